"""`State`: the physics state of every world at every kept slot, and its host copies.

A `Simulator` makes its state once (as Newton's `model.state()`) with shape (world_count,
slot_count) in front of every field: world first, then slot. A forward-only simulator keeps 2
slots that the rollout ping-pongs; a differentiable one keeps steps * substeps + 1, one per
physics substep, so nothing is overwritten and the tape's adjoint is exact. Step k of the rollout
reads slot k % slot_count and writes slot (k + 1) % slot_count.

A new state variable is one field here (the dataclass field, its dtype in `FIELDS`, a parameter
and a line in `_set_slot_kernel`), its start value in `Simulator.reset` (which hands `assign` one
host array per entry of `FIELDS`, so a missing one is a KeyError), and its place in the step's
signatures (`sandbox.sim.step`, `sandbox.sim.kernel`); the other helpers loop over `FIELDS`.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import numpy as np
import warp as wp

from sandbox.sim.morphology import CORNER_COUNT
from sandbox.sim.flags import use_compiler_flags
from sandbox.sim.model import vec8

use_compiler_flags(__name__)  # the rollout's flags, so that one setting targets every kernel


@dataclasses.dataclass
class State:
    """The seven arrays the step reads and writes, plus the torso velocity it derives.

    Joint order (vec8): FL hip, FL knee, FR hip, FR knee, BL hip, BL knee, BR hip, BR knee.
    Spatial vectors are Featherstone's, in the world frame at the world origin, angular part first.
    """

    base_pos: wp.array  # [m] vec3 (world_count, slot_count): torso centre, world frame
    base_rot: wp.array  # quat (world_count, slot_count): torso orientation, xyzw, body to world
    joint_q: wp.array  # [rad] vec8 (world_count, slot_count): hinge angles
    joint_qd: wp.array  # [rad/s] vec8 (world_count, slot_count): hinge rates
    momentum: wp.array  # [kg m^2/s, kg m/s] spatial_vector (world_count, slot_count): total
    #                     angular momentum about the origin and linear momentum of the creature
    anchors: wp.array  # [m] vec3 (world_count, slot_count, 72): per box corner (8 per body, bodies
    #                    in BODY_NAMES order) its friction anchor (x, y, 1.0 while in contact)
    alive: wp.array  # int (world_count, slot_count): 1 while valid; 0 once frozen as invalid
    # Derived, not read back by the step (diagnostics and tests):
    base_vel: wp.array  # [rad/s, m/s] spatial_vector (world_count, slot_count): torso velocity
    #                     (omega, v at the origin) that the momentum of this slot implies

    # name -> (dtype, shape after (world, slot)); the physics state proper, in kernel order.
    FIELDS: ClassVar[dict[str, tuple[Any, tuple[int, ...]]]] = {
        "base_pos": (wp.vec3, ()),
        "base_rot": (wp.quat, ()),
        "joint_q": (vec8, ()),
        "joint_qd": (vec8, ()),
        "momentum": (wp.spatial_vector, ()),
        "anchors": (wp.vec3, (CORNER_COUNT,)),
        "alive": (int, ()),
    }
    # Integer flags and diagnostics carry no gradient.
    NO_GRAD: ClassVar[tuple[str, ...]] = ("alive", "base_vel")

    @classmethod
    def zeros(cls, world_count: int, slot_count: int, requires_grad: bool = False) -> "State":
        layout = {**cls.FIELDS, "base_vel": (wp.spatial_vector, ())}
        return cls(**{name: wp.zeros((world_count, slot_count) + tail, dtype=dtype,
                                     requires_grad=requires_grad and name not in cls.NO_GRAD)
                      for name, (dtype, tail) in layout.items()})

    @property
    def world_count(self) -> int:
        return self.base_pos.shape[0]

    @property
    def slot_count(self) -> int:
        return self.base_pos.shape[1]

    def arrays(self) -> list:
        """The state arrays in the order the kernels take them (`FIELDS`)."""
        return [getattr(self, name) for name in self.FIELDS]

    def worlds(self, lo: int, hi: int) -> "State":
        """Views of worlds [lo, hi) (no copy), for a launch over part of the batch."""
        return State(**{f.name: getattr(self, f.name)[lo:hi] for f in dataclasses.fields(self)})

    def numpy(self, slot: int) -> dict:
        """Host copies of every field of `FIELDS` at `slot`, world first."""
        return {name: getattr(self, name).numpy()[:, slot].copy() for name in self.FIELDS}

    def assign(self, values: dict, slot: int = 0) -> None:
        """Write every world's `slot` from host arrays shaped as `numpy()` returns them.

        Only that slot is written (a differentiable state holds thousands); the rollout writes
        every later slot before it reads it.
        """
        sources = [wp.array(np.asarray(values[name], dtype=np.int32 if dtype is int else np.float32), dtype=dtype)
                   for name, (dtype, _) in self.FIELDS.items()]
        wp.launch(_set_slot_kernel, dim=self.world_count, inputs=[*sources, slot], outputs=self.arrays())

    def nbytes(self) -> int:
        """Bytes held by the fields of `FIELDS` (values only, not their adjoints)."""
        return sum(array.capacity for array in self.arrays())


# One fused launch rather than one per field: a reset is on the path of every short rollout, and
# seven launches of a generic kernel took 0.23 ms more than this one (4 % of a 500-step rollout of
# one creature). Its parameters follow FIELDS.
@wp.kernel
def _set_slot_kernel(
    # In:
    base_pos: wp.array(dtype=wp.vec3), base_rot: wp.array(dtype=wp.quat), joint_q: wp.array(dtype=vec8),
    joint_qd: wp.array(dtype=vec8), momentum: wp.array(dtype=wp.spatial_vector), anchors: wp.array2d(dtype=wp.vec3),
    alive: wp.array(dtype=int), slot: int,
    # State out:
    base_pos_out: wp.array2d(dtype=wp.vec3), base_rot_out: wp.array2d(dtype=wp.quat),
    joint_q_out: wp.array2d(dtype=vec8), joint_qd_out: wp.array2d(dtype=vec8),
    momentum_out: wp.array2d(dtype=wp.spatial_vector), anchors_out: wp.array3d(dtype=wp.vec3),
    alive_out: wp.array2d(dtype=int),
):
    w = wp.tid()
    base_pos_out[w, slot] = base_pos[w]
    base_rot_out[w, slot] = base_rot[w]
    joint_q_out[w, slot] = joint_q[w]
    joint_qd_out[w, slot] = joint_qd[w]
    momentum_out[w, slot] = momentum[w]
    for i in range(anchors_out.shape[2]):
        anchors_out[w, slot, i] = anchors[w, i]
    alive_out[w, slot] = alive[w]
