"""Lamarckian and Baldwinian hybrids with the other gradient estimators of `sandbox.grad.estimators`.

Each variant is its hybrid with the fine-tuning's estimator replaced (samples, sigma and the
bias tolerance stay the comparison's settings): "smoothed" (the mean tape gradient at Gaussian
perturbations; Suh, Pang and Tedrake 2022), "zeroth" (antithetic evaluations, no tape) and
"alpha" (their variance-weighted blend; Suh, Simchowitz, Zhang and Tedrake 2022). Their costs
follow the estimator (`sandbox.grad.finetune.planned_cost`), so a budget prices them honestly.
"""

from __future__ import annotations

from sandbox.evolution.methods.baldwinian import Baldwinian
from sandbox.evolution.methods.lamarckian import Lamarckian


class LamarckianSmoothed(Lamarckian):
    name = "lamarckian_smoothed"
    estimator_kind = "smoothed"


class LamarckianZeroth(Lamarckian):
    name = "lamarckian_zeroth"
    estimator_kind = "zeroth"


class LamarckianAlpha(Lamarckian):
    name = "lamarckian_alpha"
    estimator_kind = "alpha"


class BaldwinianSmoothed(Baldwinian):
    name = "baldwinian_smoothed"
    estimator_kind = "smoothed"


class BaldwinianZeroth(Baldwinian):
    name = "baldwinian_zeroth"
    estimator_kind = "zeroth"


class BaldwinianAlpha(Baldwinian):
    name = "baldwinian_alpha"
    estimator_kind = "alpha"


VARIANTS = (LamarckianSmoothed, LamarckianZeroth, LamarckianAlpha, BaldwinianSmoothed, BaldwinianZeroth,
            BaldwinianAlpha)
