"""Guided evolution: Guided ES's noise, added to the children's active weights, from tape gradients."""

import numpy as np
import pytest

from sandbox.evolution.methods import pde
from sandbox.evolution.driver import Evaluator, run
from sandbox.errors import UsageError
from sandbox.evolution.methods.guided import Guided, GuidedConfig, GuidedState, guided_noise, orthonormal_basis
from sandbox.genome import active_mask, flat_weights
from sandbox.evolution.termination import MaxGenerations

N = 13 * 15 + 16 * 8  # weights of a 15-unit genome


def subspace_share(e: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Per row of e, the share of its squared norm inside span(Q) (Q orthonormal)."""
    return ((e @ Q) ** 2).sum(axis=1) / (e ** 2).sum(axis=1)


def test_guided_noise_lies_mostly_in_the_gradient_subspace_when_alpha_is_small():
    rng = np.random.default_rng(0)
    Q = orthonormal_basis(list(rng.standard_normal((3, N))))
    assert Q.shape == (N, 3) and np.allclose(Q.T @ Q, np.eye(3))
    small = guided_noise(rng, Q, 500, alpha=0.01, sigma=0.5)
    isotropic = guided_noise(rng, Q, 500, alpha=1.0, sigma=0.5)
    assert np.median(subspace_share(small, Q)) > 0.95
    assert np.median(subspace_share(isotropic, Q)) < 0.05  # about k / n
    for e in (small, isotropic):  # E|e|^2 = sigma^2 whatever alpha
        assert (e ** 2).sum(axis=1).mean() == pytest.approx(0.25, rel=0.1)


def test_parallel_gradients_span_one_direction():
    g = np.random.default_rng(1).standard_normal(N)
    assert orthonormal_basis([g, 2 * g]).shape == (N, 1)


def asked_pair(alpha: float):
    """A PDE state after one (fake-scored) generation with two gradients, and the children that
    the guided and the plain PDE ask draw from the same stream."""
    config = pde.PDEConfig(population=8)
    rng = np.random.default_rng(5)
    state = pde.init(config)
    X = pde.ask(rng, state)
    state = pde.tell(state, X, pde.Scores(rng.uniform(0, 1, 8), np.ones(8, bool)))
    gradients = tuple(g / np.linalg.norm(g) for g in rng.standard_normal((2, N)))
    method = Guided(config, GuidedConfig(alpha=alpha, sigma=0.5, k=2))
    guided = method.ask(np.random.default_rng(9), GuidedState(state, gradients))
    plain = pde.ask(np.random.default_rng(9), state)
    return guided, plain, orthonormal_basis(gradients)


def test_guided_children_move_only_their_active_weights_mostly_along_the_gradients():
    guided, plain, Q = asked_pair(alpha=0.01)
    assert len(guided) == len(plain) > 0 and (guided.rho == plain.rho).all()
    assert (guided.parent_ids == plain.parent_ids).all()
    delta = flat_weights(guided.w_ih, guided.w_ho).astype(np.float64) - flat_weights(plain.w_ih, plain.w_ho)
    mask = active_mask(plain.rho)
    assert (delta[mask == 0] == 0).all() and (np.abs(delta[mask == 1]) > 0).mean() > 0.99
    for k in range(len(delta)):  # the masked noise lies in the span of the masked gradients
        Qk = np.linalg.qr(Q * mask[k][:, None])[0]
        assert subspace_share(delta[k:k + 1], Qk)[0] > 0.9


def test_with_alpha_one_the_noise_ignores_the_gradients():
    guided, plain, Q = asked_pair(alpha=1.0)
    delta = flat_weights(guided.w_ih, guided.w_ho).astype(np.float64) - flat_weights(plain.w_ih, plain.w_ho)
    assert np.median(subspace_share(delta, Q)) < 0.1


def test_a_generation_takes_one_tape_gradient_at_the_farthest_child_and_charges_it():
    method = Guided(pde.PDEConfig(population=6), GuidedConfig(horizon=10))
    evaluator = Evaluator(steps=25)
    final = run(method, evaluator, MaxGenerations(2), seed=2)
    cost = method.gradient_cost(25)
    assert (cost.forward_steps, cost.differentiated_steps) == (10, 20)  # windows at steps 0 and 10
    assert final.spent.differentiated_steps == 2 * cost.differentiated_steps
    assert final.spent.forward_steps == final.evaluations * 25 + 2 * cost.forward_steps
    state = final.method_state
    assert state.taken == 2 and len(state.gradients) == 2
    assert all(np.linalg.norm(g) == pytest.approx(1.0) for g in state.gradients)
    first = [r for r in state.pde.records if r["generation"] == 0]
    best = max(range(6), key=lambda k: (first[k]["distance"], -k))  # argmax: the first of ties
    X0 = pde.ask(np.random.default_rng(2), pde.init(method.config))
    assert (state.gradients[0][active_mask(X0.rho[best:best + 1])[0] == 0] == 0).all()
    # the gradient is the farthest child's, and no other child's: each one's own normalised gradient
    simulator = method._gradient_simulator(Evaluator(steps=25))
    own = []
    for k in range(6):
        result = simulator(X0[[k]])
        g = np.nan_to_num(flat_weights(result.d_w_ih, result.d_w_ho)[0], nan=0.0, posinf=0.0, neginf=0.0)
        own.append(g / np.linalg.norm(g))
    assert [k for k in range(6) if np.array_equal(own[k], state.gradients[0])] == [best]


def test_bad_guided_settings_are_usage_errors():
    for bad in ({"alpha": 1.5}, {"sigma": 0.0}, {"k": 0}, {"horizon": 0}, {"every": 0}):
        with pytest.raises(UsageError):
            GuidedConfig(**bad)


def test_a_guided_run_resumed_from_a_checkpoint_ends_bitwise_the_same():
    import pickle

    config, guided = pde.PDEConfig(population=6), GuidedConfig(horizon=10, sigma=1.0)
    saved = []
    whole = run(Guided(config, guided), Evaluator(steps=20), MaxGenerations(3), 3,
                checkpoint=lambda s: saved.append(pickle.dumps(s)))
    resumed = run(Guided(config, guided), Evaluator(steps=20), MaxGenerations(3), 3, resume=pickle.loads(saved[0]))
    assert resumed.method_state.pde.records == whole.method_state.pde.records
    assert np.array_equal(resumed.method_state.pde.X.w_ih, whole.method_state.pde.X.w_ih)
