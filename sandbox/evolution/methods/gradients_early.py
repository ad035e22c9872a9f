"""Gradients early: the Lamarckian hybrid that fine-tunes only in the first `until` generations.

Flageat, Chalumeau & Cully (2022, arXiv; ACM TELO 2023), "Empirical analysis of PGA-MAP-Elites for
neuroevolution in uncertain domains", found the gradient operator of PGA-MAP-Elites matters mainly
early in a run; this method tests that here. It is `Lamarckian` (tuned weights are inherited) with
tuning in generations g < until that `every` divides (the initial population is generation 0) and
pure PDE afterwards, so `next_cost` drops the fine-tuning cost from generation `until` on and the
saved budget buys more PDE generations.
"""

from __future__ import annotations

import dataclasses

from sandbox.errors import UsageError
from sandbox.evolution.methods.lamarckian import Lamarckian
from sandbox.evolution.methods.tuning import TuningConfig

UNTIL = 6  # default: tune in generations 0 .. 5 (with every = 2: generations 0, 2 and 4)


class GradientsEarly(Lamarckian):
    name = "gradients_early"

    @dataclasses.dataclass(frozen=True)
    class Config(Lamarckian.Config):
        tune_until: int = UNTIL  # fine-tune only in generations below this, >= 1
        every: int = 2  # its own, not the hybrids' re-tuned 5: with UNTIL, generations 0, 2 and 4

        def __post_init__(self):
            super().__post_init__()
            if self.tune_until < 1:
                raise UsageError(f"tune_until must be >= 1, not {self.tune_until}")

    def __init__(self, config: Lamarckian.Config, tuning: TuningConfig = TuningConfig(), until: int = UNTIL):
        super().__init__(config, tuning)
        if until < 1:
            raise UsageError(f"tune_until must be >= 1, not {until}")
        self.until = until

    @classmethod
    def build(cls, config: GradientsEarly.Config, seed: int) -> GradientsEarly:
        return cls(config, config.tuning(), config.tune_until)

    def _tunes(self, state) -> bool:
        return state.pde.generation < self.until and super()._tunes(state)
