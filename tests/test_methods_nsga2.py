"""NSGA-II from pymoo on the paper's genome: encoding, pymoo's front, determinism, checkpoints."""

import pickle

import numpy as np
import pytest

from sandbox.evolution.methods import pde
from sandbox.evolution.driver import Evaluator, run
from sandbox.errors import UsageError
from sandbox.genome import Genomes
from sandbox.evolution.methods.nsga2 import NSGA2, NSGA2Config, decode, encode, initial_variables
from sandbox.evolution.pareto import non_dominated
from sandbox.evolution.termination import MaxGenerations


def walk(X):
    """A fake evaluator: 'distance' rises with the first sensor's weights; about 7 % invalid."""
    distance = np.tanh(X.w_ih[:, 0, :].astype(np.float64).sum(axis=1) / 5) + 1
    valid = X.w_ih[:, 1, 0] > -1.5
    return pde.Scores(distance, valid)


FAKE = Evaluator(steps=10, evaluate=walk)


def test_the_encoding_round_trips_and_switches_turn_on_at_one_half():
    X = Genomes.random(np.random.default_rng(0), 4)
    switches = np.where(X.rho == 1, 0.75, 0.25)
    switches[0, :3] = (0.5, np.nextafter(0.5, 0), 1.0)
    x = encode(X, switches)
    assert x.shape == (4, 13 * 15 + 16 * 8 + 15)
    Y = decode(x, 15)
    assert (Y.w_ih == X.w_ih).all() and (Y.w_ho == X.w_ho).all()
    assert list(Y.rho[0, :3]) == [1, 0, 1] and (Y.rho[1:] == X.rho[1:]).all()


def test_the_first_population_is_the_papers_initial_distribution():
    x = initial_variables(np.random.default_rng(1), 400, 15, bound=10.0)
    X = decode(x, 15)
    weights = np.concatenate([X.w_ih.reshape(400, -1), X.w_ho.reshape(400, -1)], axis=1)
    assert weights.std() == pytest.approx(1.0, abs=0.02) and abs(weights.mean()) < 0.02
    assert X.hidden_units.mean() == pytest.approx(7.5, abs=0.2)


def test_nsga2_runs_through_pymoo_and_its_front_is_non_dominated():
    from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2

    method = NSGA2(12)
    final = run(method, FAKE, MaxGenerations(8), seed=3)
    algorithm = final.method_state.algorithm
    assert isinstance(algorithm, PymooNSGA2) and algorithm.n_iter == 9 and final.evaluations == 8 * 12
    F = method.objectives(final.method_state)
    X = method.controllers(final.method_state)
    scores = walk(X)  # pymoo's F is our score of the decoded genomes
    assert np.array_equal(F[:, 0], -np.where(scores.valid, scores.distance, 0.0))
    assert np.array_equal(F[:, 1], X.hidden_units)
    rank0 = algorithm.pop.get("rank") == 0
    assert np.array_equal(rank0, non_dominated(F)) and rank0.any()
    assert not np.any(non_dominated(algorithm.opt.get("F")) == 0)
    first, last = final.history[0], final.history[-1]
    assert last["hypervolume"] > first["hypervolume"]  # selection works on our objectives


def test_the_same_seed_gives_the_same_front_and_another_seed_another():
    fronts = [NSGA2(10).objectives(run(NSGA2(10), FAKE, MaxGenerations(4), seed=s).method_state) for s in (4, 4, 5)]
    assert np.array_equal(fronts[0], fronts[1]) and not np.array_equal(fronts[0], fronts[2])


def test_a_pickled_checkpoint_resumes_to_the_same_result_bit_for_bit():
    saved = []
    whole = run(NSGA2(10), FAKE, MaxGenerations(5), 6, checkpoint=lambda s: saved.append(pickle.dumps(s)))
    for blob in saved[:-1]:
        resumed = run(NSGA2(10), FAKE, MaxGenerations(5), 6, resume=pickle.loads(blob))
        assert [h["hypervolume"] for h in resumed.history] == [h["hypervolume"] for h in whole.history]
        assert np.array_equal(resumed.method_state.algorithm.pop.get("X"), whole.method_state.algorithm.pop.get("X"))


def test_ask_leaves_the_state_unchanged():
    method = NSGA2(8)
    state = run(method, FAKE, MaxGenerations(2), 0).method_state
    rng = np.random.default_rng(0)
    first, second = method.ask(rng, state), method.ask(rng, state)
    assert (first.w_ih == second.w_ih).all()


def test_the_real_simulator_scores_nsga2s_genomes():
    method = NSGA2(6)
    final = run(method, Evaluator(steps=20), MaxGenerations(2), seed=0)
    X = method.controllers(final.method_state)
    scores = Evaluator(steps=20)(X)
    assert np.array_equal(-method.objectives(final.method_state)[:, 0], np.where(scores.valid, scores.distance, 0))


def test_bad_nsga2_settings_are_usage_errors():
    for bad in ({"weight_bound": 0.0}, {"crossover_eta": -1.0}, {"crossover_prob": 2.0}):
        with pytest.raises(UsageError):
            NSGA2Config(**bad)
    with pytest.raises(UsageError):
        NSGA2(1)
