"""Pareto-frontier Differential Evolution (PDE) of the creature's neural controller, as ask/tell.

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

Objectives, both minimised internally (`objectives`): -distance (invalid creatures score distance 0)
and the number of active hidden units sum(rho). Survivors keep their scores (the simulation is
deterministic), so `ask` returns only the children to evaluate; the first `ask` returns the random
initial population. `generations` counts evaluated populations, the initial one included (the
paper's M x generations = 600 genotypes). Arithmetic is float64; children are cast to float32.

The paper leaves four things open; each is a `PDEConfig` setting (docs/evolution.md repeats the reasons):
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
- `connectivity`, `init_scale`, `clock_inputs`: the network's reading (docs/paper-choices.md).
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

import numpy as np

from sandbox.errors import check_all
from sandbox.genome import CONNECTIVITIES, HIDDEN_MAX, INPUT_COUNT, OUTPUT_COUNT, Genomes, Scores  # noqa: F401 (pde.Scores)
from sandbox.evolution.pareto import DUPLICATES, FILLS, non_dominated, pde_survivors

STEPS = ("unit", "child", "weight")
FORCES = ("nonzero_cr", "always", "never")
MUTATION_SCOPES = ("weight", "unit", "child")
CLOCK_INPUTS = ("off", "on")
SURVIVOR_COUNT = 3  # step 2(b): at least three parents, so alpha_1..3 can be distinct


@dataclasses.dataclass(frozen=True)
class PDEConfig:
    population: int = 30  # M, >= 3 (paper: 20, 30)
    generations: int = 20  # evaluated populations incl. the initial one, >= 1 (paper: 30, 20)
    crossover: float = 0.2  # CR, probability per unit, [0, 1] (paper: 0, 0.1, 0.2, 0.5, 1)
    mutation: float = 0.1  # MR, probability and noise std, [0, 1] (paper: 0, 0.1, 0.2, 0.5, 1)
    hidden_max: int = HIDDEN_MAX  # hidden units in the genome, [1, 15] (paper: 15)
    seed: int = 0  # of the numpy Generator that draws every random number, >= 0
    step: str = "unit"  # N(0, 1) ratio drawn per: "unit" | "child" | "weight"
    force: str = "nonzero_cr"  # at least one variable changed: "nonzero_cr" | "always" | "never"
    mutation_scope: str = "weight"  # MR applies per: "weight" | "unit" | "child"
    fill: str = "one"  # step 2(b) labels: "one" at a time | the whole next "front"
    duplicates: str = "keep"  # identical objective vectors: "keep" all (paper) | "drop" all but the first
    connectivity: str = "layered"  # "layered" (paper) | "direct": input-to-output weights too
    init_scale: float = 1.0  # std of the initial weights, > 0 (paper: N(0, 1))
    clock_inputs: str = "off"  # "on": clock weights for SimConfig.clock_frequency (beyond the paper)

    def __post_init__(self):
        check_all([
            (self.population >= 3, f"population must be >= 3, not {self.population}"),
            (self.generations >= 1, f"generations must be >= 1, not {self.generations}"),
            (0 <= self.crossover <= 1, f"crossover must be in [0, 1], not {self.crossover}"),
            (0 <= self.mutation <= 1, f"mutation must be in [0, 1], not {self.mutation}"),
            (1 <= self.hidden_max <= HIDDEN_MAX,
             f"hidden_max must be in [1, {HIDDEN_MAX}], not {self.hidden_max}"),
            (self.seed >= 0, f"seed must be >= 0, not {self.seed}"),
            (self.step in STEPS, f"step must be one of {STEPS}, not {self.step!r}"),
            (self.force in FORCES, f"force must be one of {FORCES}, not {self.force!r}"),
            (self.mutation_scope in MUTATION_SCOPES,
             f"mutation_scope must be one of {MUTATION_SCOPES}, not {self.mutation_scope!r}"),
            (self.fill in FILLS, f"fill must be one of {FILLS}, not {self.fill!r}"),
            (self.duplicates in DUPLICATES, f"duplicates must be one of {DUPLICATES}, not {self.duplicates!r}"),
            (self.connectivity in CONNECTIVITIES,
             f"connectivity must be one of {CONNECTIVITIES}, not {self.connectivity!r}"),
            (isinstance(self.init_scale, (int, float)) and 0 < self.init_scale < float("inf"),
             f"init_scale must be a positive number, not {self.init_scale!r}"),
            (self.clock_inputs in CLOCK_INPUTS, f"clock_inputs must be one of {CLOCK_INPUTS}, not {self.clock_inputs!r}"),
        ])


@dataclasses.dataclass
class Offspring(Genomes):
    """Genomes from `ask`, with their parents' ids (which `tell` records)."""

    parent_ids: np.ndarray  # int64 (n, 3): alpha_1, alpha_2, alpha_3; -1 for the initial population

    def __post_init__(self):
        super().__post_init__()
        self.parent_ids = np.asarray(self.parent_ids, dtype=np.int64).reshape(len(self), 3)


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


def objectives(distance: np.ndarray, hidden_units: np.ndarray) -> np.ndarray:
    """F (n, 2), both minimised: (-distance [m], active hidden units)."""
    return np.column_stack([-np.asarray(distance, np.float64), np.asarray(hidden_units, np.float64)])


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
    count = config.population - len(parents)
    index = _pick_parents(rng, len(parents), count)
    child = _crossover(rng, parents, index, config)
    child = _mutate(rng, child, config)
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


def _pick_parents(rng: np.random.Generator, parent_count: int, child_count: int) -> np.ndarray:
    """(child_count, 3) indices alpha_1, alpha_2, alpha_3, all distinct.

    With fewer than three parents (impossible: M >= 3 and step 2(b) keeps three) they repeat.
    """
    if parent_count < 3:
        return rng.integers(parent_count, size=(child_count, 3))
    # a random permutation per child, first three taken: uniform alpha_1, distinct supporters
    return np.argsort(rng.random((child_count, parent_count)), axis=1)[:, :3]


def _crossover(rng: np.random.Generator, parents: Genomes, index: np.ndarray, config: PDEConfig) -> dict:
    """Eqs 1-6 in float64: per hidden unit (its w_ih column and rho bit) and per output unit (its
    w_ho column), with probability CR, alpha_1 + N(0, 1) (alpha_2 - alpha_3); else alpha_1."""
    n, hidden = len(index), config.hidden_max
    a = [
        {name: getattr(parents, name)[index[:, k]].astype(np.float64) for name in ("w_ih", "w_ho", "rho")}
        for k in range(3)  # alpha_1, alpha_2, alpha_3
    ]
    cross_h = rng.random((n, hidden)) < config.crossover
    cross_o = rng.random((n, OUTPUT_COUNT)) < config.crossover
    _force_one(rng, cross_h, cross_o, config)
    s_ih, s_rho, s_ho = _steps(rng, n, hidden, config.step)
    trial_ih = a[0]["w_ih"] + s_ih * (a[1]["w_ih"] - a[2]["w_ih"])  # eq 1
    trial_rho = (a[0]["rho"] + s_rho * (a[1]["rho"] - a[2]["rho"]) >= 0.5).astype(np.float64)  # eq 2
    trial_ho = a[0]["w_ho"] + s_ho * (a[1]["w_ho"] - a[2]["w_ho"])  # eq 5
    child = {
        "w_ih": np.where(cross_h[:, None, :], trial_ih, a[0]["w_ih"]),  # eqs 1, 3
        "rho": np.where(cross_h, trial_rho, a[0]["rho"]),  # eqs 2, 4
        "w_ho": np.where(cross_o[:, None, :], trial_ho, a[0]["w_ho"]),  # eqs 5, 6
    }
    for name, values in parents.extras().items():  # after every draw of the paper's arrays
        p = [values[index[:, k]].astype(np.float64) for k in range(3)]
        to_hidden = name == "w_ch"
        ratio = s_ih if to_hidden else s_ho
        if config.step == "weight":  # s_ih, s_ho are shaped for w_ih, w_ho: one ratio per weight of this array
            ratio = rng.standard_normal(p[0].shape)
        cross = cross_h if to_hidden else cross_o
        child[name] = np.where(cross[:, None, :], p[0] + ratio * (p[1] - p[2]), p[0])  # eqs 1, 3 or 5, 6
    return child


def _force_one(rng: np.random.Generator, cross_h: np.ndarray, cross_o: np.ndarray, config: PDEConfig) -> None:
    """'At least one variable must be changed': cross one random unit of each child that has none."""
    # drawn whatever the setting, so the random stream (and the run) differs only where forcing acts
    unit = rng.integers(cross_h.shape[1] + cross_o.shape[1], size=len(cross_h))
    if config.force == "never" or (config.force == "nonzero_cr" and config.crossover == 0):
        return
    none = ~(cross_h.any(axis=1) | cross_o.any(axis=1))
    hidden = none & (unit < cross_h.shape[1])
    cross_h[np.flatnonzero(hidden), unit[hidden]] = True
    output = none & ~hidden
    cross_o[np.flatnonzero(output), unit[output] - cross_h.shape[1]] = True


def _steps(rng: np.random.Generator, n: int, hidden: int, step: str):
    """The N(0, 1) ratios for w_ih (n, 13, H), rho (n, H) and w_ho (n, H+1, 8), broadcastable."""
    if step == "child":
        s = rng.standard_normal(n)
        return s[:, None, None], s[:, None], s[:, None, None]
    if step == "unit":  # a hidden unit's weights and its bit share one ratio
        s_h, s_o = rng.standard_normal((n, hidden)), rng.standard_normal((n, OUTPUT_COUNT))
        return s_h[:, None, :], s_h, s_o[:, None, :]
    shapes = ((n, INPUT_COUNT, hidden), (n, hidden), (n, hidden + 1, OUTPUT_COUNT))
    return tuple(rng.standard_normal(shape) for shape in shapes)


def _mutate(rng: np.random.Generator, child: dict, config: PDEConfig) -> dict:
    """Eqs 7-9: with probability MR add N(0, MR) to a weight (eqs 7, 8) and flip a bit (eq 9)."""
    mr, n, hidden = config.mutation, len(child["rho"]), config.hidden_max
    if config.mutation_scope == "weight":
        m_ih = rng.random(child["w_ih"].shape) < mr
        m_rho = rng.random(child["rho"].shape) < mr
        m_ho = rng.random(child["w_ho"].shape) < mr
    elif config.mutation_scope == "unit":  # a hidden unit's column and its bit together
        m_rho = rng.random((n, hidden)) < mr
        m_ih, m_ho = m_rho[:, None, :], (rng.random((n, OUTPUT_COUNT)) < mr)[:, None, :]
    else:
        m = rng.random(n) < mr
        m_ih, m_rho, m_ho = m[:, None, None], m[:, None], m[:, None, None]
    # the noise is multiplied by the mask, so unmutated weights stay bit-identical
    mutated = {
        "w_ih": child["w_ih"] + m_ih * rng.normal(0.0, mr, child["w_ih"].shape),  # eq 7
        "w_ho": child["w_ho"] + m_ho * rng.normal(0.0, mr, child["w_ho"].shape),  # eq 8
        "rho": np.where(m_rho, 1.0 - child["rho"], child["rho"]),  # eq 9
    }
    for name in (n for n in ("w_io", "w_ch", "w_co") if n in child):  # after the paper's draws
        values = child[name]
        mask = m_ih if name == "w_ch" else m_ho  # the unit's (or the child's) decision
        if config.mutation_scope == "weight":
            mask = rng.random(values.shape) < mr
        mutated[name] = values + mask * rng.normal(0.0, mr, values.shape)  # eqs 7, 8
    return mutated
