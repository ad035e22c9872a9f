"""DE's operators on their own, as another method would call them: no PDE state, settings as
arguments (`sandbox.evolution.operators`)."""

import numpy as np
import pytest

from sandbox.evolution.operators import de_crossover, mutate, pick_parents
from sandbox.genome import Genomes

NAMES = ("w_ih", "w_ho", "rho")


def population(count=7, seed=0, connectivity="layered"):
    return Genomes.random(np.random.default_rng(seed), count, 5, connectivity)


def test_parents_are_three_distinct_members_of_the_population():
    index = pick_parents(np.random.default_rng(1), 7, 200)
    assert index.shape == (200, 3) and index.min() >= 0 and index.max() < 7
    assert all(len(set(row)) == 3 for row in index.tolist())
    assert set(index[:, 0]) == set(range(7))  # alpha_1 ranges over every member


def test_full_crossover_with_one_ratio_per_child_moves_it_along_its_supporters_difference():
    """CR = 1 and step "child": every weight of child k is alpha_1 + s_k (alpha_2 - alpha_3), one s_k."""
    parents = population()
    index = pick_parents(np.random.default_rng(2), len(parents), 40)
    child = de_crossover(np.random.default_rng(3), parents, index, rate=1.0, step="child")
    a = [{n: getattr(parents, n)[index[:, k]].astype(np.float64) for n in ("w_ih", "w_ho")} for k in range(3)]
    for k in range(len(index)):
        moved = np.concatenate([(child[n][k] - a[0][n][k]).ravel() for n in ("w_ih", "w_ho")])
        difference = np.concatenate([(a[1][n][k] - a[2][n][k]).ravel() for n in ("w_ih", "w_ho")])
        ratio = moved @ difference / (difference @ difference)
        np.testing.assert_allclose(moved, ratio * difference, rtol=0, atol=1e-12)


def test_no_crossover_unforced_gives_the_main_parents_bit_for_bit():
    parents = population(connectivity="direct")
    index = pick_parents(np.random.default_rng(4), len(parents), 10)
    child = de_crossover(np.random.default_rng(5), parents, index, rate=0.0, force="never")
    for name in (*NAMES, "w_io"):
        assert np.array_equal(child[name], getattr(parents, name)[index[:, 0]].astype(np.float64))


@pytest.mark.parametrize("scope", ["weight", "unit", "child"])
def test_mutation_at_rate_0_changes_nothing_and_at_rate_1_flips_every_switch(scope):
    parents = population()
    child = {name: getattr(parents, name).astype(np.float64) for name in NAMES}
    unchanged = mutate(np.random.default_rng(6), child, 0.0, scope)
    assert all(np.array_equal(unchanged[name], child[name]) for name in NAMES)
    flipped = mutate(np.random.default_rng(6), child, 1.0, scope)
    assert np.array_equal(flipped["rho"], 1.0 - child["rho"])
    assert np.all(flipped["w_ih"] != child["w_ih"])
