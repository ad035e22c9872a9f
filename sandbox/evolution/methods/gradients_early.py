"""Gradients early: the Lamarckian hybrid that fine-tunes only in the first `until` generations.

Flageat, Chalumeau & Cully (2022, arXiv; ACM TELO 2023), "Empirical analysis of PGA-MAP-Elites for
neuroevolution in uncertain domains", found the gradient operator of PGA-MAP-Elites matters mainly
early in a run; this method tests that here. It is `Lamarckian` (tuned weights are inherited) with
tuning in generations g < until that `every` divides (the initial population is generation 0) and
pure PDE afterwards, so `next_cost` drops the fine-tuning cost from generation `until` on and the
saved budget buys more PDE generations.
"""

from __future__ import annotations

from sandbox.evolution import pde
from sandbox.errors import UsageError
from sandbox.evolution.methods.lamarckian import Lamarckian
from sandbox.evolution.methods.pde import pde_config
from sandbox.evolution.methods.tuning import TuningConfig

UNTIL = 6  # default: tune in generations 0 .. 5 (with every = 2: generations 0, 2 and 4)


class GradientsEarly(Lamarckian):
    name = "gradients_early"

    def __init__(self, config: pde.PDEConfig, tuning: TuningConfig = TuningConfig(), until: int = UNTIL):
        super().__init__(config, tuning)
        if until < 1:
            raise UsageError(f"tune_until must be >= 1, not {until}")
        self.until = until

    @classmethod
    def build(cls, settings, seed: int) -> GradientsEarly:
        tuning = TuningConfig(tune_count=settings.tune_count, every=settings.every, finetune=settings.finetune)
        return cls(pde_config(settings, seed), tuning, getattr(settings, "tune_until", UNTIL))

    def _tunes(self, state) -> bool:
        return state.pde.generation < self.until and super()._tunes(state)
