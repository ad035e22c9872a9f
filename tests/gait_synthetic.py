"""Synthetic motions for the gait criterion's tests: a `Trajectory` posed from prescribed kinematics.

The torso glides along +x; each foot (the lower limb's box) is placed where the gait puts it:
planted on the ground through its stance (its bottom 5 mm into the ground, where the touch test
counts it), carried forward on an arc of height `lift` through its swing. Touch is the corner test
the simulator records (any corner below z = 0). Joint angles follow the stride (spans `hip_span`,
`knee_span`, troughs at landing). Variants make one thing wrong at a time: a dragged foot, legs
locked and held up, a tilted or low torso, a diagonal pair that hops.
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.morphology import LEG_COUNT, load_morphology
from sandbox.sim.trajectory import Trajectory

DT = 1.0 / 60.0
PHASE = (0.0, 0.5, 0.5, 0.0)  # FL, BR together; FR, BL half a stride later: a trot
PENETRATION = 0.005  # [m]


def _tilt_quat(deg: float, axis: int, n: int) -> np.ndarray:
    """(n, 4) the rotation by `deg` about world axis `axis` (0 x: roll, 1 y: pitch, 2 z: yaw)."""
    half = np.radians(deg) / 2
    quat = np.zeros(4)
    quat[axis], quat[3] = np.sin(half), np.cos(half)
    return np.tile(quat, (n, 1))


def trot(steps: int = 5000, speed: float = 0.5, stride_hz: float = 1.0, duty: float = 0.6, lift: float = 0.15,
         hip_span: float = 0.5, knee_span: float = 0.6, dragged=(), locked=(), tilt_deg: float = 0.0,
         tilt_axis: int = 0, torso_z: float = 2.5, skid: float = 0.0, raised=()) -> Trajectory:
    """A trot of `steps` control steps (T + 1 samples); legs by index 0-3 (FL, FR, BL, BR).

    dragged: feet that stay on the ground and move with the torso; locked: legs whose joints stay at
    0 with the foot held 10 cm up; raised: legs that step 10 cm above the ground (waving); skid:
    the share of the torso's speed at which stance feet slide."""
    morph = load_morphology()
    t = np.arange(steps + 1) * DT
    n = len(t)
    body_pos = np.zeros((n, 9, 3))
    body_quat = np.tile([0.0, 0.0, 0.0, 1.0], (n, 9, 1))
    torso = morph.body_com[0] + np.outer(speed * t, [1.0, 0.0, 0.0])
    torso[:, 2] = torso_z
    body_pos[:, 0] = torso
    body_quat[:, 0] = _tilt_quat(tilt_deg, tilt_axis, n)
    joint_angle = np.zeros((n, 8))
    base_z = morph.body_half_extents[2, 2] - PENETRATION
    for leg in range(LEG_COUNT):
        hip_xy = morph.joint_anchor[2 * leg, :2] - morph.body_com[0, :2]
        f = stride_hz
        foot = np.zeros((n, 3))
        foot[:, 1] = hip_xy[1]
        if leg in locked:
            foot[:, 0], foot[:, 2] = torso[:, 0] + hip_xy[0], base_z + PENETRATION + 0.1
        elif leg in dragged:
            foot[:, 0], foot[:, 2] = torso[:, 0] + hip_xy[0], base_z
        else:
            s = np.mod(f * t + PHASE[leg], 1.0)
            land = t - s / f  # when the current stride's stance began
            reach = speed * duty / f / 2
            planted = speed * land + morph.body_com[0, 0] + hip_xy[0] + reach
            stance_x = planted + skid * speed * np.minimum(t - land, duty / f)
            u = np.clip((s - duty) / (1 - duty), 0.0, 1.0)  # swing progress
            carried = stance_x + (planted + speed / f - stance_x) * 0.5 * (1 - np.cos(np.pi * u))  # to the next landing
            foot[:, 0] = np.where(s < duty, stance_x, carried)
            foot[:, 2] = base_z + lift * np.sin(np.pi * u) + (0.1 if leg in raised else 0.0)
            joint_angle[:, 2 * leg] = -hip_span / 2 * (1 + np.cos(2 * np.pi * s))
            joint_angle[:, 2 * leg + 1] = knee_span / 2 * (1 - np.cos(2 * np.pi * s))
        body_pos[:, 2 + 2 * leg] = foot
        body_pos[:, 1 + 2 * leg] = (foot + torso) / 2
    touch = (body_pos[:, 2::2, 2] - morph.body_half_extents[2, 2] < 0.0).astype(float)
    return Trajectory(t=t, torso_pos=torso.copy(), body_pos=body_pos, body_quat=body_quat,
                      joint_angle=joint_angle, touch=touch)
