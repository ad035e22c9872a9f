"""Pareto-frontier Differential Evolution (PDE) of the creature's neural controller: its settings
(`PDEConfig`), the algorithm as init / ask / tell, and the method `PDE` that runs it in the driver.

Teo & Abbass (2002), "Multi-Objectivity for Brain-Behavior Evolution of a Physically-Embodied
Organism", section "Controller Evolution Using PDE" (after Abbass 2001; 2002):
  1. a random population: weights N(0, 1), each rho_h = 1 with probability 0.5;
  2. repeat: (a) evaluate, label the non-dominated; (b) while fewer than 3 are labelled, label a
     non-dominated member of the unlabelled rest; (c) delete the unlabelled; (d) breed until the
     population has M members again: main parent alpha_1 and supporting parents alpha_2, alpha_3,
     crossover (eqs 1-6) then mutation (eqs 7-9);
  3. until the last generation.

Parents: alpha_1 uniform among the survivors, alpha_2 and alpha_3 uniform among the others, all
three distinct; that needs three survivors, which step 2(b) guarantees because M >= 3 is enforced.

Objectives, both minimised internally (`sandbox.evolution.pareto.objectives`): -distance (invalid
creatures score distance 0) and the number of active hidden units sum(rho). Survivors keep their
scores (the simulation is deterministic), so `ask` returns only the children to evaluate; the first
`ask` returns the random initial population. Crossover and mutation are the operators of
`sandbox.evolution.operators`; arithmetic is float64, children are cast to float32. How many
generations a run has and its seed are the run's (`sandbox.evolution.evolve.EvolveConfig`), not
PDE's: `ask` and `tell` go on for as long as they are called, drawing from the rng they are given.

The paper leaves four things open; each is a `PDEConfig` setting (docs/reference/evolution.md repeats the reasons):
- `step`: the N(0, 1) ratio of eqs 1, 2, 5 drawn per "unit" (default), per "child" or per
  "weight". The crossover decision is per unit, so one ratio per unit moves a unit's whole
  incoming weight vector (and its bit) along the supporting parents' difference, the
  differential move of DE, while different units still take different steps.
- `force`: "At least one variable must be changed." "nonzero_cr" (default): a child for which no
  unit was picked gets one unit, chosen uniformly among the hidden and output units, crossed over,
  unless CR = 0, so that CR = 0 with MR = 0 generates no variation at all, as the paper states.
  "always" forces even at CR = 0 (DE's j_rand); "never" does not force. A forced unit is
  "changed" in the sense of crossed over: where alpha_2 and alpha_3 agree (often for a bit) its
  value stays alpha_1's.
- `mutation_scope`: the probability MR of eqs 7-9 applies per "weight" (default: every weight and
  every bit independently, like the per-variable equations themselves; per "child", eq 9 would
  flip every bit of a mutated child at once, inverting its architecture), per "unit" (a unit's
  column and its bit together) or per "child". The paper has one mutation rate, so MR is both
  that probability and the standard deviation of the noise N(0, MR), and lies in [0, 1].
- `fill`: step 2(b) labels one non-dominated member of the rest at a time ("one", the paper's
  wording) or the whole next front ("front"); see `sandbox.evolution.pareto.pde_survivors`.
- `connectivity`, `init_scale`, `clock_inputs`: the network's reading (docs/reference/paper-choices.md).
  "direct" genomes carry input-to-output weights w_io: crossover treats column w_io[:, o] as part
  of output unit o's incoming vector (the mask and ratio of eq 5), mutation adds N(0, MR) per weight
  as eq 8. Clock weights (`clock_inputs` "on", beyond the paper) belong to the unit they feed: w_ch's
  column h to hidden unit h (eqs 1, 7), w_co's column o to output unit o (eqs 5, 8). Every draw for
  them comes after the paper's, so the layered network's random stream is unchanged.
- `duplicates`: members with identical objectives are all non-dominated and all kept ("keep", the
  paper's rule) or only the first (oldest) of them is labelled in step 2(a) ("drop"), which stops
  copies that differ only in unused weights from flooding long runs.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sandbox.errors import check_all
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method
from sandbox.evolution.methods.settings import MethodConfig, choice
from sandbox.evolution.operators import FORCES, MUTATION_SCOPES, STEPS, de_crossover, mutate, pick_parents
from sandbox.evolution.pareto import DUPLICATES, FILLS, non_dominated, objectives, pde_survivors
from sandbox.genome import Genomes, Scores  # noqa: F401 (pde.Scores, as a notebook scores a generation)

SURVIVOR_COUNT = 3  # step 2(b): at least three parents, so alpha_1..3 can be distinct
RUN_FIELDS = ("generations", "seed")  # what this config held before they became the run's (EvolveConfig)


@dataclasses.dataclass(frozen=True)
class PDEConfig(MethodConfig):
    """PDE's settings: the population and network every method has, and these (`PDE.Config`)."""

    crossover: float = 0.2  # CR, probability per unit, [0, 1] (paper: 0, 0.1, 0.2, 0.5, 1)
    mutation: float = 0.1  # MR, probability and noise std, [0, 1] (paper: 0, 0.1, 0.2, 0.5, 1)
    step: str = choice("unit", STEPS)  # the N(0, 1) crossover ratio is drawn per unit, child or weight
    force: str = choice("nonzero_cr", FORCES)  # force one changed unit: unless CR = 0, always, never
    mutation_scope: str = choice("weight", MUTATION_SCOPES)  # MR applies per weight, unit or child
    fill: str = choice("one", FILLS)  # top the survivors up to 3 one at a time or by whole fronts
    duplicates: str = choice("keep", DUPLICATES)  # equal objectives: keep all (paper) or drop all but the oldest

    def __post_init__(self):
        super().__post_init__()
        check_all([(_rate(getattr(self, name)), f"{name} must be a number, not {getattr(self, name)!r}")
                   for name in ("crossover", "mutation")])
        check_all([
            (self.population >= 3, f"population must be >= 3, not {self.population}"),
            (0 <= self.crossover <= 1, f"crossover must be in [0, 1], not {self.crossover}"),
            (0 <= self.mutation <= 1, f"mutation must be in [0, 1], not {self.mutation}"),
            (self.step in STEPS, f"step must be one of {STEPS}, not {self.step!r}"),
            (self.force in FORCES, f"force must be one of {FORCES}, not {self.force!r}"),
            (self.mutation_scope in MUTATION_SCOPES,
             f"mutation_scope must be one of {MUTATION_SCOPES}, not {self.mutation_scope!r}"),
            (self.fill in FILLS, f"fill must be one of {FILLS}, not {self.fill!r}"),
            (self.duplicates in DUPLICATES, f"duplicates must be one of {DUPLICATES}, not {self.duplicates!r}"),
        ])

    def __setstate__(self, state: dict):
        # a checkpoint written when this config also held the run's generations and seed resumes:
        # those two are the run's now, and its checkpoint's RunState still carries them
        fields = {f.name for f in dataclasses.fields(self)}
        self.__dict__.update({k: v for k, v in state.items() if k in fields or k not in RUN_FIELDS})


def _rate(value) -> bool:  # a bool is not a rate, nor is text
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_)) \
        and math.isfinite(value)


@dataclasses.dataclass(frozen=True)
class Offspring(Genomes):
    """Genomes from `ask`, with their parents' ids (which `tell` records)."""

    parent_ids: np.ndarray  # int64 (n, 3): alpha_1, alpha_2, alpha_3; -1 for the initial population

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "parent_ids", np.asarray(self.parent_ids, dtype=np.int64).reshape(len(self), 3))


@dataclasses.dataclass(frozen=True)
class PDEState:
    config: PDEConfig
    generation: int = 0  # evaluated populations so far
    X: Genomes | None = None  # the evaluated population, n = M after every tell
    ids: np.ndarray | None = None  # int64 (n,): unique, in order of evaluation
    distance: np.ndarray | None = None  # [m] float64 (n,), 0 where invalid
    valid: np.ndarray | None = None  # bool (n,)
    survived: np.ndarray | None = None  # bool (n,): kept by steps 2(a)-(c), the parents of the next brood
    next_id: int = 0
    records: tuple = ()  # one dict per evaluated individual, for evaluations.csv


def init(config: PDEConfig, rng: np.random.Generator | None = None) -> PDEState:
    """A state with no population yet; `rng` is accepted for the evosax shape, the first ask draws."""
    return PDEState(config=config)


def state_objectives(state: PDEState) -> np.ndarray:
    return objectives(state.distance, state.X.hidden_units)


def front_mask(state: PDEState) -> np.ndarray:
    """The non-dominated members of the current population, (n,) bool."""
    return non_dominated(state_objectives(state))


def ask(rng: np.random.Generator, state: PDEState) -> Offspring:
    """The genomes to evaluate: the initial population first, then the children refilling M."""
    config = state.config
    if state.X is None:
        X = Genomes.random(rng, config.population, config.hidden_max, config.connectivity, config.init_scale,
                           config.clock_inputs == "on")
        return Offspring(X.w_ih, X.w_ho, X.rho, np.full((len(X), 3), -1), **X.extras())
    parents = state.X[state.survived]
    parent_ids = state.ids[state.survived]
    index = pick_parents(rng, len(parents), config.population - len(parents))
    child = de_crossover(rng, parents, index, config.crossover, config.step, config.force)
    child = mutate(rng, child, config.mutation, config.mutation_scope)
    extras = {name: child[name] for name in parents.extras()}
    return Offspring(child["w_ih"], child["w_ho"], child["rho"], parent_ids[index], **extras)


def tell(state: PDEState, genomes: Genomes, scores) -> PDEState:
    """Add the evaluated genomes to the survivors, label the next survivors; a new state."""
    expected = state.config.population - (0 if state.X is None else int(state.survived.sum()))
    if len(genomes) != expected:
        raise ValueError(f"tell expects {expected} evaluated genomes (the last ask), not {len(genomes)}")
    valid = np.asarray(scores.valid, dtype=bool) & np.isfinite(scores.distance)
    distance = np.where(valid, np.asarray(scores.distance, dtype=np.float64), 0.0)
    new_ids = state.next_id + np.arange(len(genomes), dtype=np.int64)
    told = Genomes(genomes.w_ih, genomes.w_ho, genomes.rho, **genomes.extras())
    if state.X is None:
        X, ids, all_distance, all_valid = told, new_ids, distance, valid
    else:
        keep = state.survived
        X = Genomes.concatenate([state.X[keep], told])
        ids = np.concatenate([state.ids[keep], new_ids])
        all_distance = np.concatenate([state.distance[keep], distance])
        all_valid = np.concatenate([state.valid[keep], valid])
    survived = pde_survivors(objectives(all_distance, X.hidden_units), SURVIVOR_COUNT, state.config.fill,
                             state.config.duplicates)
    parent_ids = getattr(genomes, "parent_ids", np.full((len(genomes), 3), -1))
    records = _records(state.generation, new_ids, parent_ids, told.hidden_units, distance, valid,
                       survived[len(X) - len(told):])
    return dataclasses.replace(
        state, generation=state.generation + 1, X=X, ids=ids, distance=all_distance, valid=all_valid,
        survived=survived, next_id=state.next_id + len(told), records=state.records + records,
    )


def _records(generation, ids, parent_ids, hidden_units, distance, valid, survived) -> tuple:
    return tuple(
        {"generation": generation, "id": int(ids[k]), "parent_ids": [int(p) for p in parent_ids[k] if p >= 0],
         "hidden_units": int(hidden_units[k]), "distance": float(distance[k]), "valid": bool(valid[k]),
         "survived": bool(survived[k])}
        for k in range(len(ids))
    )


def children(state: PDEState) -> int:
    """Genomes the next ask returns: the whole population first, then M minus the survivors."""
    if state.X is None:
        return state.config.population
    return state.config.population - int(state.survived.sum())


class PDE(Method):
    """Pure PDE in the driver: this module's ask / tell, nothing spent beyond the evaluations."""

    name = "pde"
    Config = PDEConfig

    def __init__(self, config: PDEConfig):
        self.config = config

    @classmethod
    def build(cls, config: PDEConfig, seed: int) -> PDE:
        return cls(config)  # every draw comes from the driver's rng of `seed`

    def init(self, rng):
        return init(self.config, rng)

    def ask(self, rng, state):
        return ask(rng, state)

    def tell(self, rng, state, X, scores, evaluator):
        return tell(state, X, scores), Cost()

    def next_cost(self, state, evaluator) -> Cost:
        return Cost(forward_steps=children(state) * evaluator.genome_steps)

    def objectives(self, state):
        return state_objectives(state)

    def controllers(self, state):
        return state.X

    def counters(self, state) -> dict:
        return {"generations": state.generation, "evaluations": len(state.records)}
