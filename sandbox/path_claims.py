"""The shape of a torso path, and the paper's claims 5 (friction) and 7 (mass) as tests on it.

Measures, on the horizontal torso path smoothed by a moving average over `SMOOTH_SECONDS` (so the
gait's sway, which makes the raw path several times longer than the walk, does not count) and
resampled every `SEGMENT_METRES` of its length (so a creature that stands still, whose smoothed
path is a small wobble, has no heading to turn):

  straightness   |end - start| / path length, in [0, 1]; 1 for a straight line
  turning        total signed change of heading [deg], counter-clockwise (a left turn) positive:
                 the sum of the wrapped heading changes between consecutive segments
  curvature      turning / path length [rad/m]: the mean signed curvature; its sign is the
                 turn direction

The claims' thresholds were fixed before looking at any result (issue 12's last section):

  claim 5  f0: distance < 5 % of the unchanged (friction 20) world's
           f5: distance < unchanged and straightness > unchanged
           f10, f15: distance rises 5 < 10 < 15 and |curvature| rises 5 < 10 < 15
  claim 7  front legs x2: straightness > unchanged
           back legs x2: |turning| > unchanged's and >= 270 deg (nearly a full circle)
           torso x2: over the second half, straightness > unchanged's and heading within 20 deg
                     of a world axis
           FL+BR x2: distance < unchanged and |turning| < unchanged's
           FR+BL x2: turn direction opposite to unchanged's, both turning at least 45 deg
"""

from __future__ import annotations

import math

import numpy as np

# A 2 s window and 0.5 s segments (the first version) left the sway of a 1.45 s gait in the path:
# the champion, which walks a gentle curve, turned -302 deg by it, and standing creatures turned
# over 1000 deg on the spot.
SMOOTH_SECONDS = 5.0  # [s] moving-average window: several gait cycles (the champion's: 1.45 s)
SEGMENT_METRES = 0.25  # [m] heading sampled this often along the smoothed path


def smoothed(xy: np.ndarray, control_dt: float) -> np.ndarray:
    """Moving average (T', 2) of a horizontal path (T, 2) over SMOOTH_SECONDS."""
    window = max(1, min(len(xy), int(round(SMOOTH_SECONDS / control_dt))))
    kernel = np.ones(window) / window
    return np.stack([np.convolve(xy[:, i], kernel, mode="valid") for i in range(2)], axis=1)


def shape(torso_path: np.ndarray, control_dt: float) -> dict:
    """Straightness, turning [deg] and curvature [rad/m] of a torso path (T, 3)."""
    path = smoothed(np.asarray(torso_path, dtype=float)[:, :2], control_dt)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    length = float(arc[-1])
    marks = np.arange(0.0, length, SEGMENT_METRES)
    points = np.stack([np.interp(marks, arc, path[:, 0]), np.interp(marks, arc, path[:, 1])], axis=1)
    segments = np.diff(points, axis=0)
    headings = np.arctan2(segments[:, 1], segments[:, 0])
    turning = float(np.sum((np.diff(headings) + math.pi) % (2 * math.pi) - math.pi)) if len(headings) > 1 else 0.0
    chord = float(np.linalg.norm(path[-1] - path[0]))
    return {"straightness": chord / length if length > 0 else 0.0, "turning_deg": math.degrees(turning),
            "curvature": turning / length if length > 0 else 0.0, "smoothed_length": length}


def second_half(torso_path: np.ndarray, control_dt: float) -> dict:
    """`shape` of the path's second half, plus the heading [deg] of its displacement and that
    heading's distance [deg] from the nearest world axis."""
    half = np.asarray(torso_path)[len(torso_path) // 2:]
    measures = shape(half, control_dt)
    dx, dy = half[-1, :2] - half[0, :2]
    heading = math.degrees(math.atan2(dy, dx))
    measures.update(heading_deg=heading, off_axis_deg=abs((heading + 45.0) % 90.0 - 45.0))
    return measures


def describe(rows: list[dict], torso_path: np.ndarray, control_dt: float) -> dict:
    """Per condition name: distance and the measures above (whole path and second half)."""
    return {row["condition"]: {"distance": row["distance"], **shape(torso_path[k], control_dt),
                               "second_half": second_half(torso_path[k], control_dt)}
            for k, row in enumerate(rows)}


def claim5(m: dict) -> dict:
    """The friction checks on `describe`'s output; each is a bool, `holds` is their conjunction."""
    u, f0, f5, f10, f15 = (m[k] for k in ("unchanged", "friction 0", "friction 5", "friction 10", "friction 15"))
    checks = {
        "f0 no horizontal motion": f0["distance"] < 0.05 * u["distance"],
        "f5 shorter and straighter": f5["distance"] < u["distance"] and f5["straightness"] > u["straightness"],
        "f10, f15 farther and more curved": (f5["distance"] < f10["distance"] < f15["distance"]
                                             and abs(f5["curvature"]) < abs(f10["curvature"]) < abs(f15["curvature"])),
    }
    return {"checks": checks, "holds": all(checks.values())}


def claim7(m: dict) -> dict:
    """The mass-doubling checks on `describe`'s output; each is a bool, `holds` their conjunction."""
    u = m["unchanged"]
    front, back, torso = m["front legs mass x2"], m["back legs mass x2"], m["torso mass x2"]
    fl_br, fr_bl = m["FL+BR legs mass x2"], m["FR+BL legs mass x2"]
    checks = {
        "front legs: straighter": front["straightness"] > u["straightness"],
        "back legs: more curved, nearly a circle": (abs(back["turning_deg"]) > abs(u["turning_deg"])
                                                   and abs(back["turning_deg"]) >= 270.0),
        "torso: then along an axis": (torso["second_half"]["straightness"] > u["second_half"]["straightness"]
                                      and torso["second_half"]["off_axis_deg"] <= 20.0),
        "FL+BR: same path, smaller": (fl_br["distance"] < u["distance"]
                                      and abs(fl_br["turning_deg"]) < abs(u["turning_deg"])),
        "FR+BL: turn flips": (min(abs(fr_bl["turning_deg"]), abs(u["turning_deg"])) >= 45.0
                              and math.copysign(1, fr_bl["turning_deg"]) != math.copysign(1, u["turning_deg"])),
    }
    return {"checks": checks, "holds": all(checks.values())}
