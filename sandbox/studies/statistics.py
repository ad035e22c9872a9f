"""The tests the studies report: Mann-Whitney U with an effect size, the paired Wilcoxon signed-rank
test (the sweep's claim 2, the readings study, the comparison against PDE), Holm's correction, and
for paired samples the Hodges-Lehmann shift with its exact interval and the power of the test.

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


# Paired effects and power: each method of a comparison runs the same seeds, and a seed fixes what the
# methods share (PDE's initial population for PDE and its hybrids, the random worlds), so a method is
# judged by its per-seed differences from PDE rather than by two unpaired samples.

def signed_rank_null(n: int) -> np.ndarray:
    """P(T+ = t), t = 0 .. n(n+1)/2: the exact null distribution of Wilcoxon's (1945) signed-rank
    statistic for n untied non-zero differences, each rank's sign + or - with probability 1/2
    (the generating function prod_k (1 + x^k) / 2^n, expanded one rank at a time)."""
    counts = np.zeros(n * (n + 1) // 2 + 1)
    counts[0] = 1.0
    for k in range(1, n + 1):
        counts[k:] = counts[k:] + counts[:-k]  # the right side is a new array: no overlap
    return counts / 2.0 ** n


def smallest_p(n: int) -> float:
    """The smallest two-sided p the exact signed-rank test can give at n pairs: every difference of
    one sign. Below alpha only from 6 pairs on (2 / 2^6 = 0.031), so at 5 seeds nothing is significant."""
    return min(1.0, math.ldexp(2.0, -n)) if n >= 1 else 1.0  # ldexp: no overflow at large n


def hodges_lehmann(d, confidence: float = 0.95) -> dict:
    """The Hodges-Lehmann (1963) estimate of the centre of the differences d, the median of their
    n(n+1)/2 Walsh averages (d_i + d_j) / 2, i <= j, and its distribution-free interval (Tukey's;
    Hollander, Wolfe & Chicken 2014, Nonparametric Statistical Methods, ch. 3): the Walsh averages of
    order c + 1 and M - c, with c the largest count whose lower tail P(T+ <= c) is at most
    (1 - confidence) / 2. Exact for continuous untied d; at n <= 5 no c exists and the interval is
    unbounded. Its coverage, 1 - 2 P(T+ <= c), is at least `confidence`."""
    d = np.asarray(d, np.float64)
    n = len(d)
    if n == 0:
        return {"estimate": math.nan, "low": math.nan, "high": math.nan, "coverage": math.nan}
    i, j = np.triu_indices(n)
    walsh = np.sort((d[i] + d[j]) / 2.0)
    tail = np.cumsum(signed_rank_null(n))
    inside = np.flatnonzero(tail <= (1.0 - confidence) / 2.0 + 1e-12)  # slack: a tail equal to alpha/2 counts
    if len(inside) == 0:
        return {"estimate": float(np.median(walsh)), "low": -math.inf, "high": math.inf, "coverage": 1.0}
    c = int(inside[-1])
    return {"estimate": float(np.median(walsh)), "low": float(walsh[c]), "high": float(walsh[len(walsh) - 1 - c]),
            "coverage": float(1.0 - 2.0 * tail[c])}


def detectable_shift(sd: float, n: int, alpha: float = 0.05, power: float = 0.8) -> float:
    """The smallest shift of the per-seed differences that the two-sided signed-rank test at `alpha`
    detects with probability `power` at n seeds, for differences of standard deviation sd.

    The t test's shift (t_{1-alpha/2} + t_{power}, n - 1 degrees of freedom) sd / sqrt(n), scaled
    by 1 / sqrt(3 / pi): the signed-rank test's asymptotic relative efficiency to the t test for normal
    differences (Lehmann 1975, Nonparametrics, ch. 2 and 4; Noether 1987, JASA 82, 645). Checked
    against simulated exact tests on normal differences (tests/test_paired_statistics.py): power
    0.796, 0.796 and 0.802 at 10, 20 and 40 seeds; fewer seeds have less (0.75 at 8, 0.64 at 6), the
    exact test's attainable levels being coarse. Infinite where the exact test cannot reach alpha at
    all (`smallest_p`)."""
    from scipy.special import stdtrit  # the t quantile: scipy.stats.t.ppf's result, without its overhead

    if n < 2 or not math.isfinite(sd) or smallest_p(n) > alpha:
        return math.inf
    quantiles = stdtrit(n - 1, 1.0 - alpha / 2.0) + stdtrit(n - 1, power)
    return float(quantiles * sd * math.sqrt(math.pi / (3.0 * n)))


def seeds_needed(sd: float, shift: float, alpha: float = 0.05, power: float = 0.8, most: int = 10_000) -> int | None:
    """The fewest seeds at which `detectable_shift` is at most |shift|; None beyond `most` (or for no shift)."""
    if shift == 0 or not math.isfinite(sd):
        return None
    if sd == 0:  # differences without spread: any shift shows once the exact test can reach alpha
        return next(n for n in range(1, most) if smallest_p(n) <= alpha)
    low, high = 2, most
    if detectable_shift(sd, high, alpha, power) > abs(shift):
        return None
    while low < high:  # detectable_shift falls with n (from where smallest_p <= alpha): bisect
        middle = (low + high) // 2
        if detectable_shift(sd, middle, alpha, power) <= abs(shift):
            high = middle
        else:
            low = middle + 1
    return low


def paired_effect(x, y, alpha: float = 0.05, power: float = 0.8, target: float = 0.10,
                  confidence: float = 0.95) -> dict:
    """x against y, pair k being seed k of both: the two-sided Wilcoxon signed-rank test of x - y
    (`wilcoxon_paired`), the Hodges-Lehmann shift with its exact interval (`hodges_lehmann`), the
    same as a relative difference in % (`ratio_effect`), and the test's power: the smallest shift it
    detects (`detectable_shift`, from the observed spread of the differences) and the seeds a relative
    difference of `target` would take."""
    x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
    d = x - y
    n = len(d)
    sd = float(np.std(d, ddof=1)) if n >= 2 else math.nan
    return {**wilcoxon_paired(x, y), "difference": hodges_lehmann(d, confidence), "sd_difference": sd,
            "smallest_p": smallest_p(n), "detectable_difference": detectable_shift(sd, n, alpha, power),
            **ratio_effect(x, y, alpha, power, target, confidence),
            "alpha": alpha, "power": power, "target": target, "confidence": confidence}


def ratio_effect(x, y, alpha: float = 0.05, power: float = 0.8, target: float = 0.10,
                 confidence: float = 0.95) -> dict:
    """x / y in %, from the per-seed log ratios log(x_k / y_k): their Hodges-Lehmann estimate and
    interval exponentiated (100 (e^shift - 1) %; a log ratio's interval maps to the ratio's, and a
    seed's own scale cancels), the smallest relative difference the signed-rank test on them detects,
    and the seeds a relative difference of `target` (log(1 + target), the harder of +target and
    -target) would take. None where a value is not positive, for which a ratio means nothing."""
    x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
    if len(x) == 0 or not (np.all(x > 0) and np.all(y > 0) and np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        return {"relative": None, "sd_log_ratio": None, "detectable_relative": None, "seeds_for_target": None}
    log_ratio = np.log(x / y)
    n = len(log_ratio)
    sd = float(np.std(log_ratio, ddof=1)) if n >= 2 else math.nan
    shift = hodges_lehmann(log_ratio, confidence)
    return {"relative": {"estimate": _percent(shift["estimate"]), "low": _percent(shift["low"]),
                         "high": _percent(shift["high"]), "coverage": shift["coverage"]},
            "sd_log_ratio": sd, "detectable_relative": _percent(detectable_shift(sd, n, alpha, power)),
            "seeds_for_target": seeds_needed(sd, math.log1p(target), alpha, power)}


def _percent(log_ratio: float) -> float:
    """A log ratio as a relative difference in %; an unbounded one stays unbounded."""
    return 100.0 * math.expm1(log_ratio) if math.isfinite(log_ratio) else log_ratio


def mcnemar_exact(x, y) -> dict:
    """McNemar's (1947) test of paired yes/no outcomes, exact: of the pairs where x and y differ
    (`ahead`: x yes, y no; `behind`: the reverse), the share ahead against Binomial(ahead + behind, 1/2),
    two-sided (scipy's binomtest). `difference` is the paired difference of the proportions,
    (ahead - behind) / n. With fewer than 6 differing pairs no p is below 0.05 (`smallest_p`)."""
    from scipy.stats import binomtest

    x, y = np.asarray(x, bool), np.asarray(y, bool)
    ahead, behind = int(np.sum(x & ~y)), int(np.sum(~x & y))
    differing = ahead + behind
    return {"n": len(x), "ahead": ahead, "behind": behind,
            "p": float(binomtest(ahead, differing, 0.5).pvalue) if differing else 1.0,
            "difference": (ahead - behind) / len(x) if len(x) else math.nan, "smallest_p": smallest_p(differing)}
