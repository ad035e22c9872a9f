"""One declaration per world option, and every view of the world options derived from it.

A `SimConfig` field is declared with `world_option`, which puts a `WorldOption` in the field's
metadata: what it means, its unit, range and choices, where the simulator keeps it, whether MuJoCo
rebuilds it and its command-line option. Nothing else lists world options; each list is read here:

    names(SimConfig, batch="shared")     model.SHARED_FIELDS: every world of one batch agrees
    names(SimConfig, batch="per_world")  worlds.PER_WORLD: what a world of a world set may change
    names(SimConfig, kernel="contact")   model.CONTACT_FIELDS: copied by name into Model.contact
    names(SimConfig, mujoco="rebuilt")   mujoco_engine.REPRODUCED
    bounds(SimConfig)                    config.WORLD_BOUNDS
    add_arguments / changes_from_args    the command line (`config.add_sim_arguments`)
    check_kinds, check_signs_and_choices, check_bounds   what `config.validate` checks of every field
    table(SimConfig)                     the world-option table of docs/reference/commands.md

Adding a world option is its field plus the kernel line that reads it (docs/reference/commands.md, "Adding
a world option"). The functions take the dataclass, so a test can declare an option of its own.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import numbers
import re
from typing import Callable

import numpy as np

from sandbox.errors import UsageError

# The values of WorldOption's classifying fields, each with what it means (the docs table's legend).
BATCHES = {
    "shared": "every world of one batched simulation has the same value (the run's)",
    "per_world": "may differ between the worlds of one batch, and a world of a world set may change it",
    "start": "the start state, which may differ per creature but no world set changes",
}
KERNEL_PLACES = {
    "scalar": "copied by name into the kernel's Model",
    "contact": "copied by name into the kernel's Model.contact",
    "world": "one float per world, a (W,) array of the Model of the same name (one row when all agree)",
    "": "build_model or the start state has its own line for it",
}
MUJOCO = {
    "rebuilt": "the MuJoCo engine rebuilds it",
    "own": "MuJoCo's own numerics replace it, so any value is accepted",
    "refused": "the sandbox's only, so the MuJoCo engine refuses a world that changes it",
}
SIGNS = {"": None, "positive": "> 0", "non_negative": ">= 0"}
# How a world of a world set meets its base world's value: it replaces it, comes after it (mass
# factors, applied in order), or is added to it once (legs).
COMBINES = ("replace", "append", "add")
GROUPS = {"world": "world and creature", "readings": "sensor and network readings (docs/reference/paper-choices.md)"}


@dataclasses.dataclass(frozen=True)
class WorldOption:
    """What the sandbox needs to know of one SimConfig field, beside its name and default."""

    doc: str  # what it is, in a line: the docs table's
    unit: str = ""  # e.g. "m", "N s/m", "control steps"; "" for a plain number or text
    sign: str = ""  # a key of SIGNS, checked before the bounds
    bounds: tuple | None = None  # (lowest, highest), both allowed
    choices: tuple[str, ...] = ()  # the values a text setting takes
    batch: str = "shared"  # a key of BATCHES
    kernel: str = ""  # a key of KERNEL_PLACES
    mujoco: str = "refused"  # a key of MUJOCO
    combine: str = "replace"  # per world: one of COMBINES
    # Its command-line option: none unless `help` is given.
    help: str = ""  # "{default}" stands for the default as typed
    flag: str = ""  # default: "--" and the name with dashes
    metavar: str | None = None
    parse: Callable[[str], object] | None = None  # the text typed -> the value (after argparse's own type)
    repeat: bool = False  # the option may be given again: the setting is the tuple of the parsed values
    group: str = "world"  # a key of GROUPS: where --help lists it

    def __post_init__(self):  # a contributor's typo fails at import, not as a silently missing option
        for value, allowed in ((self.batch, BATCHES), (self.kernel, KERNEL_PLACES), (self.mujoco, MUJOCO),
                               (self.sign, SIGNS), (self.combine, COMBINES), (self.group, GROUPS)):
            if value not in allowed:
                raise ValueError(f"world option {self.doc!r}: {value!r} is not one of {', '.join(map(repr, allowed))}")
        # a kernel scalar is one value for every world of a Model; a per-world array is one per world
        needs = {"scalar": "shared", "contact": "shared", "world": "per_world"}.get(self.kernel, self.batch)
        if needs != self.batch:
            raise ValueError(f"world option {self.doc!r}: kernel {self.kernel!r} does not go with batch {self.batch!r}")


def world_option(default, doc: str, **rest):
    """A dataclass field with its `WorldOption` (`rest`: WorldOption's other fields, by keyword)."""
    return dataclasses.field(default=default, metadata={"world": WorldOption(doc, **rest)})


@functools.cache
def declared(cls) -> dict[str, WorldOption]:
    """name -> WorldOption of every field of `cls`, in declaration order."""
    return {f.name: f.metadata["world"] for f in dataclasses.fields(cls)}


def names(cls, **where) -> tuple[str, ...]:
    """The fields whose WorldOption has every given value, e.g. `names(SimConfig, batch="per_world")`."""
    return tuple(name for name, option in declared(cls).items()
                 if all(getattr(option, key) == value for key, value in where.items()))


def bounds(cls) -> dict[str, tuple]:
    """name -> (lowest, highest) of every bounded field."""
    return {name: option.bounds for name, option in declared(cls).items() if option.bounds is not None}


def default_of(cls, name: str):
    return next(f.default for f in dataclasses.fields(cls) if f.name == name)


# -- checks --------------------------------------------------------------------------------------

class SettingError(UsageError):
    """A bad setting. The message names the setting through a label, so that the command line can
    name its option instead of the field (`labelled`)."""

    def __init__(self, field: str, text):
        self.field, self.text = field, text  # text(label) -> the message
        super().__init__(text(field))

    def labelled(self, label) -> UsageError:
        return UsageError(self.text(label(self.field)))


def fail(field: str, rest) -> None:
    """Raise a SettingError: `rest`, after the setting's label."""
    raise SettingError(field, lambda who: f"{who} {rest}")


def shown(value) -> str:
    """A number as short as `:g` where that is exact, else in full: 100.0001 is not 'got 100'."""
    if isinstance(value, float) and math.isfinite(value):
        short = f"{value:g}"
        return short if float(short) == value else repr(value)
    return repr(value) if isinstance(value, str) else str(value)


def real(value) -> bool:
    """A finite real number that a float can hold (not a bool, not a 400-digit integer)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def integer(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


# The kind each field's annotation names; a field of another kind (a tuple) is checked by its own rule.
KINDS = {"float": (real, "a finite number"), "int": (integer, "an integer"),
         "bool": (lambda v: isinstance(v, (bool, np.bool_)), "true or false"),
         "str": (lambda v: isinstance(v, str), "text")}
# The simulator computes in float32: a setting beyond +-3.4e38 becomes inf there, and one below
# 1.2e-38 (float32's smallest normal number) vanishes to zero or loses its precision, so every float
# setting must be 0 or lie between the two.
FLOAT32_MAX = 3.4028234663852886e38
FLOAT32_TINY = 1.1754943508222875e-38


def _kind(field: dataclasses.Field) -> str:
    """The annotation's name ("float", ...), whether or not the module postponed its annotations."""
    return field.type if isinstance(field.type, str) else getattr(field.type, "__name__", "")


def check_kinds(cfg) -> None:
    for field in dataclasses.fields(cfg):
        value, kind = getattr(cfg, field.name), _kind(field)
        if kind in KINDS and not KINDS[kind][0](value):
            fail(field.name, f"must be {KINDS[kind][1]}, got {shown(value)[:40]}")


def check_signs_and_choices(cfg) -> None:
    """Each field's sign and choices (after `check_kinds`)."""
    for name, option in declared(type(cfg)).items():
        value, unit = getattr(cfg, name), f" [{option.unit}]" if option.unit else ""
        if option.sign == "positive" and not value > 0:
            fail(name, f"must be a positive number{unit}, got {shown(value)}")
        if option.sign == "non_negative" and not value >= 0:
            fail(name, f"must be a non-negative number{unit}, got {shown(value)}")
        if option.choices and value not in option.choices:
            fail(name, f"must be one of {', '.join(option.choices)}, got {value!r}")


def check_bounds(cfg) -> None:
    """Each bounded field within its bounds, then every float setting representable in float32."""
    for field in dataclasses.fields(cfg):
        option, value = field.metadata["world"], getattr(cfg, field.name)
        if option.bounds is None:
            continue
        low, high = option.bounds
        if _kind(field) == "int" and not low <= value <= high:
            unit = f" {option.unit}" if option.unit else ""
            fail(field.name, f"must be an integer in [{low}, {high}]{unit}, got {value}")
        if not low <= value <= high:
            fail(field.name, f"must be in [{low:g}, {high:g}], got {shown(value)}")
    for field in dataclasses.fields(cfg):
        value = getattr(cfg, field.name)
        if _kind(field) == "float" and real(value) and not (value == 0 or FLOAT32_TINY <= abs(value) <= FLOAT32_MAX):
            fail(field.name, f"{shown(value)} does not fit float32, which the simulator computes in "
                             f"(0 or a magnitude in [{FLOAT32_TINY:.3g}, {FLOAT32_MAX:.3g}])")


# -- the command line ----------------------------------------------------------------------------

def option_name(cls, name: str) -> str:
    """The command-line option of a field (for another name: --name-with-dashes)."""
    option = declared(cls).get(name)
    return (option.flag if option is not None and option.flag else None) or "--" + name.replace("_", "-")


def _dest(cls, name: str) -> str:
    return option_name(cls, name)[2:].replace("-", "_")


def cli_names(cls) -> tuple[str, ...]:
    """The fields that have a command-line option."""
    return tuple(name for name, option in declared(cls).items() if option.help)


def add_arguments(parser: argparse.ArgumentParser, cls) -> None:
    """One option per field with a `help`, in declaration order, in its group; each defaults to None
    (or [] when repeated), so `changes_from_args` sees what was typed."""
    groups = {}
    for name in cli_names(cls):
        option = declared(cls)[name]
        if option.group not in groups:
            groups[option.group] = parser.add_argument_group(GROUPS[option.group])
        settings = {"default": [] if option.repeat else None,
                    "help": option.help.format(default=shown_default(default_of(cls, name)))}
        if option.repeat:
            settings["action"] = "append"
        if option.metavar:
            settings["metavar"] = option.metavar
        if option.choices:
            settings["choices"] = option.choices
        elif option.parse is None and type(default_of(cls, name)) in (int, float):
            settings["type"] = type(default_of(cls, name))
        groups[option.group].add_argument(option_name(cls, name), **settings)


def given(args: argparse.Namespace, cls, name: str) -> bool:
    """Whether the command line set the field."""
    return getattr(args, _dest(cls, name), None) not in (None, [])


def given_names(args: argparse.Namespace, cls) -> tuple[str, ...]:
    """The fields the command line set, in declaration order."""
    return tuple(name for name in cli_names(cls) if given(args, cls, name))


def changes_from_args(args: argparse.Namespace, cls) -> dict:
    """field -> value of every option given, parsed (a bad text raises the parser's SettingError)."""
    changes = {}
    for name in given_names(args, cls):
        option, value = declared(cls)[name], getattr(args, _dest(cls, name))
        parse = option.parse or (lambda text: text)
        changes[name] = tuple(parse(v) for v in value) if option.repeat else parse(value)
    return changes


# -- the docs table ------------------------------------------------------------------------------

TABLE_START = ("<!-- The world-option table, generated from the SimConfig declarations (sandbox/sim/config.py): "
               "edit those and run scripts/world_options_table.py. -->")
TABLE_END = "<!-- End of the generated world-option table. -->"


def shown_default(value) -> str:
    """A default as typed: 20 not 20.0, 0.0166667 for 1/60, none for an empty tuple."""
    if isinstance(value, tuple):
        return "none" if not value else ", ".join(map(str, value))
    if isinstance(value, bool):
        return str(value).lower()
    return f"{value:g}" if isinstance(value, float) else str(value)


def _range(option: WorldOption) -> str:
    if option.choices:
        return ", ".join(option.choices)
    if option.bounds is not None:
        return f"[{shown_default(option.bounds[0])}, {shown_default(option.bounds[1])}]"
    return SIGNS[option.sign] or ""


def table(cls) -> str:
    """The world options as a markdown table, one row per field, and the legend of its columns."""
    rows = ["| option | setting | default | range | unit | worlds | MuJoCo | what it is |",
            "|---|---|---|---|---|---|---|---|"]
    for name, option in declared(cls).items():
        flag = f"`{' '.join(filter(None, (option_name(cls, name), option.metavar)))}`" if option.help else ""
        cells = (flag, f"`{name}`", f"`{shown_default(default_of(cls, name))}`", _range(option), option.unit,
                 option.batch.replace("_", " "), option.mujoco, option.doc.replace("|", "\\|"))
        rows.append("| " + " | ".join(cells) + " |")
    legend = ["", "Worlds: " + "; ".join(f"*{k.replace('_', ' ')}*, {v}" for k, v in BATCHES.items()) + ".",
              "", "MuJoCo: " + "; ".join(f"*{k}*, {v}" for k, v in MUJOCO.items()) + "."]
    return "\n".join(rows + legend)


def with_table(text: str, cls) -> str:
    """`text` (docs/reference/commands.md) with the generated table between its markers."""
    pattern = re.compile(re.escape(TABLE_START) + r"\n(?:.*?\n)?" + re.escape(TABLE_END), re.S)
    if not pattern.search(text):
        raise ValueError("the text has no world-option table between the markers")
    return pattern.sub(lambda _: f"{TABLE_START}\n{table(cls)}\n{TABLE_END}", text)
