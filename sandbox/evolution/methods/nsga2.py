"""NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002) from pymoo, on the paper's genome and objectives.

The standard multi-objective algorithm as a baseline for the paper's PDE: pymoo's own `NSGA2`
(binary tournament by rank and crowding, SBX crossover, polynomial mutation, rank-and-crowding
survival, duplicates eliminated), driven through its ask / tell interface; evaluation stays in our
driver, which simulates the Genomes decoded from pymoo's population, and `tell` passes our scores
back as F = (-distance, hidden units), both minimised, invalid creatures at distance 0.

Encoding, n_var = 13 H + 8 (H + 1) + H = 338 reals for H = 15:
- the weights w_ih (13, H) then w_ho (H + 1, 8), row-major, bounded to [-b, b] (`weight_bound`):
  SBX and polynomial mutation need bounds and scale their steps to them. b = 10 puts the paper's
  N(0, 1) start well inside (clipping changes none of its draws in practice). PDE, unbounded,
  reaches |w| of 18 to 39 in its final populations at the paper's budget (5 seeds), but in a
  quick measurement (docs/studies/methods-settings.md) b = 40, which covers that, gave NSGA-II the same
  hypervolume as b = 10 (medians 56.5 and 55.0 over 5 seeds) and b = 5 a lower one (49.9);
- each hidden-unit switch rho_h as a real s_h in [0, 1], on when s_h >= 0.5. SBX and mutation move
  s_h like any variable, so a switch flips when its real crosses 0.5; the unit's weights stay in
  the genome while it is off, as in PDE.
The initial population is the paper's (and PDE's) initial distribution: weights N(0, 1) clipped to
the bounds, s_h ~ U(0, 1), so each unit is on with probability 0.5; it is drawn from the run's rng,
which also seeds pymoo's own generator, so a seed gives the same run bit for bit.

The state holds the pymoo algorithm, which pickles (the driver's checkpoints). `ask` works on a
deep copy of it and hands that copy to `tell` with the genomes, so a state is never changed.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from sandbox.errors import UsageError, check_all
from sandbox.genome import HIDDEN_MAX, INPUT_COUNT, OUTPUT_COUNT, Genomes, flat_weights, unflatten, weight_count
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method
from sandbox.evolution.methods.settings import MethodConfig


@dataclasses.dataclass(frozen=True)
class NSGA2Config:
    option_prefix = "nsga2"  # its settings are --nsga2-weight-bound, ... (sandbox.evolution.methods.settings)
    weight_bound: float = 10.0  # b: weights lie in [-b, b], > 0 (measured: 5, 10, 40; the start is N(0, 1))
    crossover_eta: float = 15.0  # SBX distribution index, > 0 (pymoo's NSGA2 default)
    crossover_prob: float = 0.9  # SBX probability per mating, [0, 1] (pymoo's default)
    mutation_eta: float = 20.0  # polynomial mutation index, > 0 (pymoo's default; 1/n_var per variable)

    def __post_init__(self):
        check_all([
            (self.weight_bound > 0 and np.isfinite(self.weight_bound),
             f"nsga2 weight_bound must be a positive number, not {self.weight_bound}"),
            (self.crossover_eta > 0 and self.mutation_eta > 0,
             f"nsga2 crossover_eta and mutation_eta must be > 0, not {self.crossover_eta}, {self.mutation_eta}"),
            (0 <= self.crossover_prob <= 1, f"nsga2 crossover_prob must be in [0, 1], not {self.crossover_prob}"),
        ])


@dataclasses.dataclass(frozen=True)
class AskedGenomes(Genomes):
    """Genomes from `ask`, with the pymoo algorithm and population they were decoded from."""

    asked: tuple = ()  # (algorithm after its ask, the pymoo Population asked for)


@dataclasses.dataclass(frozen=True)
class NSGA2State:
    algorithm: object  # pymoo NSGA2, set up; its population is the current one once told
    generation: int = 0
    evaluations: int = 0
    exhausted: bool = False  # pymoo's mating produced no new (non-duplicate) offspring


def encode(X: Genomes, switches: np.ndarray) -> np.ndarray:
    """(n, n_var) pymoo variables: the weights, then the switches' reals `switches` (n, H)."""
    return np.concatenate([flat_weights(X.w_ih, X.w_ho), switches], axis=1).astype(np.float64)


def decode(x: np.ndarray, hidden_max: int) -> Genomes:
    """Genomes of pymoo variables (n, n_var): weights as they are, rho_h = s_h >= 0.5."""
    x = np.asarray(x, np.float64).reshape(-1, weight_count(hidden_max) + hidden_max)
    w_ih, w_ho = unflatten(x[:, :weight_count(hidden_max)], hidden_max)
    return Genomes(w_ih, w_ho, (x[:, weight_count(hidden_max):] >= 0.5).astype(np.int8))


def initial_variables(rng: np.random.Generator, population: int, hidden_max: int, bound: float,
                      init_scale: float = 1.0) -> np.ndarray:
    """The paper's initial distribution, encoded: weights N(0, init_scale) clipped to [-b, b], s_h ~ U(0, 1)."""
    weights = rng.standard_normal((population, weight_count(hidden_max)))
    weights = np.clip(weights if init_scale == 1.0 else init_scale * weights, -bound, bound)
    return np.concatenate([weights, rng.uniform(size=(population, hidden_max))], axis=1)


class NSGA2(Method):
    name = "nsga2"

    @dataclasses.dataclass(frozen=True)
    class Config(MethodConfig, NSGA2Config):
        def __post_init__(self):
            MethodConfig.__post_init__(self)
            NSGA2Config.__post_init__(self)
            # pymoo's variables encode the paper's arrays only
            check_all([(self.connectivity == "layered", "nsga2 takes connectivity layered only"),
                       (self.clock_inputs == "off", "nsga2 takes clock_inputs off only")])

    def __init__(self, population: int, hidden_max: int = HIDDEN_MAX, config: NSGA2Config = NSGA2Config(),
                 init_scale: float = 1.0):
        if population < 2:
            raise UsageError(f"nsga2 population must be >= 2, not {population}")
        self.population, self.hidden_max, self.config = population, hidden_max, config
        self.init_scale = init_scale

    @classmethod
    def build(cls, config: NSGA2.Config, seed: int) -> NSGA2:
        return cls(config.population, config.hidden_max, config, config.init_scale)  # an NSGA2.Config is an NSGA2Config

    def init(self, rng):
        from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
        from pymoo.core.problem import Problem
        from pymoo.core.termination import NoTermination
        from pymoo.operators.crossover.sbx import SBX
        from pymoo.operators.mutation.pm import PM

        b, H = self.config.weight_bound, self.hidden_max
        lower = np.concatenate([np.full(weight_count(H), -b), np.zeros(H)])
        upper = np.concatenate([np.full(weight_count(H), b), np.ones(H)])
        problem = Problem(n_var=len(lower), n_obj=2, xl=lower, xu=upper)  # never evaluated by pymoo
        algorithm = PymooNSGA2(pop_size=self.population, sampling=initial_variables(rng, self.population, H, b, self.init_scale),
                               crossover=SBX(eta=self.config.crossover_eta, prob=self.config.crossover_prob),
                               mutation=PM(eta=self.config.mutation_eta), eliminate_duplicates=True)
        algorithm.setup(problem, termination=NoTermination(), seed=int(rng.integers(2**32)), verbose=False)
        return NSGA2State(algorithm)

    def ask(self, rng, state):
        algorithm = copy.deepcopy(state.algorithm)
        pop = None if state.exhausted else algorithm.ask()
        X = decode(np.zeros((0, weight_count(self.hidden_max) + self.hidden_max)) if pop is None else pop.get("X"),
                   self.hidden_max)
        return AskedGenomes(X.w_ih, X.w_ho, X.rho, (algorithm, pop))

    def tell(self, rng, state, X, scores, evaluator):
        from pymoo.core.evaluator import Evaluator
        from pymoo.problems.static import StaticProblem

        algorithm, pop = X.asked
        if pop is None:
            return dataclasses.replace(state, exhausted=True), Cost()
        valid = np.asarray(scores.valid, bool) & np.isfinite(scores.distance)
        distance = np.where(valid, np.asarray(scores.distance, np.float64), 0.0)
        F = np.column_stack([-distance, X.hidden_units.astype(np.float64)])
        Evaluator().eval(StaticProblem(algorithm.problem, F=F), pop)
        algorithm.tell(infills=pop)
        return NSGA2State(algorithm, state.generation + 1, state.evaluations + len(X)), Cost()

    def next_cost(self, state, evaluator) -> Cost:
        if state.exhausted:
            return Cost()
        count = self.population if state.generation == 0 else state.algorithm.n_offsprings
        return Cost(forward_steps=count * evaluator.genome_steps)

    def objectives(self, state):
        return np.asarray(state.algorithm.pop.get("F"), np.float64)

    def controllers(self, state):
        return decode(state.algorithm.pop.get("X"), self.hidden_max)

    def counters(self, state) -> dict:
        return {"generations": state.generation, "evaluations": state.evaluations}
