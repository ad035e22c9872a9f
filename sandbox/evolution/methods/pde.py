"""Pure PDE (Teo & Abbass 2002) as a method: `sandbox.evolution.pde`'s ask / tell, nothing spent beyond
the evaluations."""

from __future__ import annotations

import dataclasses

from sandbox.evolution import pde
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method
from sandbox.evolution.methods.settings import MethodConfig, choice
from sandbox.evolution.pareto import DUPLICATES, FILLS


class PDE(Method):
    name = "pde"

    @dataclasses.dataclass(frozen=True)
    class Config(MethodConfig):
        """`sandbox.evolution.pde.PDEConfig` without the run's generations and seed."""

        crossover: float = 0.2  # CR, probability per unit, [0, 1] (paper: 0, 0.1, 0.2, 0.5, 1)
        mutation: float = 0.1  # MR, probability and noise std, [0, 1] (paper: 0, 0.1, 0.2, 0.5, 1)
        step: str = choice("unit", pde.STEPS)  # the N(0, 1) crossover ratio is drawn per unit, child or weight
        force: str = choice("nonzero_cr", pde.FORCES)  # force one changed unit: unless CR = 0, always, never
        mutation_scope: str = choice("weight", pde.MUTATION_SCOPES)  # MR applies per weight, unit or child
        fill: str = choice("one", FILLS)  # top the survivors up to 3 one at a time or by whole fronts
        duplicates: str = choice("keep", DUPLICATES)  # equal objectives: keep all (paper) or drop all but the oldest

        def __post_init__(self):
            super().__post_init__()
            self.pde_config(seed=0)  # PDEConfig checks the rest

        def pde_config(self, seed: int, generations: int = pde.PDEConfig.generations) -> pde.PDEConfig:
            fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(PDE.Config)}
            return pde.PDEConfig(**fields, generations=generations, seed=seed)

        @classmethod
        def of(cls, config: pde.PDEConfig) -> PDE.Config:
            """The settings of a PDEConfig (its generations and seed are the run's, not the method's)."""
            return cls(**{f.name: getattr(config, f.name) for f in dataclasses.fields(PDE.Config)})

    def __init__(self, config: pde.PDEConfig):
        self.config = config

    @classmethod
    def build(cls, config: PDE.Config, seed: int) -> PDE:
        return cls(config.pde_config(seed))

    def init(self, rng):
        return pde.init(self.config, rng)

    def ask(self, rng, state):
        return pde.ask(rng, state)

    def tell(self, rng, state, X, scores, evaluator):
        return pde.tell(state, X, scores), Cost()

    def next_cost(self, state, evaluator) -> Cost:
        return Cost(forward_steps=children(state) * evaluator.genome_steps)

    def objectives(self, state):
        return pde.state_objectives(state)

    def controllers(self, state):
        return state.X

    def counters(self, state) -> dict:
        return {"generations": state.generation, "evaluations": len(state.records)}


def children(state: pde.PDEState) -> int:
    """Genomes the next ask returns: the whole population first, then M minus the survivors."""
    if state.X is None:
        return state.config.population
    return state.config.population - int(state.survived.sum())
