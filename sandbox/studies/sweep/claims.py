"""The paper's claims about its parameter study, as tests on a sweep's table.

Teo & Abbass (2002), "Results and Discussion, Evolutionary Parameters". Quality is a run's average
locomotion fitness (the mean distance of its final front), spread the number of different network
sizes on it (distinct hidden-unit counts).
- Claim 2: population 20 and 30 give no significant difference in quality, 30 slightly better on
  average. Test: two-sided Wilcoxon signed-rank on quality, runs paired by every other setting and
  the seed (crossover, mutation, seed in the paper grid); effect size the matched-pairs
  rank-biserial correlation (positive: population 30 better).
- Claim 3: mutation 0.1 to 0.2 with crossover 0.1 to 0.5 gives high quality with low spread,
  mutation 1 lower quality with a much wider spread. Tests: one-sided Mann-Whitney U that the first
  group's quality exceeds the second's, and that the second's spread exceeds the first's; effect
  size the rank-biserial correlation 2U / (n1 n2) - 1.
Each claim "holds here" when its tests agree at ALPHA, and the verdict says which part fails.
"""

from __future__ import annotations

import math

import numpy as np

from sandbox.studies.statistics import wilcoxon_paired  # the one home of the paired test

ALPHA = 0.05

PAIRED_OVER = ("population", "generations")  # what claim 2 varies; every other setting and the seed pair runs


def mann_whitney_greater(a, b) -> dict:
    """One-sided Mann-Whitney U that a tends to exceed b; effect size 2U / (n_a n_b) - 1 in [-1, 1]."""
    from scipy import stats

    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    if len(a) == 0 or len(b) == 0:
        return {"n": [len(a), len(b)], "p": math.nan, "U": math.nan, "effect_size": math.nan,
                "medians": [math.nan, math.nan]}
    result = stats.mannwhitneyu(a, b, alternative="greater")
    return {"n": [len(a), len(b)], "p": float(result.pvalue), "U": float(result.statistic),
            "effect_size": float(2 * result.statistic / (len(a) * len(b)) - 1),
            "medians": [float(np.median(a)), float(np.median(b))]}


def population_pairs(df, small: int = 20, large: int = 30):
    """(quality at `small`, quality at `large`), paired by every other setting and the seed."""
    from sandbox.studies.sweep.grid import SETTINGS

    keys = [k for k in (*SETTINGS, "seed") if k in df.columns and k not in PAIRED_OVER]
    left = df[df["population"] == small][[*keys, "quality"]]
    right = df[df["population"] == large][[*keys, "quality"]]
    pairs = left.merge(right, on=keys, suffixes=("_small", "_large"))
    return pairs["quality_small"].to_numpy(), pairs["quality_large"].to_numpy()


def claim_2(df) -> dict:
    q20, q30 = population_pairs(df)
    test = wilcoxon_paired(q30, q20)
    if test["n"] == 0:
        verdict = "cannot be tested here: no runs of population 20 and 30 that differ only in it"
    elif test["p"] < ALPHA:
        better = "30" if test["mean_difference"] > 0 else "20"
        verdict = f"does not hold here: population {better} is significantly better"
    elif test["mean_difference"] > 0:
        verdict = "holds here: no significant difference, population 30 slightly better on average"
    else:
        verdict = "holds in part here: no significant difference, but population 30 is not better on average"
    return {"test": test, "mean_quality": {"20": _mean(q20), "30": _mean(q30)}, "verdict": verdict}


def claim_3_groups(df):
    """(mutation 0.1-0.2 with crossover 0.1-0.5, mutation 1): the two groups of runs claim 3 contrasts."""
    low = df[df["mutation"].between(0.1, 0.2) & df["crossover"].between(0.1, 0.5)]
    high = df[df["mutation"] == 1.0]
    return low, high


def claim_3(df) -> dict:
    low, high = claim_3_groups(df)
    quality = mann_whitney_greater(low["quality"], high["quality"])
    spread = mann_whitney_greater(high["spread"], low["spread"])
    if len(low) == 0 or len(high) == 0:
        verdict = "cannot be tested here: the sweep lacks runs at mutation 0.1-0.2 with crossover 0.1-0.5 or at mutation 1"
    elif quality["p"] < ALPHA and spread["p"] < ALPHA:
        verdict = "holds here: mutation 1 gives significantly lower quality and a significantly wider spread"
    elif quality["p"] < ALPHA:
        verdict = "holds in part here: mutation 1 gives significantly lower quality, but not a significantly wider spread"
    elif spread["p"] < ALPHA:
        verdict = "holds in part here: mutation 1 gives a significantly wider spread, but not significantly lower quality"
    else:
        verdict = "does not hold here: neither the quality nor the spread differs significantly"
    return {"quality": quality, "spread": spread, "verdict": verdict}


def _mean(values) -> float:
    return float(np.mean(values)) if len(values) else math.nan
