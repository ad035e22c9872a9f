"""What an evolution method is: ask / tell over a population of genomes, and what it spends.

A method is a small class (one file each, listed in `sandbox.evolution.methods.METHODS`) with its
own settings, `SomeMethod.Config` (a frozen dataclass, `sandbox.evolution.methods.settings`). Its
public calls:

    method = SomeMethod.build(SomeMethod.Config(population=20), seed)
    state = method.init(rng)
    X = method.ask(rng, state)                 # the genomes to simulate
    state, spent = method.tell(rng, state, X, scores, evaluator)
    method.next_cost(state, evaluator)         # worst-case Cost of the next generation
    method.objectives(state), method.controllers(state), method.counters(state)

`sandbox.evolution.driver.run` owns the loop; evaluation stays outside the method, so a notebook can drive
one generation at a time or swap the evaluator. `tell` returns what the method spent beyond the
driver's evaluation of X (a hybrid's fine-tuning), so each method owns its own costs.

`sandbox evolve`, `sandbox compare` and `sandbox sweep` generate their options and grid keys from
`Config`, so a method with settings of its own needs nothing beyond its file and a registry line.
"""

from __future__ import annotations

import numpy as np

from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.settings import MethodConfig  # noqa: F401 (a new method's base settings)
from sandbox.genome import Genomes


class Method:
    name: str = ""  # the registry key, as `--method` and `--methods` spell it
    uses_gradients: bool = False  # simulates on a tape (so torch is loaded before timing starts)
    Config = MethodConfig  # its settings; a subclass with settings of its own extends it

    @classmethod
    def build(cls, config, seed: int) -> Method:
        """The method with settings `config` (a `cls.Config`), drawing from `seed`'s stream."""
        raise NotImplementedError

    def make_rng(self, seed: int) -> np.random.Generator:
        """The stream every random draw of a run comes from."""
        return np.random.default_rng(seed)

    def init(self, rng: np.random.Generator):
        raise NotImplementedError

    def ask(self, rng: np.random.Generator, state) -> Genomes:
        raise NotImplementedError

    def tell(self, rng: np.random.Generator, state, X: Genomes, scores, evaluator) -> tuple[object, Cost]:
        raise NotImplementedError

    def next_cost(self, state, evaluator) -> Cost:
        raise NotImplementedError

    def objectives(self, state) -> np.ndarray:
        """F (n, 2) of the current population, both minimised: (-distance [m], hidden units)."""
        raise NotImplementedError

    def controllers(self, state) -> Genomes:
        """The creatures of the current population, in the order of `objectives`."""
        raise NotImplementedError

    def counters(self, state) -> dict:
        """Method-specific counts for the run's record (generations, tunings, ...)."""
        return {}
