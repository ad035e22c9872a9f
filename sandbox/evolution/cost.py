"""What a run spends, in creature-steps: the unit of every budget (`sandbox.evolution.termination`)
and of what a method reports (`sandbox.evolution.methods.base.Method.tell`).

MuJoCo's creature-steps (the transfer_min objective's second engine) are counted apart: they are
not the sandbox's, cost another engine's time, and no budget counts them."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class Cost:
    """Creature-steps: forward ones cost 1, differentiated ones (tape forward + backward) more."""

    forward_steps: int = 0
    differentiated_steps: int = 0
    mujoco_steps: int = 0  # control steps simulated in MuJoCo (`sandbox.sim.mujoco_engine`), per creature

    def __add__(self, other: Cost) -> Cost:
        return Cost(self.forward_steps + other.forward_steps, self.differentiated_steps + other.differentiated_steps,
                    self.mujoco_steps + other.mujoco_steps)

    def engine_record(self) -> dict:
        """run.json's record of the creature-steps per engine, when a second engine ran; else {}."""
        if not self.mujoco_steps:
            return {}
        return {"creature_steps": {"sandbox": self.forward_steps + self.differentiated_steps,
                                   "mujoco": self.mujoco_steps}}
