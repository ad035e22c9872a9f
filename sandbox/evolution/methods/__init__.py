"""The evolution methods, one file each; `--method` / `--methods` and a sweep grid's `method` name
them by these keys.

Adding a method is one file (a `sandbox.evolution.methods.base.Method` subclass with a `name`, its
settings `Config` and a `build(config, seed)`) plus one line here. An installed package adds
methods without touching this file through the entry-point group `sandbox.methods` (the
convention pytest's plugins use), e.g. in its pyproject.toml:

    [project.entry-points."sandbox.methods"]
    mutate_only = "my_package.mutate_only:MutateOnly"
"""

from __future__ import annotations

import sys
from importlib.metadata import entry_points

from sandbox.errors import UsageError
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.baldwinian import Baldwinian
from sandbox.evolution.methods.base import Method
from sandbox.evolution.methods.estimator_variants import VARIANTS
from sandbox.evolution.methods.gradients_early import GradientsEarly
from sandbox.evolution.methods.guided import Guided
from sandbox.evolution.methods.lamarckian import Lamarckian
from sandbox.evolution.methods.nsga2 import NSGA2
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.random_search import RandomSearch

ENTRY_POINT_GROUP = "sandbox.methods"

METHODS: dict[str, type[Method]] = {m.name: m for m in (PDE, Lamarckian, Baldwinian, RandomSearch, Guided,
                                                        GradientsEarly, NSGA2, *VARIANTS)}


def installed_methods(warn=lambda line: print(line, file=sys.stderr)) -> dict[str, type[Method]]:
    """The methods installed packages register in the `sandbox.methods` entry-point group. A plugin
    that fails to load (an import error, a `sys.exit` while importing) or is not a proper method is
    named in one line through `warn`, and the sandbox goes on without it: someone else's broken
    package must neither end a command silently nor stop the commands that do not use it."""
    found = {}
    for point in entry_points(group=ENTRY_POINT_GROUP):
        try:
            method = _load(point)
        except UsageError as exc:
            warn(f"sandbox: warning: {exc}; going on without it")
            continue
        found[point.name] = method
    return found


def _load(point) -> type[Method]:
    where = f"method plugin {point.name!r} ({point.value}) of entry-point group {ENTRY_POINT_GROUP}"
    try:
        method = point.load()
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # SystemExit included: a plugin must not end the command
        raise UsageError(f"{where} failed to load: {type(exc).__name__}: {exc}") from None
    if not (isinstance(method, type) and issubclass(method, Method) and method.name == point.name):
        raise UsageError(f"{where} is not a Method subclass with name = {point.name!r}")
    if point.name in METHODS and METHODS[point.name] is not method:
        raise UsageError(f"{where} would replace the method of the same name")
    return method


METHODS.update(installed_methods())


def method_class(name: str) -> type[Method]:
    try:
        return METHODS[name]
    except KeyError:
        raise UsageError(f"unknown method {name!r}; the methods are {', '.join(METHODS)}") from None


__all__ = ["METHODS", "NSGA2", "PDE", "Baldwinian", "Cost", "GradientsEarly", "Guided", "Lamarckian", "Method",
           "RandomSearch", "installed_methods", "method_class"]
