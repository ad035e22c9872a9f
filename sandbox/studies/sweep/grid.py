"""A sweep's grid: lists of values for `evolve` settings and the seeds; its cells are the
Cartesian product of the lists, minus exclusions.

A grid file is TOML (stdlib `tomllib`); `PAPER_TOML`, the built-in `paper` grid, is the example:

    seeds = 10                       # seeds 0..9, or a list such as [0, 3, 7]
    [grid]                           # one axis per key; its cells take each value in turn
    budget = [{population = 20, generations = 30}, {population = 30, generations = 20}]
    crossover = [0, 0.1, 0.2, 0.5, 1]
    [[exclude]]                      # a cell matching every key of one table is left out
    crossover = 0
    mutation = 0

A key that names a setting is an axis of that setting. Any other key is a linked axis: its values
are tables of settings that change together (population with its generations). Settings: every
field of `sandbox.evolution.pde.PDEConfig` but the seed, `steps`, and every field of `sandbox.sim.config.SimConfig`
(the world options: friction, gravity (a number or moon|mars|earth|jupiter), mass_scale (a table
{front_legs = 2}), disabled_legs (a list of legs), drop_height, substeps, contact_smoothing, ...).
Hyphens may stand for underscores. Anything not named takes `sandbox evolve`'s default.

Every cell's `EvolveConfig` is built when the grid is read, so a bad value is a `UsageError` before
any cell runs. Cells are ordered seed by seed, so a partial sweep covers the whole grid early.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import pathlib
import re
import tomllib

from sandbox.sim.config import SimConfig, parse_gravity
from sandbox.errors import UsageError
from sandbox.evolution.pde import PDEConfig

PDE_SETTINGS = tuple(f.name for f in dataclasses.fields(PDEConfig) if f.name != "seed")
SIM_SETTINGS = tuple(f.name for f in dataclasses.fields(SimConfig))
SETTINGS = (*PDE_SETTINGS, "steps", *SIM_SETTINGS)  # the order of sweep.csv's setting columns
DEFAULTS = {**{name: getattr(PDEConfig(), name) for name in PDE_SETTINGS}, "steps": 500,
            **{name: getattr(SimConfig(), name) for name in SIM_SETTINGS}}

PAPER_TOML = """\
# Teo & Abbass (2002), "Experimental Setup": 480 runs of 500 steps, at most 15 hidden units.
seeds = 10

[grid]
budget = [{population = 20, generations = 30}, {population = 30, generations = 20}]
crossover = [0, 0.1, 0.2, 0.5, 1]
mutation = [0, 0.1, 0.2, 0.5, 1]
steps = [500]
hidden_max = [15]

[[exclude]]  # "does not generate any variability at all"
crossover = 0
mutation = 0
"""


@dataclasses.dataclass(frozen=True)
class Cell:
    name: str  # its directory under DIR/runs/
    settings: dict  # setting -> value, only those the grid names
    seed: int


@dataclasses.dataclass(frozen=True)
class Grid:
    axes: tuple[tuple[str, tuple[dict, ...]], ...]  # (axis name, values: each a dict setting -> value)
    seeds: tuple[int, ...]
    exclude: tuple[dict, ...] = ()  # each a dict setting (or "seed") -> value

    def cells(self) -> list[Cell]:
        cells = []
        for seed in self.seeds:
            for combination in itertools.product(*(values for _, values in self.axes)):
                settings = {k: v for value in combination for k, v in value.items()}
                if not any(_matches(rule, settings, seed) for rule in self.exclude):
                    cells.append(Cell(self._name(settings, seed), settings, seed))
        return cells

    def _name(self, settings: dict, seed: int) -> str:
        varying = [k for _, values in self.axes if len(values) > 1 for k in values[0]]
        parts = [f"{k}={_format(settings[k])}" for k in varying] + [f"seed={seed}"]
        return "_".join(parts)

    def to_dict(self) -> dict:
        """The canonical form (JSON-ready) that sweep.json records and a re-run must match."""
        # axes as lists, not tables: the settings' order names the cells, and JSON writers sort keys
        return {"axes": [{"name": name, "settings": list(values[0]),
                          "values": [[jsonable(v[k]) for k in values[0]] for v in values]} for name, values in self.axes],
                "seeds": list(self.seeds), "exclude": [jsonable(rule) for rule in self.exclude]}


def _matches(rule: dict, settings: dict, seed: int) -> bool:
    return all((seed if k == "seed" else settings.get(k, DEFAULTS[k])) == v for k, v in rule.items())


def _format(value) -> str:
    if isinstance(value, tuple):
        return "+".join("*".join(_format(x) for x in v) if isinstance(v, tuple) else _format(v) for v in value) or "none"
    if isinstance(value, float):
        return f"{value:g}"
    return re.sub(r"[^A-Za-z0-9.+-]", "-", str(value))


def jsonable(value):
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return [jsonable(v) for v in value]
    return value


def grid_from_canonical(data: dict) -> Grid:
    """The grid of `Grid.to_dict()` (as sweep.json stores it)."""
    def value(name, v):
        return tuple((str(p), float(k)) for p, k in v) if name == "mass_scale" else coerce(name, v)

    axes = tuple((axis["name"], tuple({k: value(k, v) for k, v in zip(axis["settings"], row)} for row in axis["values"]))
                 for axis in data["axes"])
    exclude = tuple({k: (v if k == "seed" else value(k, v)) for k, v in rule.items()} for rule in data["exclude"])
    return Grid(axes=axes, seeds=tuple(data["seeds"]), exclude=exclude)


def setting_name(key: str) -> str:
    name = key.replace("-", "_")
    if name not in SETTINGS:
        raise UsageError(f"unknown setting {key!r} in the grid; settings are {', '.join(SETTINGS)}")
    return name


def coerce(name: str, value):
    """A grid value as the type of the setting's default; a wrong type is a `UsageError`."""
    default = DEFAULTS[name]
    if name == "gravity" and isinstance(value, str):
        return parse_gravity(value)
    if name == "mass_scale":
        if not isinstance(value, dict):
            raise UsageError(f"mass_scale values must be tables such as {{front_legs = 2}}, not {value!r}")
        return tuple((str(part), coerce("friction", k)) for part, k in value.items())
    if name == "disabled_legs":
        if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
            raise UsageError(f"disabled_legs values must be lists of legs such as [\"FR\"], not {value!r}")
        return tuple(v.upper() for v in value)
    if isinstance(default, bool) or isinstance(default, str):
        if type(value) is not type(default):
            raise UsageError(f"{name} must be {type(default).__name__}, not {value!r}")
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise UsageError(f"{name} must be an integer, not {value!r}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UsageError(f"{name} must be a number, not {value!r}")
    return float(value)


def _axis(key: str, values) -> tuple[str, tuple[dict, ...]]:
    if not isinstance(values, list) or not values:
        raise UsageError(f"grid axis {key!r} must be a non-empty list of values (write [x] for one value)")
    if key.replace("-", "_") in SETTINGS:
        name = setting_name(key)
        return name, tuple({name: coerce(name, v)} for v in values)
    if not all(isinstance(v, dict) and v for v in values):
        raise UsageError(f"unknown setting {key!r} in the grid; a linked axis such as {key!r} takes a list of tables "
                         f"of settings; settings are {', '.join(SETTINGS)}")
    linked = [{setting_name(k): coerce(setting_name(k), v) for k, v in table.items()} for table in values]
    if any(set(t) != set(linked[0]) for t in linked):
        raise UsageError(f"every table of the linked axis {key!r} must name the same settings")
    return key, tuple(linked)


def _seeds(value) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool) and value >= 1:
        return tuple(range(value))
    if (isinstance(value, list) and value and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0
                                                  for s in value) and len(set(value)) == len(value)):
        return tuple(value)
    raise UsageError(f"seeds must be a count >= 1 or a non-empty list of distinct seeds >= 0, not {value!r}")


def grid_from_dict(data: dict) -> Grid:
    """A validated grid from the parsed TOML (top level: seeds, grid, exclude)."""
    unknown = sorted(set(data) - {"seeds", "grid", "exclude"})
    if unknown:
        raise UsageError(f"unknown grid key {unknown[0]!r}; a grid has seeds, [grid] and [[exclude]]")
    if "seeds" not in data:
        raise UsageError("the grid needs seeds (a count or a list)")
    if not isinstance(data.get("grid", {}), dict):
        raise UsageError("[grid] must be a table of axes")
    axes = tuple(_axis(k, v) for k, v in data.get("grid", {}).items())
    named = [k for _, values in axes for k in values[0]]
    twice = sorted({k for k in named if named.count(k) > 1})
    if twice:
        raise UsageError(f"setting {twice[0]!r} is on two axes of the grid")
    rules = data.get("exclude", [])
    if not isinstance(rules, list) or not all(isinstance(r, dict) and r for r in rules):
        raise UsageError("exclude must be a list of tables ([[exclude]] with settings)")
    exclude = tuple({("seed" if k == "seed" else setting_name(k)): (v if k == "seed" else coerce(setting_name(k), v))
                     for k, v in rule.items()} for rule in rules)
    grid = Grid(axes=axes, seeds=_seeds(data["seeds"]), exclude=exclude)
    cells = grid.cells()
    if not cells:
        raise UsageError("the grid has no cells (every combination is excluded)")
    for cell in cells:  # every value checked now, not when its cell comes up
        evolve_config(cell, threads=1)
    names = [c.name for c in cells]
    if len(set(names)) != len(names):
        raise UsageError("two cells of the grid get the same name; make the values' text differ")
    return grid


def parse_grid(text: str, source: str = "grid") -> Grid:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UsageError(f"{source} is not valid TOML: {exc}") from None
    return grid_from_dict(data)


def load_grid(spec: str) -> Grid:
    """`paper` or the path of a TOML grid file."""
    if spec == "paper":
        return parse_grid(PAPER_TOML, "the paper grid")
    path = pathlib.Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"cannot read grid file {spec}: {exc.strerror if isinstance(exc, OSError) else exc}") from None
    return parse_grid(text, f"grid file {spec}")


def evolve_config(cell: Cell, threads: int):
    """The cell's `EvolveConfig`: `sandbox evolve`'s defaults with the cell's settings."""
    from sandbox.evolution.evolve import EvolveConfig

    pde_changes = {k: v for k, v in cell.settings.items() if k in PDE_SETTINGS}
    sim_changes = {k: v for k, v in cell.settings.items() if k in SIM_SETTINGS}
    try:
        return EvolveConfig(pde=PDEConfig(**pde_changes, seed=cell.seed), steps=cell.settings.get("steps", 500),
                            threads=threads, sim=SimConfig().replace(**sim_changes))
    except TypeError as exc:  # e.g. comparing a number with a string the coercion let through
        raise UsageError(f"bad value in cell {cell.name}: {exc}") from None
