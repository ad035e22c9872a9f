"""A scripted trot, posed by forward kinematics of the morphology: a `Trajectory` with no physics.

It lets the viewer, the plots and their tests run without the simulator: the torso glides along +x
at a constant height while diagonal leg pairs (FL + BR, FR + BL) swing in turn; a foot "touches"
while its leg is in stance. Angles stay inside the MJCF joint ranges.
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.morphology import BODY_COUNT, LEG_NAMES, Morphology, load_morphology
from sandbox.sim.trajectory import Trajectory

STRIDE_HZ = 1.0  # [1/s] gait cycles per second
SPEED = 1.0  # [m/s] forward speed of the torso


def _axis_quat(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(n, 4) unit quaternions (x, y, z, w) of rotations by `angle` (n,) about the unit `axis` (3,)."""
    half = 0.5 * np.asarray(angle)[:, None]
    return np.concatenate([np.sin(half) * axis, np.cos(half)], axis=1)


def _rotate(axis: np.ndarray, angle: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rodrigues: (n, 3) vectors `v` (3,) rotated by `angle` (n,) about the unit `axis`."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return v * c + np.cross(axis, v) * s + axis * (axis @ v) * (1 - c)


def scripted_trot(steps: int = 240, control_dt: float = 1.0 / 60.0, morph: Morphology | None = None) -> Trajectory:
    """`steps` control steps of the scripted trot, sampled like a recorded rollout (T + 1 samples)."""
    morph = morph or load_morphology()
    t = np.arange(steps + 1) * control_dt
    phase = 2 * np.pi * STRIDE_HZ * t
    shift = SPEED * t[:, None] * np.array([1.0, 0.0, 0.0])  # (T+1, 3) torso displacement
    body_pos = np.empty((steps + 1, BODY_COUNT, 3))
    body_quat = np.empty((steps + 1, BODY_COUNT, 4))
    joint_angle = np.empty((steps + 1, 2 * len(LEG_NAMES)))
    touch = np.empty((steps + 1, len(LEG_NAMES)))
    body_pos[:, 0] = morph.body_com[0] + shift
    body_quat[:, 0] = [0.0, 0.0, 0.0, 1.0]
    for leg in range(len(LEG_NAMES)):
        swing = np.sin(phase + (np.pi if leg in (1, 2) else 0.0))  # FL, BR together; FR, BL opposite
        hip = -0.5 * (1 + swing) * 0.6  # in [-1.2, 0]: negative swings the foot forward
        knee = 0.8 * np.clip(swing, 0, None)  # folds only while swinging
        upper, lower, j = 1 + 2 * leg, 2 + 2 * leg, 2 * leg
        hip_at, knee_at = morph.joint_anchor[j], morph.joint_anchor[j + 1]
        axis_hip, axis_knee = morph.joint_axis[j], morph.joint_axis[j + 1]
        knee_pos = hip_at + _rotate(axis_hip, hip, knee_at - hip_at)
        body_pos[:, upper] = hip_at + _rotate(axis_hip, hip, morph.body_com[upper] - hip_at) + shift
        # Both hinge axes are the body y axis at q = 0, so the lower limb turns by hip + knee.
        body_pos[:, lower] = knee_pos + _rotate(axis_knee, hip + knee, morph.body_com[lower] - knee_at) + shift
        body_quat[:, upper] = _axis_quat(axis_hip, hip)
        body_quat[:, lower] = _axis_quat(axis_knee, hip + knee)
        joint_angle[:, j], joint_angle[:, j + 1] = hip, knee
        touch[:, leg] = (swing <= 0).astype(float)
    return Trajectory(t=t, torso_pos=body_pos[:, 0].copy(), body_pos=body_pos, body_quat=body_quat,
                      joint_angle=joint_angle, touch=touch)
