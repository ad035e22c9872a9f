"""The claim tests on synthetic tables whose answer is known by construction: each test could fail
if a statistic, its direction or a verdict were wrong."""

import math

import numpy as np
import pytest

from sandbox.studies.sweep import claims

from sweep_helpers import paper_like_quality, paper_like_spread, synthetic_table

def test_wilcoxon_sees_a_consistent_shift_and_its_direction():
    rng = np.random.default_rng(1)
    x = rng.normal(size=30)
    up = claims.wilcoxon_paired(x + 1.0, x)
    assert up["p"] < 1e-6 and up["effect_size"] == 1.0 and up["mean_difference"] == pytest.approx(1.0)
    down = claims.wilcoxon_paired(x, x + 1.0)
    assert down["p"] == up["p"] and down["effect_size"] == -1.0


def test_wilcoxon_finds_nothing_where_there_is_nothing():
    x = np.arange(10.0)
    tied = claims.wilcoxon_paired(x, x)
    assert (tied["p"], tied["effect_size"], tied["n"]) == (1.0, 0.0, 10)
    rng = np.random.default_rng(2)
    noise = claims.wilcoxon_paired(rng.normal(size=200), rng.normal(size=200))
    assert noise["p"] > 0.05 and abs(noise["effect_size"]) < 0.2
    assert math.isnan(claims.wilcoxon_paired([], [])["p"])


def test_mann_whitney_is_one_sided():
    a, b = np.arange(10.0) + 100, np.arange(10.0)
    greater = claims.mann_whitney_greater(a, b)
    assert greater["p"] < 1e-4 and greater["effect_size"] == 1.0 and greater["medians"] == [104.5, 4.5]
    less = claims.mann_whitney_greater(b, a)
    assert less["p"] > 0.99 and less["effect_size"] == -1.0


def test_pairs_match_by_every_other_setting_and_the_seed():
    df = synthetic_table(lambda p, cr, mr: p + 10 * cr + 100 * mr, lambda cr, mr: 1)
    q20, q30 = claims.population_pairs(df)
    assert len(q20) == len(q30) == 240
    assert np.allclose(q30 - q20, 10, atol=1.0)  # paired right: only the population differs (noise 0.1 each)


def test_claim_2_holds_when_30_is_only_slightly_better():
    df = synthetic_table(lambda p, cr, mr: 3.0 + (0.005 if p == 30 else 0.0), lambda cr, mr: 3)
    result = claims.claim_2(df)
    assert result["test"]["p"] >= claims.ALPHA and result["mean_quality"]["30"] > result["mean_quality"]["20"]
    assert result["verdict"].startswith("holds here")


def test_claim_2_fails_when_one_population_is_clearly_better():
    df = synthetic_table(lambda p, cr, mr: 3.0 + (0.5 if p == 20 else 0.0), lambda cr, mr: 3)
    result = claims.claim_2(df)
    assert result["test"]["p"] < 1e-6 and result["test"]["effect_size"] < -0.9
    assert result["verdict"] == "does not hold here: population 20 is significantly better"


def test_claim_3_holds_on_a_table_built_to_the_paper_s_description():
    result = claims.claim_3(synthetic_table(paper_like_quality, paper_like_spread))
    assert result["quality"]["n"] == [2 * 3 * 2 * 10, 2 * 5 * 10]  # mr 0.1-0.2 x cr 0.1-0.5; mr 1
    assert result["quality"]["p"] < 1e-6 and result["spread"]["p"] < 1e-6
    assert result["verdict"].startswith("holds here")


def test_claim_3_reports_the_part_that_fails():
    same_spread = claims.claim_3(synthetic_table(paper_like_quality, lambda cr, mr: 3))
    assert same_spread["verdict"].startswith("holds in part here: mutation 1 gives significantly lower quality")
    reversed_quality = claims.claim_3(synthetic_table(lambda p, cr, mr: 3.0 + (mr == 1.0), paper_like_spread))
    assert reversed_quality["quality"]["p"] > 0.99
    assert reversed_quality["verdict"].startswith("holds in part here: mutation 1 gives a significantly wider spread")
    neither = claims.claim_3(synthetic_table(lambda p, cr, mr: 3.0, lambda cr, mr: 3))
    assert neither["verdict"].startswith("does not hold here")


def test_claims_say_when_a_table_cannot_test_them():
    df = synthetic_table(paper_like_quality, paper_like_spread)
    assert claims.claim_2(df[df["population"] == 20])["verdict"].startswith("cannot be tested")
    assert claims.claim_3(df[df["mutation"] < 1])["verdict"].startswith("cannot be tested")


def test_wilcoxon_drops_tied_pairs_and_gives_the_exact_p_of_the_rest():
    """zero_method "wilcox": tied pairs are dropped, and the p is the exact two-sided one of the
    signed ranks of the other differences (enumerated here over every sign assignment)."""
    import itertools

    x = np.array([5.0, 7.0, 1.0, 2.0, 3.0, 0.0, 5.0])
    y = np.array([5.0, 7.0, 0.0, 0.0, 0.0, 4.0, 0.0])  # differences 0, 0, 1, 2, 3, -4, 5
    ranks = np.arange(1, 6)
    observed = 1 + 2 + 3 + 5  # the positive differences' ranks
    null = [sum(r for r, s in zip(ranks, signs) if s) for signs in itertools.product([0, 1], repeat=5)]
    expected = min(1.0, 2 * min(np.mean([t <= observed for t in null]), np.mean([t >= observed for t in null])))
    test = claims.wilcoxon_paired(x, y)
    assert test["n"] == 7 and test["p"] == pytest.approx(expected, rel=1e-12)
    assert test["effect_size"] == pytest.approx((11 - 4) / 15)
