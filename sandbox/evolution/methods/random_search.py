"""Random search: genomes drawn from the paper's initial distribution, the best kept.

Each generation draws `population` genomes (weights N(0, 1), each hidden unit on with probability
0.5: `Genomes.random`, what PDE's first population is) from a stream of its own,
SeedSequence([RANDOM_SEARCH_KEY, seed]), so that it shares no draws with PDE's stream of the same
seed. The state is the archive of non-dominated genomes found so far (its hypervolume is the
run's), plus every evaluated distance in order (`distances`), for benchmarks that ask what the
first N draws found.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.genome import HIDDEN_MAX, Genomes
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method
from sandbox.evolution.pareto import non_dominated, objectives

RANDOM_SEARCH_KEY = 0x52414E44  # "RAND"


@dataclasses.dataclass(frozen=True)
class ArchiveState:
    X: Genomes | None = None  # the non-dominated genomes so far
    distance: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0))  # [m] (n,) of X
    distances: tuple = ()  # [m] every evaluated genome's distance (0 if invalid), in draw order
    generation: int = 0


class RandomSearch(Method):
    name = "random_search"

    def __init__(self, population: int, hidden_max: int = HIDDEN_MAX, seed: int = 0, connectivity: str = "layered",
                 init_scale: float = 1.0, clock: bool = False):
        self.population, self.hidden_max, self.seed = population, hidden_max, seed
        self.network = (connectivity, init_scale, clock)  # Genomes.random's settings

    @classmethod
    def build(cls, config: RandomSearch.Config, seed: int) -> RandomSearch:  # the settings every method has
        return cls(config.population, config.hidden_max, seed, config.connectivity, config.init_scale,
                   config.clock_inputs == "on")

    def make_rng(self, seed: int) -> np.random.Generator:
        return np.random.default_rng(np.random.SeedSequence([RANDOM_SEARCH_KEY, seed]))

    def init(self, rng):
        return ArchiveState()

    def ask(self, rng, state):
        return Genomes.random(rng, self.population, self.hidden_max, *self.network)

    def tell(self, rng, state, X, scores, evaluator):
        distance = np.where(np.asarray(scores.valid, bool) & np.isfinite(scores.distance),
                            np.asarray(scores.distance, np.float64), 0.0)
        pool = X if state.X is None else Genomes.concatenate([state.X, X])
        pool_distance = np.concatenate([state.distance, distance])
        keep = non_dominated(objectives(pool_distance, pool.hidden_units))
        return ArchiveState(pool[keep], pool_distance[keep], state.distances + tuple(distance.tolist()),
                            state.generation + 1), Cost()

    def next_cost(self, state, evaluator) -> Cost:
        return Cost(forward_steps=self.population * evaluator.genome_steps)

    def objectives(self, state):
        return objectives(state.distance, state.X.hidden_units)

    def controllers(self, state):
        return state.X

    def counters(self, state) -> dict:
        return {"generations": state.generation, "evaluations": len(state.distances)}
