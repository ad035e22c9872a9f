"""Gradient estimators: on toy problems through the same code path they match the true gradient within
their expected error; alpha-order trusts an exact pathwise gradient and distrusts a wrong one; on the
simulator (free flight, where the tape is exact) they agree with it; costs are counted; seeds repeat."""

import numpy as np
import pytest

from sandbox.grad import estimators
from sandbox.grad import tape
from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError
from sandbox.grad.estimators import EstimatorConfig, estimate
from sandbox.genome import Genomes, active_mask, flatten

# Free flight at the original readings: its 20 steps are smooth there (with tanh hidden units the
# same small weights drive legs into their limits, and a smoothed estimate's cosine drops to 0.5)
FREE = SimConfig(ground=False, touch="contact", hidden_activation="logistic")


def toy_genome(units: int, seed: int = 0) -> Genomes:
    g = Genomes.random(np.random.default_rng(seed), 1, hidden_max=3)
    return g.replace(rho=[[1] * units + [0] * (3 - units)])


class Quadratic:
    """f(x) = b.x - sum_j a_j x_j^2 / 2: the tape gradient b - a x is exact and smoothing leaves it."""

    def __init__(self, dim, seed=1):
        rng = np.random.default_rng(seed)
        self.a, self.b = rng.uniform(0.5, 2.0, dim), rng.standard_normal(dim)

    def grad(self, X):
        return self.b - self.a * X

    def values(self, X, owner):
        return X @ self.b - 0.5 * (self.a * X ** 2).sum(1), len(X)

    def values_and_grads(self, X, owner):
        return self.values(X, owner)[0], self.grad(X), 0, len(X)


class Sawtooth:
    """f(x) = sum_j c_j (2 h floor(x_j / h) - x_j): slope c on average (h << sigma) but -c everywhere
    the tape can see, a pathwise gradient that is wrong however many samples it averages."""

    def __init__(self, dim, h=1e-3, seed=2):
        self.c, self.h = np.random.default_rng(seed).standard_normal(dim), h

    def values(self, X, owner):
        return (self.c * (2 * self.h * np.floor(X / self.h) - X)).sum(1), len(X)

    def values_and_grads(self, X, owner):
        return self.values(X, owner)[0], np.broadcast_to(-self.c, X.shape).copy(), 0, len(X)


def run(kind, genome, oracle, samples=64, sigma=0.1, seed=0, **kw):
    config = EstimatorConfig(kind=kind, samples=samples, sigma=sigma, **kw)
    return estimate(genome, config, steps=1, rng=np.random.default_rng(seed), grad_cost=5.0, oracle=oracle)


def quadratic_case(units=2):
    genome = toy_genome(units)
    mask = active_mask(genome.rho)[0]
    oracle = Quadratic(mask.size)
    truth = np.where(mask, oracle.grad(flatten(genome))[0], 0.0)
    return genome, mask, oracle, truth


def test_pathwise_on_a_quadratic_is_the_exact_gradient():
    genome, mask, oracle, truth = quadratic_case()
    np.testing.assert_allclose(run("pathwise", genome, oracle).flat[0], truth, rtol=1e-12)


def test_smoothed_first_order_on_a_quadratic_errs_by_its_expected_standard_error():
    genome, mask, oracle, truth = quadratic_case()
    est = run("smoothed", genome, oracle, samples=64, sigma=0.1)
    expected = (oracle.a[mask] ** 2).sum() * 0.1 ** 2 / 64  # E ||mean of -a sigma z_i||^2
    assert 0.5 * expected < est.info["variance"][0] < 2 * expected
    assert np.linalg.norm(est.flat[0] - truth) < 2 * np.sqrt(expected)


def test_zeroth_order_on_a_quadratic_errs_by_its_expected_standard_error():
    genome, mask, oracle, truth = quadratic_case()
    est = run("zeroth", genome, oracle, samples=4000, sigma=0.1)
    expected = (mask.sum() + 1) * (truth ** 2).sum() / 4000  # E ||(g.z) z - g||^2 / N for z ~ N(0, I)
    assert 0.5 * expected < est.info["variance"][0] < 2 * expected
    assert np.linalg.norm(est.flat[0] - truth) < 2 * np.sqrt(expected)


def test_alpha_order_trusts_an_exact_pathwise_gradient():
    genome, mask, oracle, truth = quadratic_case()
    est = run("alpha", genome, oracle, samples=64)
    assert est.info["alpha"][0] > 0.95
    np.testing.assert_allclose(est.flat[0], truth, rtol=0.02, atol=1e-9)


def test_alpha_order_distrusts_a_wrong_pathwise_gradient():
    genome = toy_genome(0)  # only the 8 output biases act
    mask = active_mask(genome.rho)[0]
    oracle = Sawtooth(mask.size)
    est = run("alpha", genome, oracle, samples=2000, sigma=0.1)
    truth = np.where(mask, oracle.c, 0.0)
    assert est.info["alpha_star"][0] > 0.99  # the variances alone would trust the tape fully
    assert est.info["alpha"][0] < 0.1
    assert np.linalg.norm(est.flat[0] - truth) < 0.3 * np.linalg.norm(truth)
    pathwise = run("pathwise", genome, oracle).flat[0]
    assert pathwise @ truth < 0  # what alpha = 1 would have followed


def test_costs_are_counted_in_creature_steps():
    genome, mask, oracle, truth = quadratic_case()
    assert run("pathwise", genome, oracle).cost == 5.0
    assert run("smoothed", genome, oracle, samples=8).cost == 8 * 5.0
    assert run("zeroth", genome, oracle, samples=8).cost == 16
    assert run("alpha", genome, oracle, samples=8).cost == 16 * 5.0


@pytest.fixture(scope="module")
def free_flight():
    genome = tape.small_weights(Genomes.random(np.random.default_rng(7), 1, hidden_max=4), 0.3)
    genome = genome.replace(rho=[[1, 1, 0, 1]])
    exact = tape.distance_grad(genome, 20, FREE)  # free flight: the tape is exact (test_gradients)
    return genome, np.concatenate([exact.d_w_ih.ravel(), exact.d_w_ho.ravel()])


def cosine(a, b):
    return float(a @ b / np.linalg.norm(a) / np.linalg.norm(b))


def test_on_the_smooth_simulator_every_estimator_agrees_with_the_exact_tape(free_flight):
    genome, truth = free_flight
    common = dict(sim=FREE, steps=20, grad_cost=5.0)
    for kind, samples, sigma, floor in [("pathwise", 1, 0.01, 0.9999), ("smoothed", 8, 0.01, 0.999),
                                        ("zeroth", 1500, 0.01, 0.9), ("alpha", 16, 0.01, 0.999)]:
        est = estimate(genome, EstimatorConfig(kind, samples, sigma), rng=np.random.default_rng(1), **common)
        assert cosine(est.flat[0], truth) > floor, kind
        if kind == "alpha":
            assert est.info["alpha"][0] > 0.9
        if kind == "zeroth":
            assert est.forward_steps == 2 * 1500 * 20 and est.differentiated_steps == 0


def test_the_same_seed_gives_the_same_estimate_bit_for_bit(free_flight):
    genome, _ = free_flight
    runs = [estimate(genome, EstimatorConfig("alpha", 4, 0.05), SimConfig(), 30, np.random.default_rng(3),
                     grad_cost=5.0, horizon=10) for _ in range(2)]
    assert np.array_equal(runs[0].flat, runs[1].flat) and runs[0].cost == runs[1].cost
    assert runs[0].forward_steps == 8 * 20 and runs[0].differentiated_steps == 8 * 30


def test_bad_settings_are_usage_errors():
    for bad in [dict(kind="adjoint"), dict(kind="alpha", samples=1), dict(sigma=0.0), dict(bias_tolerance=-1.0)]:
        with pytest.raises(UsageError):
            EstimatorConfig(**bad)
    genome, mask, oracle, truth = quadratic_case()
    with pytest.raises(UsageError):
        estimate(genome, EstimatorConfig("zeroth"), grad_cost=5.0, oracle=oracle)  # no rng


def test_planned_steps_are_the_steps_an_estimate_takes(free_flight):
    genome, _ = free_flight
    for kind in estimators.KINDS:
        config = EstimatorConfig(kind, samples=3, sigma=0.05)
        for horizon in (None, 10):
            est = estimate(genome, config, FREE, 35, np.random.default_rng(0), grad_cost=5.0, horizon=horizon)
            assert (est.forward_steps, est.differentiated_steps) == estimators.steps_per_estimate(config, 35, horizon)
