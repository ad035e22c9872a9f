"""The evolution methods, one file each; `sandbox compare --methods` names them by these keys.

Adding a method is one file (a `sandbox.methods.base.Method` subclass with a `name` and a
`build(settings, seed)`) plus one line here.
"""

from __future__ import annotations

from sandbox.errors import UsageError
from sandbox.methods.baldwinian import Baldwinian
from sandbox.methods.base import Cost, Method
from sandbox.methods.estimator_variants import VARIANTS
from sandbox.methods.gradients_early import GradientsEarly
from sandbox.methods.guided import Guided
from sandbox.methods.lamarckian import Lamarckian
from sandbox.methods.nsga2 import NSGA2
from sandbox.methods.pde import PDE
from sandbox.methods.random_search import RandomSearch

METHODS: dict[str, type[Method]] = {m.name: m for m in (PDE, Lamarckian, Baldwinian, RandomSearch, Guided,
                                                        GradientsEarly, NSGA2, *VARIANTS)}


def method_class(name: str) -> type[Method]:
    try:
        return METHODS[name]
    except KeyError:
        raise UsageError(f"unknown method {name!r}; the methods are {', '.join(METHODS)}") from None


__all__ = ["METHODS", "NSGA2", "PDE", "Baldwinian", "Cost", "GradientsEarly", "Guided", "Lamarckian", "Method",
           "RandomSearch", "method_class"]
