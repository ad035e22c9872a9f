"""PDE on the real simulator at tiny sizes: progress, exact re-evaluation, determinism, batch invariance."""

import dataclasses
import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.evolution.methods import pde
from sandbox.sim.config import SimConfig
from sandbox.evolution.evolve import EvolveConfig, evolve
from sandbox.genome import Genomes, load_genome
from sandbox.sim.rollout import evaluate_genomes

STEPS = 60  # 1 s of simulated time: enough for gaits to differ, a fraction of a second per batch
# at this size the front beat the initial best for each of seeds 0..9 (checked when written)
TINY = EvolveConfig(settings=pde.PDEConfig(population=10), generations=6, seed=0, steps=STEPS)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("evolve") / "run"
    return evolve(TINY, out_dir=out)


def without_wall_clock(run: dict) -> dict:
    return {k: v for k, v in run.items() if k != "wall_seconds"}


def test_front_best_beats_the_best_of_the_initial_population(tiny_run):
    initial = [r["distance"] for r in tiny_run.state.records if r["generation"] == 0]
    front_best = max(m["distance"] for m in tiny_run.run["front"])
    assert len(initial) == TINY.settings.population
    assert front_best > max(initial)


def test_run_json_records_the_simulator_settings(tiny_run):
    config = json.loads((tiny_run.out_dir / "run.json").read_text())["config"]
    assert SimConfig.from_dict(config["sim"]) == SimConfig()
    assert config["steps"] == STEPS


def test_front_genomes_re_evaluate_bit_for_bit_in_a_batch(tiny_run):
    run = json.loads((tiny_run.out_dir / "run.json").read_text())
    sim = SimConfig.from_dict(run["config"]["sim"])
    genomes = Genomes.concatenate([load_genome(tiny_run.out_dir / m["genome"]) for m in run["front"]])
    scores = evaluate_genomes(genomes, steps=run["config"]["steps"], sim=sim)
    assert [float(d) for d in scores.distance] == [m["distance"] for m in run["front"]]


def test_front_genomes_re_evaluate_bit_for_bit_through_sandbox_rollout(tiny_run, capsys):
    for member in tiny_run.run["front"]:
        argv = ["rollout", "--genome", str(tiny_run.out_dir / member["genome"]), "--steps", str(STEPS), "--json"]
        assert cli.main(argv) == 0
        assert json.loads(capsys.readouterr().out)["distance"] == member["distance"]


def test_same_seed_same_run_json_apart_from_wall_clock(tiny_run, tmp_path):
    again = evolve(TINY, out_dir=tmp_path / "again")
    first = json.loads((tiny_run.out_dir / "run.json").read_text())
    second = json.loads((again.out_dir / "run.json").read_text())
    assert without_wall_clock(first) == without_wall_clock(second)
    assert (tiny_run.out_dir / "evaluations.csv").read_text() == (again.out_dir / "evaluations.csv").read_text()


def test_threads_change_the_speed_never_the_run(tiny_run):
    threaded = evolve(dataclasses.replace(TINY, threads=2)).run
    assert threaded["front"] == tiny_run.run["front"] and threaded["history"] == tiny_run.run["history"]


def test_a_genomes_distance_alone_equals_its_distance_in_any_batch():
    genomes = Genomes.random(np.random.default_rng(11), 7)
    batch = evaluate_genomes(genomes, steps=STEPS).distance
    threaded = evaluate_genomes(genomes, steps=STEPS, threads=2).distance
    reversed_batch = evaluate_genomes(genomes[::-1], steps=STEPS).distance[::-1]
    alone = [evaluate_genomes(genomes[k], steps=STEPS).distance[0] for k in range(len(genomes))]
    assert list(batch) == list(threaded) == list(reversed_batch) == alone
    assert len(set(alone)) == len(alone)  # distinct gaits, so the comparison means something


def test_cli_sim_options_reach_run_json_and_re_evaluate(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["evolve", "--population", "5", "--generations", "2", "--steps", "40", "--friction", "5",
            "--gravity", "mars", "--mass-scale", "torso=2", "--threads", "2", "--out", str(out), "--json"]
    assert cli.main(argv) == 0
    capsys.readouterr()
    run = json.loads((out / "run.json").read_text())
    sim = SimConfig.from_dict(run["config"]["sim"])
    assert (sim.friction, sim.gravity, sim.mass_scale) == (5.0, 3.71, (("torso", 2.0),))
    member = run["front"][0]
    argv = ["rollout", "--genome", str(out / member["genome"]), "--steps", "40", "--friction", "5",
            "--gravity", "mars", "--mass-scale", "torso=2", "--json"]
    assert cli.main(argv) == 0
    assert json.loads(capsys.readouterr().out)["distance"] == member["distance"]
