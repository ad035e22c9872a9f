"""`sandbox sweep` end to end at a tiny size: cells are ordinary run directories, sweep.csv is
derived from them, re-runs skip finished cells, failures are recorded and retried, and a sweep
killed with SIGKILL resumes to the same table as an uninterrupted one."""

import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from sandbox import cli
from sandbox.studies.sweep import load_grid, make_engine, run_sweep
from sandbox.studies.sweep.report import FIGURES

from sweep_helpers import cell_failing_for_seed_1, results_table, write_grid

pytestmark = pytest.mark.slow

CELLS = 12


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted sweep of the tiny grid through the command line, on 2 workers."""
    base = tmp_path_factory.mktemp("reference")
    grid = write_grid(base)
    out = base / "sweep"
    assert cli.main(["sweep", "--grid", str(grid), "--out", str(out), "--workers", "2", "--json"]) == 0
    return grid, out


def test_every_cell_is_an_evolve_run_and_a_row_of_the_table(reference, capsys):
    grid, out = reference
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no lock left in a finished DIR
    table = pd.read_csv(out / "sweep.csv", keep_default_na=False)
    assert len(table) == CELLS and table["cell"].is_unique
    assert sorted(p.name for p in (out / "runs").iterdir()) == sorted(table["cell"])
    for _, row in table.iterrows():
        run = json.loads((out / "runs" / row["cell"] / "run.json").read_text())
        front = run["front"]
        assert row["quality"] == pytest.approx(sum(m["distance"] for m in front) / len(front), rel=1e-15)
        assert row["spread"] == len({m["hidden_units"] for m in front}) and row["front_size"] == len(front)
        assert (row["population"], row["seed"], row["steps"]) == (run["config"]["pde"]["population"],
                                                                  run["config"]["pde"]["seed"], 20)
        assert row["simulations"] == run["evaluations"] and row["engine"] == "local"
    # any cell re-simulates with the existing commands: its farthest member, bit for bit
    run = json.loads((out / "runs" / table["cell"][5] / "run.json").read_text())
    best = max(run["front"], key=lambda m: m["distance"])
    capsys.readouterr()
    assert cli.main(["rollout", "--genome", str(out / "runs" / table["cell"][5] / best["genome"]), "--steps", "20",
                     "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["distance"] == best["distance"]
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["cells"] == CELLS and manifest["engine"]["name"] == "local" and manifest["versions"]["warp"]
    assert all((out / name).stat().st_size > 0 for name in ("report.md", *FIGURES))


def test_a_rerun_skips_finished_cells_and_changes_nothing(reference, capsys):
    grid, out = reference
    before = (out / "sweep.csv").read_bytes()
    capsys.readouterr()
    assert cli.main(["sweep", "--grid", str(grid), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["ran"], summary["skipped"], summary["finished"]) == (0, CELLS, CELLS)
    assert (out / "sweep.csv").read_bytes() == before


def test_the_report_command_rebuilds_the_table_from_the_cells(reference, capsys):
    grid, out = reference
    before = (out / "sweep.csv").read_bytes()
    (out / "sweep.csv").unlink()
    (out / "report.md").unlink()
    assert cli.main(["sweep", "--report", str(out)]) == 0
    assert (out / "sweep.csv").read_bytes() == before and (out / "report.md").is_file()


def test_a_failed_cell_is_recorded_does_not_stop_the_others_and_is_retried(reference, tmp_path):
    grid_path, out = reference
    grid, target = load_grid(str(grid_path)), tmp_path / "s"
    summary = run_sweep(grid, target, make_engine("local", workers=2), progress=False, cell_fn=cell_failing_for_seed_1)
    assert (summary["ran"], summary["failed"]) == (CELLS // 2, CELLS // 2)
    failures = [json.loads(p.read_text()) for p in (target / "failures").glob("*.json")]
    assert len(failures) == CELLS // 2 and all(f["seed"] == 1 and "planted failure" in f["error"] for f in failures)
    assert len(pd.read_csv(target / "sweep.csv")) == CELLS // 2
    assert "6 failed" in (target / "report.md").read_text()
    summary = run_sweep(grid, target, make_engine("local", workers=2), progress=False)
    assert (summary["ran"], summary["failed"], summary["skipped"]) == (CELLS // 2, 0, CELLS // 2)
    assert not list((target / "failures").glob("*.json"))
    pd.testing.assert_frame_equal(results_table(target), results_table(out))


def test_the_command_exits_1_when_a_cell_failed(tmp_path, capsys, monkeypatch):
    import functools

    from sandbox.studies import sweep

    # a cell that fails as it runs (a bad value in the grid is refused when the grid is read instead)
    monkeypatch.setattr(sweep, "run_sweep", functools.partial(run_sweep, cell_fn=cell_failing_for_seed_1))
    grid = write_grid(tmp_path, "seeds = 2\n[grid]\npopulation = [4]\ngenerations = [1]\nsteps = [20]\n")
    assert cli.main(["sweep", "--grid", str(grid), "--out", str(tmp_path / "s")]) == 1
    assert "1 cells failed" in capsys.readouterr().err
    assert len(list((tmp_path / "s" / "failures").glob("*.json"))) == 1


def _children(pid: int) -> list[int]:
    children = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as handle:
            children += [int(c) for c in handle.read().split()]
    return children


def test_a_sweep_killed_with_sigkill_resumes_to_the_uninterrupted_table(reference, tmp_path):
    grid, out = reference
    target = tmp_path / "killed"
    command = [sys.executable, "-m", "sandbox.cli", "sweep", "--grid", str(grid), "--out", str(target),
               "--workers", "1"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list((target / "runs").glob("[!.]*"))) < 3:
        time.sleep(0.005)
    workers = _children(process.pid)
    process.send_signal(signal.SIGKILL)
    process.wait()
    done = len(list((target / "runs").glob("[!.]*")))
    assert 3 <= done < CELLS, "the kill came mid-way"
    assert workers, "the sweep had a worker process"
    while time.monotonic() < deadline and any(os.path.exists(f"/proc/{w}") for w in workers):
        time.sleep(0.05)  # the worker is killed with its driver (PR_SET_PDEATHSIG), not left computing
    assert not any(os.path.exists(f"/proc/{w}") for w in workers)
    assert len(pd.read_csv(target / "sweep.csv")) <= done  # never ahead of the cells
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    table = pd.read_csv(target / "sweep.csv")
    assert len(table) == CELLS and table["cell"].is_unique
    pd.testing.assert_frame_equal(results_table(target), results_table(out))
    assert not [p for p in (target / "runs").iterdir() if p.name.startswith(".")]


CELL = "population=4_generations=2_crossover=0.5_mutation=0_seed=0"
DAMAGE = [  # file in the sweep directory, what it is made to hold
    ("sweep.json", []),
    ("sweep.json", {"grid": None}),
    (f"runs/{CELL}/run.json", {}),
    (f"runs/{CELL}/run.json", {"config": {}, "front": [], "history": [], "evaluations": 1, "wall_seconds": 1}),
    (f"runs/{CELL}/cell.json", [1]),
    (f"runs/{CELL}/cell.json", {"cell": CELL, "engine": "local", "host": "h", "worker": [1]}),
]


@pytest.mark.parametrize("command", ["run", "report"])
@pytest.mark.parametrize("name,content", DAMAGE)
def test_a_damaged_file_of_a_sweep_is_one_line_naming_it(reference, tmp_path, capsys, command, name, content):
    import shutil

    grid, out = reference
    copy = tmp_path / "sweep"
    shutil.copytree(out, copy)
    (copy / name).write_text(json.dumps(content))
    capsys.readouterr()
    argv = ["sweep", "--grid", str(grid), "--out", str(copy)] if command == "run" else ["sweep", "--report", str(copy)]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sandbox: error: "), err
    named = str(copy / name) in err[0] or (name == "sweep.json" and f"{copy} holds a sweep of other settings" in err[0])
    assert named, err  # a grid that is not this one: the directory holds another sweep
