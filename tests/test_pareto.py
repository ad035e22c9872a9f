"""Pareto dominance, the PDE three-member survivor rule and the 2-D hypervolume."""

import numpy as np
import pytest

from sandbox.evolution.pareto import dominance_matrix, dominates, hypervolume_2d, non_dominated, pde_survivors


def brute_non_dominated(F):
    return np.array([not any(dominates(F[j], F[i]) for j in range(len(F)) if j != i) for i in range(len(F))], bool)


def random_sets(count=200, seed=0):
    """Small integer objectives, so ties in one objective and duplicate points are common."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        n, n_obj = rng.integers(1, 25), rng.integers(1, 4)
        yield rng.integers(0, 5, size=(n, n_obj)).astype(float)


def test_dominates_needs_no_worse_everywhere_and_better_somewhere():
    assert dominates([0, 1], [1, 1])
    assert not dominates([1, 1], [1, 1])  # identical points do not dominate each other
    assert not dominates([0, 2], [1, 1])  # a trade-off
    assert not dominates([1, 1], [0, 1])


def test_non_dominated_matches_brute_force_with_ties_and_duplicates():
    for F in random_sets():
        np.testing.assert_array_equal(non_dominated(F), brute_non_dominated(F))


def test_duplicates_of_a_non_dominated_point_are_all_non_dominated():
    F = np.array([[1.0, 1.0], [1.0, 1.0], [2.0, 2.0], [2.0, 2.0]])
    np.testing.assert_array_equal(non_dominated(F), [True, True, False, False])
    assert non_dominated(np.zeros((0, 2))).shape == (0,)


def test_survivors_are_the_front_when_it_has_three_or_more():
    F = np.array([[0, 3], [1, 2], [2, 1], [3, 3], [2, 2]], float)
    np.testing.assert_array_equal(pde_survivors(F), [True, True, True, False, False])


def test_three_member_rule_labels_one_at_a_time_best_first_objective_then_index():
    # one point dominates all; the next front is {1, 2, 4} (4 duplicates 1); then {3}
    F = np.array([[0, 0], [1, 2], [2, 1], [3, 3], [1, 2]], float)
    # 1 and 4 tie on the first objective: the lower index wins; then the new rest's front is {2, 4}
    np.testing.assert_array_equal(pde_survivors(F), [True, True, False, False, True])
    np.testing.assert_array_equal(pde_survivors(F, fill="front"), [True, True, True, False, True])


def test_three_member_rule_always_keeps_min_count_and_each_addition_is_non_dominated_in_the_rest():
    for F in random_sets(seed=1):
        kept = pde_survivors(F)
        front = non_dominated(F)
        assert np.all(kept[front])  # the non-dominated are never deleted
        assert kept.sum() == max(front.sum(), min(3, len(F)))
        # every kept point outside the front is dominated only by kept points (it was non-dominated
        # among the unlabelled when it was labelled, and labelling never removes anything)
        for i in np.flatnonzero(kept & ~front):
            assert all(kept[j] for j in range(len(F)) if dominates(F[j], F[i]))
        whole = pde_survivors(F, fill="front")
        assert whole.sum() >= min(3, len(F))
        assert np.all(whole[front])


def test_three_member_rule_keeps_everyone_in_a_population_smaller_than_three():
    assert pde_survivors(np.array([[0.0, 0.0], [1.0, 1.0]])).all()


def test_unknown_fill_is_rejected():
    with pytest.raises(ValueError):
        pde_survivors(np.zeros((3, 2)), fill="two")


def test_hypervolume_hand_computed():
    ref = (0.0, 16.0)
    assert hypervolume_2d(np.array([[-2.0, 3.0]]), ref) == 2 * 13
    # union of [-3, 0] x [5, 16] (33) and [-1, 0] x [2, 16] (14) overlapping in [-1, 0] x [5, 16] (11)
    assert hypervolume_2d(np.array([[-3.0, 5.0], [-1.0, 2.0]]), ref) == 36
    # a dominated point and a duplicate add nothing
    assert hypervolume_2d(np.array([[-3.0, 5.0], [-1.0, 2.0], [-1.0, 6.0], [-3.0, 5.0]]), ref) == 36


def test_hypervolume_ignores_points_that_do_not_dominate_the_reference():
    ref = (0.0, 16.0)
    assert hypervolume_2d(np.array([[1.0, 3.0]]), ref) == 0  # walked backwards
    assert hypervolume_2d(np.array([[0.0, 3.0]]), ref) == 0  # did not move
    assert hypervolume_2d(np.array([[-2.0, 16.0]]), ref) == 0  # on the boundary
    assert hypervolume_2d(np.zeros((0, 2)), ref) == 0
    assert hypervolume_2d(np.array([[1.0, 3.0], [-2.0, 3.0]]), ref) == 26


def test_hypervolume_matches_counting_unit_cells_on_integer_points():
    rng = np.random.default_rng(2)
    ref = (0, 16)
    for _ in range(50):
        F = np.column_stack([-rng.integers(-2, 8, size=8), rng.integers(0, 18, size=8)]).astype(float)
        cells = sum(
            np.any((F[:, 0] <= x) & (F[:, 1] <= y))
            for x in range(-10, ref[0]) for y in range(0, ref[1])
        )
        assert hypervolume_2d(F, ref) == cells


def test_duplicates_drop_labels_one_of_each_identical_point_and_keep_labels_all():
    F = np.array([[-3.0, 2.0], [-3.0, 2.0], [-1.0, 0.0], [-1.0, 0.0], [-1.0, 0.0], [-0.5, 5.0], [-2.0, 1.0]])
    keep = pde_survivors(F, min_count=3, duplicates="keep")
    assert keep.tolist() == [True, True, True, True, True, False, True]
    drop = pde_survivors(F, min_count=3, duplicates="drop")
    assert drop.tolist() == [True, False, True, False, False, False, True]  # the first of each copy


def test_duplicates_drop_still_tops_up_to_three_with_copies():
    F = np.array([[-1.0, 0.0], [-1.0, 0.0], [-1.0, 0.0], [-1.0, 0.0]])
    assert pde_survivors(F, min_count=3, duplicates="drop").sum() == 3
    assert pde_survivors(F, min_count=3, duplicates="keep").sum() == 4


def test_non_dominated_equals_the_pairwise_matrix_with_infinities_nan_and_signed_zeros():
    """The sort-and-scan front is the dominance matrix's, also for the values a sort mishandles."""
    rng = np.random.default_rng(4)
    for trial in range(600):
        F = rng.integers(0, 5, size=(rng.integers(1, 30), rng.integers(1, 4))).astype(float)
        for value, share in ((np.inf, 0.1), (-np.inf, 0.1), (np.nan, 0.05), (-0.0, 0.2)):
            F[rng.uniform(size=F.shape) < share] = value
        expected = ~dominance_matrix(F).any(axis=0)
        np.testing.assert_array_equal(non_dominated(F), expected, err_msg=str(F))


def test_non_dominated_of_a_hundred_thousand_needs_memory_linear_in_the_population():
    """A population of 100000 asked the O(M^2) matrix for 18.6 GiB; the scan needs a few copies of F."""
    import tracemalloc

    rng = np.random.default_rng(5)
    F = np.column_stack([-rng.uniform(size=100_000), rng.integers(0, 16, size=100_000)]).astype(float)
    tracemalloc.start()
    try:
        mask = non_dominated(F)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 20 * F.nbytes
    # the front of (-uniform, integer) points: for each unit count, the farthest, if farther than every smaller count
    best = [F[F[:, 1] == h, 0].min() for h in range(16)]
    expected = [h for h in range(16) if all(best[h] < best[k] for k in range(h))]
    assert sorted(F[mask, 1].astype(int).tolist()) == expected
