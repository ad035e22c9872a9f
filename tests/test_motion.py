"""Sustained motion (sandbox.sim.motion) and the objectives that pay for a gait (sandbox.sim.objectives)."""

import json

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.genome import Genomes, load_genome
from sandbox.sim.config import ORIGINAL_READINGS, SimConfig
from sandbox.sim.motion import STILL_MOVING_M, measure_motion
from sandbox.sim.objectives import Objective
from sandbox.sim.rollout import evaluate_genomes
from sandbox.sim.simulator import Controller, Simulator

CHAMPION = "assets/champion.npz"


def test_the_champion_still_moves_and_random_genomes_at_the_original_readings_do_not():
    """The shipped champion walks through steps 4000-5000; none of a random batch at the original
    readings does (they lunge and stop: 0 of 300 in docs/studies/readings.md's screen)."""
    champion = measure_motion(load_genome(CHAMPION), threads=2)
    assert champion.still_moving[0] and champion.last_fifth[0] > 10 * STILL_MOVING_M
    assert champion.distance_5000[0] > 3 * champion.distance_500[0]  # it walks on, not only at first
    original = SimConfig().replace(**dict(ORIGINAL_READINGS))
    motion = measure_motion(Genomes.random(np.random.default_rng(0), 12), sim=original, threads=2)
    assert not motion.still_moving.any()
    assert (motion.last_fifth < STILL_MOVING_M).all()
    assert (motion.distance_500 > 0).all()  # they did move at first: a push, not nothing


def test_the_500_step_distance_is_the_papers_fitness_bit_for_bit():
    genomes = Genomes.random(np.random.default_rng(3), 9)
    motion = measure_motion(genomes, threads=2)
    assert np.array_equal(motion.distance_500, evaluate_genomes(genomes, steps=500, threads=2).distance)
    assert np.array_equal(motion.distance_5000, evaluate_genomes(genomes, steps=5000).distance)


def test_a_non_finite_genome_is_invalid_and_not_moving():
    genomes = Genomes.random(np.random.default_rng(1), 2)
    w_ih = genomes.w_ih.copy()
    w_ih[1, 0, 0] = np.nan
    genomes = genomes.replace(w_ih=w_ih)
    motion = measure_motion(genomes)
    assert motion.valid.tolist() == [True, False]
    assert motion.distance_5000[1] == motion.last_fifth[1] == 0.0 and not motion.still_moving[1]


def test_checkpoints_change_no_result_and_give_each_step_its_own_distance():
    genomes = Genomes.random(np.random.default_rng(2), 4)
    plain = Simulator(SimConfig(), 4, 300)
    checked = Simulator(plain.config, 4, 300, checkpoints=(7, 100, 300))
    a = plain.run(Controller.network(genomes))
    b = checked.run(Controller.network(genomes), threads=2)
    assert np.array_equal(a.distance, b.distance) and np.array_equal(a.final_torso, b.final_torso)
    assert np.array_equal(checked.checkpoint_distance[:, 1], evaluate_genomes(genomes, steps=100).distance)
    assert np.array_equal(checked.checkpoint_torso[:, 2], b.final_torso)
    with pytest.raises(ValueError):
        Simulator(plain.config, 1, 10, checkpoints=(11,))


# A synthetic torso path: 10 steps, moving 1 m per step along x for steps 0-6, then standing.
PATH_STEPS = 10
X = np.minimum(np.arange(PATH_STEPS + 1), 6).astype(float)


def sampled(objective: Objective) -> np.ndarray:
    steps = objective.path_steps(PATH_STEPS)
    return np.stack([X[list(steps)], np.zeros(len(steps))], axis=-1)[None]


@pytest.mark.parametrize("spec, expected", [
    ("distance", 6.0),
    ("last_window:5", 1.0),  # p(10) - p(5) = 6 - 5
    ("last_window:3", 0.0),  # stopped by step 7
    # windows of 2 steps: d = 2, 2, 2, 0, 0; w_k = k / 15; 5 * (2 + 4 + 6) / 15 = 4
    ("weighted_windows:5", 4.0),
    ("min_windows:5", 0.0),  # it stops in the last windows
    ("min_windows:2", 2.0),  # windows 0-5 and 5-10: d = 5, 1; 2 * 1
    # windows 0-3, 3-6, 6-10: d = 3, 3, 0; w = 1/6, 2/6, 3/6; 3 * (3/6 + 6/6) = 4.5
    ("weighted_windows:3", 4.5),
])
def test_each_objective_formula_on_a_synthetic_path(spec, expected):
    objective = Objective.parse(spec)
    assert objective.score(sampled(objective))[0] == pytest.approx(expected)


def test_a_steady_walk_scores_its_distance_under_every_window_objective():
    steady = np.stack([np.linspace(0, 10, 11), np.zeros(11)], axis=-1)  # 1 m per step, 10 steps
    for spec in ("weighted_windows:5", "min_windows:5", "min_windows:10", "distance"):
        objective = Objective.parse(spec)
        assert objective.score(steady[list(objective.path_steps(10))][None])[0] == pytest.approx(10.0)


def test_objective_specs_parse_and_bad_ones_are_usage_errors():
    assert Objective.parse("last_window").spec == "last_window:100"
    assert Objective.parse("long_episode").episode_steps(500) == 2500
    assert Objective.parse("min_windows:4").path_steps(10) == (0, 2, 5, 7, 10)
    for bad in ("walking", "distance:3", "min_windows:1", "min_windows:x", "last_window:0"):
        with pytest.raises(UsageError):
            Objective.parse(bad)
    with pytest.raises(UsageError):
        Objective.parse("last_window:600").check(500)


def test_the_simulated_objectives_match_their_formulas_on_the_simulated_path():
    """evaluate_genomes' window objectives equal the formula applied to a recorded rollout's torso path,
    and long_episode is the distance of the longer episode bit for bit."""
    genomes = Genomes.random(np.random.default_rng(4), 3)
    sim = Simulator(SimConfig(), 3, 200, record=True)
    path = sim.run(Controller.network(genomes)).record["body_pos"][:, :, 0, :2]
    for spec in ("last_window:50", "weighted_windows:4", "min_windows:4"):
        objective = Objective.parse(spec)
        got = evaluate_genomes(genomes, steps=200, objective=objective).distance
        assert np.allclose(got, objective.score(path[:, list(objective.path_steps(200))]), atol=1e-6)
    long = evaluate_genomes(genomes, steps=200, objective=Objective.parse("long_episode:300")).distance
    assert np.array_equal(long, evaluate_genomes(genomes, steps=300).distance)


def test_evolve_records_each_front_members_motion_and_the_objective(tmp_path):
    from sandbox.evolution.methods import pde
    from sandbox.evolution.evolve import EvolveConfig, evolve

    config = EvolveConfig(settings=pde.PDEConfig(population=6), generations=2, seed=0, steps=40, motion="front",
                          objective="min_windows:4")
    result = evolve(config, out_dir=tmp_path / "run")
    run = json.loads((tmp_path / "run" / "run.json").read_text())
    assert run["config"]["objective"] == "min_windows:4"
    assert run["front"] and all({"distance_500", "distance_5000", "last_fifth", "still_moving"} <= set(m)
                                for m in run["front"])
    genomes = Genomes.concatenate([load_genome(tmp_path / "run" / m["genome"]) for m in run["front"]])
    motion = measure_motion(genomes)
    assert [m["last_fifth"] for m in run["front"]] == motion.last_fifth.tolist()
    assert result.run["history"][-1]["evaluations"] == run["evaluations"]


def test_long_episode_is_costed_at_its_own_length():
    from sandbox.evolution.methods import pde
    from sandbox.evolution.driver import run as drive
    from sandbox.evolution.evolve import EvolveConfig, build_method, simulator_evaluator
    from sandbox.evolution.termination import MaxGenerations

    config = EvolveConfig(settings=pde.PDEConfig(population=4), generations=1, seed=0, steps=20, objective="long_episode:60")
    evaluator, _ = simulator_evaluator(config)
    final = drive(build_method(config), evaluator, MaxGenerations(1), 0)
    assert final.spent.forward_steps == 4 * 60


@pytest.mark.parametrize("command", [["evolve"], ["compare", "--methods", "pde"]])
def test_a_bad_objective_is_a_one_line_error_and_nothing_is_written(tmp_path, capsys, command):
    from sandbox.cli import main

    assert main([*command, "--objective", "walking", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sandbox: error: ") and "unknown objective 'walking'" in err[0]
    assert not (tmp_path / "out").exists()


def test_compare_records_the_objective_and_each_cells_walker(tmp_path):
    from sandbox.studies.compare import compare, compare_config

    config = compare_config(("pde",), seeds=1, budget=1200, steps=20, objective="weighted_windows:4")
    summary = compare(config, tmp_path / "cmp")
    cell = json.loads((tmp_path / "cmp" / "cells" / "pde-0.json").read_text())
    assert {"best_distance_5000", "best_last_fifth", "best_still_moving"} <= set(cell)
    assert summary["settings"]["config"]["objective"] == "weighted_windows:4"
    assert summary["walkers"]["pde"]["measured"] == 1
    assert "| pde | " in (tmp_path / "cmp" / "compare.md").read_text().split("Sustained walkers", 1)[1]


def test_the_paper_walker_counts_mark_older_directories_as_not_measured():
    """A paper report over a sweep and runs written before the measurement: counts of 0 measured."""
    import pandas as pd

    from sandbox.studies.paper import markdown
    from sandbox.studies.paper.report import paper_walkers

    old_runs = {0: {"front": [{"distance": 1.0, "hidden_units": 2}]}}
    counts = paper_walkers({}, old_runs, pd.DataFrame({"quality": [1.0, 2.0]}))
    assert counts == {"typical_front": [0, 0, 0], "seeds": [0, 0, 1], "sweep": [0, 0, 2]}
    text = "\n".join(markdown.paper_walker_lines({"walkers": counts, "typical": {}}))
    assert text.count("not measured") == 3
