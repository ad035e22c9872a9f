"""The transfer_min objective (`sandbox.sim.transfer_min`): the smaller of the two engines' distances,
MuJoCo's creature-steps counted apart, and a one-line refusal where MuJoCo cannot run."""

import json
import sys

import numpy as np
import pytest

from sandbox.cli import main
from sandbox.errors import UsageError
from sandbox.evolution.driver import evaluator_for
from sandbox.genome import Genomes
from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.objectives import Objective
from sandbox.sim.rollout import evaluate_genomes

SIM = SimConfig(touch="force", hidden_activation="tanh")  # explicit, whatever the default readings
STEPS = 60


def test_transfer_min_scores_the_smaller_of_the_two_engines_distances_computed_apart():
    """Each engine's distance computed on its own (the batched sandbox, one MuJoCo rollout per genome);
    the objective's score (the evolution's evaluator of it) is their minimum, bit for bit, at one
    thread or two. The genomes are such that each engine is the smaller one for some of them, so
    neither distance alone passes; a genome with a non-finite weight scores 0 in both, unsimulated."""
    X = Genomes.random(np.random.default_rng(1), 6)
    sandbox = evaluate_genomes(X, STEPS, SIM).distance.astype(np.float64)
    mujoco = np.array([mujoco_engine.rollout(X[i], STEPS, SIM).distance for i in range(len(X))])
    assert (sandbox < mujoco).any() and (mujoco < sandbox).any()
    for threads in (1, 2):
        scores = evaluator_for(STEPS, SIM, threads, Objective.parse("transfer-min"))(X)
        np.testing.assert_array_equal(scores.distance, np.minimum(sandbox, mujoco))
        assert scores.valid.all()
    broken = Genomes.concatenate([X[:2], X[2:3].replace(w_ih=np.full_like(X.w_ih[2:3], np.nan)), X[3:]])
    scores = evaluator_for(STEPS, SIM, 1, Objective.parse("transfer-min"))(broken)
    np.testing.assert_array_equal(scores.distance, np.minimum(sandbox, mujoco) * (np.arange(6) != 2))
    assert list(scores.valid) == [True, True, False, True, True, True]
    with pytest.raises(ValueError, match="simulates in MuJoCo too"):  # the sandbox alone cannot score it
        evaluate_genomes(X, STEPS, SIM, objective=Objective.parse("transfer-min"))


def test_transfer_min_is_spelt_either_way_and_takes_no_parameter():
    assert Objective.parse("transfer-min") == Objective.parse("transfer_min")
    assert Objective.parse("transfer-min").spec == "transfer_min"
    assert Objective.parse("transfer_min").mujoco_steps(500) == 500 and Objective.parse("min_windows").mujoco_steps(500) == 0
    with pytest.raises(UsageError, match="takes no parameter"):
        Objective.parse("transfer_min:3")


def test_an_evolve_run_counts_mujoco_creature_steps_apart_from_the_sandboxs(tmp_path):
    """run.json's creature_steps: one MuJoCo episode per evaluation, as many as the sandbox's; a plain
    run records no such key (its run.json keeps its form)."""
    from sandbox.evolution.methods import pde
    from sandbox.evolution.evolve import EvolveConfig, evolve

    runs = {}
    for objective in ("transfer_min", "distance"):
        config = EvolveConfig(settings=pde.PDEConfig(population=4), generations=2, seed=0, steps=20, sim=SIM,
                              objective=objective)
        evolve(config, out_dir=tmp_path / objective)
        runs[objective] = json.loads((tmp_path / objective / "run.json").read_text())
    run = runs["transfer_min"]
    assert run["config"]["objective"] == "transfer_min"
    assert run["creature_steps"] == {"sandbox": run["evaluations"] * 20, "mujoco": run["evaluations"] * 20}
    assert "creature_steps" not in runs["distance"]


@pytest.mark.parametrize("command", [["evolve"], ["compare", "--methods", "pde"]])
def test_without_mujoco_transfer_min_is_a_one_line_error_and_nothing_is_written(tmp_path, capsys, monkeypatch,
                                                                                command):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # `import mujoco` raises ImportError
    assert main([*command, "--objective", "transfer-min", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sandbox: error: objective transfer_min needs MuJoCo")
    assert "pip install 'sandbox[mujoco]'" in err[0]
    assert not (tmp_path / "out").exists()


def test_without_mujoco_a_sweep_grid_of_transfer_min_is_refused_before_any_cell(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    grid = tmp_path / "grid.toml"
    grid.write_text('seeds = 1\n[grid]\nobjective = ["transfer_min"]\nsteps = [20]\n')
    assert main(["sweep", "--grid", str(grid), "--out", str(tmp_path / "out")]) == 2
    assert "needs MuJoCo" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_transfer_min_in_a_world_mujoco_cannot_rebuild_is_refused():
    from sandbox.evolution.evolve import EvolveConfig
    from sandbox.studies.compare import compare_config

    stiff = SimConfig(contact_stiffness=1000.0)
    with pytest.raises(UsageError, match="cannot reproduce"):
        EvolveConfig(objective="transfer_min", sim=stiff)
    with pytest.raises(UsageError, match="cannot reproduce"):
        compare_config(("pde",), objective="transfer_min", sim=stiff)
    EvolveConfig(objective="min_windows", sim=stiff)  # the sandbox's own objectives take any world


def test_transfer_min_over_a_set_of_worlds_is_refused_by_the_evaluator_too():
    """The API path (evaluator_for), not only the commands' configs, names the one check."""
    from sandbox.errors import UsageError
    from sandbox.evolution.driver import evaluator_for
    from sandbox.sim.config import SimConfig
    from sandbox.sim.objectives import Objective

    with pytest.raises(UsageError, match="cannot be combined with --worlds"):
        evaluator_for(500, SimConfig(), 1, Objective.parse("transfer-min"), worlds=[SimConfig(), SimConfig(gravity=1.0)])
