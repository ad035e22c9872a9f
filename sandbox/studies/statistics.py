"""The tests the studies report: Mann-Whitney U with an effect size, the paired Wilcoxon signed-rank
test (the sweep's claim 2, the readings study), Holm's correction.

Small pure functions over plain sequences, so that a table's every p-value can be recomputed from
its cells' values.
"""

from __future__ import annotations

import math

import numpy as np


def mann_whitney(a, b) -> dict:
    """Two-sided Mann-Whitney U of a against b (scipy's; exact for small samples without ties)
    and the rank-biserial correlation r = 2 U / (n_a n_b) - 1 in [-1, 1]: +1 when every a beats
    every b, 0 when neither tends to be larger."""
    from scipy.stats import mannwhitneyu

    if len(a) < 1 or len(b) < 1:
        return {"U": None, "p": None, "effect": None}
    result = mannwhitneyu(a, b, alternative="two-sided")
    return {"U": float(result.statistic), "p": float(result.pvalue),
            "effect": float(2.0 * result.statistic / (len(a) * len(b)) - 1.0)}


def holm(p_values: dict) -> dict:
    """Holm's step-down adjustment of a family of p-values {name: p} (None stays None): the k-th
    smallest of m is multiplied by m - k + 1, then made monotone and capped at 1."""
    named = sorted(((p, name) for name, p in p_values.items() if p is not None))
    m, adjusted, running = len(named), {name: None for name in p_values}, 0.0
    for k, (p, name) in enumerate(named):
        running = max(running, min(1.0, (m - k) * p))
        adjusted[name] = running
    return adjusted


def quartiles(values) -> dict:
    """Median and quartiles (numpy's linear interpolation) with the values themselves."""
    q1, median, q3 = np.percentile(np.asarray(values, np.float64), [25, 50, 75])
    return {"median": float(median), "q1": float(q1), "q3": float(q3),
            "values": np.asarray(values, np.float64).tolist()}


def wilcoxon_paired(x, y) -> dict:
    """Two-sided Wilcoxon signed-rank test of x - y; effect size in [-1, 1], positive when x is larger."""
    from scipy import stats

    d = np.asarray(x, np.float64) - np.asarray(y, np.float64)
    nonzero = d[d != 0]
    if len(d) == 0:
        return {"n": 0, "p": math.nan, "statistic": math.nan, "effect_size": math.nan, "mean_difference": math.nan,
                "median_difference": math.nan}
    if len(nonzero) == 0:  # every pair tied: no evidence of any difference
        p, statistic, effect = 1.0, 0.0, 0.0
    else:
        result = stats.wilcoxon(x, y, zero_method="wilcox")
        p, statistic = float(result.pvalue), float(result.statistic)
        ranks = stats.rankdata(np.abs(nonzero))
        effect = float((ranks[nonzero > 0].sum() - ranks[nonzero < 0].sum()) / ranks.sum())
    return {"n": len(d), "p": p, "statistic": statistic, "effect_size": effect,
            "mean_difference": float(d.mean()), "median_difference": float(np.median(d))}
