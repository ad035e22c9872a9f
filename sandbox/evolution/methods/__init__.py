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


def installed_methods() -> dict[str, type[Method]]:
    """The methods installed packages register in the `sandbox.methods` entry-point group."""
    found = {}
    for point in entry_points(group=ENTRY_POINT_GROUP):
        try:
            method = point.load()
        except Exception as exc:  # a broken plugin is named, not a traceback from deep inside it
            raise UsageError(f"cannot load method {point.name!r} ({point.value}) of entry-point group "
                             f"{ENTRY_POINT_GROUP}: {exc}") from None
        if not (isinstance(method, type) and issubclass(method, Method) and method.name == point.name):
            raise UsageError(f"entry point {point.name!r} ({point.value}) of group {ENTRY_POINT_GROUP} must be a "
                             f"Method subclass with name = {point.name!r}")
        if point.name in METHODS and METHODS[point.name] is not method:
            raise UsageError(f"entry point {point.name!r} ({point.value}) would replace a method of the same name")
        found[point.name] = method
    return found


METHODS.update(installed_methods())


def method_class(name: str) -> type[Method]:
    try:
        return METHODS[name]
    except KeyError:
        raise UsageError(f"unknown method {name!r}; the methods are {', '.join(METHODS)}") from None


__all__ = ["METHODS", "NSGA2", "PDE", "Baldwinian", "Cost", "GradientsEarly", "Guided", "Lamarckian", "Method",
           "RandomSearch", "installed_methods", "method_class"]
