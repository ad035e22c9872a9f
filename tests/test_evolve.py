"""A whole PDE run with a cheap fake evaluator: run directory, determinism, atomicity, the CLI."""

import csv
import dataclasses
import json
import os

import numpy as np
import pytest

from sandbox import cli
from sandbox.evolution import evolve as evolve_module
from sandbox.evolution import results as results_module
from sandbox.evolution.methods import METHODS, pde
from sandbox.errors import UsageError
from sandbox.evolution.evolve import EvolveConfig, evolve
from sandbox.genome import load_genome
from sandbox.evolution.pareto import dominates, non_dominated

TINY = EvolveConfig(settings=pde.PDEConfig(population=8), generations=5, seed=1)


class FakeEvaluator:
    """Deterministic 'distance' that rewards hidden units, so the front holds a trade-off."""

    def __init__(self, interrupt_at=None):
        self.calls, self.interrupt_at = 0, interrupt_at

    def __call__(self, X):
        self.calls += 1
        if self.calls == self.interrupt_at:
            raise KeyboardInterrupt
        w = X.w_ho.astype(np.float64)
        distance = np.tanh(w[:, -1, :]).sum(axis=1) + 0.2 * X.hidden_units
        valid = X.w_ih[:, 0, 0] < 1.5  # a few creatures 'blow up'
        return pde.Scores(np.where(valid, distance, 0.0), valid)


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_run_directory_holds_run_json_genomes_and_one_csv_row_per_simulation(tmp_path):
    result = evolve(TINY, FakeEvaluator(), out_dir=tmp_path / "run")
    run = json.loads((tmp_path / "run" / "run.json").read_text())
    assert set(run) == {"config", "front", "history", "evaluations", "wall_seconds", "versions"}
    assert run["config"]["pde"]["population"] == 8 and run["config"]["steps"] == 500
    assert set(run["versions"]) == {"package", "warp", "numpy", "python"}
    assert [h["generation"] for h in run["history"]] == list(range(5))
    rows = read_csv(tmp_path / "run" / "evaluations.csv")
    assert list(rows[0]) == list(evolve_module.CSV_FIELDS)
    assert len(rows) == run["evaluations"] == len({r["id"] for r in rows}) == run["history"][-1]["evaluations"]
    seen = set()
    for row in rows:  # every child's three distinct parents were evaluated before it
        parents = row["parent_ids"].split()
        assert (len(parents), len(set(parents))) == ((0, 0) if row["generation"] == "0" else (3, 3))
        assert set(parents) <= seen
        seen.add(row["id"])
    assert len(list((tmp_path / "run" / "genomes").glob("*.npz"))) == 8 == len(result.state.X)


def test_front_is_sorted_non_dominated_and_re_evaluates_exactly(tmp_path):
    result = evolve(TINY, FakeEvaluator(), out_dir=tmp_path / "run")
    front = result.run["front"]
    # the front is the final population's non-dominated set, found pairwise (not by front_mask)
    state = result.state
    F_all = np.column_stack([-state.distance, state.X.hidden_units])
    pairwise = [i for i in range(len(F_all)) if not any(dominates(F_all[j], F_all[i]) for j in range(len(F_all)))]
    assert {m["id"] for m in front} == {int(state.ids[i]) for i in pairwise}
    assert [m["hidden_units"] for m in front] == sorted(m["hidden_units"] for m in front)
    F = np.array([[-m["distance"], m["hidden_units"]] for m in front])
    assert np.all(non_dominated(F))
    for member in front:
        genome = load_genome(tmp_path / "run" / member["genome"])
        assert genome.hidden_units[0] == member["hidden_units"]
        assert FakeEvaluator()(genome).distance[0] == member["distance"]  # bit for bit through the file


def test_best_distance_and_hypervolume_never_decrease():
    history = evolve(EvolveConfig(settings=pde.PDEConfig(population=10), generations=12), FakeEvaluator()).run["history"]
    best = [h["best_distance"] for h in history]
    volume = [h["hypervolume"] for h in history]
    assert best == sorted(best) and volume == sorted(volume)
    assert best[-1] > best[0]  # selection plus variation does find something better


def test_population_restored_and_only_children_simulated():
    sizes = []

    def evaluator(X):
        sizes.append(len(X))
        return FakeEvaluator()(X)

    result = evolve(EvolveConfig(settings=pde.PDEConfig(population=9), generations=6), evaluator)
    assert len(result.state.X) == 9 and sizes[0] == 9 and all(s <= 6 for s in sizes[1:])
    assert result.run["evaluations"] == sum(sizes)


def test_same_seed_same_run_apart_from_wall_clock(tmp_path):
    a = evolve(TINY, FakeEvaluator(), out_dir=tmp_path / "a")
    b = evolve(TINY, FakeEvaluator(), out_dir=tmp_path / "b")
    load = lambda d: {k: v for k, v in json.loads((d / "run.json").read_text()).items() if k != "wall_seconds"}
    assert load(a.out_dir) == load(b.out_dir)
    assert (a.out_dir / "evaluations.csv").read_text() == (b.out_dir / "evaluations.csv").read_text()
    for path in (a.out_dir / "genomes").iterdir():
        ga, gb = load_genome(path), load_genome(b.out_dir / "genomes" / path.name)
        np.testing.assert_array_equal(ga.w_ih, gb.w_ih)
    other = evolve(dataclasses.replace(TINY, seed=2), FakeEvaluator()).run
    assert other["front"] != a.run["front"]


class TickingClock:
    """time.perf_counter that advances one second per reading, so wall times are exact."""

    def __init__(self):
        self.now = 1000.0

    def perf_counter(self):
        self.now += 1.0
        return self.now


def test_interrupted_run_leaves_no_directory_and_the_same_command_resumes_it(tmp_path, monkeypatch):
    """The resumed files equal the uninterrupted run's byte for byte, wall_seconds included: with a
    clock that ticks once per generation, a resumed run counts its earlier invocation's time."""
    from sandbox.evolution import driver

    monkeypatch.setattr(driver, "time", TickingClock())
    with pytest.raises(KeyboardInterrupt):
        evolve(TINY, FakeEvaluator(interrupt_at=3), out_dir=tmp_path / "run")
    assert [p.name for p in tmp_path.iterdir()] == [".run.partial"]  # no DIR, only its checkpointed build
    evaluator = FakeEvaluator()
    monkeypatch.setattr(driver, "time", TickingClock())
    resumed = evolve(TINY, evaluator, out_dir=tmp_path / "run")
    assert evaluator.calls == TINY.generations - 2  # the two checkpointed generations are not redone
    monkeypatch.setattr(driver, "time", TickingClock())
    whole = evolve(TINY, FakeEvaluator(), out_dir=tmp_path / "whole")
    assert whole.run["wall_seconds"] == TINY.generations  # one tick per generation
    for name in ("evaluations.csv", "run.json"):
        assert (resumed.out_dir / name).read_bytes() == (whole.out_dir / name).read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run", "whole"]


def test_a_resume_with_other_settings_is_refused(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        evolve(TINY, FakeEvaluator(interrupt_at=3), out_dir=tmp_path / "run")
    with pytest.raises(UsageError, match="other settings"):
        evolve(dataclasses.replace(TINY, seed=2), FakeEvaluator(), out_dir=tmp_path / "run")


def test_a_second_run_into_the_same_directory_fails_at_once(tmp_path):
    from sandbox import study_dir

    with study_dir.DirectoryLock(evolve_module.partial_dir(tmp_path / "run")):
        evaluator = FakeEvaluator()
        with pytest.raises(UsageError, match=f"in use by process {os.getpid()}"):
            evolve(TINY, evaluator, out_dir=tmp_path / "run")
        assert evaluator.calls == 0


def test_interrupted_write_leaves_no_directory_and_a_rerun_completes_it(tmp_path, monkeypatch):
    calls = []
    save = results_module.save_genome

    def save_then_interrupt(*args, **kwargs):
        calls.append(args)
        if len(calls) == 4:
            raise KeyboardInterrupt
        save(*args, **kwargs)

    monkeypatch.setattr(results_module, "save_genome", save_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        evolve(TINY, FakeEvaluator(), out_dir=tmp_path / "run")
    assert not (tmp_path / "run").exists()
    monkeypatch.setattr(results_module, "save_genome", save)
    evaluator = FakeEvaluator()
    evolve(TINY, evaluator, out_dir=tmp_path / "run")
    assert evaluator.calls == 0  # every generation was checkpointed; only the files were missing
    assert len(list((tmp_path / "run" / "genomes").glob("*.npz"))) == TINY.settings.population
    assert not list((tmp_path / "run").glob("*.pkl")) and not (tmp_path / "run" / ".lock").exists()


def test_an_occupied_output_is_refused_before_simulating(tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "keep.txt").write_text("x")
    evaluator = FakeEvaluator()
    with pytest.raises(UsageError):
        evolve(TINY, evaluator, out_dir=tmp_path / "run")
    assert evaluator.calls == 0
    (tmp_path / "empty").mkdir()
    evolve(TINY, evaluator, out_dir=tmp_path / "empty")  # an empty directory is fine
    assert (tmp_path / "empty" / "run.json").exists()


def test_progress_reports_every_generation():
    seen = []
    evolve(TINY, FakeEvaluator(), progress=seen.append)
    assert [s["generation"] for s in seen] == list(range(5))
    assert all(s["generations"] == 5 and s["survivors"] >= 3 for s in seen)


def test_bad_run_settings_are_usage_errors():
    with pytest.raises(UsageError):
        EvolveConfig(steps=0)
    with pytest.raises(UsageError):
        EvolveConfig(threads=0)


@pytest.fixture
def fake_simulator(monkeypatch):
    monkeypatch.setattr(evolve_module, "simulator_evaluator", lambda config: (FakeEvaluator(), {"fake": True}))


def test_cli_runs_and_prints_the_summary_as_json(tmp_path, capsys, fake_simulator):
    out = tmp_path / "run"
    assert cli.main(["evolve", "--population", "6", "--generations", "3", "--crossover", "0.5",
                     "--step", "weight", "--out", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["generations"] == 3 and summary["out"] == str(out) and summary["front"]
    run = json.loads((out / "run.json").read_text())
    assert run["config"]["pde"]["crossover"] == 0.5 and run["config"]["pde"]["step"] == "weight"
    assert run["config"]["sim"] == {"fake": True}
    assert captured.err.count("gen ") == 3  # one progress line per generation off a terminal
    assert f"sandbox view {out} --member" in captured.err.splitlines()[-1]  # what it wrote, how to look
    assert (out / "front.png").stat().st_size > 0


@pytest.mark.parametrize("argv", [
    ["--population", "2"], ["--crossover", "1.5"], ["--mutation", "-1"], ["--steps", "0"], ["--threads", "0"],
    ["--step", "gene"], ["--generations", "x"], ["--hidden-max", "16"], [],  # the last: no --out
])
def test_cli_bad_input_exits_non_zero_with_one_line(tmp_path, capsys, fake_simulator, argv):
    out = [] if not argv else ["--out", str(tmp_path / "run")]
    assert cli.main(["evolve", *argv, *out]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and err.startswith("sandbox: error:")
    assert not (tmp_path / "run").exists()


def test_cli_refuses_an_occupied_output(tmp_path, capsys, fake_simulator):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "x").write_text("")
    assert cli.main(["evolve", "--out", str(tmp_path / "run")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


@pytest.mark.parametrize("changes", [{"generations": 0}, {"generations": True}, {"generations": 2.0}, {"seed": -1},
                                     {"seed": 1.0}, {"method": "lamarckian", "settings": pde.PDEConfig()},
                                     {"settings": {"population": 8}}])
def test_the_runs_generations_seed_and_method_settings_are_checked_at_construction(changes):
    """The run's generations and seed are EvolveConfig's (a count and a seed, no bool), its settings the method's Config."""
    with pytest.raises(UsageError):
        EvolveConfig(**changes)
    assert EvolveConfig(method="lamarckian").settings == METHODS["lamarckian"].Config()  # None: the method's defaults
