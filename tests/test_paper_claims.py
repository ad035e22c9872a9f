"""The claims' verdicts on synthetic measurements built to satisfy, or to break, each part."""

from __future__ import annotations

import math

import pytest

from sandbox.studies.paper import claims


def world(distance=20.0, straightness=0.6, curvature=0.05, turn_deg=180.0, second_half=0.6, height_std=0.1,
          similarity=1.0, farthest=None, vertical_share=0.2) -> dict:
    turn = "left" if turn_deg > 45 else "right" if turn_deg < -45 else "straight"
    return {"distance": distance, "farthest": distance if farthest is None else farthest,
            "straightness": straightness, "curvature": curvature, "turn_deg": turn_deg,
            "turn": turn, "second_half_straightness": second_half, "height_std": height_std, "similarity": similarity,
            "vertical_share": vertical_share}


def paper_like_worlds() -> dict:
    """Every robustness condition as the paper describes it, against a left-turning U of 20 m."""
    return {
        "unchanged": world(),
        "friction 0": world(distance=0.2, similarity=math.nan, vertical_share=0.8),
        "friction 5": world(distance=10.0, straightness=0.9, curvature=0.01),
        "friction 10": world(distance=13.0, curvature=0.02),
        "friction 15": world(distance=16.0, curvature=0.04),
        "moon": world(distance=12.0, height_std=0.3),
        "mars": world(distance=12.0, similarity=0.9),
        "jupiter": world(distance=1.0),
        "front legs mass x2": world(straightness=0.9),
        "back legs mass x2": world(distance=3.0, farthest=12.0, curvature=0.2, turn_deg=330.0),
        "torso mass x2": world(second_half=0.9),
        "FL+BR legs mass x2": world(distance=12.0, similarity=0.95, turn_deg=120.0),
        "FR+BL legs mass x2": world(turn_deg=-120.0),
        "FR leg disabled": world(distance=0.01, similarity=math.nan),
        "BL leg disabled": world(distance=8.0, similarity=0.85),
    }


@pytest.mark.parametrize("number", [5, 6, 7, 8])
def test_worlds_as_the_paper_describes_them_make_each_robustness_claim_hold(number):
    assert claims.ROBUSTNESS_CLAIMS[number](paper_like_worlds())["verdict"] == "holds"


@pytest.mark.parametrize("number, condition, change, failing", [
    (5, "friction 0", {"distance": 3.0}, "friction 0: no horizontal motion"),
    (5, "friction 15", {"curvature": 0.015}, "more curvature as friction rises"),
    (6, "moon", {"height_std": 0.105}, "Moon: more vertical movement"),
    (6, "jupiter", {"distance": 5.0}, "Jupiter: little motion"),
    (7, "back legs mass x2", {"turn_deg": 200.0}, "nearly a full circle"),
    (7, "back legs mass x2", {"distance": 11.0}, "nearly a full circle"),  # loops that never come back
    (8, "BL leg disabled", {"similarity": 0.5}, "the pattern kept"),
])
def test_breaking_one_side_part_makes_the_claim_mostly_hold_and_names_that_part(number, condition, change, failing):
    worlds = paper_like_worlds()
    worlds[condition] = {**worlds[condition], **change}
    if "turn_deg" in change:
        worlds[condition]["turn"] = "left" if change["turn_deg"] > 45 else "right" if change["turn_deg"] < -45 else "straight"
    result = claims.ROBUSTNESS_CLAIMS[number](worlds)
    assert result["verdict"] == "mostly"
    assert failing in result["reason"] and "central" not in result["reason"]
    assert sum(not p["holds"] for p in result["parts"]) == 1


def test_a_flip_needs_a_turn_to_flip_from():
    worlds = paper_like_worlds()
    worlds["unchanged"] = world(turn_deg=10.0)
    flip = [p for p in claims.claim_7(worlds)["parts"] if "flips" in p["words"]][0]
    assert not flip["holds"]


def _part(result: dict, words: str) -> bool:
    (part,) = [p for p in result["parts"] if p["words"].startswith(words)]
    return part["holds"]


def _robust(condition: str, **changes):
    """Claim inputs: the paper-like worlds with one condition changed."""
    def build(value):
        worlds = paper_like_worlds()
        worlds[condition] = {**worlds[condition], **{k: f(value) for k, f in changes.items()}}
        return worlds
    return build


REF = paper_like_worlds()["unchanged"]
EPS = 1e-6
# (threshold's name, claim, inputs from a value, the part's words, the threshold, whether the part
# holds just above it); each is tried at threshold + EPS and threshold - EPS
THRESHOLDS = [
    ("ALMOST_10_M", claims.claim_1, lambda v: [{"hidden_units": 3, "distance": v}, {"hidden_units": 0, "distance": 0.5},
                                               {"hidden_units": 1, "distance": 1.0}],
     "the best member walks", claims.ALMOST_10_M, True),
    ("ABOUT_HALF_M low", claims.claim_1, lambda v: [{"hidden_units": 3, "distance": 9.0},
                                                     {"hidden_units": 0, "distance": v}],
     "the 0-hidden-unit member moves", claims.ABOUT_HALF_M[0], True),
    ("ABOUT_HALF_M high", claims.claim_1, lambda v: [{"hidden_units": 3, "distance": 9.0},
                                                      {"hidden_units": 0, "distance": v}],
     "the 0-hidden-unit member moves", claims.ABOUT_HALF_M[1], False),
    ("MEMBERS_BETWEEN", claims.claim_1, lambda v: [{"hidden_units": k, "distance": 1.0 + k} for k in range(round(v) + 2)],
     "members between", claims.MEMBERS_BETWEEN - 0.5, True),  # 0, 1-3 and 4: 3 sizes between hold, 2 do not
    ("FAR_MORE_BY", claims.claim_4, lambda v: ({"strong_positive": round(v)}, [{"strong_positive": 1}]),
     "far more strongly", 1 + claims.FAR_MORE_BY - 0.5, True),  # 1 + 2 = 3 pairs hold, 2 do not
    ("FAR_MORE_BY twice", claims.claim_4, lambda v: ({"strong_positive": round(v)}, [{"strong_positive": 3}]),
     "far more strongly", 2 * 3 - 0.5, True),  # max(3 + 2, 2 x 3) = 6
    ("STRONG_POSITIVE_NEAR", claims.claim_4, lambda v: ({"strong_positive": round(v)}, []),
     "about the paper's", claims.PAPER_STRONG_POSITIVE + claims.STRONG_POSITIVE_NEAR + 0.5, False),
    ("LESS", claims.claim_5, _robust("friction 5", distance=lambda v: v * REF["distance"]),
     "friction 5: less distance", claims.LESS, False),
    ("MORE", claims.claim_6, _robust("moon", height_std=lambda v: v * REF["height_std"]),
     "Moon: more vertical", claims.MORE, True),
    ("STRAIGHTER_BY", claims.claim_5, _robust("friction 5", straightness=lambda v: REF["straightness"] + v),
     "friction 5: a straighter path", claims.STRAIGHTER_BY, True),
    ("STRAIGHTER_BY torso", claims.claim_7, _robust("torso mass x2", second_half_straightness=lambda v:
                                                    REF["second_half_straightness"] + v),
     "torso: more directly", claims.STRAIGHTER_BY, True),
    ("NO_HORIZONTAL_MOTION_M", claims.claim_5, _robust("friction 0", distance=lambda v: v),
     "friction 0: no horizontal motion", claims.NO_HORIZONTAL_MOTION_M, False),
    ("LITTLE_MOTION", claims.claim_6, _robust("jupiter", distance=lambda v: v * REF["distance"]),
     "Jupiter: little motion", claims.LITTLE_MOTION, False),
    ("NEARLY_FULL_CIRCLE_DEG", claims.claim_7, _robust("back legs mass x2", turn_deg=lambda v: v),
     "back legs: nearly a full circle", claims.NEARLY_FULL_CIRCLE_DEG, True),
    ("BACK_TOWARDS_START", claims.claim_7, _robust("back legs mass x2", distance=lambda v: v * 12.0),
     "back legs: nearly a full circle", claims.BACK_TOWARDS_START, False),
    ("PATTERN_KEPT", claims.claim_6, _robust("mars", similarity=lambda v: v),
     "Mars: the unchanged path's pattern", claims.PATTERN_KEPT, True),
]


@pytest.mark.parametrize("name,claim,inputs,words,threshold,holds_above", THRESHOLDS, ids=[t[0] for t in THRESHOLDS])
def test_every_named_threshold_decides_just_above_and_just_below(name, claim, inputs, words, threshold, holds_above):
    def holds(value):
        given = inputs(value)
        return _part(claim(*given) if isinstance(given, tuple) else claim(given), words)

    step = 0.5 if name in ("MEMBERS_BETWEEN", "FAR_MORE_BY", "FAR_MORE_BY twice", "STRONG_POSITIVE_NEAR") else EPS
    assert holds(threshold + step) is holds_above and holds(threshold - step) is (not holds_above)
