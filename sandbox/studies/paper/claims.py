"""The paper's eight claims as tests on measured numbers, each graded from its parts by one rule.

Teo & Abbass (2002), "Results and Discussion". A claim is a list of parts; each part is one
statement of the paper (quoted), the measure, the threshold, the measured number and whether it
meets the threshold. Exactly one part is central: the statement the paper draws its conclusion
from (docs/reference/paper-choices.md, "Grading the paper's claims", says which and why). The verdict
follows from the parts by this rule, fixed before any claim was graded by it (`grade`):

    holds             every part holds
    mostly            the central part holds, and at least half of the other parts hold
    partly            the central part holds, and fewer than half of the other parts hold
    does not hold     the central part fails (a reversed comparison fails); whatever the others do
    cannot be tested  the data for the claim are missing (a sweep without the cells claim 2 or 3 compares)

"Half" counts up (of 3 other parts, 2). Claims 2 and 3 take their numbers from
`sandbox.studies.sweep.claims`'s tests of the sweep's table.

The thresholds were chosen before any typical-run number was seen (the champion's robustness
table in docs/studies/champion-robustness.md was known); they are round numbers meant to separate a change the
paper would describe in words from noise.
"""

from __future__ import annotations

import dataclasses
import math

from sandbox.sim.motion import STILL_MOVING_M
from sandbox.studies.sweep.claims import ALPHA

VERDICTS = ("holds", "mostly", "partly", "does not hold", "cannot be tested")

ALMOST_10_M = 8.0  # [m] "almost 10 m" in 500 steps: at least 80 % of 10 m (more also counts)
PAPER_BEST_HIDDEN = 4  # "the best ANN that uses 4 hidden nodes": exactly the paper's count
ABOUT_HALF_M = (0.25, 1.0)  # [m] "approximately 0.5 m": within a factor of 2 of 0.5 m
MEMBERS_BETWEEN = 3  # "a further 3 ANNs ... between 1 and 3 hidden nodes": 3 sizes between 0 and the best's
PAPER_STRONG_POSITIVE = 6  # the paper's best controller: 6 correlations > 0.7
STRONG_POSITIVE_NEAR = 2  # "like the paper's best": within 2 of its 6 (and of its 1-unit member's 5 negative)
PAPER_SMALLER_STRONG = 3  # "at most 3 strongly correlated sets" in the less successful members
PAPER_ONE_UNIT_NEGATIVE = 5  # "5 strongly negative correlations (<-0.8) ... in the controller with 1 hidden unit"
FAR_MORE_BY = 2  # "far more": at least 2 pairs more than, and twice, the most of any smaller member
LESS = 0.9  # "less distance": below 90 % of the reference's; a 10 % change is one the eye sees on a path plot
MORE = 1.1  # "more" (distance, curvature, vertical movement): above 110 % of the reference's
STRAIGHTER_BY = 0.05  # "straighter": straightness (displacement / path length) higher by 0.05; a path's
# shape is "kept" when its straightness changed by no more than that, in either direction
NO_HORIZONTAL_MOTION_M = 1.0  # [m] "no horizontal motion": displaced under one limb length in 5000 steps;
# "able to move", "still able to function": displaced at least that far
LITTLE_MOTION = 0.1  # "little motion": under 10 % of the unchanged world's distance
NEARLY_FULL_CIRCLE_DEG = 270.0  # "almost completed a full circle": turned through three quarters or more
# "... back to its original starting position": ends at most half as far out as it got. Added after the
# first full-size look, because small loops alone add up to 270 degrees on a path that never comes back.
BACK_TOWARDS_START = 0.5
PATTERN_KEPT = 0.8  # "the pattern kept": pattern similarity (measures.pattern_similarity) at least 0.8
MAINLY = 0.5  # "mainly along the vertical direction": more than half the torso's movement (measures.vertical_share)


@dataclasses.dataclass(frozen=True)
class Part:
    words: str  # a short name of the part, as the report's tables and reasons name it
    quote: str  # the paper's words this part tests, quoted from its results section
    measure: str  # what is measured
    threshold: str  # what the measured number must do for the part to hold
    measured: str  # the numbers, one line
    holds: bool
    central: bool = False  # the statement the paper draws the claim's conclusion from


def grade(parts) -> str:
    """The verdict of a claim from its parts (each with `holds` and `central`), by the written rule:
    holds (all), mostly (the central part and at least half the rest), partly (the central part and
    fewer than half the rest), does not hold (the central part fails, whatever the rest)."""
    central = [p for p in parts if p.central]
    if len(central) != 1:
        raise ValueError(f"a claim needs exactly one central part, not {len(central)}")
    if not central[0].holds:
        return "does not hold"
    rest = [p for p in parts if not p.central]
    held = sum(bool(p.holds) for p in rest)
    if held == len(rest):
        return "holds"
    return "mostly" if 2 * held >= len(rest) else "partly"


def verdict(parts: list[Part]) -> tuple[str, str]:
    """(verdict, one-line reason): the central part if it fails, else which parts fail, or that all hold."""
    name = grade(parts)
    if name == "holds":
        return name, "every part holds: " + "; ".join(p.measured for p in parts)
    failing = [p for p in parts if not p.holds]
    central = [p for p in failing if p.central]
    lead = f"the central part fails: {central[0].words} ({central[0].measured})" if central else ""
    others = "; ".join(f"{p.words} ({p.measured})" for p in failing if not p.central)
    return name, "; ".join(x for x in (lead, ("fails: " + others) if others else "") if x)


def result(number: int, parts: list[Part]) -> dict:
    name, reason = verdict(parts)
    return {"claim": number, "verdict": name, "reason": reason, "parts": [dataclasses.asdict(p) for p in parts]}


def _m(value: float, digits: int = 2) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


# -- claim 1: the front of a typical run ---------------------------------------------------------


def claim_1(front: list[dict]) -> dict:
    """`front`: the typical run's members (hidden_units, distance at 500 steps, and late_distance: the
    displacement over the last fifth of the long run, where measured), one per size."""
    best = max(front, key=lambda m: m["distance"])
    zero = [m for m in front if m["hidden_units"] == 0]
    late = zero[0].get("late_distance") if zero else None
    between = sorted({m["hidden_units"] for m in front if 0 < m["hidden_units"] < best["hidden_units"]})
    parts = [
        Part("the best member walks almost 10 m in 500 steps", "[the best ANN] is able to move almost 10m within "
             "the same time period", "the best member's distance in its 500-step episode", f"at least {ALMOST_10_M:g} m",
             f"{best['distance']:.2f} m", best["distance"] >= ALMOST_10_M, central=True),
        Part("the best member has 4 hidden units", "the best ANN that uses 4 hidden nodes",
             "the best member's hidden units", f"exactly {PAPER_BEST_HIDDEN}", f"{best['hidden_units']} hidden units",
             best["hidden_units"] == PAPER_BEST_HIDDEN),
        Part("the 0-hidden-unit member moves about 0.5 m", "the movement achieved within the stipulated 500 timesteps "
             "is extremely minimal (approximately 0.5m)", "the 0-hidden-unit member's distance in 500 steps",
             f"{ABOUT_HALF_M[0]:g} to {ABOUT_HALF_M[1]:g} m",
             f"{zero[0]['distance']:.2f} m" if zero else "no 0-hidden-unit member on the front",
             bool(zero) and ABOUT_HALF_M[0] <= zero[0]["distance"] <= ABOUT_HALF_M[1]),
        Part("the 0-hidden-unit member stops", "it is unable to perform further locomotion due to the lack of "
             "synchronization ability", "the 0-hidden-unit member's displacement over the last fifth of the long run",
             f"at most {STILL_MOVING_M:g} m (not still moving)",
             "no 0-hidden-unit member on the front" if not zero else "not measured" if late is None else f"{late:.2f} m",
             late is not None and late <= STILL_MOVING_M),
        Part("members between trade size for distance", "a further 3 ANNs ... that utilize between 1 and 3 hidden nodes "
             "which again have differing locomotion capabilities", "hidden-unit counts on the front between 0 and the "
             "best member's", f"at least {MEMBERS_BETWEEN}", f"{len(between)} size{'s' * (len(between) != 1)} between: "
             f"{', '.join(str(s) for s in between) or 'none'}", len(between) >= MEMBERS_BETWEEN),
    ]
    return result(1, parts)


# -- claims 2 and 3: the sweep -------------------------------------------------------------------


def from_sweep(number: int, tested: dict) -> dict:
    """A `sandbox.studies.sweep.claims` test as a claim of parts, graded by `grade`; "cannot be tested"
    when the sweep lacks the runs it compares (its verdict line says so)."""
    parts = _population_parts(tested) if number == 2 else _rates_parts(tested)
    found = result(number, parts)
    if tested["verdict"].startswith("cannot be tested"):
        found = {**found, "verdict": "cannot be tested", "reason": tested["verdict"]}
    return {**found, "test": tested}


def _population_parts(tested: dict) -> list[Part]:
    t, mean = tested["test"], tested["mean_quality"]
    quality = f"mean quality {_m(mean['30'])} m at 30 against {_m(mean['20'])} m at 20"
    return [
        Part("population 20 and 30: no significant difference", "the difference was not significant",
             f"two-sided Wilcoxon signed-rank on quality, runs paired by the other settings and the seed",
             f"p at least {ALPHA:g}", f"p = {_m(t['p'], 3)} over {t['n']} pairs",
             math.isfinite(t["p"]) and t["p"] >= ALPHA, central=True),
        Part("population 30: slightly better on average", "a larger population size did seem to produce controllers "
             "that were slightly better in terms of average locomotion fitness", "mean quality (mean distance of "
             "the final front) at population 30 against 20, paired", "higher at 30", quality,
             math.isfinite(t["mean_difference"]) and t["mean_difference"] > 0),
    ]


def _rates_parts(tested: dict) -> list[Part]:
    def part(value, words, quote, central=False):
        t = tested[value]
        return Part(words, quote, f"one-sided Mann-Whitney U on {value}, mutation 1 against mutation 0.1-0.2 with "
                    "crossover 0.1-0.5", f"p under {ALPHA:g}", f"p = {_m(t['p'], 3)}, medians {_m(t['medians'][0])} "
                    f"and {_m(t['medians'][1])}, n = {t['n'][0]} and {t['n'][1]}",
                    math.isfinite(t["p"]) and t["p"] < ALPHA, central)

    return [part("quality", "mutation 1: lower quality", "the second group of pareto optimal solutions with lower "
                 "quality ... were observed when a high mutation rate of 1 was used", central=True),
            part("spread", "mutation 1: a wider spread", "but with a much wider spread of controller sizes")]


# -- claim 4: limb coordination ------------------------------------------------------------------


def claim_4(best: dict, smaller: list[dict]) -> dict:
    """`best` and each of `smaller`: a member's coordination (strong_positive, strong_negative) and,
    for the smaller ones, hidden_units."""
    most = max((m["strong_positive"] for m in smaller), default=None)
    far_more = most is not None and best["strong_positive"] >= max(most + FAR_MORE_BY, 2 * most)
    one = [m for m in smaller if m.get("hidden_units") == 1]
    negative = one[0].get("strong_negative") if one else None
    parts = [
        Part("far more strongly correlated pairs (> 0.7) than the smaller front members", "there is far less "
             "coordination achieved by these [less successful] controllers", "strong positive pairs (r > 0.7): the "
             "best member's against the most of any smaller front member", f"at least {FAR_MORE_BY} more, and twice "
             "as many", f"{best['strong_positive']} against at most {most}" if most is not None else "no smaller member",
             far_more, central=True),
        Part(f"about the paper's {PAPER_STRONG_POSITIVE} strong positive pairs", "the best evolved controller with 4 "
             "hidden units has 6 strongly positive correlation coefficients (>0.7)", "the best member's strong "
             "positive pairs", f"within {STRONG_POSITIVE_NEAR} of {PAPER_STRONG_POSITIVE}", f"{best['strong_positive']}",
             abs(best["strong_positive"] - PAPER_STRONG_POSITIVE) <= STRONG_POSITIVE_NEAR),
        Part(f"at most {PAPER_SMALLER_STRONG} strong pairs in any smaller member", "At most 3 strongly correlated sets "
             "of limb movements were obtained using these controllers", "the most strong positive pairs of any "
             "smaller front member", f"at most {PAPER_SMALLER_STRONG}", "no smaller member" if most is None else f"{most}",
             most is not None and most <= PAPER_SMALLER_STRONG),
        Part(f"about {PAPER_ONE_UNIT_NEGATIVE} strong negative pairs with 1 hidden unit", "5 strongly negative "
             "correlations (<-0.8) were detected in the controller with 1 hidden unit", "the 1-hidden-unit member's "
             "strong negative pairs (r < -0.8)", f"within {STRONG_POSITIVE_NEAR} of {PAPER_ONE_UNIT_NEGATIVE}",
             "no 1-hidden-unit member" if negative is None else f"{negative}",
             negative is not None and abs(negative - PAPER_ONE_UNIT_NEGATIVE) <= STRONG_POSITIVE_NEAR),
    ]
    return result(4, parts)


# -- claims 5 to 8: the robustness study ---------------------------------------------------------
# `worlds`: condition name (sandbox.studies.robustness.PAPER_CONDITIONS) -> measures.describe() of its path,
# plus "similarity" to the unchanged world's path (measures.pattern_similarity).


def _less(worlds: dict, name: str, words: str, quote: str, central: bool = False) -> Part:
    d, ref = worlds[name]["distance"], worlds["unchanged"]["distance"]
    return Part(words, quote, f"distance, {name} against the unchanged world", f"below {LESS:g} x",
                f"{d:.2f} m against {ref:.2f} m unchanged", d < LESS * ref, central)


def _no_motion(worlds: dict, name: str, quote: str) -> Part:
    d = worlds[name]["distance"]
    return Part(f"{name}: no horizontal motion", quote, f"distance, {name}", f"under {NO_HORIZONTAL_MOTION_M:g} m",
                f"displaced {d:.2f} m", d < NO_HORIZONTAL_MOTION_M)


def _moves(worlds: dict, name: str, words: str, quote: str) -> Part:
    d = worlds[name]["distance"]
    return Part(words, quote, f"distance, {name}", f"at least {NO_HORIZONTAL_MOTION_M:g} m", f"displaced {d:.2f} m",
                d >= NO_HORIZONTAL_MOTION_M)


def _similar(worlds: dict, name: str, words: str, quote: str) -> Part:
    value = worlds[name]["similarity"]
    return Part(words, quote, f"pattern similarity of the {name} path with the unchanged world's",
                f"at least {PATTERN_KEPT:g}", f"pattern similarity {_m(value)}", _at_least(value, PATTERN_KEPT))


def _same_turn(worlds: dict, name: str, label: str, quote: str) -> Part:
    w, ref = worlds[name], worlds["unchanged"]
    return Part(f"{label}: the same turn direction", quote, f"turn direction of the {name} path",
                "the unchanged world's", f"{w['turn']} ({w['turn_deg']:.0f} deg) against {ref['turn']} "
                f"({ref['turn_deg']:.0f} deg)", w["turn"] == ref["turn"])


def _same_shape(worlds: dict, name: str, label: str, quote: str) -> Part:
    s, ref = worlds[name]["straightness"], worlds["unchanged"]["straightness"]
    kept = s is not None and ref is not None and math.isfinite(s) and math.isfinite(ref) and abs(s - ref) <= STRAIGHTER_BY
    return Part(f"{label}: the same straightness", quote, f"straightness of the {name} path",
                f"within {STRAIGHTER_BY:g} of the unchanged world's", f"straightness {_m(s)} against {_m(ref)}", kept)


def _straighter(worlds: dict, name: str, key: str, words: str, quote: str, central: bool = False) -> Part:
    s, ref = worlds[name][key], worlds["unchanged"][key]
    what = "straightness" if key == "straightness" else "second-half straightness"
    return Part(words, quote, f"{what} of the {name} path", f"higher by more than {STRAIGHTER_BY:g}",
                f"{what} {_m(s)} against {_m(ref)}", _finite(s) and _finite(ref) and s > ref + STRAIGHTER_BY, central)


def _finite(value) -> bool:
    return value is not None and math.isfinite(value)


def _at_least(value: float, threshold: float) -> bool:
    return _finite(value) and value >= threshold


def claim_5(worlds: dict) -> dict:
    rising = [worlds[f"friction {mu}"] for mu in (5, 10, 15)]
    distances = [w["distance"] for w in rising]
    curvatures = [abs(w["curvature"]) for w in rising]
    parts = [
        _no_motion(worlds, "friction 0", "The creature was not able to move horizontally at all with no ground friction"),
        Part("friction 0: moves mainly vertically", "Its main movement here was mainly along the vertical direction",
             "vertical share of the torso's movement at friction 0 (path length along z over that along z and in x-y)",
             f"above {MAINLY:g}", f"{_m(worlds['friction 0']['vertical_share'])}",
             _finite(worlds["friction 0"]["vertical_share"]) and worlds["friction 0"]["vertical_share"] > MAINLY),
        _moves(worlds, "friction 5", "friction 5: moves forwards", "With a very small friction of 5, the creature "
               "was able to move forwards"),
        _less(worlds, "friction 5", "friction 5: less distance than friction 20", "the overall distance travelled "
              "was less than in the original environment"),
        _straighter(worlds, "friction 5", "straightness", "friction 5: a straighter path", "the path travelled in "
                    "the environment with a friction of 5 was much straighter than in the original environment",
                    central=True),
        Part("friction 5, 10, 15: more curvature as friction rises", "increasingly higher frictions of 10 and 15, the "
             "overall trajectory of the paths begin to have more curvature", "|curvature| at friction 5, 10, 15",
             f"each above {MORE:g} x the one before", "|curvature| " + ", ".join(f"{c:.4f}" for c in curvatures) +
             " 1/m", all(b > MORE * a for a, b in zip(curvatures, curvatures[1:]))),
        Part("friction 5, 10, 15: more distance as friction rises", "as well as increasing overall distance "
             "travelled", "distance at friction 5, 10, 15", f"each above {MORE:g} x the one before",
             ", ".join(f"{d:.2f}" for d in distances) + " m", all(b > MORE * a for a, b in zip(distances, distances[1:]))),
    ]
    return result(5, parts)


def claim_6(worlds: dict) -> dict:
    moon, ref = worlds["moon"], worlds["unchanged"]
    planets = ("moon", "mars", "jupiter")
    u_shape = "the creature's familiar U-shaped path becomes visible again"
    parts = [
        Part("less distance on the Moon, Mars and Jupiter", "it's locomotion was less successful than under Earth's "
             "normal gravity", "distance on the Moon, Mars, Jupiter against Earth's", f"each below {LESS:g} x",
             ", ".join(f"{worlds[n]['distance']:.2f}" for n in planets) + f" m against {ref['distance']:.2f} m",
             all(worlds[n]["distance"] < LESS * ref["distance"] for n in planets), central=True),
        _moves(worlds, "moon", "Moon: still able to function", "The creature was still able to function under the "
               "moon's much smaller gravity"),
        Part("Moon: more vertical movement", "noticeably more vertical movement during the creature's locomotion",
             "standard deviation of the torso height, Moon against Earth", f"above {MORE:g} x",
             f"{moon['height_std']:.3f} m against {ref['height_std']:.3f} m", moon["height_std"] > MORE * ref["height_std"]),
        _similar(worlds, "mars", "Mars: the unchanged path's pattern again", u_shape),
        _same_turn(worlds, "mars", "Mars", u_shape),
        _same_shape(worlds, "mars", "Mars", u_shape),
        Part("Jupiter: little motion", "after standing up, it was only able to move a small distance forward",
             "distance on Jupiter against Earth's", f"under {LITTLE_MOTION:g} x",
             f"{worlds['jupiter']['distance']:.2f} m against {ref['distance']:.2f} m",
             worlds["jupiter"]["distance"] < LITTLE_MOTION * ref["distance"]),
    ]
    return result(6, parts)


def claim_7(worlds: dict) -> dict:
    ref = worlds["unchanged"]
    back, fr_bl = worlds["back legs mass x2"], worlds["FR+BL legs mass x2"]
    fl_br = "FL+BR legs mass x2"
    kept = "did not appear to alter the creature's path significantly"
    flips = ref["turn"] != "straight" and fr_bl["turn"] not in ("straight", ref["turn"])
    less_turn = abs(worlds[fl_br]["turn_deg"]) < LESS * abs(ref["turn_deg"])
    parts = [
        _straighter(worlds, "front legs mass x2", "straightness", "front legs: a straighter heading", "a locomotion "
                    "path that had a straighter heading compared to the path observed with the original uniform mass "
                    "distribution"),
        Part("back legs: more curved", "an even more pronounced curved locomotion trajectory than the original "
             "U-shaped path", "|curvature|, back legs doubled against unchanged", f"above {MORE:g} x",
             f"{abs(back['curvature']):.4f} against {abs(ref['curvature']):.4f} 1/m",
             abs(back["curvature"]) > MORE * abs(ref["curvature"])),
        Part("back legs: nearly a full circle back to the start", "the creature almost completed a full circle back "
             "to its original starting position", "total turn; final distance against the farthest the path got",
             f"at least {NEARLY_FULL_CIRCLE_DEG:g} deg, ending at most {BACK_TOWARDS_START:g} x the farthest",
             f"turned {back['turn_deg']:.0f} deg, ends {back['distance']:.2f} m out of {back['farthest']:.2f} m",
             abs(back["turn_deg"]) >= NEARLY_FULL_CIRCLE_DEG and back["distance"] <= BACK_TOWARDS_START * back["farthest"]),
        _straighter(worlds, "torso mass x2", "second_half_straightness", "torso: more directly along one axis after "
                    "the first turn", "head more directly towards the Z axis after making its initial left turn"),
        _similar(worlds, fl_br, "front-left + back-right: about the same path", kept),
        _same_turn(worlds, fl_br, "front-left + back-right", kept),
        _less(worlds, fl_br, "front-left + back-right: smaller", "except reducing the magnitude ... of its horizontal "
              "movement"),
        Part("front-left + back-right: less turning", "[reducing the] turning effect of its horizontal movement",
             "|total turn|, FL+BR doubled against unchanged", f"below {LESS:g} x",
             f"{abs(worlds[fl_br]['turn_deg']):.0f} against {abs(ref['turn_deg']):.0f} deg", less_turn),
        _most_heading_change(worlds),
        Part("front-right + back-left: the turn direction flips", "altered the nature of the creature's locomotion path "
             "from a predominantly left-turning trajectory to a right-turning trajectory", "turn direction, FR+BL "
             "doubled against unchanged", "the opposite of a turning unchanged path",
             f"{fr_bl['turn']} ({fr_bl['turn_deg']:.0f} deg) against {ref['turn']} ({ref['turn_deg']:.0f} deg)", flips,
             central=True),
    ]
    return result(7, parts)


MASS_CONDITIONS = ("front legs mass x2", "back legs mass x2", "torso mass x2", "FL+BR legs mass x2", "FR+BL legs mass x2")


def _most_heading_change(worlds: dict) -> Part:
    """"The most pronounced change in the creature's overall heading" of the five mass conditions: the
    change of total turn from the unchanged world's (the final heading's change, for the same start)."""
    ref = worlds["unchanged"]["turn_deg"]
    change = {name: abs(worlds[name]["turn_deg"] - ref) for name in MASS_CONDITIONS}
    most = max(change, key=change.get)
    return Part("front-right + back-left: the most pronounced change in heading", "The most pronounced change in the "
                "creature's overall heading was observed when the front right and back left legs were doubled in mass",
                "change of the total turn from the unchanged world's, in each of the five mass conditions",
                "the largest of the five", f"{change['FR+BL legs mass x2']:.0f} deg; the largest {change[most]:.0f} deg "
                f"({most})", change["FR+BL legs mass x2"] >= change[most])


def claim_8(worlds: dict) -> dict:
    fr, bl = worlds["FR leg disabled"]["distance"], worlds["BL leg disabled"]["distance"]
    pattern = "the distinctive U-shaped locomotion pattern could still be observed but on a smaller scale"
    parts = [
        Part("front-right disabled: no horizontal motion; back-left disabled: moves", "the creature could not perform "
             "any horizontal movement at all. On the other hand, disabling the back left leg did not seem to cause as "
             "much harm", "distance with the front-right leg disabled; with the back-left leg disabled",
             f"under {NO_HORIZONTAL_MOTION_M:g} m; at least {NO_HORIZONTAL_MOTION_M:g} m",
             f"{fr:.2f} m; {bl:.2f} m", fr < NO_HORIZONTAL_MOTION_M <= bl, central=True),
        _less(worlds, "BL leg disabled", "back-left disabled: less distance", "its overall distance travelled was "
              "still significantly less compared to the original creature"),
        _similar(worlds, "BL leg disabled", "back-left disabled: the pattern kept on a smaller scale", pattern),
        _same_turn(worlds, "BL leg disabled", "back-left disabled", pattern),
        _same_shape(worlds, "BL leg disabled", "back-left disabled", pattern),
    ]
    return result(8, parts)


ROBUSTNESS_CLAIMS = {5: claim_5, 6: claim_6, 7: claim_7, 8: claim_8}
