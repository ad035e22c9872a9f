"""The paper's "operational dynamics" analysis of a gait: limb coordination and ground contacts.

Teo & Abbass (2002) correlate the movements of the 8 limbs over 5000 timesteps, count the
strongly correlated pairs (> 0.7 positive, < -0.8 negative) and the times each leg touches the
ground. Here a limb's movement is its joint angle: the hip angle moves the upper limb, the knee
angle the lower limb (the paper does not say which angle it used; relative angles are what the
network senses and drives). Correlations are Pearson's over the recorded control steps.

    traj = rollout(load_genome("assets/champion.npz"), steps=5000).trajectory
    report = coordination(traj)
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.morphology import LEG_NAMES
from sandbox.sim.trajectory import Trajectory

# The paper's limb labels, in joint order: upper/lower, front/back, left/right.
LIMB_NAMES = ("UFL", "LFL", "UFR", "LFR", "UBL", "LBL", "UBR", "LBR")
STRONG_POSITIVE = 0.7
STRONG_NEGATIVE = -0.8


def limb_correlations(traj: Trajectory, start: int = 0) -> np.ndarray:
    """(8, 8) Pearson correlations of the limbs' joint angles from control step `start` on.

    A limb that never moves has no correlation with anything: its row and column are NaN.
    """
    angles = np.asarray(traj.joint_angle[start:], dtype=np.float64)
    centred = angles - angles.mean(axis=0)
    scale = np.sqrt((centred**2).sum(axis=0))
    moving = scale > 1e-9 * max(1.0, float(np.abs(angles).max()))
    C = np.full((8, 8), np.nan)
    unit = centred[:, moving] / scale[moving]
    C[np.ix_(moving, moving)] = np.clip(unit.T @ unit, -1.0, 1.0)
    return C


def strong_pairs(C: np.ndarray, positive: float = STRONG_POSITIVE, negative: float = STRONG_NEGATIVE) -> list[dict]:
    """The limb pairs (each once) correlated above `positive` or below `negative`, strongest first."""
    pairs = []
    for a in range(8):
        for b in range(a + 1, 8):
            r = C[a, b]
            if np.isfinite(r) and (r > positive or r < negative):
                pairs.append({"limbs": (LIMB_NAMES[a], LIMB_NAMES[b]), "r": float(r)})
    return sorted(pairs, key=lambda p: -abs(p["r"]))


def touchdowns(traj: Trajectory) -> dict[str, int]:
    """How many times each leg's lower limb comes down onto the ground (0 -> 1 transitions)."""
    touch = np.asarray(traj.touch) > 0.5
    downs = (touch[1:] & ~touch[:-1]).sum(axis=0)
    return {leg: int(n) for leg, n in zip(LEG_NAMES, downs)}


def coordination(traj: Trajectory, start: int = 0) -> dict:
    """Correlations, the strong pairs (positive and negative counted apart) and the touch-downs."""
    C = limb_correlations(traj, start)
    pairs = strong_pairs(C)
    return {
        "correlations": C,
        "strong_pairs": pairs,
        "strong_positive": sum(p["r"] > 0 for p in pairs),
        "strong_negative": sum(p["r"] < 0 for p in pairs),
        "touchdowns": touchdowns(traj),
    }
