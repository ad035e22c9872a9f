"""The paper's eight claims as tests on measured numbers, each with a verdict and its reason.

Teo & Abbass (2002), "Results and Discussion". A claim is a list of parts, each the paper's words,
the measured number and whether the measured number satisfies the words under the thresholds
below. The verdict is "holds" when every part holds, "does not hold" when none does, "partly"
otherwise; "cannot be tested" only when the data for it are missing (a sweep without the cells
claim 2 or 3 compares). Claims 2 and 3 are `sandbox.studies.sweep.claims`'s tests of the sweep's table.

The thresholds were chosen before any typical-run number was seen (the champion's robustness
table in docs/analyses.md was known); they are round numbers meant to separate a change the
paper would describe in words from noise.
"""

from __future__ import annotations

import dataclasses
import math

VERDICTS = ("holds", "partly", "does not hold", "cannot be tested")

ALMOST_10_M = 8.0  # [m] "almost 10 m" in 500 steps: at least 80 % of 10 m (more also counts)
ABOUT_HALF_M = (0.25, 1.0)  # [m] "approximately 0.5 m": within a factor of 2 of 0.5 m
MEMBERS_BETWEEN = 3  # "members between": a front of at least 3 sizes (0 units, one between, the best)
PAPER_STRONG_POSITIVE = 6  # the paper's best controller: 6 correlations > 0.7
STRONG_POSITIVE_NEAR = 2  # "like the paper's best": within 2 of its 6
FAR_MORE_BY = 2  # "far more": at least 2 pairs more than, and twice, the most of any smaller member
LESS = 0.9  # "less distance": below 90 % of the reference's; a 10 % change is one the eye sees on a path plot
MORE = 1.1  # "more" (distance, curvature, vertical movement): above 110 % of the reference's
STRAIGHTER_BY = 0.05  # "straighter": straightness (displacement / path length) higher by 0.05
NO_HORIZONTAL_MOTION_M = 1.0  # [m] "no horizontal motion": displaced under one limb length in 5000 steps
LITTLE_MOTION = 0.1  # "little motion": under 10 % of the unchanged world's distance
NEARLY_FULL_CIRCLE_DEG = 270.0  # "almost completed a full circle": turned through three quarters or more
# "... back to its original starting position": ends at most half as far out as it got. Added after the
# first full-size look, because small loops alone add up to 270 degrees on a path that never comes back.
BACK_TOWARDS_START = 0.5
PATTERN_KEPT = 0.8  # "the pattern kept": pattern similarity (measures.pattern_similarity) at least 0.8


@dataclasses.dataclass(frozen=True)
class Part:
    words: str  # the paper's words, as this part tests them
    measured: str  # the numbers, one line
    holds: bool


def verdict(parts: list[Part]) -> tuple[str, str]:
    """(verdict, one-line reason): which parts fail, or that all hold."""
    failing = [p for p in parts if not p.holds]
    if not failing:
        return "holds", "every part holds: " + "; ".join(p.measured for p in parts)
    name = "does not hold" if len(failing) == len(parts) else "partly"
    return name, "fails: " + "; ".join(f"{p.words} ({p.measured})" for p in failing)


def result(number: int, parts: list[Part]) -> dict:
    name, reason = verdict(parts)
    return {"claim": number, "verdict": name, "reason": reason, "parts": [dataclasses.asdict(p) for p in parts]}


def _m(value: float, digits: int = 2) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


# -- claim 1: the front of a typical run ---------------------------------------------------------


def claim_1(front: list[dict]) -> dict:
    """`front`: the typical run's members (hidden_units, distance at 500 steps), one per size."""
    best = max(front, key=lambda m: m["distance"])
    zero = [m for m in front if m["hidden_units"] == 0]
    sizes = sorted({m["hidden_units"] for m in front})
    parts = [
        Part("the best member walks almost 10 m in 500 steps", f"{best['distance']:.2f} m with "
             f"{best['hidden_units']} hidden units", best["distance"] >= ALMOST_10_M),
        Part("the 0-hidden-unit member moves about 0.5 m",
             f"{zero[0]['distance']:.2f} m" if zero else "no 0-hidden-unit member on the front",
             bool(zero) and ABOUT_HALF_M[0] <= zero[0]["distance"] <= ABOUT_HALF_M[1]),
        Part("members between trade size for distance", f"{len(sizes)} sizes on the front: "
             f"{', '.join(str(s) for s in sizes)} hidden units", len(sizes) >= MEMBERS_BETWEEN),
    ]
    return result(1, parts)


# -- claims 2 and 3: the sweep -------------------------------------------------------------------


def from_sweep(number: int, tested: dict) -> dict:
    """A `sandbox.studies.sweep.claims` result as a claim: its verdict line mapped onto VERDICTS."""
    line = tested["verdict"]
    for prefix, name in (("holds here", "holds"), ("holds in part", "partly"), ("does not hold", "does not hold"),
                         ("cannot be tested", "cannot be tested")):
        if line.startswith(prefix):
            return {"claim": number, "verdict": name, "reason": line, "parts": [], "test": tested}
    raise ValueError(f"unknown sweep verdict {line!r}")


# -- claim 4: limb coordination ------------------------------------------------------------------


def claim_4(best: dict, smaller: list[dict]) -> dict:
    """`best` and each of `smaller`: a member's coordination (strong_positive, strong_negative)."""
    most = max((m["strong_positive"] for m in smaller), default=None)
    far_more = most is not None and best["strong_positive"] >= max(most + FAR_MORE_BY, 2 * most)
    parts = [
        Part("far more strongly correlated pairs (> 0.7) than the smaller front members",
             f"{best['strong_positive']} against at most {most}" if most is not None else "no smaller member",
             far_more),
        Part(f"about the paper's {PAPER_STRONG_POSITIVE} strong positive pairs", f"{best['strong_positive']}",
             abs(best["strong_positive"] - PAPER_STRONG_POSITIVE) <= STRONG_POSITIVE_NEAR),
    ]
    return result(4, parts)


# -- claims 5 to 8: the robustness study ---------------------------------------------------------
# `worlds`: condition name (sandbox.studies.robustness.PAPER_CONDITIONS) -> measures.describe() of its path,
# plus "similarity" to the unchanged world's path (measures.pattern_similarity).


def _less(worlds: dict, name: str) -> tuple[bool, str]:
    d, ref = worlds[name]["distance"], worlds["unchanged"]["distance"]
    return d < LESS * ref, f"{d:.2f} m against {ref:.2f} m unchanged"


def _no_motion(worlds: dict, name: str) -> Part:
    d = worlds[name]["distance"]
    return Part(f"{name}: no horizontal motion", f"displaced {d:.2f} m", d < NO_HORIZONTAL_MOTION_M)


def claim_5(worlds: dict) -> dict:
    f5, ref = worlds["friction 5"], worlds["unchanged"]
    less, less_text = _less(worlds, "friction 5")
    rising = [worlds[f"friction {mu}"] for mu in (5, 10, 15)]
    distances = [w["distance"] for w in rising]
    curvatures = [abs(w["curvature"]) for w in rising]
    parts = [
        _no_motion(worlds, "friction 0"),
        Part("friction 5: less distance than friction 20", less_text, less),
        Part("friction 5: a straighter path", f"straightness {_m(f5['straightness'])} against "
             f"{_m(ref['straightness'])}", f5["straightness"] > ref["straightness"] + STRAIGHTER_BY),
        Part("friction 5, 10, 15: more distance as friction rises",
             ", ".join(f"{d:.2f}" for d in distances) + " m at friction 5, 10, 15",
             all(b > MORE * a for a, b in zip(distances, distances[1:]))),
        Part("friction 5, 10, 15: more curvature as friction rises",
             "|curvature| " + ", ".join(f"{c:.4f}" for c in curvatures) + " 1/m at friction 5, 10, 15",
             all(b > MORE * a for a, b in zip(curvatures, curvatures[1:]))),
    ]
    return result(5, parts)


def claim_6(worlds: dict) -> dict:
    moon, ref = worlds["moon"], worlds["unchanged"]
    moon_less, moon_text = _less(worlds, "moon")
    mars_less, mars_text = _less(worlds, "mars")
    jupiter = worlds["jupiter"]["distance"]
    parts = [
        Part("Moon: less distance", moon_text, moon_less),
        Part("Moon: more vertical movement", f"torso height std {moon['height_std']:.3f} m against "
             f"{ref['height_std']:.3f} m", moon["height_std"] > MORE * ref["height_std"]),
        Part("Mars: less distance", mars_text, mars_less),
        Part("Mars: the unchanged path's pattern again", f"pattern similarity {_m(worlds['mars']['similarity'])}",
             _at_least(worlds["mars"]["similarity"], PATTERN_KEPT)),
        Part("Jupiter: little motion", f"{jupiter:.2f} m against {ref['distance']:.2f} m unchanged",
             jupiter < LITTLE_MOTION * ref["distance"]),
    ]
    return result(6, parts)


def claim_7(worlds: dict) -> dict:
    ref = worlds["unchanged"]
    front, back, torso = worlds["front legs mass x2"], worlds["back legs mass x2"], worlds["torso mass x2"]
    fl_br, fr_bl = worlds["FL+BR legs mass x2"], worlds["FR+BL legs mass x2"]
    fl_br_less, fl_br_text = _less(worlds, "FL+BR legs mass x2")
    flips = ref["turn"] != "straight" and fr_bl["turn"] not in ("straight", ref["turn"])
    parts = [
        Part("front legs: a straighter heading", f"straightness {_m(front['straightness'])} against "
             f"{_m(ref['straightness'])}", front["straightness"] > ref["straightness"] + STRAIGHTER_BY),
        Part("back legs: more curved", f"|curvature| {abs(back['curvature']):.4f} against "
             f"{abs(ref['curvature']):.4f} 1/m", abs(back["curvature"]) > MORE * abs(ref["curvature"])),
        Part("back legs: nearly a full circle back to the start", f"turned {back['turn_deg']:.0f} deg, ends "
             f"{back['distance']:.2f} m out of {back['farthest']:.2f} m", abs(back["turn_deg"]) >= NEARLY_FULL_CIRCLE_DEG
             and back["distance"] <= BACK_TOWARDS_START * back["farthest"]),
        Part("torso: more directly along one axis after the first turn", "second-half straightness "
             f"{_m(torso['second_half_straightness'])} against {_m(ref['second_half_straightness'])}",
             torso["second_half_straightness"] > ref["second_half_straightness"] + STRAIGHTER_BY),
        Part("front-left + back-right: about the same path", f"pattern similarity {_m(fl_br['similarity'])}",
             _at_least(fl_br["similarity"], PATTERN_KEPT)),
        Part("front-left + back-right: smaller", fl_br_text, fl_br_less),
        Part("front-right + back-left: the turn direction flips",
             f"{fr_bl['turn']} ({fr_bl['turn_deg']:.0f} deg) against {ref['turn']} ({ref['turn_deg']:.0f} deg)", flips),
    ]
    return result(7, parts)


def claim_8(worlds: dict) -> dict:
    bl_less, bl_text = _less(worlds, "BL leg disabled")
    parts = [
        _no_motion(worlds, "FR leg disabled"),
        Part("back-left disabled: less distance", bl_text, bl_less),
        Part("back-left disabled: the pattern kept on a smaller scale",
             f"pattern similarity {_m(worlds['BL leg disabled']['similarity'])}",
             _at_least(worlds["BL leg disabled"]["similarity"], PATTERN_KEPT)),
    ]
    return result(8, parts)


def _at_least(value: float, threshold: float) -> bool:
    return value is not None and math.isfinite(value) and value >= threshold


ROBUSTNESS_CLAIMS = {5: claim_5, 6: claim_6, 7: claim_7, 8: claim_8}
