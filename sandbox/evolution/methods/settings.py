"""A method's own settings: one frozen dataclass per method (`Method.Config`), and the command-line
options and sweep-grid keys generated from it.

Each field is one setting, validated in `__post_init__`; the comment on its line (range, the
paper's values) is its help. A field declared by a class with an `option_prefix` is spelled with
it (`GuidedConfig.alpha` is `--guided-alpha`, grid key `guided_alpha`), so settings of different
methods share a name only where they mean the same thing; the shared fields (population,
crossover, mutation, ...) have none. One option serves every method whose Config has the field:
`sandbox compare --lr 0.05` sets it for every hybrid compared, and an option that none of the
chosen methods takes is an error rather than silently ignored.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import inspect
import math
import re
import textwrap

from sandbox.errors import UsageError, check_all
from sandbox.genome import CONNECTIVITIES, HIDDEN_MAX, check_init_scale


def choice(default: str, choices: tuple[str, ...]):
    """A text field that takes one of `choices` (its option gets them as argparse choices)."""
    return dataclasses.field(default=default, metadata={"choices": tuple(choices)})


@dataclasses.dataclass(frozen=True)
class MethodConfig:
    """The settings every method has."""

    population: int = 30  # M, genomes per generation (PDE: >= 3; paper: 20, 30)
    hidden_max: int = HIDDEN_MAX  # hidden units in a genome, [1, 15] (paper: 15)
    connectivity: str = choice("layered", CONNECTIVITIES)  # layered (paper) or direct: input-to-output weights too
    init_scale: float = 1.0  # std of the initial weights, > 0 (paper: 1, N(0, 1))
    clock_inputs: str = choice("off", ("off", "on"))  # on: weights for the clock inputs (--clock-frequency; beyond the paper)

    def __post_init__(self):
        check_method_config(self)


def check_method_config(config: MethodConfig) -> None:
    checks = [
        (_is_int(config.population) and config.population >= 1, f"population must be >= 1, not {config.population}"),
        (_is_int(config.hidden_max) and 1 <= config.hidden_max <= HIDDEN_MAX,
         f"hidden_max must be in [1, {HIDDEN_MAX}], not {config.hidden_max}"),
        (config.connectivity in CONNECTIVITIES,
         f"connectivity must be one of {', '.join(CONNECTIVITIES)}, not {config.connectivity!r}"),
        (config.clock_inputs in ("off", "on"), f"clock_inputs must be off or on, not {config.clock_inputs!r}"),
    ]
    check_all(checks)
    check_init_scale(config.init_scale)


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


@dataclasses.dataclass(frozen=True)
class Option:
    """One setting as the command line and a sweep grid spell it."""

    key: str  # the grid key and argparse dest: the field's name, with its declaring class's prefix
    field: str  # the Config field it fills
    kind: type  # int, float or str
    default: object
    choices: tuple | None
    help: str

    @property
    def flag(self) -> str:
        return "--" + self.key.replace("_", "-")


@functools.cache
def options(config_class: type) -> dict[str, Option]:
    """key -> Option for every field of a Config class."""
    result = {}
    for field in dataclasses.fields(config_class):
        owner = next(c for c in config_class.__mro__ if field.name in c.__dict__.get("__annotations__", {}))
        prefix = owner.__dict__.get("option_prefix", "")
        key = f"{prefix}_{field.name}" if prefix else field.name
        default = field.default
        result[key] = Option(key, field.name, type(default), default, field.metadata.get("choices"),
                             _field_comments(owner).get(field.name, ""))
    return result


@functools.cache
def _field_comments(cls: type) -> dict[str, str]:
    """field name -> the comment on its line in the class's source (empty if the source is not at hand)."""
    try:
        source = textwrap.dedent(inspect.getsource(cls))
    except (OSError, TypeError):
        return {}
    found = (re.match(r"^    (\w+)\s*:[^#]*#\s*(.*)$", line) for line in source.splitlines())
    return {m.group(1): m.group(2).strip() for m in found if m}


def coerce(option: Option, value, where: str):
    """A value (from TOML or JSON) as the option's type; a wrong type is a `UsageError`."""
    if option.kind is str:
        ok = isinstance(value, str) and (option.choices is None or value in option.choices)
        if not ok:
            one_of = f"one of {', '.join(option.choices)}" if option.choices else "text"
            raise UsageError(f"{where}: {option.key} must be {one_of}, not {value!r}")
        return value
    if option.kind is int:
        if not _is_int(value):
            raise UsageError(f"{where}: {option.key} must be an integer, not {value!r}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UsageError(f"{where}: {option.key} must be a number, not {value!r}")
    return float(value)


def make_config(method, settings: dict, where: str = "settings"):
    """`method.Config` with `settings` (option key -> value) over its defaults; a key that is not
    one of the method's settings is a `UsageError` naming them."""
    known = options(method.Config)
    unknown = sorted(set(settings) - set(known))
    if unknown:
        raise UsageError(f"{where}: {method.name} has no setting {unknown[0]!r}; its settings are {', '.join(known)}")
    try:
        return method.Config(**{known[k].field: coerce(known[k], v, where) for k, v in settings.items()})
    except TypeError as exc:  # e.g. a comparison of a number with text that the coercion let through
        raise UsageError(f"{where}: {exc}") from None


def config_dict(config) -> dict:
    """option key -> value of a Config: what run.json and settings.json record."""
    return {key: getattr(config, option.field) for key, option in options(type(config)).items()}


def add_method_arguments(parser: argparse.ArgumentParser, methods) -> None:
    """One option per setting of the given method classes, grouped by the methods that take it.
    Every option defaults to None (each method's own default), so `given_settings` sees what was typed."""
    methods = list(methods)
    takers: dict[str, list] = {}
    first: dict[str, Option] = {}
    for method in methods:
        for key, option in options(method.Config).items():
            takers.setdefault(key, []).append(method)
            first.setdefault(key, option)
    groups: dict[tuple, argparse._ArgumentGroup] = {}
    for key, option in first.items():
        names = tuple(m.name for m in takers[key])
        if names not in groups:
            title = "settings of every method" if len(names) == len(methods) else f"settings of {', '.join(names)}"
            groups[names] = parser.add_argument_group(title)
        defaults = {}
        for m in takers[key]:
            defaults.setdefault(str(options(m.Config)[key].default), []).append(m.name)
        shown = "; ".join(d if len(defaults) == 1 else f"{d} for {', '.join(n)}" for d, n in defaults.items())
        groups[names].add_argument(option.flag, dest=key, type=option.kind, choices=option.choices, default=None,
                                   metavar=None if option.choices else key.split("_")[-1].upper(),
                                   help=f"{option.help} (default {shown})".replace("%", "%%"))


def given_settings(args: argparse.Namespace, methods) -> dict:
    """option key -> value of the method options given on the command line."""
    keys = {key for method in methods for key in options(method.Config)}
    return {key: getattr(args, key) for key in sorted(keys) if getattr(args, key, None) is not None}


def configs_for(methods, settings: dict, where: str = "settings") -> dict:
    """name -> Config of each method, with the settings it has; a setting none of them has is an error."""
    unused = sorted(k for k in settings if not any(k in options(m.Config) for m in methods))
    if unused:
        raise UsageError(f"{where}: {unused[0]!r} is a setting of none of {', '.join(m.name for m in methods)}")
    return {m.name: make_config(m, {k: v for k, v in settings.items() if k in options(m.Config)}, where)
            for m in methods}
