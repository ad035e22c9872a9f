"""Fine-tuning: a small step improves the short-horizon distance; the torch wrapper; the CLI."""

import json

import numpy as np
import pytest
import torch

from sandbox import cli
from sandbox.grad import tape
from sandbox.sim.config import ORIGINAL_READINGS, SimConfig
from sandbox.grad.finetune import FinetuneConfig, finetune, planned_cost
from sandbox.genome import Genomes, load_genome, save_genome
from sandbox.sim.rollout import evaluate_genomes
from sandbox.grad.torch_bridge import TorchRollout


# where these genomes' gradients explode: the original readings on the semi-implicit physics they were found on
ORIGINAL = SimConfig(integrator="semi_implicit").replace(**dict(ORIGINAL_READINGS))
ORIGINAL_OPTIONS = ["--touch", "contact", "--hidden-activation", "logistic", "--integrator", "semi_implicit"]

def random_genome(seed=3):
    return Genomes.random(np.random.default_rng(seed), 1)


@pytest.mark.slow
def test_a_small_learning_rate_improves_the_short_horizon_distance_of_a_random_genome():
    g = tape.small_weights(random_genome(), 0.3)
    config = FinetuneConfig(iterations=5, horizon=None, steps=30, lr=0.01, clip=None, keep_best=False)
    result = finetune(g, config, SimConfig(ground=False))
    assert result.after[0] > result.before[0]
    assert result.objective.shape == result.grad_norms.shape == (5, 1)
    assert np.all(result.genomes.rho == g.rho)


def test_switched_off_units_keep_their_weights():
    g = random_genome(4)
    g = g.replace(rho=np.where(np.arange(g.hidden_max) < 5, 0, g.rho))
    result = finetune(g, FinetuneConfig(iterations=2, horizon=20, steps=40, lr=0.05, keep_best=False))
    assert np.array_equal(result.genomes.w_ih[0, :, :5], g.w_ih[0, :, :5])
    assert np.array_equal(result.genomes.w_ho[0, :5], g.w_ho[0, :5])
    assert result.differentiated_steps == 2 * 40 and result.forward_steps == 2 * 20 + 2 * 40


def test_torch_rollout_backward_matches_the_tape_gradient_scaled_by_grad_output():
    g = tape.small_weights(random_genome(5), 0.3)
    module = TorchRollout(g.rho, steps=20, sim=SimConfig(ground=False))
    w_ih = torch.tensor(g.w_ih, requires_grad=True)
    w_ho = torch.tensor(g.w_ho, requires_grad=True)
    (3.0 * module(w_ih, w_ho).sum()).backward()
    reference = tape.distance_grad(g, steps=20, sim=SimConfig(ground=False))
    np.testing.assert_allclose(w_ih.grad.numpy(), 3.0 * reference.d_w_ih, rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(w_ho.grad.numpy(), 3.0 * reference.d_w_ho, rtol=1e-5, atol=1e-7)


def test_finetune_command_writes_the_genome_and_reports_before_after(tmp_path, capsys):
    src, dst = tmp_path / "g.npz", tmp_path / "g2.npz"
    save_genome(src, random_genome(6))
    assert cli.main(["finetune", "--genome", str(src), "--iterations", "2", "--horizon", "10", "--steps", "30",
                     "--out", str(dst), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert len(report["grad_norms"]) == 2 and {"before", "after"} <= set(report)
    assert load_genome(dst).w_ih.shape == (1, 13, 15)
    # keep-best, checked through the results: the written genome re-simulates to max(before, after)
    written = float(evaluate_genomes(load_genome(dst), steps=30).distance[0])
    assert written == max(report["before"], report["after"])
    assert report["kept_tuned"] == (report["after"] >= report["before"])
    if not report["kept_tuned"]:
        np.testing.assert_array_equal(load_genome(dst).w_ih, load_genome(src).w_ih)
    assert cli.main(["finetune", "--genome", str(src), "--out", str(tmp_path / "x.txt")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert cli.main(["finetune", "--genome", str(src), "--lr", "-1", "--out", str(dst)]) == 2


def strict_json(text: str):
    """json.loads that rejects NaN and Infinity, as strict parsers do."""
    def reject(name):
        raise ValueError(f"bare {name} in JSON")
    return json.loads(text, parse_constant=reject)


def exploding_genomes():
    """Random genomes x 0.1 over 200 steps at the original readings (ORIGINAL): #0 has a gradient
    norm of 1e20 (its float32 square overflows), #1 a non-finite gradient (docs/studies/nan-gradient.md)."""
    return tape.small_weights(Genomes.random(np.random.default_rng(0), 6), 0.1)[[1, 4]]


def test_a_non_finite_gradient_stops_that_genomes_tuning_and_a_huge_finite_one_still_steps():
    X = exploding_genomes()
    config = FinetuneConfig(iterations=2, horizon=None, steps=200, lr=0.02, clip=1.0, keep_best=False)
    result = finetune(X, config, ORIGINAL)
    assert list(result.stopped_at) == [-1, 0]
    assert np.array_equal(result.genomes.w_ih[1], X.w_ih[1]) and np.array_equal(result.genomes.w_ho[1], X.w_ho[1])
    assert np.isnan(result.grad_norms[:, 1]).all() and result.summary()["stopped_at"] == [None, 0]
    assert 1e19 < result.grad_norms[0, 0] < np.inf  # reported in float64, and clipped to a real step:
    assert not np.array_equal(result.genomes.w_ih[0], X.w_ih[0])


def test_finetune_takes_an_estimator_setting():
    from sandbox.grad.estimators import EstimatorConfig

    g = tape.small_weights(random_genome(), 0.3)
    config = FinetuneConfig(iterations=5, horizon=None, steps=30, lr=0.01, clip=None, keep_best=False,
                            estimator=EstimatorConfig("zeroth", samples=64, sigma=0.01), seed=1)
    result = finetune(g, config, SimConfig(ground=False))
    assert result.after[0] > result.before[0]
    assert result.differentiated_steps == 0 and result.forward_steps == 5 * 2 * 64 * 30 + 2 * 30
    assert planned_cost(config, 1) == (result.forward_steps - 30, 0)  # planned: `before` given
    again = finetune(g, config, SimConfig(ground=False))
    assert np.array_equal(again.genomes.w_ih, result.genomes.w_ih)


def test_commands_print_strict_json_with_null_for_non_finite_values(tmp_path, capsys):
    path = tmp_path / "g.npz"
    save_genome(path, exploding_genomes(), index=1)
    assert cli.main(["grad", "--genome", str(path), "--steps", "200", *ORIGINAL_OPTIONS, "--json"]) == 0
    report = strict_json(capsys.readouterr().out)
    assert report["finite"] is False and report["grad_norm"] is None and "null" in report["null_means"]
    assert cli.main(["finetune", "--genome", str(path), "--iterations", "2", "--horizon", "0", "--steps", "200",
                     *ORIGINAL_OPTIONS, "--out", str(tmp_path / "t.npz"), "--json"]) == 0
    report = strict_json(capsys.readouterr().out)
    assert report["non_finite_gradient"] is True and report["stopped_at"] == 0 and report["grad_norms"] == [None, None]
