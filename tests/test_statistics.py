"""The comparison's statistics against hand-computed cases."""

import pytest

from sandbox.studies.statistics import holm, mann_whitney, quartiles


def test_holm_multiplies_the_kth_smallest_by_m_minus_k_and_keeps_order():
    adjusted = holm({"a": 0.01, "b": 0.04, "c": 0.03, "d": None})
    assert adjusted == {"a": pytest.approx(0.03), "b": pytest.approx(0.06), "c": pytest.approx(0.06), "d": None}
    assert holm({"x": 0.6, "y": 0.7}) == {"x": 1.0, "y": 1.0}  # capped at 1


def test_rank_biserial_effect_is_plus_one_when_every_a_beats_every_b():
    assert mann_whitney([5, 6, 7], [1, 2, 3])["effect"] == 1.0
    assert mann_whitney([1, 2, 3], [5, 6, 7])["effect"] == -1.0
    assert mann_whitney([1, 3, 5], [2, 4, 6])["effect"] == pytest.approx(2 * 3 / 9 - 1)
    assert mann_whitney([], [1])["p"] is None


def test_spread_gives_numpy_quartiles():
    s = quartiles([1, 2, 3, 4])
    assert (s["q1"], s["median"], s["q3"]) == (1.75, 2.5, 3.25) and s["values"] == [1.0, 2.0, 3.0, 4.0]


def exact_mann_whitney_p(a, b) -> float:
    """Two-sided exact p of U (pairs with a > b) by enumerating every split of the pooled values."""
    import itertools

    pooled = [*a, *b]
    u = lambda x, y: sum(xi > yi for xi in x for yi in y)
    observed, null = u(a, b), []
    for chosen in itertools.combinations(range(len(pooled)), len(a)):
        x = [pooled[k] for k in chosen]
        null.append(u(x, [pooled[k] for k in range(len(pooled)) if k not in chosen]))
    low, high = (sum(v <= observed for v in null) / len(null), sum(v >= observed for v in null) / len(null))
    return min(1.0, 2 * min(low, high))


@pytest.mark.parametrize("a,b", [([1, 2, 3], [4, 5, 6]), ([1, 3, 5], [2, 4, 6]), ([1, 2, 7, 9], [3, 4, 5])])
def test_mann_whitney_p_is_the_exact_two_sided_one_and_symmetric(a, b):
    expected = exact_mann_whitney_p(a, b)
    assert mann_whitney(a, b)["p"] == pytest.approx(expected, rel=1e-12)
    assert mann_whitney(b, a)["p"] == pytest.approx(expected, rel=1e-12)  # swapping changes only the sign of r
    assert mann_whitney(b, a)["effect"] == pytest.approx(-mann_whitney(a, b)["effect"])
