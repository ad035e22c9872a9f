"""Genomes in the Python API: what is refused, what is invalid, and what cannot matter."""

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.genome import Genomes, acting_weights, load_genome, save_genome
from sandbox.sim.rollout import evaluate_genomes, rollout

STEPS = 120


@pytest.fixture(scope="module")
def batch():
    return Genomes.random(np.random.default_rng(7), 4)


@pytest.mark.parametrize("rho_value", [0.5, 257, np.nan, -1])
def test_rho_must_be_exactly_0_or_1_before_any_cast(batch, rho_value):
    rho = batch.rho.astype(np.float64)
    rho[1, 3] = rho_value
    with pytest.raises(UsageError, match="rho"):
        Genomes(batch.w_ih, batch.w_ho, rho)


@pytest.mark.parametrize("weights", [lambda w: w.astype(str), lambda w: w + 1j, lambda w: w.astype(object)])
def test_weights_must_be_real_numbers(batch, weights):
    with pytest.raises(UsageError, match="real numbers"):
        Genomes(weights(batch.w_ih), batch.w_ho, batch.rho)


def test_more_than_15_hidden_units_is_a_usage_error_not_a_traceback():
    with pytest.raises(UsageError, match="at most 15 hidden units"):
        Genomes(np.zeros((1, 13, 16)), np.zeros((1, 17, 8)), np.zeros((1, 16)))


def test_non_finite_genomes_are_invalid_and_never_simulated(batch):
    """Distance 0, valid False; the other genomes score bit for bit what they score without it."""
    w_ih = batch.w_ih.astype(np.float64)
    w_ih[1, 4, np.flatnonzero(batch.rho[1])[0]] = np.nan
    w_ih[2, 0, 0] = 1e39  # overflows float32 to inf
    mixed = Genomes(w_ih, batch.w_ho, batch.rho)
    assert mixed.finite.tolist() == [True, False, False, True]
    scores = evaluate_genomes(mixed, steps=STEPS)
    assert scores.valid.tolist() == [True, False, False, True] and scores.distance[1:3].tolist() == [0.0, 0.0]
    alone = evaluate_genomes(batch[[0, 3]], steps=STEPS)
    np.testing.assert_array_equal(scores.distance[[0, 3]], alone.distance)
    with pytest.raises(UsageError, match="non-finite"):
        rollout(mixed[1], steps=STEPS)
    with pytest.raises(UsageError, match="non-finite"):
        acting_weights(mixed)


def test_switched_off_units_cannot_change_the_result_whatever_their_weights(batch):
    """Extreme weights of off units (whose activation overflows, 0 * inf = NaN in the network) give
    bit for bit the distance of the same genome with those weights zeroed."""
    off = batch.rho == 0
    assert off.any(axis=1).all()
    extreme_ih, extreme_ho = batch.w_ih.copy(), batch.w_ho.copy()
    zero_ih, zero_ho = batch.w_ih.copy(), batch.w_ho.copy()
    for k in range(len(batch)):
        extreme_ih[k][:, off[k]] = np.float32(3e38) * np.sign(np.arange(13) - 6.5)[:, None]
        extreme_ho[k][:-1][off[k]] = np.float32(-3e38)
        zero_ih[k][:, off[k]] = 0
        zero_ho[k][:-1][off[k]] = 0
    extreme = evaluate_genomes(Genomes(extreme_ih, extreme_ho, batch.rho), steps=STEPS)
    zeroed = evaluate_genomes(Genomes(zero_ih, zero_ho, batch.rho), steps=STEPS)
    original = evaluate_genomes(batch, steps=STEPS)
    np.testing.assert_array_equal(extreme.distance, zeroed.distance)
    np.testing.assert_array_equal(original.distance, zeroed.distance)
    assert extreme.valid.all()


def test_acting_weights_zero_only_switched_off_units_and_keep_the_biases(batch):
    w_ih, w_ho = acting_weights(batch)
    on = batch.rho.astype(bool)
    np.testing.assert_array_equal(w_ih[~np.repeat(on[:, None, :], 13, 1)], 0)
    np.testing.assert_array_equal(w_ih[np.repeat(on[:, None, :], 13, 1)], batch.w_ih[np.repeat(on[:, None, :], 13, 1)])
    np.testing.assert_array_equal(w_ho[:, -1], batch.w_ho[:, -1])  # the output bias row always acts
    np.testing.assert_array_equal(w_ho[:, :-1][~on], 0)
    np.testing.assert_array_equal(w_ho[:, :-1][on], batch.w_ho[:, :-1][on])


def test_a_saved_genome_loads_bit_for_bit_and_leaves_no_temporary(batch, tmp_path):
    save_genome(tmp_path / "g.npz", batch, index=2)
    loaded = load_genome(tmp_path / "g.npz")
    for name in ("w_ih", "w_ho", "rho"):
        np.testing.assert_array_equal(getattr(loaded, name)[0], getattr(batch, name)[2])
    assert [p.name for p in tmp_path.iterdir()] == ["g.npz"]
