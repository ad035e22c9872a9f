"""Pure PDE (Teo & Abbass 2002) as a method: `sandbox.evolution.pde`'s ask / tell, nothing spent beyond
the evaluations."""

from __future__ import annotations

from sandbox.evolution import pde
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method


class PDE(Method):
    name = "pde"

    def __init__(self, config: pde.PDEConfig):
        self.config = config

    @classmethod
    def build(cls, settings, seed: int) -> PDE:
        return cls(pde_config(settings, seed))

    def init(self, rng):
        return pde.init(self.config, rng)

    def ask(self, rng, state):
        return pde.ask(rng, state)

    def tell(self, rng, state, X, scores, evaluator):
        return pde.tell(state, X, scores), Cost()

    def next_cost(self, state, evaluator) -> Cost:
        return Cost(forward_steps=children(state) * evaluator.steps)

    def objectives(self, state):
        return pde.state_objectives(state)

    def controllers(self, state):
        return state.X

    def counters(self, state) -> dict:
        return {"generations": state.generation, "evaluations": len(state.records)}


def pde_config(settings, seed: int) -> pde.PDEConfig:
    """The PDEConfig a comparison's settings describe (population, crossover, mutation, hidden max)."""
    return pde.PDEConfig(population=settings.population, crossover=settings.crossover, mutation=settings.mutation,
                         hidden_max=getattr(settings, "hidden_max", pde.PDEConfig.hidden_max), seed=seed)


def children(state: pde.PDEState) -> int:
    """Genomes the next ask returns: the whole population first, then M minus the survivors."""
    if state.X is None:
        return state.config.population
    return state.config.population - int(state.survived.sum())
