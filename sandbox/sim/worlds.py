"""Sets of worlds: the conditions that make each world of a set from a base world, and how a
genome's scores in a set's worlds become one fitness.

    worlds = load_world_set("random:8", seed=0)    # or "paper", or a TOML file
    configs = worlds.configs(base)                 # one SimConfig per world, changed from `base`
    Aggregate.parse("quantile:0.25").apply(D)      # (n,) from the scores D (n, W) of n genomes

A `Condition` changes a base world: friction, gravity and the motor torque scale replace the
base's, a mass scaling is applied after the base's own, a disabled leg is added to the base's. These
are the settings that may differ between the worlds of one batched simulation (`PER_WORLD`);
every other one is the run's.

Sets (`load_world_set`):
paper      the robustness study's 14 perturbed worlds (`PAPER_CONDITIONS` without the unchanged
           one; Teo & Abbass 2002): friction 0, 5, 10, 15; Moon, Mars, Jupiter; five mass doublings;
           the front-right or the back-left leg disabled
random:N   N worlds drawn from `RANDOM_RANGES`, each setting log-uniform between its bounds, by a
           generator seeded from (the run's seed, `WORLD_STREAM`; a test set's from `TEST_STREAM`),
           so evolution's own draws are not shifted; the values are rounded to 3 significant digits and recorded, so a run.json's
           worlds are the worlds simulated
FILE.toml  one `[[world]]` table per world: `name` (default "world K"), and any of friction,
           gravity (a number or moon|mars|earth|jupiter), mass_scale (a table such as
           {front_legs = 2}), disabled_legs (a list such as ["FR"]), motor_torque_scale

Aggregates (`Aggregate`), over a genome's W per-world scores d_1..d_W (distances, or an
objective's scores): mean (1/W) sum_w d_w (the default); min min_w d_w; quantile:Q the Q-quantile
with linear interpolation, d_(i) + (h - i)(d_(i+1) - d_(i)) for the sorted scores d_(0) <= ... <=
d_(W-1), h = Q (W - 1), i = floor(h) (quantile:0 is the min, quantile:0.5 the median). A genome is
valid when it is valid in every world.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
import tomllib

import numpy as np

from sandbox.errors import UsageError
from sandbox.sim import world_options
from sandbox.sim.config import GRAVITY_PRESETS, MASS_GROUPS, SimConfig
from sandbox.sim.morphology import BODY_NAMES


# The settings that may differ between the worlds of one batched simulation, from their
# declarations (sandbox.sim.world_options): what a Condition, a world of a set, may change.
PER_WORLD = world_options.names(SimConfig, batch="per_world")
_COMBINE = {name: world_options.declared(SimConfig)[name].combine for name in PER_WORLD}
_UNCHANGED = {name: None if combine == "replace" else () for name, combine in _COMBINE.items()}


@dataclasses.dataclass(frozen=True, init=False)
class Condition:
    """A world of a set: its name, its group and the per-world settings it changes, each read as an
    attribute (`condition.friction`: the value, or None; `mass_scale`, `disabled_legs`: () for none)."""

    name: str
    group: str  # the paper's section (world, friction, gravity, mass, failure), or random, file
    changes: tuple[tuple[str, object], ...]  # (setting, value) in PER_WORLD order, the unchanged left out

    def __init__(self, name: str, group: str, **changes):
        unknown = sorted(set(changes) - set(PER_WORLD))
        if unknown:
            raise TypeError(f"a condition changes only {', '.join(PER_WORLD)}, not {unknown[0]}")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "group", group)
        object.__setattr__(self, "changes", tuple((key, changes[key]) for key in PER_WORLD
                                                  if changes.get(key, _UNCHANGED[key]) != _UNCHANGED[key]))

    def __getattr__(self, key):  # only for what is not an attribute: the per-world settings
        if key not in _UNCHANGED:
            raise AttributeError(key)
        return dict(self.changes).get(key, _UNCHANGED[key])

    def apply(self, base: SimConfig) -> SimConfig:
        """`base` changed: a value replaces the base's, mass factors come after the base's own, a
        disabled leg is added to the base's (each setting's `combine`)."""
        return base.replace(**{key: _combined(_COMBINE[key], getattr(base, key), value) for key, value in self.changes})

    def to_dict(self) -> dict:
        """The condition as run.json records it: its name and the settings it changes."""
        return {"name": self.name, **{key: _jsonable(value) for key, value in self.changes}}


def _combined(combine: str, base, value):
    if combine == "append":
        return base + value
    if combine == "add":
        return base + tuple(v for v in value if v not in base)
    return value


def _jsonable(value):
    return [_jsonable(v) for v in value] if isinstance(value, tuple) else value


PAPER_CONDITIONS = (
    Condition("unchanged", "world"),
    *(Condition(f"friction {mu:g}", "friction", friction=mu) for mu in (0.0, 5.0, 10.0, 15.0)),
    *(Condition(body, "gravity", gravity=GRAVITY_PRESETS[body]) for body in ("moon", "mars", "jupiter")),
    Condition("front legs mass x2", "mass", mass_scale=(("front_legs", 2.0),)),
    Condition("back legs mass x2", "mass", mass_scale=(("back_legs", 2.0),)),
    Condition("torso mass x2", "mass", mass_scale=(("torso", 2.0),)),
    Condition("FL+BR legs mass x2", "mass", mass_scale=(("FL_BR", 2.0),)),
    Condition("FR+BL legs mass x2", "mass", mass_scale=(("FR_BL", 2.0),)),
    Condition("FR leg disabled", "failure", disabled_legs=("FR",)),
    Condition("BL leg disabled", "failure", disabled_legs=("BL",)),
)

# random:N's ranges, each drawn log-uniformly (docs/reference/worlds.md says why these). Every paper condition
# but friction 0 and the disabled legs lies inside them, none on an edge.
RANDOM_RANGES = {
    "friction": (0.5, 20.0),  # the paper's 20 at the top; the champion keeps a fifth of its distance at 0.5, 5 % at 0.25
    "gravity": (1.3, 31.0),  # [m/s^2] the Moon's 1.62 and Jupiter's 24.79, each 1.25 times further out
    "mass_scale": (0.4, 2.5),  # per part of MASS_PARTS: the paper's doubling times 1.25, and its inverse
    "motor_torque_scale": (0.5, 2.0),  # the sensitivity study's two torque settings (15 and 60 N m)
}
MASS_PARTS = ("torso", "FL", "FR", "BL", "BR")  # each scaled by its own draw
WORLD_STREAM = 0x776F726C64  # "world": random:N's stream, beside the run's own from the same seed
TEST_STREAM = WORLD_STREAM + 1  # a random test set's: random:N for testing draws other worlds than for training
RANDOM_MAX = 10_000  # worlds of one random set
SIGNIFICANT = 3  # digits kept of each drawn value


@dataclasses.dataclass(frozen=True)
class WorldSet:
    spec: str  # as given: paper, random:N, or the TOML file's path
    conditions: tuple[Condition, ...]

    def __len__(self) -> int:
        return len(self.conditions)

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.conditions]

    def configs(self, base: SimConfig) -> list[SimConfig]:
        """One SimConfig per world: `base` changed by each condition (a bad value named with its world)."""
        worlds = []
        for condition in self.conditions:
            try:
                worlds.append(condition.apply(base))
            except UsageError as exc:
                raise UsageError(f"world set {self.spec}: world {condition.name!r}: {exc}") from None
        return worlds

    def record(self) -> dict:
        """What run.json records: the set as given and every world's changes."""
        return {"set": self.spec, "worlds": [c.to_dict() for c in self.conditions]}


def load_world_set(spec: str, seed: int = 0, stream: int = WORLD_STREAM) -> WorldSet:
    """`paper`, `random:N` (drawn from `seed` and `stream`) or the path of a TOML file; a bad one is a
    `UsageError`."""
    spec = str(spec)
    if spec == "paper":
        return WorldSet(spec, tuple(c for c in PAPER_CONDITIONS if c.group != "world"))
    if spec.startswith("random:") or spec == "random":
        return WorldSet(spec, random_conditions(_random_count(spec), seed, stream))
    if spec.endswith(".toml"):
        return WorldSet(spec, _file_conditions(spec))
    raise UsageError(f"world set must be paper, random:N or a .toml file, not {spec!r}")


def _random_count(spec: str) -> int:
    _, _, count = spec.partition(":")
    # digits only: int() would also take " 2", "+2" and "1_0", each a second spelling of a set
    plain = count.isascii() and count.isdigit() and not count.startswith("0") and len(count) <= len(str(RANDOM_MAX))
    n = int(count) if plain else 0
    if not 1 <= n <= RANDOM_MAX:
        raise UsageError(f"world set {spec!r}: random:N needs a count N in [1, {RANDOM_MAX}]")
    return n


def random_conditions(count: int, seed: int, stream: int = WORLD_STREAM) -> tuple[Condition, ...]:
    """`count` worlds drawn log-uniformly from RANDOM_RANGES by the generator of (seed, stream)."""
    rng = np.random.default_rng([int(seed), int(stream)])
    columns = ["friction", "gravity", *(("mass_scale", p) for p in MASS_PARTS), "motor_torque_scale"]
    low = np.log([RANDOM_RANGES[c if isinstance(c, str) else c[0]][0] for c in columns])
    high = np.log([RANDOM_RANGES[c if isinstance(c, str) else c[0]][1] for c in columns])
    draws = np.exp(rng.uniform(low, high, size=(count, len(columns))))
    rounded = [[float(f"{x:.{SIGNIFICANT}g}") for x in row] for row in draws]
    return tuple(Condition(f"random {k + 1}", "random", friction=row[0], gravity=row[1],
                           mass_scale=tuple(zip(MASS_PARTS, row[2:2 + len(MASS_PARTS)])), motor_torque_scale=row[-1])
                 for k, row in enumerate(rounded))


def _file_conditions(spec: str) -> tuple[Condition, ...]:
    where = f"world set {spec}"
    try:
        data = tomllib.loads(pathlib.Path(spec).read_text(encoding="utf-8"))
    except OSError as exc:
        raise UsageError(f"cannot read {where}: {exc.strerror}") from None
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise UsageError(f"{where} is not valid TOML: {exc}") from None
    unknown = sorted(set(data) - {"world"})
    if unknown:
        raise UsageError(f"{where}: unknown key {unknown[0]!r}; a world set holds [[world]] tables")
    tables = data.get("world")
    if not (isinstance(tables, list) and tables and all(isinstance(t, dict) for t in tables)):
        raise UsageError(f"{where} needs at least one [[world]] table")
    conditions = tuple(_file_condition(table, k, where) for k, table in enumerate(tables))
    names = [c.name for c in conditions]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise UsageError(f"{where}: two worlds are named {twice[0]!r}")
    for condition in conditions:  # every value checked now, against the default world
        try:
            condition.apply(SimConfig())
        except UsageError as exc:
            raise UsageError(f"{where}: world {condition.name!r}: {exc}") from None
    return conditions


def _file_condition(table: dict, k: int, where: str) -> Condition:
    name = table.get("name", f"world {k + 1}")
    if not isinstance(name, str) or not name:
        raise UsageError(f"{where}: world {k + 1}'s name must be text, not {name!r}")
    here = f"{where}: world {name!r}"
    shared = {f.name for f in dataclasses.fields(SimConfig)} - set(PER_WORLD)
    for key in table:
        if key in shared:
            raise UsageError(f"{here}: {key} is shared by every world of a batch (set it for the run); "
                             f"a world may set {', '.join(PER_WORLD)}")
        if key not in (*PER_WORLD, "name"):
            raise UsageError(f"{here}: unknown key {key!r}; a world may set name, {', '.join(PER_WORLD)}")
    changes = {key: _file_value(key, value, here) for key, value in table.items() if key != "name"}
    return Condition(name, "file", **changes)


def _file_value(key: str, value, here: str):
    """A world file's value of a per-world setting: a table of mass factors, a list of legs, a
    number, or a text the setting's command-line parser reads (gravity's presets)."""
    if key == "mass_scale":
        if not isinstance(value, dict):
            raise UsageError(f"{here}: mass_scale must be a table such as {{front_legs = 2}}, not {value!r}")
        return tuple((str(p), finite_number(f, f"{here}: mass_scale.{p}")) for p, f in value.items())
    if key == "disabled_legs":
        if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
            raise UsageError(f"{here}: disabled_legs must be a list of legs such as [\"FR\"], not {value!r}")
        return tuple(v.upper() for v in value)
    parse = world_options.declared(SimConfig)[key].parse
    if isinstance(value, str) and parse is not None:
        try:
            return parse(value)
        except UsageError as exc:
            raise UsageError(str(exc) if str(exc).startswith(here) else f"{here}: {exc}") from None
    return finite_number(value, f"{here}: {key}")


def finite_number(value, what: str) -> float:
    """`value` as a float if it is a finite real number (not a bool), else a one-line UsageError naming `what`."""
    try:
        finite = not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)
    except OverflowError:  # an integer of hundreds of digits
        finite = False
    if not finite:
        raise UsageError(f"{what} must be a finite number, not {str(value)[:40]!r}")
    return float(value)


def world_key(config: SimConfig) -> tuple:
    """What makes two worlds the same simulation: every setting, the masses as per-body factors
    (front_legs=2 is FL=2 with FR=2) and the disabled legs as a set."""
    factors = dict.fromkeys(BODY_NAMES, 1.0)
    for part, factor in config.mass_scale:
        for body in MASS_GROUPS[part]:
            factors[body] *= factor
    rest = dataclasses.replace(config, mass_scale=(), disabled_legs=())
    return rest, tuple(factors.values()), frozenset(config.disabled_legs)


def check_objective(worlds, objective: str) -> None:
    """transfer_min re-simulates its one world in MuJoCo: refuse it over a set of worlds."""
    from sandbox.sim.objectives import Objective

    if worlds is not None and Objective.parse(objective).name == "transfer_min":
        raise UsageError("--objective transfer_min re-simulates one world in MuJoCo; it cannot be combined with --worlds")


def check_held_out(training: WorldSet | None, testing: WorldSet, base: SimConfig) -> None:
    """Refuse test worlds that are training worlds (the base world alone when `training` is None)."""
    if training is not None and training.spec == testing.spec and training.conditions == testing.conditions:
        raise UsageError(f"the test worlds ({testing.spec}) are the training worlds: robustness measured on the "
                         "worlds that selected a controller is not held out; choose another --test-worlds")
    trained = (list(zip(training.names, training.configs(base))) if training is not None
               else [("the run's own world", base)])
    seen = {world_key(config): name for name, config in trained}
    for name, config in zip(testing.names, testing.configs(base)):
        if world_key(config) in seen:
            raise UsageError(f"test world {name!r} of {testing.spec} is the training world {seen[world_key(config)]!r}; "
                             "held-out test worlds must differ from every world evolution scored")


@dataclasses.dataclass(frozen=True)
class Aggregate:
    name: str = "mean"  # mean, min or quantile
    q: float | None = None  # quantile only, in [0, 1]

    @staticmethod
    def parse(spec: str) -> "Aggregate":
        name, sep, given = str(spec).partition(":")
        if name in ("mean", "min") and not sep:
            return Aggregate(name)
        if name == "quantile":
            try:
                q = float(given)
            except ValueError:
                q = math.nan
            if not 0.0 <= q <= 1.0:
                raise UsageError(f"aggregate quantile:Q needs Q in [0, 1], not {given!r}")
            return Aggregate(name, q)
        raise UsageError(f"aggregate must be mean, min or quantile:Q, not {spec!r}")

    @property
    def spec(self) -> str:
        return self.name if self.q is None else f"quantile:{self.q!r}"

    def apply(self, scores: np.ndarray) -> np.ndarray:
        """(n,) from per-world scores (n, W)."""
        scores = np.asarray(scores, dtype=np.float64)
        if self.name == "mean":
            return scores.mean(axis=1)
        if self.name == "min":
            return scores.min(axis=1)
        return np.quantile(scores, self.q, axis=1)
