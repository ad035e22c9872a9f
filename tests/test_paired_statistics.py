"""The paired statistics against PDE: the signed-rank null, Hodges-Lehmann intervals, the power formula,
and compare's summary and verdict sentences on synthetic cells with known differences."""

import itertools
import json
import math
import types

import numpy as np
import pytest
from scipy.stats import mannwhitneyu, wilcoxon

from sandbox import files
from sandbox.studies.compare.report import compare_markdown, seed_pairs, summarize_cells, verdict_sentences
from sandbox.studies.statistics import (detectable_shift, hodges_lehmann, holm, mcnemar_exact, paired_effect,
                                        seeds_needed, signed_rank_null, smallest_p)


@pytest.mark.parametrize("n", [1, 2, 5, 8])
def test_the_signed_rank_null_is_the_count_of_sign_patterns_over_two_to_the_n(n):
    counts = np.zeros(n * (n + 1) // 2 + 1)
    for signs in itertools.product((0, 1), repeat=n):
        counts[sum(rank for rank, plus in zip(range(1, n + 1), signs) if plus)] += 1
    assert np.array_equal(signed_rank_null(n), counts / 2 ** n)


def test_nothing_is_significant_below_six_seeds():
    assert smallest_p(5) == 0.0625 and smallest_p(6) == 0.03125
    assert detectable_shift(1.0, 5) == math.inf and math.isfinite(detectable_shift(1.0, 6))
    assert hodges_lehmann([1.0, 2.0, 4.0, 8.0, 16.0])["low"] == -math.inf
    six = hodges_lehmann([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])  # c = 0: the extreme Walsh averages, coverage 62/64
    assert (six["estimate"], six["low"], six["high"], six["coverage"]) == (2.5, 0.0, 5.0, 62 / 64)


@pytest.mark.parametrize("n", [6, 9, 14, 20])
def test_the_interval_is_the_set_of_shifts_the_exact_test_does_not_reject(n):
    """Inverting the test: just inside either bound scipy's exact p exceeds 0.05, just outside it is at most 0.05."""
    d = np.random.default_rng(n).standard_t(3, n) + 1.0
    interval = hodges_lehmann(d)
    p = lambda shift: wilcoxon(d - shift, method="exact").pvalue  # noqa: E731
    eps = 1e-7
    assert p(interval["low"] + eps) > 0.05 and p(interval["high"] - eps) > 0.05
    assert p(interval["low"] - eps) <= 0.05 and p(interval["high"] + eps) <= 0.05
    assert interval["coverage"] >= 0.95


def test_the_interval_excludes_zero_exactly_when_the_test_rejects():
    rng = np.random.default_rng(5)
    for n in (6, 7, 10, 15):
        for _ in range(50):
            x, y = rng.normal(0.6, 1.0, n), rng.normal(0.0, 1.0, n)
            effect = paired_effect(x, y)
            excluded = not effect["difference"]["low"] <= 0.0 <= effect["difference"]["high"]
            assert excluded == (effect["p"] <= 0.05)


def test_the_interval_covers_the_true_shift_in_most_of_many_draws():
    """1000 draws of 10 heavy-tailed differences (t, 3 degrees of freedom) about 2: the 95 % interval
    covers 2 as often as its stated coverage, within three binomial standard errors."""
    rng = np.random.default_rng(0)
    hits, coverage = 0, None
    for _ in range(1000):
        interval = hodges_lehmann(2.0 + rng.standard_t(3, 10))
        hits += interval["low"] <= 2.0 <= interval["high"]
        coverage = interval["coverage"]
    assert abs(hits / 1000 - coverage) < 3 * math.sqrt(coverage * (1 - coverage) / 1000)


def test_the_relative_interval_covers_a_planted_ratio_in_most_of_many_draws():
    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(400):
        pde = rng.lognormal(4.5, 0.2, 12)
        method = pde * 1.2 * rng.lognormal(0.0, 0.1, 12)
        relative = paired_effect(method, pde)["relative"]
        hits += relative["low"] <= 20.0 <= relative["high"]
    assert hits / 400 >= 0.92


def simulated_power(n: int, shift: float, draws: int = 20000, seed: int = 0) -> float:
    """How often scipy's exact two-sided signed-rank test rejects at 0.05 for normal differences (sd 1)."""
    d = np.random.default_rng(seed).normal(shift, 1.0, (draws, n))
    return float(np.mean(wilcoxon(d, axis=1, method="exact").pvalue <= 0.05))


@pytest.mark.parametrize("n", [10, 20, 40])
def test_the_detectable_shift_is_detected_eight_times_in_ten(n):
    """Within 0.015 below and 0.03 above 0.8 (20,000 draws: a standard error of 0.003); without the
    efficiency factor sqrt(3 / pi) the power would be about 0.78."""
    assert 0.785 <= simulated_power(n, detectable_shift(1.0, n)) <= 0.83


def test_the_seed_count_for_a_difference_gives_power_point_eight_and_half_of_it_far_less():
    n = seeds_needed(1.0, 0.5)
    assert 25 <= n <= 40  # (t + t)^2 pi / (3 * 0.5^2): about 34
    assert detectable_shift(1.0, n) <= 0.5 < detectable_shift(1.0, n - 1)
    assert 0.785 <= simulated_power(n, 0.5) <= 0.83
    assert simulated_power(n - 3, 0.5) < simulated_power(n, 0.5) - 0.02
    assert simulated_power(n // 2, 0.5) < 0.6
    assert seeds_needed(2.0, 0.5) > 3.5 * n  # four times the variance, about four times the seeds


def test_seeds_for_a_ten_percent_difference_follow_the_spread_of_the_log_ratios():
    rng = np.random.default_rng(2)
    pde = rng.lognormal(4.5, 0.3, 20)
    method = pde * rng.lognormal(0.0, 0.15, 20)
    effect = paired_effect(method, pde)
    sd = np.std(np.log(method / pde), ddof=1)
    assert effect["sd_log_ratio"] == pytest.approx(sd)
    assert effect["seeds_for_target"] == seeds_needed(sd, math.log(1.1))
    assert effect["detectable_relative"] == pytest.approx(100 * math.expm1(detectable_shift(sd, 20)))
    assert paired_effect([1.0, -2.0, 3.0], [1.0, 1.0, 1.0])["relative"] is None  # a ratio of a negative value


# compare's summary of synthetic cells --------------------------------------------------------------

def synthetic_cells(factors: dict, seeds: int, seed_sd: float = 0.3, noise: float = 0.08, rng_seed: int = 0):
    """Cells of every method and seed: a seed's difficulty (lognormal, sd `seed_sd`) shared by all methods,
    times the method's factor, times its own noise; best distance and 5000-step distance follow hypervolume."""
    rng = np.random.default_rng(rng_seed)
    cells = []
    for seed in range(seeds):
        difficulty = 90.0 * rng.lognormal(0.0, seed_sd)
        for method, factor in factors.items():
            hv = difficulty * factor * rng.lognormal(0.0, noise)
            cells.append({"method": method, "seed": seed, "hypervolume": hv, "best_distance": hv / 14,
                          "best_distance_5000": hv / 2.5, "best_still_moving": True, "best_last_fifth": 1.0,
                          "front_spread": 4, "simulations": 600, "wall_seconds": 10.0 * rng.lognormal(0.0, 0.1),
                          "generations": 20, "tuned": 0, "improved": None, "non_finite": 0, "front": [],
                          "history": [{"spent": 300000.0, "hypervolume": hv}]})
    return cells


def summary_of(cells, methods, seeds):
    config = types.SimpleNamespace(methods=tuple(methods), seeds=seeds, budget=300000.0)
    return summarize_cells(cells, config, {"grad_cost": 5.49, "config": {"budget": 300000.0, "steps": 500}})


def test_a_planted_twenty_percent_effect_is_found_and_no_effect_is_not():
    factors = {"pde": 1.0, "better": 1.2, "same": 1.0, "worse": 0.8}
    summary = summary_of(synthetic_cells(factors, 20), factors, 20)
    tests = summary["paired_vs_pde"]
    for metric in ("hypervolume", "best_distance"):
        assert tests["better"][metric]["p_holm"] < 0.05 and tests["worse"][metric]["p_holm"] < 0.05
        assert tests["same"][metric]["p_holm"] > 0.05
        better = tests["better"][metric]["relative"]
        assert better["low"] <= 20.0 <= better["high"] and better["low"] > 0
        assert tests["same"][metric]["relative"]["low"] < 0 < tests["same"][metric]["relative"]["high"]
    for metric in ("hypervolume", "best_distance", "wall_seconds"):  # one Holm family per metric, over the methods
        family = holm({m: t[metric]["p"] for m, t in tests.items()})
        assert {m: t[metric]["p_holm"] for m, t in tests.items()} == family
        first = min(tests, key=lambda m: tests[m][metric]["p"])
        assert family[first] == pytest.approx(3 * tests[first][metric]["p"])  # the smallest of three, times 3
    text = compare_markdown(summary)
    assert "Hypervolume: significantly better than pde (Holm p < 0.05): better (+" in text
    assert "; significantly worse: worse (-" in text


def test_without_a_difference_the_verdict_says_how_small_a_difference_could_have_been_seen():
    factors = {"pde": 1.0, "a": 1.0, "b": 1.0}
    summary = summary_of(synthetic_cells(factors, 10), factors, 10)
    hv = [s for s in verdict_sentences(summary["paired_vs_pde"]) if s.startswith("Hypervolume")][0]
    detectable = sorted(t["hypervolume"]["detectable_relative"] for t in summary["paired_vs_pde"].values())
    needed = sorted(t["hypervolume"]["seeds_for_target"] for t in summary["paired_vs_pde"].values())
    assert hv.startswith("Hypervolume: no method is significantly better than pde (Holm p < 0.05); the smallest "
                         "difference these tests could detect (power 0.8, alpha 0.05, 10 seeds) was "
                         f"{detectable[0]:.3g} %")
    assert f"to {detectable[1]:.3g} %" in hv and f"a 10 % difference would take {needed[0]} (" in hv
    assert "significantly worse" not in hv


def test_at_two_seeds_the_verdict_says_no_test_can_be_significant():
    factors = {"pde": 1.0, "better": 2.0}
    summary = summary_of(synthetic_cells(factors, 2), factors, 2)
    assert summary["paired_vs_pde"]["better"]["hypervolume"]["detectable_relative"] == math.inf
    assert "at 2 seeds no test can reach p < 0.05 (the exact signed-rank test's smallest p is 0.5)" in \
        compare_markdown(summary)


def test_no_method_is_significant_in_many_draws_without_a_difference():
    """The false-positive rate of the paired test at alpha 0.05, over 400 comparisons of equal methods."""
    rng = np.random.default_rng(3)
    rejected = sum(paired_effect(rng.lognormal(0, 0.2, 15), rng.lognormal(0, 0.2, 15))["p"] <= 0.05
                   for _ in range(400))
    assert rejected / 400 <= 0.05 + 3 * math.sqrt(0.05 * 0.95 / 400)


def test_pairing_by_seed_finds_what_the_unpaired_test_misses():
    """Seeds that differ in difficulty far more than the methods do: a 10 % effect the signed-rank test
    on the per-seed differences finds and Mann-Whitney U on the two samples does not."""
    factors = {"pde": 1.0, "better": 1.1}
    cells = synthetic_cells(factors, 20, seed_sd=0.4, noise=0.03)
    summary = summary_of(cells, factors, 20)
    values = {m: [c["hypervolume"] for c in cells if c["method"] == m] for m in factors}
    assert summary["paired_vs_pde"]["better"]["hypervolume"]["p"] < 0.001
    assert mannwhitneyu(values["better"], values["pde"]).pvalue > 0.05


def test_cells_are_paired_by_their_seed_not_their_order():
    factors = {"pde": 1.0, "better": 1.2}
    cells = synthetic_cells(factors, 8, noise=0.01)
    shuffled = [cells[k] for k in np.random.default_rng(4).permutation(len(cells))]
    mine = [c for c in shuffled if c["method"] == "better"]
    reference = [c for c in shuffled if c["method"] == "pde" and c["seed"] != 3]  # seed 3 of pde lost
    x, y, seeds = seed_pairs(mine, reference, "hypervolume")
    assert seeds == [0, 1, 2, 4, 5, 6, 7]
    assert all(a / b == pytest.approx(1.2, rel=0.05) for a, b in zip(x, y))
    mine[0] = {**mine[0], "best_distance_5000": None}  # not re-simulated: left out of that metric only
    assert len(seed_pairs(mine, reference, "best_distance_5000")[2]) == len(seeds) - (mine[0]["seed"] != 3)


def test_compare_md_reads_the_same_from_compare_json():
    """compare.json holds an unbounded interval or detectable difference as null; the report reads it alike."""
    for seeds in (3, 12):
        factors = {"pde": 1.0, "a": 1.1, "b": 0.9}
        summary = summary_of(synthetic_cells(factors, seeds), factors, seeds)
        stored = json.loads(files.to_json(summary))
        assert compare_markdown(stored) == compare_markdown(summary)
        again = summary_of(synthetic_cells(factors, seeds), factors, seeds)
        assert compare_markdown(again) == compare_markdown(summary)  # same cells, same report


@pytest.mark.parametrize("name", ["lamarckian", "baldwinian", "guided", "gradients_early", "lamarckian_zeroth"])
def test_pde_and_the_methods_built_on_it_start_a_seed_from_the_same_population(name):
    """Why pairing by seed removes a seed's difficulty: the first generation asked of each is PDE's."""
    from sandbox.evolution.methods import method_class

    def first(method_name):
        cls = method_class(method_name)
        method = cls.build(cls.Config(), 3)
        rng = method.make_rng(3)
        return method.ask(rng, method.init(rng))

    theirs, ours = first(name), first("pde")
    for field in ("w_ih", "w_ho", "w_io", "rho", "hidden_units"):
        assert np.array_equal(np.asarray(getattr(theirs, field)), np.asarray(getattr(ours, field)))


def test_mcnemar_counts_the_seeds_where_the_outcomes_differ_against_a_fair_coin():
    x = [True] * 9 + [False] * 3 + [True] * 2   # ahead on 9 seeds, behind on 3, tied on 2
    y = [False] * 9 + [True] * 3 + [True] * 2
    test = mcnemar_exact(x, y)
    assert (test["ahead"], test["behind"], test["n"]) == (9, 3, 14)
    assert test["p"] == pytest.approx(2 * sum(math.comb(12, k) for k in range(4)) / 2 ** 12)
    assert test["difference"] == pytest.approx(6 / 14)
    assert mcnemar_exact([True, False], [True, False])["p"] == 1.0


def test_walker_counts_are_tested_seed_by_seed_and_an_absent_outcome_is_left_out():
    factors = {"pde": 1.0, "more": 1.0, "some": 1.0}
    cells = synthetic_cells(factors, 20)
    for cell in cells:  # pde walks on seeds 0-9; "more" on 0-17 (8 seeds ahead); "some" on 0-14 (5 ahead: p 0.0625)
        cell["best_still_moving"] = cell["seed"] < {"pde": 10, "more": 18, "some": 15}[cell["method"]]
    summary = summary_of(cells, factors, 20)
    walkers = summary["walkers_vs_pde"]
    assert (walkers["more"]["best_still_moving"]["ahead"], walkers["more"]["best_still_moving"]["behind"]) == (8, 0)
    assert walkers["more"]["best_still_moving"]["p_holm"] < 0.05 < walkers["some"]["best_still_moving"]["p_holm"]
    assert walkers["some"]["best_still_moving"]["p"] == pytest.approx(2 / 2 ** 5)
    assert "best_walks" not in walkers["more"]  # cells without the gait verdict: no table of it
    text = compare_markdown(summary)
    assert ("Significantly more runs whose farthest controller is still moving than pde's (Holm p < 0.05): "
            "more.\n") in text
    assert "walks by the gait criterion, against pde's on the same seed" not in text


def test_cells_with_the_gait_verdict_get_its_table_too():
    factors = {"pde": 1.0, "other": 1.0}
    cells = synthetic_cells(factors, 8)
    for cell in cells:
        cell["best_walks"] = cell["method"] == "other" or cell["seed"] < 2  # other ahead on 6 seeds, all one way
    walks = summary_of(cells, factors, 8)["walkers_vs_pde"]["other"]["best_walks"]
    assert (walks["ahead"], walks["behind"], walks["p"]) == (6, 0, pytest.approx(2 / 2 ** 6))
    assert "Runs whose farthest controller walks by the gait criterion, against pde's" in \
        compare_markdown(summary_of(cells, factors, 8))
