"""Gradients along real gaits are finite, or non-finite only by overflow (the explosion), never by an
undefined adjoint: the shipped champion, and every final-front member of three paper-setting runs."""

import numpy as np
import pytest
import warp as wp

from sandbox.grad import tape
from sandbox.evolution.methods import pde
from sandbox.sim.config import SimConfig
from sandbox.evolution.evolve import EvolveConfig, evolve
from sandbox.genome import load_genome
from sandbox.sim.control import logistic

CASES = [(60, None), (100, None), (500, None), (500, 50), (5000, 50)]  # (episode steps, window)


@wp.kernel
def _logistic_kernel(x: wp.array(dtype=float), y: wp.array(dtype=float)):
    i = wp.tid()
    y[i] = logistic(x[i])


@wp.kernel
def _inline_logistic_kernel(x: wp.array(dtype=float), y: wp.array(dtype=float)):
    i = wp.tid()
    y[i] = 1.0 / (1.0 + wp.exp(-x[i]))  # the same expression, with Warp's own adjoint


def _adjoint(kernel, values: np.ndarray) -> np.ndarray:
    x = wp.array(values.astype(np.float32), dtype=float, requires_grad=True)
    y = wp.zeros(len(values), dtype=float, requires_grad=True)
    tape = wp.Tape()
    with tape:
        wp.launch(kernel, dim=len(values), inputs=[x, y])
    tape.backward(grads={y: wp.ones(len(values), dtype=float)})
    return x.grad.numpy()


def test_logistic_adjoint_is_finite_where_exp_overflows_and_bitwise_warps_elsewhere():
    x = np.concatenate([np.linspace(-88, 88, 2001), [-89.0, -100.0, -1e4]])
    ours, warps = _adjoint(_logistic_kernel, x), _adjoint(_inline_logistic_kernel, x)
    assert np.isnan(warps[-3:]).all()  # the defect: inf * 0 where exp(-x) overflows
    assert np.array_equal(ours[:-3], warps[:-3])
    assert np.all(ours[-3:] == 0.0)  # y (1 - y) underflows to 0 there
    # below x = -44 Warp's e * (1 / b) / b underflows to 0, where the derivative is below 1e-19
    assert np.all((ours[x < -44] >= 0) & (ours[x < -44] < 1e-19))
    normal = np.abs(x) <= 40
    e = np.exp(-x[normal].astype(np.float32).astype(np.float64))
    np.testing.assert_allclose(ours[normal], e / (1 + e) ** 2, rtol=1e-5)


def test_champion_gradient_is_finite_over_windows_and_only_overflows_over_a_whole_episode():
    """The champion's whole-episode gradient grows about 1e4 times every 50 steps (2e14 at 100
    steps, 2e27 at 250) and overflows float32 by 300: an explosion, not an undefined adjoint."""
    champion = load_genome("assets/champion.npz")
    for steps, horizon in CASES:
        result = tape.distance_grad(champion, steps, SimConfig(), horizon)
        if steps <= 100 or horizon is not None:
            assert result.finite.all(), (steps, horizon)
        elif not result.finite.all():
            causes = {row["cause"] for row in tape.non_finite_origin(champion, steps, SimConfig(), horizon)}
            assert causes == {"overflow"}, (steps, causes)


@pytest.fixture(scope="module")
def paper_fronts():
    """The final fronts of seeds 0, 1 and 2 at the paper's settings (population 30, 20 generations)."""
    fronts = []
    for seed in range(3):
        state = evolve(EvolveConfig(seed=seed, threads=2)).state
        fronts.append(state.X[np.flatnonzero(pde.front_mask(state))])
    return fronts


@pytest.mark.slow
def test_front_gradients_are_finite_or_overflow_never_undefined(paper_fronts):
    causes = []
    for front in paper_fronts:
        for steps, horizon in CASES:
            result = tape.distance_grad(front, steps, SimConfig(), horizon)
            if steps <= 100:
                assert result.finite.all(), (steps, horizon)
            for k in np.flatnonzero(~result.finite):
                causes += [row["cause"] for row in tape.non_finite_origin(front[k], steps, SimConfig(), horizon)]
    # seed 0's one-unit member explodes (docs/studies/gradient-overflow.md)
    assert causes and set(causes) == {"overflow"}


def test_forward_objective_is_bitwise_the_taped_distance():
    champion = load_genome("assets/champion.npz")
    for steps, horizon in [(120, None), (500, 50)]:
        value, cost = tape.objective(champion, steps, SimConfig(), horizon)
        assert np.array_equal(value, tape.distance_grad(champion, steps, SimConfig(), horizon).distance)
        assert cost == steps
