"""The evolution methods, one file each; `sandbox compare --methods` names them by these keys.

Adding a method is one file (a `sandbox.evolution.methods.base.Method` subclass with a `name` and a
`build(settings, seed)`) plus one line here.
"""

from __future__ import annotations

from sandbox.errors import UsageError
from sandbox.evolution.methods.baldwinian import Baldwinian
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method
from sandbox.evolution.methods.estimator_variants import VARIANTS
from sandbox.evolution.methods.gradients_early import GradientsEarly
from sandbox.evolution.methods.guided import Guided
from sandbox.evolution.methods.lamarckian import Lamarckian
from sandbox.evolution.methods.nsga2 import NSGA2
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.random_search import RandomSearch

METHODS: dict[str, type[Method]] = {m.name: m for m in (PDE, Lamarckian, Baldwinian, RandomSearch, Guided,
                                                        GradientsEarly, NSGA2, *VARIANTS)}


def method_class(name: str) -> type[Method]:
    try:
        return METHODS[name]
    except KeyError:
        raise UsageError(f"unknown method {name!r}; the methods are {', '.join(METHODS)}") from None


__all__ = ["METHODS", "NSGA2", "PDE", "Baldwinian", "Cost", "GradientsEarly", "Guided", "Lamarckian", "Method",
           "RandomSearch", "method_class"]
