"""PDE ask/tell: selection, population bookkeeping, crossover (eqs 1-6) and mutation (eqs 7-9)."""

import itertools

import numpy as np
import pytest

from sandbox.evolution.methods import pde
from sandbox.errors import UsageError

NAMES = ("w_ih", "w_ho", "rho")


def fake_scores(X):
    """A cheap deterministic 'distance': the sum of the output biases."""
    return pde.Scores(X.w_ho[:, -1, :].astype(np.float64).sum(axis=1), np.ones(len(X), bool))


def brute_survivors(distance, hidden_units):
    """Steps 2(a)-(c) written out pairwise: the non-dominated, then, while fewer than three, the
    farthest (lowest index on a tie) of those no other unlabelled member dominates."""
    F = list(zip(-np.asarray(distance, float), np.asarray(hidden_units, float)))
    beats = lambda a, b: a[0] <= b[0] and a[1] <= b[1] and a != b  # noqa: E731
    labelled = [not any(beats(g, f) for g in F) for f in F]
    while sum(labelled) < min(3, len(F)):
        rest = [i for i in range(len(F)) if not labelled[i]]
        front = [i for i in rest if not any(beats(F[j], F[i]) for j in rest)]
        labelled[min(front, key=lambda i: (F[i][0], i))] = True
    return np.array(labelled)


def first_generation(seed=0, **settings):
    config = pde.PDEConfig(**settings)
    rng = np.random.default_rng(seed)
    state = pde.init(config, rng)
    X = pde.ask(rng, state)
    return rng, pde.tell(state, X, fake_scores(X))


def parents_of(state, children):
    """alpha_1, alpha_2, alpha_3 of every child as float64 arrays, keyed by genome field."""
    row = {int(i): k for k, i in enumerate(state.ids)}
    return [
        {name: getattr(state.X, name)[[row[int(i)] for i in children.parent_ids[:, k]]].astype(np.float64)
         for name in NAMES}
        for k in range(3)
    ]


def changed_units(children, a1):
    """(n, H + 8) bool: which hidden units (column of w_ih or bit) and output units differ from alpha_1."""
    hidden = np.any(children.w_ih != a1["w_ih"], axis=1) | (children.rho != a1["rho"])
    return np.concatenate([hidden, np.any(children.w_ho != a1["w_ho"], axis=1)], axis=1)


def test_first_ask_is_the_papers_random_initial_population():
    rng, state = np.random.default_rng(0), pde.init(pde.PDEConfig(population=400))
    X = pde.ask(rng, state)
    assert len(X) == 400 and np.all(X.parent_ids == -1)
    assert abs(X.rho.mean() - 0.5) < 0.03
    for weights in (X.w_ih, X.w_ho):  # both N(0, 1): N(0, 4) or N(1, 1) fails
        assert abs(weights.mean()) < 0.02 and abs(weights.std() - 1) < 0.02


def test_tell_labels_survivors_and_ask_breeds_only_the_deleted_ones_from_them():
    rng, state = first_generation(population=20)
    np.testing.assert_array_equal(state.survived, brute_survivors(fake_scores(state.X).distance, state.X.hidden_units))
    assert state.survived.sum() >= 3
    children = pde.ask(rng, state)
    assert len(children) == 20 - state.survived.sum()
    assert set(children.parent_ids.ravel()) <= set(state.ids[state.survived])
    assert all(len(set(row)) == 3 for row in children.parent_ids)  # alpha_1..3 distinct


def test_population_restored_every_generation_and_survivors_keep_their_scores():
    config = pde.PDEConfig(population=12)
    rng = np.random.default_rng(3)
    state, evaluated = pde.init(config), 0
    for _ in range(8):
        X = pde.ask(rng, state)
        evaluated += len(X)
        kept = dict(zip(state.ids[state.survived], state.distance[state.survived])) if state.X is not None else {}
        state = pde.tell(state, X, fake_scores(X))
        assert len(state.X) == 12 and len(set(state.ids)) == 12
        assert all(state.distance[list(state.ids).index(i)] == d for i, d in kept.items())
    assert len(state.records) == evaluated == state.next_id  # only children were evaluated


def test_invalid_and_non_finite_creatures_score_distance_zero():
    rng, state = np.random.default_rng(0), pde.init(pde.PDEConfig(population=4))
    X = pde.ask(rng, state)
    state = pde.tell(state, X, pde.Scores(np.array([1.0, 2.0, np.nan, 3.0]), np.array([True, False, True, True])))
    np.testing.assert_array_equal(state.distance, [1.0, 0.0, 0.0, 3.0])
    np.testing.assert_array_equal(state.valid, [True, False, False, True])


def test_tell_rejects_a_batch_of_the_wrong_size():
    rng, state = first_generation(population=10)
    children = pde.ask(rng, state)
    with pytest.raises(ValueError):
        pde.tell(state, children[:-1], fake_scores(children[:-1]))


def test_no_crossover_and_no_mutation_generates_no_variation():
    rng, state = first_generation(population=30, crossover=0.0, mutation=0.0)
    initial = {tuple(np.concatenate([getattr(state.X, n)[k].ravel().astype(float) for n in NAMES])) for k in range(30)}
    for _ in range(5):
        children = pde.ask(rng, state)
        a1 = parents_of(state, children)[0]
        for name in NAMES:
            np.testing.assert_array_equal(getattr(children, name), a1[name])
        state = pde.tell(state, children, fake_scores(children))
    now = {tuple(np.concatenate([getattr(state.X, n)[k].ravel().astype(float) for n in NAMES])) for k in range(30)}
    assert now <= initial


@pytest.mark.parametrize("step", pde.STEPS)
def test_full_crossover_applies_eqs_1_2_5_with_the_configured_step(step):
    rng, state = first_generation(population=60, crossover=1.0, mutation=0.0, step=step)
    children = pde.ask(rng, state)
    a1, a2, a3 = parents_of(state, children)
    ratio_ih = (children.w_ih - a1["w_ih"]) / (a2["w_ih"] - a3["w_ih"])  # the N(0, 1) step of eq 1
    ratio_ho = (children.w_ho - a1["w_ho"]) / (a2["w_ho"] - a3["w_ho"])  # ... of eq 5
    spread_in_unit = np.concatenate([ratio_ih.std(axis=1).ravel(), ratio_ho.std(axis=1).ravel()])
    spread_in_child = np.concatenate([ratio_ih.reshape(len(children), -1), ratio_ho.reshape(len(children), -1)], 1).std(1)
    if step == "weight":
        assert np.median(spread_in_unit) > 0.3
    else:
        assert np.all(spread_in_unit < 1e-3)  # one ratio per unit, up to the float32 cast
        assert (np.all(spread_in_child < 1e-3)) == (step == "child")
    assert abs(np.concatenate([ratio_ih.ravel(), ratio_ho.ravel()]).std() - 1) < 0.1
    # eq 2: the bit can move only where the supporting parents disagree, and then by the step's sign
    same = a2["rho"] == a3["rho"]
    np.testing.assert_array_equal(children.rho[same], a1["rho"][same])
    if step != "weight":  # the bit shares its unit's ratio
        s = ratio_ih[:, 0, :]
        expect = (a1["rho"] + s * (a2["rho"] - a3["rho"]) >= 0.5)
        clear = np.abs(a1["rho"] + s * (a2["rho"] - a3["rho"]) - 0.5) > 1e-3
        np.testing.assert_array_equal(children.rho[clear], expect[clear])


def test_a_tiny_crossover_rate_still_changes_exactly_one_unit_per_child():
    for force, rate, changed in [("nonzero_cr", 1e-12, 1), ("always", 0.0, 1), ("never", 1e-12, 0), ("nonzero_cr", 0.0, 0)]:
        rng, state = first_generation(population=40, crossover=rate, mutation=0.0, force=force)
        children = pde.ask(rng, state)
        a1 = parents_of(state, children)[0]
        np.testing.assert_array_equal(changed_units(children, a1).sum(axis=1), changed, err_msg=force)


def test_full_mutation_per_weight_changes_every_weight_and_flips_every_bit():
    rng, state = first_generation(population=100, crossover=0.0, mutation=1.0)
    children = pde.ask(rng, state)
    a1 = parents_of(state, children)[0]
    np.testing.assert_array_equal(children.rho, 1 - a1["rho"])  # eq 9
    for name in ("w_ih", "w_ho"):  # eqs 7, 8: noise N(0, MR), MR = 1
        delta = getattr(children, name) - a1[name]
        assert np.all(delta != 0) and abs(delta.std() - 1.0) < 0.05


def test_half_mutation_per_weight_touches_half_the_weights_with_std_mr():
    rng, state = first_generation(population=200, crossover=0.0, mutation=0.5)
    children = pde.ask(rng, state)
    a1 = parents_of(state, children)[0]
    assert abs((children.rho != a1["rho"]).mean() - 0.5) < 0.03
    delta = children.w_ih - a1["w_ih"]
    assert abs((delta != 0).mean() - 0.5) < 0.02 and abs(delta[delta != 0].std() - 0.5) < 0.02


def test_mutation_per_unit_moves_a_hidden_units_column_with_its_bit():
    rng, state = first_generation(population=200, crossover=0.0, mutation=0.5, mutation_scope="unit")
    children = pde.ask(rng, state)
    a1 = parents_of(state, children)[0]
    flipped = children.rho != a1["rho"]
    np.testing.assert_array_equal(np.all(children.w_ih != a1["w_ih"], axis=1), flipped)
    np.testing.assert_array_equal(np.any(children.w_ih != a1["w_ih"], axis=1), flipped)


def test_mutation_per_child_changes_all_of_a_child_or_none_of_it():
    rng, state = first_generation(population=200, crossover=0.0, mutation=0.5, mutation_scope="child")
    children = pde.ask(rng, state)
    changed = changed_units(children, parents_of(state, children)[0])
    assert np.all(changed.all(axis=1) | ~changed.any(axis=1))
    assert 0.3 < changed.all(axis=1).mean() < 0.7


def test_children_are_float32_with_bits_0_or_1_for_every_setting():
    for cr, mr, step, scope in itertools.product((0.0, 0.2, 1.0), (0.0, 0.1, 1.0), pde.STEPS, pde.MUTATION_SCOPES):
        rng, state = first_generation(population=20, crossover=cr, mutation=mr, step=step, mutation_scope=scope)
        children = pde.ask(rng, state)
        assert children.w_ih.dtype == np.float32 and children.rho.dtype == np.int8
        assert set(np.unique(children.rho)) <= {0, 1}


def test_same_seed_same_children():
    a = pde.ask(*first_generation(seed=5, population=15))
    b = pde.ask(*first_generation(seed=5, population=15))
    for name in NAMES + ("parent_ids",):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


@pytest.mark.parametrize("bad", [dict(population=2), dict(crossover=1.5), dict(mutation=-0.1), dict(population=3.5),
                                 dict(hidden_max=16), dict(step="gene"), dict(force="x"), dict(fill="all"),
                                 dict(crossover=True), dict(mutation="0.1"), dict(mutation=float("nan"))])
def test_bad_settings_are_usage_errors(bad):
    with pytest.raises(UsageError):
        pde.PDEConfig(**bad)


def test_crossover_at_cr_0_2_crosses_each_unit_independently_with_probability_0_2():
    """Per unit, not per child: a fifth of all units cross, every unit as often, and a child's count of
    crossed units is binomial (23 units, 0.2), not 0 or 23."""
    rng, state = first_generation(seed=1, population=800, crossover=0.2, mutation=0.0)
    children = pde.ask(rng, state)
    crossed = changed_units(children, parents_of(state, children)[0])  # (n, 15 + 8)
    units = crossed.shape[1]
    assert abs(crossed.mean() - 0.2) < 0.01
    assert np.all(np.abs(crossed.mean(axis=0) - 0.2) < 0.06)
    counts = crossed.sum(axis=1)
    assert abs(counts.var() - units * 0.2 * 0.8) < 0.6  # binomial 3.68; once per child would be ~85
    assert np.abs(np.corrcoef(crossed.T.astype(float))[np.triu_indices(units, 1)]).max() < 0.15


def test_mutation_noise_of_w_ho_has_standard_deviation_mr_not_its_root():
    """Eq 8 at MR 0.1: a tenth of the output weights move, by N(0, 0.1) (sqrt(MR) would be 0.32)."""
    rng, state = first_generation(seed=2, population=400, crossover=0.0, mutation=0.1)
    children = pde.ask(rng, state)
    a1 = parents_of(state, children)[0]
    for name in ("w_ih", "w_ho"):
        delta = getattr(children, name) - a1[name]
        moved = delta[delta != 0]
        assert abs((delta != 0).mean() - 0.1) < 0.01, name
        assert abs(moved.std() - 0.1) < 0.005 and abs(moved.mean()) < 0.005, name
