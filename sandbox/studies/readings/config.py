"""What the readings study runs: every open reading of the paper as a named `Reading` (its
SimConfig and PDE-method changes, a one-line justification, what the paper's text says of it), the
seeds that choose and those that confirm, the screen a reading shares, the settings every cell of a
study directory shares (`ReadingsConfig`), and a reading's world and run settings.
"""

from __future__ import annotations

import dataclasses

from sandbox.errors import UsageError
from sandbox.evolution.evolve import evolve_config
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.settings import options
from sandbox.sim.config import ORIGINAL_READINGS, SimConfig

TEXT = {  # what the paper's text says of a reading (docs/reference/paper-choices.md, decision rule 1)
    "original": "the sandbox's original reading",
    "allowed": "the text allows it (says nothing against it)",
    "adds": "the text has no such thing (eqs 1-8 list no such weights): a setting, never a default",
    "excluded": "the text excludes it: measured for comparison only",
    "beyond": "beyond the paper: for comparing reactive and rhythmic controllers",
}


@dataclasses.dataclass(frozen=True)
class Reading:
    name: str  # also its directory name
    why: str  # the one-line justification
    text: str  # a key of TEXT
    sim: tuple[tuple[str, object], ...] = ()  # SimConfig fields and their values
    method: tuple[tuple[str, object], ...] = ()  # PDE settings (option keys) and their values
    baseline: str = "original"  # the reading its paired p is taken against

    def record(self) -> dict:
        return {"sim": [list(c) for c in self.sim], "method": [list(c) for c in self.method],
                "text": self.text, "baseline": self.baseline}


SEARCH = (("crossover", 0.5), ("mutation", 0.2))  # the champion's rates, inside the paper's band
FORCE, TANH, DIRECT = ("touch", "force"), ("hidden_activation", "tanh"), ("connectivity", "direct")
CLOCK, CLOCK_INPUTS = ("clock_frequency", 1.0), ("clock_inputs", "on")  # the clock's signal and its weights
FRONT_BACK, FILTER, POSITION = ("joint_orientation", "front_back"), ("touch_filter", 0.05), ("motor_targets", "position")
READINGS = (
    Reading("original", "the original readings: binary touch, logistic hidden units, layered network", "original"),
    Reading("search_cr0.5_mr0.2", "CR 0.5, MR 0.2: another point of the paper's high-quality band", "allowed",
            method=SEARCH),
    Reading("touch_force", "touch reads the foot's normal force over a quarter of the standing weight", "allowed",
            sim=(FORCE,)),
    Reading("tanh", "hidden units tanh: no activation is named", "allowed", sim=(TANH,)),
    Reading("direct", "input-to-output weights (the authors' later thesis)", "adds", method=(DIRECT,)),
    Reading("angle_unit", "joint angles scaled to [-1, 1] over their range: a sensor's units are free",
            "allowed", sim=(("angle_encoding", "unit"),)),
    Reading("orient_front_back", "front and back legs mirrored, as a real quadruped's", "allowed",
            sim=(("joint_orientation", "front_back"),)),
    Reading("orient_left_right", "left and right legs mirrored", "allowed", sim=(("joint_orientation", "left_right"),)),
    Reading("orient_both", "front-back and left-right mirrored", "allowed", sim=(("joint_orientation", "both"),)),
    Reading("delay_5", "sensors lag 5 control steps (83 ms): a lag can make a loop oscillate", "allowed",
            sim=(("sensor_delay", 5),)),
    Reading("limit_bounce", "joint limits without damping: restitution at the stops", "allowed",
            sim=(("limit_damping", 0.0),)),
    Reading("torque_5nm", "torque limit 5 N m instead of 30: a servo sized to the 5 kg body", "allowed",
            sim=(("motor_torque_scale", 1.0 / 6.0),)),
    Reading("step_1/30", "one timestep 1/30 s (16 substeps): the timestep's length is not given", "allowed",
            sim=(("control_dt", 1.0 / 30.0), ("substeps", 16))),
    Reading("init_scale_3", "initial weights N(0, 3^2): the text says N(0, 1)", "excluded",
            method=(("init_scale", 3.0),)),
    Reading("clock_1hz", "a 1 Hz sine and cosine input to the hidden units (a CPG's clock)", "beyond",
            sim=(CLOCK,), method=(CLOCK_INPUTS,)),
    Reading("force_tanh", "force touch with tanh hidden units: both allowed", "allowed", sim=(FORCE, TANH)),
    Reading("force_tanh_cr0.5_mr0.2", "force touch, tanh, at CR 0.5, MR 0.2", "allowed", sim=(FORCE, TANH),
            method=SEARCH, baseline="search_cr0.5_mr0.2"),
    Reading("force_direct", "force touch with input-to-output weights", "adds", sim=(FORCE,), method=(DIRECT,)),
    Reading("force_direct_tanh", "force touch, tanh, input-to-output weights", "adds", sim=(FORCE, TANH),
            method=(DIRECT,)),
    Reading("direct_tanh", "tanh with input-to-output weights", "adds", sim=(TANH,), method=(DIRECT,)),
    Reading("clock_direct", "the 1 Hz clock with input-to-output weights", "beyond",
            sim=(CLOCK,), method=(DIRECT, CLOCK_INPUTS)),
    # On top of the defaults (force touch, tanh), the readings the gait audit points at: each
    # judged against force_tanh, the reading it would replace.
    Reading("force_tanh_front_back", "force, tanh, back legs mirrored as a real quadruped's", "allowed",
            sim=(FORCE, TANH, FRONT_BACK), baseline="force_tanh"),
    Reading("force_tanh_filter", "force, tanh, touch low-passed over 50 ms (3 control steps)", "allowed",
            sim=(FORCE, TANH, FILTER), baseline="force_tanh"),
    Reading("force_tanh_filter_front_back", "force, tanh, filtered touch, back legs mirrored", "allowed",
            sim=(FORCE, TANH, FILTER, FRONT_BACK), baseline="force_tanh"),
    Reading("force_tanh_position", "force, tanh, outputs as joint-angle targets: the motors set velocities",
            "excluded", sim=(FORCE, TANH, POSITION), baseline="force_tanh"),
)
READING_NAMES = tuple(r.name for r in READINGS)
CHOICE_SEEDS, CONFIRM_FIRST, CONFIRM_SEEDS = 10, 10, 20  # seeds 0-9 choose, 10-29 confirm
UNSEEN_FIRST = 50  # seeds 50-69 confirm a second choice, made after 10-29 had been used


def reading(name: str) -> Reading:
    if name not in READING_NAMES:
        raise UsageError(f"unknown reading {name!r}; choose from {', '.join(READING_NAMES)}")
    return READINGS[READING_NAMES.index(name)]


SEARCH_KEYS = ("crossover", "mutation")  # what changes the search, not the initial distribution


def screen_source(r: Reading) -> Reading:
    """The first reading with the same initial distribution and physics as `r`: the one whose
    screen `r` shares (the rates decide nothing before the first generation)."""
    def start(x: Reading):
        return x.sim, tuple(c for c in x.method if c[0] not in SEARCH_KEYS)
    return next(x for x in READINGS if start(x) == start(r))


def missing_settings(r: Reading) -> list[str]:
    """The settings a reading needs that this sandbox does not have (so the study cannot run it)."""
    sim_fields = {f.name for f in dataclasses.fields(SimConfig)}
    return ([k for k, _ in r.sim if k not in sim_fields] +
            [k for k, _ in r.method if k not in options(PDE.Config)])


@dataclasses.dataclass(frozen=True)
class ReadingsConfig:
    """What every cell of a study directory shares; the readings and seeds are chosen per command."""

    population: int = 30
    generations: int = 20
    crossover: float = 0.2  # a reading's method changes override the rates
    mutation: float = 0.1
    steps: int = 500  # control steps per evaluation (the fitness; the re-simulation is sandbox.sim.motion's)
    screen_genomes: int = 300  # random genomes of the initial distribution per reading
    screen_seed: int = 12345


TINY = ReadingsConfig(population=6, generations=2, steps=20, screen_genomes=6)


def sim_config(r: Reading) -> SimConfig:
    """A reading's world: its changes on top of the original readings (not the current defaults,
    which are this study's choice), so the study measures the same worlds whatever the defaults."""
    return SimConfig().replace(**{**dict(ORIGINAL_READINGS), **dict(r.sim)})


def evolve_settings(study: ReadingsConfig, r: Reading, seed: int, threads: int, population: int | None = None,
                    generations: int | None = None):
    """The EvolveConfig of a reading's run (`population` for the screen's one draw)."""
    settings = {"population": population or study.population, "crossover": study.crossover,
                "mutation": study.mutation, **dict(r.method)}
    return evolve_config("pde", settings, generations=generations or study.generations, seed=seed,
                         steps=study.steps, threads=threads, sim=sim_config(r), where=f"reading {r.name}",
                         motion="front")
