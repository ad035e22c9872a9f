"""Measured definitions of the paper's qualitative words about a torso path.

Teo & Abbass (2002) describe their paths in words: "much straighter", "more curvature", "left
turning", "more vertical movement", "no horizontal movement", "the U-shaped pattern ... on a
smaller scale". Each word is a number here, computed from the torso centre's path sampled at every
control step, `path` of shape (T + 1, 3) [m] with z up, +x forward, +y left (seen from above, a
positive turn is counter-clockwise, to the creature's left).

The gait sways the torso sideways once a stride (about 1.45 s for the champion), so every
horizontal measure is taken on the smoothed path: a Gaussian average over `SMOOTHING_SIGMA_STEPS`,
which removes the sway and keeps turns that take tens of seconds. Turning is measured on that path
resampled every `RESAMPLE_M` metres of arc, so a creature that stands still adds no heading noise.

The thresholds that turn numbers into words (here `TURN_MIN_DEG`, the rest in
`sandbox.studies.paper.claims`) were chosen before any typical-run number was seen.
"""

from __future__ import annotations

import math

import numpy as np

# [control steps] 1 s. The champion's stride is ~87 steps: a Gaussian of this width (cut at 3 sigma)
# leaves 0.02 % of a sway of that period and 1 % of one of 120 steps, but 93 % of a turn that takes
# 1000 steps (a moving average of 120 steps left 21 % of the stride's sway).
SMOOTHING_SIGMA_STEPS = 60.0
RESAMPLE_M = 0.25  # [m] a quarter of a limb's length: finer than any turn, coarser than the residual sway
PATTERN_POINTS = 100  # samples along a path when comparing shapes
MIN_SHAPE_M = 1.0  # [m] a smoothed path shorter than a limb has no shape: straightness and pattern are NaN
LATE_FRACTION = 0.2  # "still moving": the displacement over the run's last fifth (1000 of 5000 steps)
TURN_MIN_DEG = 45.0  # a path "turns" when its heading changes by more than an eighth of a circle


def smoothed_xy(path: np.ndarray, sigma: float = SMOOTHING_SIGMA_STEPS) -> np.ndarray:
    """(n, 2) horizontal path relative to the start, Gaussian-smoothed over `sigma` samples.

    The ends are padded with the first and last positions, so the smoothed path keeps every sample
    and ends near where the creature ended; `sigma` 0 returns the raw path."""
    xy = np.asarray(path, np.float64)[:, :2] - np.asarray(path, np.float64)[0, :2]
    half = int(math.ceil(3 * sigma))
    if half == 0:
        return xy
    offsets = np.arange(-half, half + 1)
    kernel = np.exp(-0.5 * (offsets / sigma) ** 2)
    padded = np.pad(xy, ((half, half), (0, 0)), mode="edge")
    return np.stack([np.convolve(padded[:, k], kernel / kernel.sum(), mode="valid") for k in range(2)], axis=1)


def path_length(xy: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))


def resample_by_arc(xy: np.ndarray, spacing: float | None = None, count: int | None = None) -> np.ndarray:
    """Points equally spaced along the path's arc (every `spacing` m, or `count` of them); the
    empty array when the path has no length."""
    segment = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(segment)])
    if arc[-1] <= 0.0:
        return np.zeros((0, 2))
    if count is not None:
        s = np.linspace(0.0, arc[-1], count)
    else:
        s = np.arange(0.0, arc[-1] + 1e-12, spacing)
    keep = np.concatenate([[True], segment > 0])  # np.interp needs increasing arc lengths
    return np.stack([np.interp(s, arc[keep], xy[keep, k]) for k in range(2)], axis=1)


def total_turn(xy: np.ndarray, spacing: float = RESAMPLE_M) -> float:
    """[rad] the signed sum of heading changes along the path (positive: to the left)."""
    points = resample_by_arc(xy, spacing=spacing)
    if len(points) < 3:
        return 0.0
    step = np.diff(points, axis=0)
    heading = np.unwrap(np.arctan2(step[:, 1], step[:, 0]))
    return float(heading[-1] - heading[0])


def turn_direction(turn_deg: float, threshold: float = TURN_MIN_DEG) -> str:
    """"left", "right" or "straight": the sign of the total turning, when it exceeds the threshold."""
    if turn_deg > threshold:
        return "left"
    if turn_deg < -threshold:
        return "right"
    return "straight"


def straightness(xy: np.ndarray) -> float:
    """Displacement over path length, in [0, 1]; NaN for a path shorter than `MIN_SHAPE_M` (a
    creature standing still has only jitter, whose straightness means nothing)."""
    length = path_length(xy)
    return float(np.linalg.norm(xy[-1] - xy[0]) / length) if length >= MIN_SHAPE_M else math.nan


def pattern_similarity(xy_a: np.ndarray, xy_b: np.ndarray, points: int = PATTERN_POINTS) -> float:
    """How alike two paths' shapes are, whatever their size and speed, in [-1, 1].

    Each path (relative to its start) is resampled at `points` equal steps of its own arc and the
    two point sequences are compared by uncentred correlation (the cosine of the angle between
    them as vectors): 1 for the same shape in the same orientation at any scale, 0 for unrelated,
    -1 for the same shape pointing the other way. NaN when either path is shorter than `MIN_SHAPE_M`."""
    if path_length(xy_a) < MIN_SHAPE_M or path_length(xy_b) < MIN_SHAPE_M:
        return math.nan
    a = resample_by_arc(xy_a - xy_a[0], count=points)
    b = resample_by_arc(xy_b - xy_b[0], count=points)
    norm = np.linalg.norm(a) * np.linalg.norm(b)
    return float(np.sum(a * b) / norm) if norm > 0 else math.nan


def describe(path: np.ndarray, sigma: float = SMOOTHING_SIGMA_STEPS) -> dict:
    """Every measure of one torso path; the claims compare these between conditions."""
    path = np.asarray(path, np.float64)
    xy = smoothed_xy(path, sigma)
    raw = path[:, :2] - path[0, :2]
    length = path_length(xy)
    turn = total_turn(xy) if length >= MIN_SHAPE_M else 0.0  # jitter of a creature standing still is no turn
    half = len(xy) // 2
    late = len(raw) - 1 - int(round((len(raw) - 1) * LATE_FRACTION))  # the sample that starts the last fifth
    return {
        "distance": float(np.linalg.norm(raw[-1])),  # [m] the paper's fitness, on the raw path
        "farthest": float(np.max(np.linalg.norm(raw, axis=1))),  # [m] the farthest from the start it got
        "late_distance": float(np.linalg.norm(raw[-1] - raw[late])),  # [m] still moving?
        "path_length": length,  # [m] of the smoothed path
        "straightness": straightness(xy),
        "turn_deg": math.degrees(turn),  # signed total turning, + left
        "turn": turn_direction(math.degrees(turn)),
        "curvature": turn / length if length >= MIN_SHAPE_M else 0.0,  # [1/m] mean signed curvature
        "second_half_straightness": straightness(xy[half:]) if half > 0 else math.nan,
        "height_std": float(np.std(path[:, 2])),  # [m] vertical movement of the torso
        "vertical_share": vertical_share(path),
    }


def vertical_share(path: np.ndarray) -> float:
    """The share of the torso's movement that is vertical: its path length along z over that along z
    plus that in x-y, both on the raw path (a creature that bobs in place: near 1; one that glides: 0).
    Raw, not smoothed: the paper's "movement" at friction 0 is the bobbing itself."""
    path = np.asarray(path, np.float64)
    step = np.diff(path, axis=0)
    vertical = float(np.abs(step[:, 2]).sum())
    total = vertical + float(np.linalg.norm(step[:, :2], axis=1).sum())
    return vertical / total if total > 0 else math.nan
