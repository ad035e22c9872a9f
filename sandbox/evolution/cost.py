"""What a run spends, in creature-steps: the unit of every budget (`sandbox.evolution.termination`)
and of what a method reports (`sandbox.evolution.methods.base.Method.tell`)."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class Cost:
    """Creature-steps: forward ones cost 1, differentiated ones (tape forward + backward) more."""

    forward_steps: int = 0
    differentiated_steps: int = 0

    def __add__(self, other: Cost) -> Cost:
        return Cost(self.forward_steps + other.forward_steps, self.differentiated_steps + other.differentiated_steps)
