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
are tables of settings that change together (population with its generations). Settings:
`generations`, every method's settings (below), `steps`, `objective` (a spec of
`sandbox.sim.objectives`, NAME or NAME:N, as `sandbox evolve --objective` takes it), and every
`worlds` and `aggregate` (a world set, paper, random:N drawn from each cell's seed or a TOML file,
and mean|min|quantile:Q, as `sandbox evolve --worlds` and `--aggregate` take them), and every
field of `sandbox.sim.config.SimConfig`
(the world options: friction, gravity (a number or moon|mars|earth|jupiter), mass_scale (a table
{front_legs = 2}), disabled_legs (a list of legs), drop_height, substeps, contact_smoothing, ...),
`method` (a key of `sandbox.evolution.methods.METHODS`, default pde) and every method's settings,
spelled as `sandbox evolve`'s options (tune_count, lr, guided_alpha, nsga2_weight_bound, ...).
Hyphens may stand for underscores. Anything not named takes `sandbox evolve`'s default.

Per-method axes: a table `[grid.NAME]` for a method on the `method` axis holds axes that only
that method's cells take, so one file sweeps hybrids over their own settings:

    [grid]
    method = ["pde", "lamarckian", "baldwinian"]
    crossover = [0.1, 0.2]             # every method's cells
    [grid.lamarckian]
    lr = [0.01, 0.05]                  # lamarckian's cells only: 2 x 2 of them
    [grid.baldwinian]
    lr = [0.02]

A cell's setting must be one of its method's (crossover with method = ["nsga2"] is an error).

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

from sandbox.sim.config import SimConfig, option_name, parse_gravity
from sandbox.sim.worlds import finite_number
from sandbox.errors import UsageError
from sandbox.evolution.methods import METHODS
from sandbox.evolution.evolve import EvolveConfig
from sandbox.evolution.methods import settings as method_settings

RUN = EvolveConfig()  # a cell's defaults: `sandbox evolve`'s, with its default method
SIM_SETTINGS = tuple(f.name for f in dataclasses.fields(SimConfig))
# the default method's settings, as its options spell them: sweep.csv always has their columns
DEFAULT_SETTINGS = tuple(method_settings.options(type(RUN.settings)))
# the other methods' own settings (tune_count, lr, guided_alpha, ...): their columns only when a cell has them
METHOD_SETTINGS = tuple(sorted({k for m in METHODS.values() for k in method_settings.options(m.Config)}
                               - set(DEFAULT_SETTINGS)))
WORLD_SETTINGS = ("worlds", "aggregate")  # evolution over a set of worlds; sweep.csv's columns only when a cell has one
SETTINGS = ("method", "generations", *DEFAULT_SETTINGS, *METHOD_SETTINGS, "steps", "objective", *WORLD_SETTINGS,
            *SIM_SETTINGS)  # sweep.csv's columns
DEFAULTS = {"method": RUN.method, "generations": RUN.generations,
            **{key: option.default for key, option in method_settings.options(type(RUN.settings)).items()},
            "steps": RUN.steps, "objective": RUN.objective, "worlds": None, "aggregate": RUN.aggregate,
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


Axes = tuple[tuple[str, tuple[dict, ...]], ...]  # (axis name, values: each a dict setting -> value)


@dataclasses.dataclass(frozen=True)
class Grid:
    axes: Axes
    seeds: tuple[int, ...]
    exclude: tuple[dict, ...] = ()  # each a dict setting (or "seed") -> value
    method_axes: tuple[tuple[str, Axes], ...] = ()  # (method, axes only its cells take)
    # (path, SHA-256) of every file the cells read (world sets, MJCF files), as sweep.json records
    # them: a resume after one of them changed is refused, so one sweep.csv never mixes two versions
    files: tuple[tuple[str, str], ...] = ()

    def cells(self) -> list[Cell]:
        cells = []
        own = dict(self.method_axes)
        for seed in self.seeds:
            for combination in itertools.product(*(values for _, values in self.axes)):
                shared = {k: v for value in combination for k, v in value.items()}
                method_axes = own.get(shared.get("method", DEFAULTS["method"]), ())
                for extra in itertools.product(*(values for _, values in method_axes)):
                    settings = {**shared, **{k: v for value in extra for k, v in value.items()}}
                    if not any(_matches(rule, settings, seed) for rule in self.exclude):
                        cells.append(Cell(self._name(settings, method_axes, seed), settings, seed))
        return cells

    def _name(self, settings: dict, method_axes: Axes, seed: int) -> str:
        varying = [k for _, values in (*self.axes, *method_axes) if len(values) > 1 for k in values[0]]
        parts = [f"{k}={_format(settings[k])}" for k in varying] + [f"seed={seed}"]
        return "_".join(parts)

    def to_dict(self) -> dict:
        """The canonical form (JSON-ready) that sweep.json records and a re-run must match."""
        data = {"axes": _axes_dict(self.axes), "seeds": list(self.seeds),
                "exclude": [jsonable(rule) for rule in self.exclude]}
        if self.method_axes:  # only then: a grid without them keeps the form it always had
            data["method_axes"] = [{"method": m, "axes": _axes_dict(axes)} for m, axes in self.method_axes]
        if self.files:  # likewise
            data["files"] = dict(self.files)
        return data


def _axes_dict(axes: Axes) -> list:
    # axes as lists, not tables: the settings' order names the cells, and JSON writers sort keys
    return [{"name": name, "settings": list(values[0]), "values": [[jsonable(v[k]) for k in values[0]] for v in values]}
            for name, values in axes]


def _matches(rule: dict, settings: dict, seed: int) -> bool:
    method = settings.get("method", DEFAULTS["method"])
    return all((seed if k == "seed" else settings.get(k, _default(k, method))) == v for k, v in rule.items())


def _default(name: str, method: str):
    """A setting's value in a cell that does not name it: its method's default, or evolve's."""
    option = method_settings.options(METHODS[method].Config).get(name)
    if option is not None:
        return option.default
    if name in METHOD_SETTINGS or name in DEFAULT_SETTINGS:
        return None  # a setting this method does not have matches no rule
    return DEFAULTS[name]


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
        return tuple((str(p), float(k)) for p, k in v) if name == "mass_scale" else grid_value(name, v)

    def axes(listed):
        return tuple((axis["name"], tuple({k: value(k, v) for k, v in zip(axis["settings"], row)}
                                          for row in axis["values"])) for axis in listed)

    exclude = tuple({k: (v if k == "seed" else value(k, v)) for k, v in rule.items()} for rule in data["exclude"])
    method_axes = tuple((entry["method"], axes(entry["axes"])) for entry in data.get("method_axes", ()))
    return Grid(axes=axes(data["axes"]), seeds=tuple(data["seeds"]), exclude=exclude, method_axes=method_axes,
                files=tuple(sorted(data.get("files", {}).items())))


def setting_name(key: str) -> str:
    name = key.replace("-", "_")
    if name not in SETTINGS:
        raise UsageError(f"unknown setting {key!r} in the grid; settings are {', '.join(SETTINGS)}")
    return name


def grid_value(name: str, value):
    """A grid value as the type of the setting's default; a wrong type is a `UsageError`."""
    if name == "method":
        if value not in METHODS:
            raise UsageError(f"method must be one of {', '.join(METHODS)}, not {value!r}")
        return value
    if name in METHOD_SETTINGS:
        option = next(method_settings.options(m.Config)[name] for m in METHODS.values()
                      if name in method_settings.options(m.Config))
        return method_settings.coerce(option, value, "the grid")
    default = DEFAULTS[name]
    if name in WORLD_SETTINGS:
        return _world_value(name, value)
    if name == "objective":
        from sandbox.sim.objectives import Objective

        if not isinstance(value, str):
            raise UsageError(f"objective must be text such as \"min_windows:5\", not {value!r}")
        Objective.parse(value)
        return value
    if name == "gravity" and isinstance(value, str):
        return parse_gravity(value)
    if name == "mass_scale":
        if not isinstance(value, dict):
            raise UsageError(f"mass_scale values must be tables such as {{front_legs = 2}}, not {value!r}")
        return tuple((str(part), finite_number(k, f"mass_scale.{part}")) for part, k in value.items())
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
    return finite_number(value, name)


def _world_value(name: str, value) -> str:
    """A world set (paper, random:N, a TOML file's path, read now to check it) or an aggregate, as text."""
    from sandbox.sim.worlds import Aggregate, load_world_set

    if not isinstance(value, str):
        raise UsageError(f"{name} must be text such as \"random:8\" or \"min\", not {value!r}")
    if name == "aggregate":
        return Aggregate.parse(value).spec
    load_world_set(value)
    return value


def _axis(key: str, values) -> tuple[str, tuple[dict, ...]]:
    if not isinstance(values, list) or not values:
        raise UsageError(f"grid axis {key!r} must be a non-empty list of values (write [x] for one value)")
    if key.replace("-", "_") in SETTINGS:
        name = setting_name(key)
        return name, tuple({name: grid_value(name, v)} for v in values)
    if not all(isinstance(v, dict) and v for v in values):
        raise UsageError(f"unknown setting {key!r} in the grid; a linked axis such as {key!r} takes a list of tables "
                         f"of settings; settings are {', '.join(SETTINGS)}")
    linked = [{setting_name(k): grid_value(setting_name(k), v) for k, v in table.items()} for table in values]
    if any(set(t) != set(linked[0]) for t in linked):
        raise UsageError(f"every table of the linked axis {key!r} must name the same settings")
    return key, tuple(linked)


def _seeds(value) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool) and value >= 1:
        from sandbox.sim.memory import check_cells_fit

        check_cells_fit(value, f"a grid of {value} seeds")  # before the tuple of them is built
        return tuple(range(value))
    if (isinstance(value, list) and value and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0
                                                  for s in value) and len(set(value)) == len(value)):
        return tuple(value)
    raise UsageError(f"seeds must be a count >= 1 or a non-empty list of distinct seeds >= 0, not {value!r}")


def _check_size(grid: Grid) -> None:
    """Refuse a grid whose cells (at most: seeds x every axis x the largest method's own axes) the
    bookkeeping could not hold, before they are enumerated."""
    from sandbox.sim.memory import check_cells_fit

    own = [math.prod(len(values) for _, values in axes) for _, axes in grid.method_axes]
    count = len(grid.seeds) * math.prod(len(values) for _, values in grid.axes) * max(own, default=1)
    check_cells_fit(count, f"a grid of {count} cells")


def grid_from_dict(data: dict, fixed: dict | None = None) -> Grid:
    """A validated grid from the parsed TOML (top level: seeds, grid, exclude). `fixed` (setting ->
    value: `sandbox sweep --worlds`) adds one-value axes, so the cells keep their names and sweep.json
    records them (a re-run must give the same); a setting the grid already has an axis of is refused."""
    unknown = sorted(set(data) - {"seeds", "grid", "exclude"})
    if unknown:
        raise UsageError(f"unknown grid key {unknown[0]!r}; a grid has seeds, [grid] and [[exclude]]")
    if "seeds" not in data:
        raise UsageError("the grid needs seeds (a count or a list)")
    if not isinstance(data.get("grid", {}), dict):
        raise UsageError("[grid] must be a table of axes")
    table = _with_fixed(data.get("grid", {}), fixed or {})
    per_method = {k: v for k, v in table.items() if k in METHODS and isinstance(v, dict)}
    axes = tuple(_axis(k, v) for k, v in table.items() if k not in per_method)
    method_axes = tuple((m, tuple(_axis(k, v) for k, v in own.items())) for m, own in per_method.items())
    on_axis = {v["method"] for _, values in axes for v in values if "method" in v}
    for m, own in method_axes:
        if m not in on_axis:
            raise UsageError(f"[grid.{m}] holds axes of method {m}, which is not on the method axis")
        if any(k == "method" for _, values in own for k in values[0]):
            raise UsageError(f"[grid.{m}] cannot set the method")
    for named in ([k for _, values in (*axes, *own) for k in values[0]] for _, own in (*method_axes, ("", ()))):
        twice = sorted({k for k in named if named.count(k) > 1})
        if twice:
            raise UsageError(f"setting {twice[0]!r} is on two axes of the grid")
    rules = data.get("exclude", [])
    if not isinstance(rules, list) or not all(isinstance(r, dict) and r for r in rules):
        raise UsageError("exclude must be a list of tables ([[exclude]] with settings)")
    exclude = tuple({("seed" if k == "seed" else setting_name(k)): (v if k == "seed" else grid_value(setting_name(k), v))
                     for k, v in rule.items()} for rule in rules)
    grid = Grid(axes=axes, seeds=_seeds(data["seeds"]), exclude=exclude, method_axes=method_axes)
    _check_size(grid)
    cells = grid.cells()
    if not cells:
        raise UsageError("the grid has no cells (every combination is excluded)")
    for cell in cells:  # every value checked now, not when its cell comes up
        cell_evolve_config(cell, threads=1)
    names = [c.name for c in cells]
    if len(set(names)) != len(names):
        raise UsageError("two cells of the grid get the same name; make the values' text differ")
    return dataclasses.replace(grid, files=read_files(cells))


def read_files(cells) -> tuple[tuple[str, str], ...]:
    """(path, SHA-256) of every file the cells read: a TOML world set, an MJCF other than the shipped one."""
    from sandbox.files import file_sha256
    from sandbox.sim.morphology import mjcf_path

    worlds = {c.settings["worlds"] for c in cells if str(c.settings.get("worlds")).endswith(".toml")}
    bodies = {c.settings["mjcf"] for c in cells if c.settings.get("mjcf", SimConfig().mjcf) != SimConfig().mjcf}
    return tuple(sorted([(path, file_sha256(path)) for path in worlds] +
                        [(path, file_sha256(mjcf_path(path))) for path in bodies]))


def _axis_settings(table: dict) -> set:
    """The settings a [grid] table's axes name (a linked axis: its tables'; a method's table: its axes')."""
    named = set()
    for key, values in table.items():
        if key in METHODS and isinstance(values, dict):
            named |= _axis_settings(values)
        elif isinstance(values, list) and values and all(isinstance(v, dict) for v in values):
            named |= {k.replace("-", "_") for v in values for k in v}
        else:
            named.add(key.replace("-", "_"))
    return named


def _with_fixed(table: dict, fixed: dict) -> dict:
    named = _axis_settings(table)
    for name in fixed:
        if name in named:
            raise UsageError(f"the grid has a {name} axis; {option_name(name)} would override it")
    return {**table, **{name: [value] for name, value in fixed.items()}}


def parse_grid(text: str, source: str = "grid", fixed: dict | None = None) -> Grid:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UsageError(f"{source} is not valid TOML: {exc}") from None
    return grid_from_dict(data, fixed)


def load_grid(spec: str, fixed: dict | None = None) -> Grid:
    """`paper` or the path of a TOML grid file; `fixed`: see `grid_from_dict`."""
    if spec == "paper":
        return parse_grid(PAPER_TOML, "the paper grid", fixed)
    path = pathlib.Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"cannot read grid file {spec}: {exc.strerror if isinstance(exc, OSError) else exc}") from None
    return parse_grid(text, f"grid file {spec}", fixed)


def cell_evolve_config(cell: Cell, threads: int):
    """The cell's `EvolveConfig`: `sandbox evolve`'s defaults with the cell's settings."""
    from sandbox.evolution.evolve import evolve_config as build

    run_keys = ("method", "generations", "steps", "objective", *WORLD_SETTINGS, *SIM_SETTINGS)
    method = cell.settings.get("method", DEFAULTS["method"])
    sim_changes = {k: v for k, v in cell.settings.items() if k in SIM_SETTINGS}
    try:
        return build(method, {k: v for k, v in cell.settings.items() if k not in run_keys},
                     generations=cell.settings.get("generations", DEFAULTS["generations"]), seed=cell.seed,
                     steps=cell.settings.get("steps", DEFAULTS["steps"]), threads=threads,
                     sim=SimConfig().replace(**sim_changes), where=f"cell {cell.name}",
                     objective=cell.settings.get("objective", DEFAULTS["objective"]),
                     worlds=cell.settings.get("worlds"), aggregate=cell.settings.get("aggregate", "mean"))
    except TypeError as exc:  # e.g. comparing a number with a string the coercion let through
        raise UsageError(f"bad value in cell {cell.name}: {exc}") from None
