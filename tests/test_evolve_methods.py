"""`sandbox evolve --method NAME`: any method of the registry into an ordinary run directory, its
settings as options; an option the method does not take is refused before anything is written."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.evolution.evolve import evolve, evolve_config
from sandbox.genome import load_genome
from sandbox.sim.rollout import evaluate_genomes

SMALL = ["--population", "4", "--generations", "3", "--steps", "20"]


def test_random_search_writes_its_archive_as_the_front(tmp_path):
    assert cli.main(["evolve", "--method", "random_search", *SMALL, "--out", str(tmp_path / "run")]) == 0
    run = json.loads((tmp_path / "run" / "run.json").read_text())
    assert run["config"]["method"] == "random_search" and "pde" not in run["config"]
    assert run["config"]["random_search"] == {"population": 4, "hidden_max": 15, "generations": 3, "seed": 0,
                                               "connectivity": "layered", "init_scale": 1.0, "clock_inputs": "off"}
    assert run["evaluations"] == 12 and not (tmp_path / "run" / "evaluations.csv").exists()  # no PDE records
    for member in run["front"]:  # each front genome walks its recorded distance
        genome = load_genome(tmp_path / "run" / member["genome"])
        assert evaluate_genomes(genome, steps=20).distance[0] == member["distance"]


def test_a_hybrid_run_is_the_driver_run_of_its_method(tmp_path):
    config = evolve_config("lamarckian", {"population": 4, "tune_count": 1, "iterations": 1, "horizon": 10},
                           generations=2, seed=3, steps=20)
    result = evolve(config, out_dir=tmp_path / "run")
    run = json.loads((tmp_path / "run" / "run.json").read_text())
    assert run["config"]["lamarckian"]["tune_count"] == 1 and run["config"]["lamarckian"]["seed"] == 3
    assert result.state.tuned == 1  # tune_count 1 in generation 0 only (every: 5)
    ids = [int(line.split(",")[1]) for line in (tmp_path / "run" / "evaluations.csv").read_text().splitlines()[1:]]
    assert len(ids) == run["evaluations"]
    assert np.array_equal(result.population.ids, result.state.pde.ids)


@pytest.mark.parametrize("args, message", [
    (["--lr", "0.1"], "pde has no setting 'lr'"),
    (["--method", "nsga2", "--crossover", "0.5"], "nsga2 has no setting 'crossover'"),
    (["--method", "guided", "--guided-alpha", "2"], "guided alpha must be in"),
])
def test_an_option_the_method_does_not_take_is_a_one_line_error(tmp_path, capsys, args, message):
    assert cli.main(["evolve", *args, "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and not (tmp_path / "run").exists()
