"""What the convergence study measures of one motion, the same way in both engines.

From a `Trajectory` (the 9 boxes' poses at every control step): the episode's and the whole
motion's distance, the torso's mean height, whether it still moves at the end, and how far its
loaded feet slide against the torso's travel (`sandbox.sim.gait.stance_slip`, the gait
criterion's own measure: the corners below the ground plane, which the sandbox's compliant corners
and MuJoCo's soft contacts both reach under load). The weight the feet carry is the ground's normal force on the four lower limbs over
the creature's weight, against that on every other box: in the sandbox the corners' spring forces
(contact_stiffness times depth), in MuJoCo its contact forces.
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.gait import box_corners, stance_slip
from sandbox.sim.motion import STILL_MOVING_M

FEET = (2, 4, 6, 8)  # the lower limbs in morphology.BODY_NAMES order (FL, FR, BL, BR)


def spring_loads(traj, half_extents: np.ndarray, stiffness: float) -> np.ndarray:
    """[N] (T+1, 5): the sandbox's normal spring force on each foot, then on every other box."""
    heights = np.stack([box_corners(traj, b, half_extents[b])[..., 2] for b in range(len(half_extents))], axis=1)
    depth = np.maximum(0.0, -heights).sum(-1)  # (T+1, 9) summed over each box's corners
    feet = depth[:, FEET]
    others = depth.sum(-1) - feet.sum(-1)
    return stiffness * np.concatenate([feet, others[:, None]], axis=1)


MIN_TRAVEL = 1.0  # [m] below this the torso has not travelled: a slide per metre of travel means nothing


def slide_ratio(foot_slide, torso_travel) -> float | None:
    """The worst loaded foot's slide per metre of the torso's travel (None when it did not travel)."""
    if foot_slide is None or torso_travel is None or torso_travel < MIN_TRAVEL:
        return None
    return float(max(foot_slide) / torso_travel)


def horizontal(traj, a: int, b: int) -> float:
    d = np.asarray(traj.torso_pos[b, :2], np.float64) - np.asarray(traj.torso_pos[a, :2], np.float64)
    return float(np.hypot(*d))


def measure(traj, loads: np.ndarray, weight: float, half_extents: np.ndarray, episode: int, valid: bool) -> dict:
    """One motion's figures; `loads` [N] (T+1, 5) as `spring_loads`, `weight` [N] the creature's."""
    steps = traj.steps
    window = (steps // 5, steps)  # steps 1000-5000 of 5000: after the start, as the gait criterion's
    slides, travel = stance_slip(traj, *window)
    last = horizontal(traj, 4 * steps // 5, steps)
    mean_load = np.asarray(loads, np.float64).mean(0) / weight
    ends = list(range(0, steps + 1, episode))
    windows = [horizontal(traj, a, b) if valid else 0.0 for a, b in zip(ends[:-1], ends[1:])]
    return {
        "valid": bool(valid),
        "distance_episode": horizontal(traj, 0, min(episode, steps)) if valid else 0.0,
        "distance": horizontal(traj, 0, steps) if valid else 0.0,
        "windows": windows,  # [m] the displacement over each episode-long window, in order
        "torso_height": float(np.mean(traj.torso_pos[:, 2])),
        "last_fifth": last,
        "still_moving": bool(valid and last > STILL_MOVING_M),
        "foot_slide": [float(s) for s in slides],  # [m] FL FR BL BR, over the window
        "torso_travel": travel,  # [m] over the same window
        "slide_ratio": slide_ratio(slides, travel),  # the worst foot's slide per metre of travel
        "feet_load": float(mean_load[:4].sum()),  # mean ground force on the feet / weight
        "other_load": float(mean_load[4]),  # mean ground force on every other box / weight
    }
