"""Tape gradients of the distance: agreement with central differences, shapes, masking, the CLI."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.grad import tape
from sandbox.sim.config import SimConfig
from sandbox.genome import Genomes, save_genome
from sandbox.sim.rollout import rollout

FREE = SimConfig(ground=False)  # no contact: the rollout is smooth


def genome(seed=1, scale=0.1, hidden=15):
    return tape.small_weights(Genomes.random(np.random.default_rng(seed), 1, hidden), scale)


def test_tape_gradient_agrees_with_central_differences_on_a_smooth_short_horizon():
    check = tape.check_grad(genome(), steps=30, sim=FREE, entries=8)
    assert check["relative_error"] < 0.05 and check["cosine"] > 0.99
    assert all(abs(e["tape"] - e["fd"]) < 0.05 * max(abs(r["fd"]) for r in check["entries"]) for e in check["entries"])


def test_gradient_is_of_the_distance_rollout_reports():
    g = genome(seed=2, scale=1.0)
    result = tape.distance_grad(g, steps=25)
    assert result.distance[0] == pytest.approx(rollout(g, steps=25, record=False).distance, abs=1e-6)


def test_gradient_has_the_genome_shape_and_zero_for_switched_off_units():
    g = genome(seed=3, scale=0.3, hidden=9)
    g = g.replace(rho=np.where(np.arange(9) < 3, 0, g.rho))
    result = tape.distance_grad(g, steps=20, sim=FREE)
    assert result.d_w_ih.shape == (1, 13, 9) and result.d_w_ho.shape == (1, 10, 8)
    assert np.all(result.d_w_ih[0, :, :3] == 0) and np.all(result.d_w_ho[0, :3] == 0)
    assert np.abs(result.d_w_ih[0, :, 3:]).sum() > 0 and np.abs(result.d_w_ho[0, 9]).sum() > 0


def test_windows_are_differentiated_from_their_own_start_state():
    g = genome(seed=4, scale=1.0)
    whole = tape.distance_grad(g, steps=40, horizon=None)
    windowed = tape.distance_grad(g, steps=40, horizon=20)
    assert tape.window_starts(40, 20) == [0, 20]
    assert windowed.differentiated_steps == 40 and windowed.forward_steps == 20
    first = tape.distance_grad(g, steps=20)  # window 0 is the first 20 steps from reset
    assert windowed.distance[0] >= first.distance[0] - 1e-6
    assert np.isfinite(whole.distance).all()


def test_grad_command_prints_json_and_bad_input_is_one_line(tmp_path, capsys):
    path = tmp_path / "g.npz"
    save_genome(path, genome(seed=5))
    assert cli.main(["grad", "--genome", str(path), "--steps", "20", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert np.array(report["d_w_ih"]).shape == (13, 15) and report["smoothed"] is False
    assert cli.main(["grad", "--genome", str(tmp_path / "missing.npz")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not found" in err
    assert cli.main(["grad", "--genome", str(path), "--steps", "0"]) == 2
