"""The grading rule (holds / mostly / partly / does not hold from a claim's parts) and the parts the
claims test beyond the paper's headline words: claim 1's 4 hidden units, claim 4's smaller members,
claim 8's pattern kept in shape and turn, claims 2 and 3 from the sweep's numbers."""

from __future__ import annotations

import math

import pytest

from sandbox.studies.paper import claims
from test_paper_claims import paper_like_worlds, world


def part(holds: bool, central: bool = False) -> claims.Part:
    return claims.Part("w", "q", "m", "t", "1", holds, central)


# -- the rule, one test per branch ---------------------------------------------------------------


def test_every_part_holding_is_holds():
    assert claims.grade([part(True, central=True), part(True), part(True)]) == "holds"
    assert claims.grade([part(True, central=True)]) == "holds"


def test_the_central_part_and_at_least_half_the_rest_is_mostly():
    assert claims.grade([part(True, central=True), part(True), part(False)]) == "mostly"  # exactly half
    assert claims.grade([part(True, central=True), part(True), part(True), part(False)]) == "mostly"


def test_the_central_part_and_fewer_than_half_the_rest_is_partly():
    assert claims.grade([part(True, central=True), part(True), part(False), part(False)]) == "partly"  # 1 of 3
    assert claims.grade([part(True, central=True), part(False)]) == "partly"


def test_a_failing_central_part_is_does_not_hold_whatever_the_rest():
    assert claims.grade([part(False, central=True), part(True), part(True), part(True)]) == "does not hold"
    assert claims.grade([part(False, central=True), part(False)]) == "does not hold"


def test_a_claim_needs_exactly_one_central_part():
    with pytest.raises(ValueError):
        claims.grade([part(True), part(True)])
    with pytest.raises(ValueError):
        claims.grade([part(True, central=True), part(True, central=True)])


def test_the_reason_names_a_failing_central_part_first():
    central = claims.Part("the heart", "q", "m", "t", "3 m", False, True)
    side = claims.Part("a side", "q", "m", "t", "2 m", False)
    assert claims.verdict([central, side, part(True)]) == ("does not hold",
                                                           "the central part fails: the heart (3 m); fails: a side (2 m)")
    assert claims.verdict([part(True, central=True), side]) == ("partly", "fails: a side (2 m)")


# -- claim 1 -------------------------------------------------------------------------------------


def front(*members) -> list[dict]:
    return [{"hidden_units": h, "distance": d, "late_distance": late} for h, d, late in members]


PAPER_FRONT = front((0, 0.5, 0.0), (1, 2.0, 0.5), (2, 4.0, 0.8), (3, 6.0, 1.0), (4, 9.6, 2.0))


def test_claim_1_on_the_papers_front_holds_with_every_part_tested():
    result = claims.claim_1(PAPER_FRONT)
    assert result["verdict"] == "holds"
    assert [p["central"] for p in result["parts"]] == [True, False, False, False, False]


def test_claim_1_tests_the_best_members_4_hidden_units():
    larger = [{**m, "hidden_units": 10} if m["hidden_units"] == 4 else m for m in PAPER_FRONT]
    result = claims.claim_1(larger)
    assert result["verdict"] == "mostly"
    assert "the best member has 4 hidden units (10 hidden units)" in result["reason"]


def test_claim_1_short_of_almost_10_m_does_not_hold_on_its_other_parts():
    """The full report's typical run: 7.36 m with 10 hidden units, a 0-unit member at 1.76 m, 7 sizes."""
    typical = front((0, 1.76, 0.0), (1, 3.0, 0.5), (2, 4.0, 0.5), (4, 5.0, 0.5), (6, 6.0, 1.0), (8, 7.0, 1.0),
                    (10, 7.36, 1.6))
    result = claims.claim_1(typical)
    assert result["verdict"] == "does not hold"
    assert [p["holds"] for p in result["parts"]] == [False, False, False, True, True]


def test_claim_1_a_0_unit_member_that_keeps_moving_or_was_not_measured_fails_stopping():
    def stops(members):
        return [p for p in claims.claim_1(members)["parts"] if p["words"] == "the 0-hidden-unit member stops"][0]

    assert not stops([{**PAPER_FRONT[0], "late_distance": 0.5}, *PAPER_FRONT[1:]])["holds"]
    unmeasured = stops([{"hidden_units": m["hidden_units"], "distance": m["distance"]} for m in PAPER_FRONT])
    assert not unmeasured["holds"] and unmeasured["measured"] == "not measured"


def test_claim_1_counts_only_the_sizes_between_the_0_unit_member_and_the_best():
    beyond = claims.claim_1(front((0, 0.5, 0.0), (1, 2.0, 0.0), (4, 9.6, 1.0), (6, 3.0, 0.0), (9, 4.0, 0.0)))
    between = [p for p in beyond["parts"] if p["words"].startswith("members between")][0]
    assert not between["holds"] and between["measured"] == "1 size between: 1"


# -- claim 4 -------------------------------------------------------------------------------------


def member(hidden: int, positive: int, negative: int = 0) -> dict:
    return {"hidden_units": hidden, "strong_positive": positive, "strong_negative": negative}


PAPER_SMALLER = [member(0, 0), member(1, 3, 5), member(2, 2), member(3, 3)]


def test_claim_4_on_the_papers_members_holds():
    assert claims.claim_4(member(4, 6), PAPER_SMALLER)["verdict"] == "holds"


def test_claim_4_reversed_does_not_hold_although_the_best_is_near_the_papers_6():
    """The full report: the best has 5 strong pairs, a smaller member 7."""
    result = claims.claim_4(member(10, 5), [member(0, 7), member(1, 2, 0)])
    assert result["verdict"] == "does not hold"
    assert result["reason"].startswith("the central part fails: far more strongly correlated pairs")


def test_claim_4_tests_the_smaller_members_at_most_3_and_the_1_unit_members_5_negative_pairs():
    def holds(smaller):
        return [p["holds"] for p in claims.claim_4(member(4, 8), smaller)["parts"][2:]]

    assert holds(PAPER_SMALLER) == [True, True]
    assert holds([member(0, 4), member(1, 3, 5)]) == [False, True]  # 8 is still twice 4: the central part holds
    assert holds([member(0, 0), member(1, 3, 2)]) == [True, False]  # 2 is not within 2 of 5
    assert holds([member(0, 0), member(2, 1)]) == [True, False]  # no 1-unit member to show them
    assert claims.claim_4(member(4, 8), [member(0, 4), member(1, 3, 5)])["verdict"] == "mostly"


# -- claims 5 to 8: the parts beyond the headline words ------------------------------------------


def test_claim_8_the_champions_back_left_path_straightening_and_turning_the_other_way_is_not_the_pattern_kept():
    """The champion without its back-left leg: straightness 0.97 falls to 0.45 and its left turn flips,
    at a pattern similarity of 0.89: 2 of the 4 side parts fail, so the claim mostly holds, no more."""
    worlds = paper_like_worlds()
    worlds["unchanged"] = world(distance=33.25, straightness=0.97, turn_deg=55.0)
    worlds["FR leg disabled"] = world(distance=0.65)
    worlds["BL leg disabled"] = world(distance=2.84, straightness=0.45, turn_deg=-80.0, similarity=0.89)
    result = claims.claim_8(worlds)
    assert result["verdict"] == "mostly"
    assert [p["holds"] for p in result["parts"]] == [True, True, True, False, False]


def test_claim_8_a_creature_that_walks_without_its_front_right_leg_does_not_hold():
    worlds = paper_like_worlds()
    worlds["FR leg disabled"] = world(distance=4.10)
    assert claims.claim_8(worlds)["verdict"] == "does not hold"
    worlds = paper_like_worlds()
    worlds["BL leg disabled"] = world(distance=0.2, similarity=math.nan)  # neither moves: no contrast either
    assert claims.claim_8(worlds)["verdict"] == "does not hold"


@pytest.mark.parametrize("number, condition, change", [
    (5, "friction 5", {"straightness": 0.62}),  # not straighter
    (6, "jupiter", {"distance": 30.0}),  # Jupiter farther than Earth: not less successful
    (7, "FR+BL legs mass x2", {"turn_deg": 120.0, "turn": "left"}),  # no flip
])
def test_a_failing_central_robustness_part_makes_the_claim_not_hold(number, condition, change):
    worlds = paper_like_worlds()
    worlds[condition] = {**worlds[condition], **change}
    result = claims.ROBUSTNESS_CLAIMS[number](worlds)
    assert result["verdict"] == "does not hold" and result["reason"].startswith("the central part fails")


@pytest.mark.parametrize("number, condition, change, words", [
    (5, "friction 0", {"vertical_share": 0.3}, "friction 0: moves mainly vertically"),
    (5, "friction 5", {"distance": 0.5}, "friction 5: moves forwards"),
    (6, "moon", {"distance": 0.5}, "Moon: still able to function"),
    (6, "mars", {"turn_deg": -120.0, "turn": "right"}, "Mars: the same turn direction"),
    (6, "mars", {"straightness": 0.9}, "Mars: the same straightness"),
    (7, "FL+BR legs mass x2", {"turn_deg": 175.0}, "front-left + back-right: less turning"),
    (7, "back legs mass x2", {"turn_deg": -300.0, "turn": "right"},  # a change of 480 deg against FR+BL's 300
     "front-right + back-left: the most pronounced change in heading"),
    (7, "FL+BR legs mass x2", {"turn_deg": -120.0, "turn": "right"}, "front-left + back-right: the same turn direction"),
    (8, "BL leg disabled", {"straightness": 0.5}, "back-left disabled: the same straightness"),
])
def test_each_new_robustness_part_fails_on_its_own(number, condition, change, words):
    worlds = paper_like_worlds()
    worlds[condition] = {**worlds[condition], **change}
    parts = claims.ROBUSTNESS_CLAIMS[number](worlds)["parts"]
    assert [p["words"] for p in parts if not p["holds"]] == [words]


def test_every_claims_parts_have_one_central_part_and_say_their_measure_and_threshold():
    results = [claims.claim_1(PAPER_FRONT), claims.claim_4(member(4, 6), PAPER_SMALLER),
               *(claim(paper_like_worlds()) for claim in claims.ROBUSTNESS_CLAIMS.values()),
               claims.from_sweep(2, sweep_2(0.5, 0.1)), claims.from_sweep(3, sweep_3(0.01, 0.01))]
    for result in results:
        assert sum(p["central"] for p in result["parts"]) == 1, result["claim"]
        assert all(p["quote"] and p["measure"] and p["threshold"] for p in result["parts"]), result["claim"]


# -- claims 2 and 3 from the sweep's numbers -----------------------------------------------------


def sweep_2(p: float, mean_difference: float, verdict: str = "holds here") -> dict:
    return {"test": {"n": 240, "p": p, "mean_difference": mean_difference},
            "mean_quality": {"20": 4.0, "30": 4.0 + mean_difference}, "verdict": verdict}


def sweep_3(p_quality: float, p_spread: float, verdict: str = "holds here") -> dict:
    test = {"n": [80, 80], "medians": [4.3, 4.2]}
    return {"quality": {**test, "p": p_quality}, "spread": {**test, "p": p_spread}, "verdict": verdict}


@pytest.mark.parametrize("p, difference, verdict", [
    (0.73, 0.04, "holds"), (0.73, -0.04, "partly"), (0.01, 0.3, "does not hold"), (math.nan, math.nan, "does not hold"),
])
def test_claim_2_is_graded_from_the_wilcoxon_p_and_the_mean_difference(p, difference, verdict):
    assert claims.from_sweep(2, sweep_2(p, difference))["verdict"] == verdict


@pytest.mark.parametrize("p_quality, p_spread, verdict", [
    (0.01, 0.01, "holds"), (0.01, 0.5, "partly"), (0.5, 0.01, "does not hold"), (0.78, 0.9, "does not hold"),
])
def test_claim_3_is_graded_from_the_quality_and_spread_tests_quality_central(p_quality, p_spread, verdict):
    assert claims.from_sweep(3, sweep_3(p_quality, p_spread))["verdict"] == verdict


def test_a_sweep_without_the_runs_cannot_be_tested_and_says_why():
    line = "cannot be tested here: no runs of population 20 and 30 that differ only in it"
    result = claims.from_sweep(2, sweep_2(math.nan, math.nan, line))
    assert result["verdict"] == "cannot be tested" and result["reason"] == line and len(result["parts"]) == 2


# -- the new thresholds, just above and just below -----------------------------------------------


def _holds(result: dict, words: str) -> bool:
    (found,) = [p for p in result["parts"] if p["words"] == words]
    return found["holds"]


EPS = 1e-6
THRESHOLDS = [  # (name, result from a value, the part's words, threshold, step, holds just above)
    ("STILL_MOVING_M", lambda v: claims.claim_1([{**PAPER_FRONT[0], "late_distance": v}, *PAPER_FRONT[1:]]),
     "the 0-hidden-unit member stops", claims.STILL_MOVING_M, EPS, False),
    ("PAPER_SMALLER_STRONG", lambda v: claims.claim_4(member(4, 12), [member(0, round(v)), member(1, 0, 5)]),
     f"at most {claims.PAPER_SMALLER_STRONG} strong pairs in any smaller member", claims.PAPER_SMALLER_STRONG + 0.5,
     0.5, False),
    ("PAPER_ONE_UNIT_NEGATIVE", lambda v: claims.claim_4(member(4, 6), [member(0, 0), member(1, 0, round(v))]),
     f"about {claims.PAPER_ONE_UNIT_NEGATIVE} strong negative pairs with 1 hidden unit",
     claims.PAPER_ONE_UNIT_NEGATIVE + claims.STRONG_POSITIVE_NEAR + 0.5, 0.5, False),
    ("NO_HORIZONTAL_MOTION_M moves", lambda v: claims.claim_5({**paper_like_worlds(), "friction 5": world(
        distance=v, straightness=0.9, curvature=0.01)}), "friction 5: moves forwards", claims.NO_HORIZONTAL_MOTION_M,
     EPS, True),
    ("STRAIGHTER_BY kept", lambda v: claims.claim_8({**paper_like_worlds(), "BL leg disabled": world(
        distance=8.0, similarity=0.85, straightness=0.6 + v)}), "back-left disabled: the same straightness",
     claims.STRAIGHTER_BY, EPS, False),
    ("MAINLY", lambda v: claims.claim_5({**paper_like_worlds(), "friction 0": world(distance=0.2, vertical_share=v)}),
     "friction 0: moves mainly vertically", claims.MAINLY, EPS, True),
    ("LESS turning", lambda v: claims.claim_7({**paper_like_worlds(), "FL+BR legs mass x2": world(
        distance=12.0, similarity=0.95, turn_deg=180.0 * v)}), "front-left + back-right: less turning", claims.LESS,
     EPS, False),
]


@pytest.mark.parametrize("name, result_of, words, threshold, step, holds_above", THRESHOLDS,
                         ids=[t[0] for t in THRESHOLDS])
def test_every_new_threshold_decides_just_above_and_just_below(name, result_of, words, threshold, step, holds_above):
    assert _holds(result_of(threshold + step), words) is holds_above
    assert _holds(result_of(threshold - step), words) is (not holds_above)


def test_the_best_member_must_have_exactly_the_papers_4_hidden_units():
    for hidden, holds in ((3, False), (4, True), (5, False)):
        members = [*PAPER_FRONT[:3], {"hidden_units": hidden, "distance": 9.6, "late_distance": 1.0}]
        assert _holds(claims.claim_1(members), "the best member has 4 hidden units") is holds


def test_vertical_share_is_near_1_for_a_torso_bobbing_in_place_and_0_for_one_gliding_level():
    import numpy as np

    from sandbox.studies.paper import measures

    t = np.linspace(0.0, 10.0, 601)
    bobbing = np.stack([1e-4 * t, np.zeros_like(t), 0.3 + 0.05 * np.sin(2 * np.pi * t)], axis=1)
    gliding = np.stack([0.5 * t, 0.1 * t, np.full_like(t, 0.3)], axis=1)
    assert measures.vertical_share(bobbing) > 0.99 and measures.vertical_share(gliding) == 0.0
    assert math.isnan(measures.vertical_share(np.zeros((10, 3))))  # no movement at all: no share
    assert 0.45 < measures.vertical_share(np.stack([t, 0 * t, t], axis=1)) < 0.55  # as much up as along
