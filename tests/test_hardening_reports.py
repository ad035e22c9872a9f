"""Studies over what they hold: a sweep whose method axis holds methods without crossover and
mutation rates still writes its report (the heat maps over the runs that have them), compare
re-reads a cell file of the wrong shape as one line, not a traceback, and a resume after a file
the study reads (a world set, an MJCF) changed is refused."""

import json
import re

import pandas as pd
import pytest

from sandbox.errors import UsageError
from sandbox.studies.sweep import report

from sweep_helpers import paper_like_quality, paper_like_spread, synthetic_table


def test_a_sweep_with_a_non_pde_method_axis_writes_its_report_and_heat_maps(tmp_path):
    df = synthetic_table(paper_like_quality, paper_like_spread, seeds=2).assign(method="pde")
    others = df.head(6).assign(method="random_search", crossover="", mutation="")  # empty cells, as sweep.csv has
    table = pd.concat([df, others], ignore_index=True)
    table["cell"] = [f"c{k}" for k in range(len(table))]
    (tmp_path / "sweep.csv").write_text(table.to_csv(index=False))
    text = report.write_sweep_report(tmp_path).read_text()
    assert f"{len(table)} runs finished" in text
    assert "6 runs are of methods without crossover and mutation rates (random_search)" in text
    assert text.count("## Median quality, population") == 2
    assert all((tmp_path / name).stat().st_size > 1000 for name in report.FIGURES)


def test_a_sweep_of_methods_without_rates_alone_still_writes_its_report(tmp_path):
    df = synthetic_table(paper_like_quality, paper_like_spread, seeds=1).head(4)
    table = df.assign(method="nsga2", crossover="", mutation="", cell=[f"c{k}" for k in range(4)])
    (tmp_path / "sweep.csv").write_text(table.to_csv(index=False))
    text = report.write_sweep_report(tmp_path).read_text()
    assert "4 runs finished" in text and "(nsga2)" in text and "## Median" not in text


COMPARE = ["compare", "--methods", "pde", "--seeds", "1", "--budget", "400", "--population", "4", "--steps", "20",
           "--grad-cost", "4", "--no-motion"]


@pytest.fixture(scope="module")
def finished_comparison(tmp_path_factory):
    """A tiny finished comparison: its argv and its one cell's file."""
    from sandbox import cli

    out = tmp_path_factory.mktemp("cmp") / "c"
    argv = [*COMPARE, "--out", str(out)]
    assert cli.main(argv) == 0
    return argv, out / "cells" / "pde-0.json"


@pytest.mark.parametrize("key, value, problem", [
    ("best_distance", [1.0, 2.0], "best_distance is list, not int or float"),
    ("best_distance", "far", "best_distance is str, not int or float"),
    ("hypervolume", None, "hypervolume is NoneType, not int or float"),
    ("history", [], "history is not an array of at least 1 items"),
    ("front", [{"hidden_units": "3", "distance": 1.0}], r"front\[0\].hidden_units is str"),
])
def test_compare_rereading_a_cell_of_the_wrong_shape_is_one_line(finished_comparison, capsys, key, value, problem):
    from sandbox import cli

    argv, path = finished_comparison
    original = path.read_text()
    try:
        path.write_text(json.dumps({**json.loads(original), key: value}))
        capsys.readouterr()
        assert cli.main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("sandbox: error: comparison cell ") and str(path) in err[0]
        assert re.search(problem, err[0]) and err[0].endswith("remove it to rerun it")
    finally:
        path.write_text(original)


def test_a_sweep_resumed_after_its_world_set_file_changed_is_refused(tmp_path, monkeypatch):
    from sandbox.files import write_json
    from sandbox.studies.sweep.driver import check_sweep_dir
    from sandbox.studies.sweep.grid import grid_from_canonical, parse_grid

    monkeypatch.chdir(tmp_path)
    (tmp_path / "w.toml").write_text("[[world]]\nfriction = 0.8\n")
    text = 'seeds = 2\n[grid]\nworlds = ["w.toml"]\nsteps = [20]\n'
    first = parse_grid(text)
    (tmp_path / "sweep").mkdir()
    write_json(tmp_path / "sweep" / "sweep.json", {"grid": first.to_dict(), "cells": 2})
    assert grid_from_canonical(json.loads((tmp_path / "sweep" / "sweep.json").read_text())["grid"]) == first
    check_sweep_dir(tmp_path / "sweep", parse_grid(text))  # unchanged: it resumes
    (tmp_path / "w.toml").write_text("[[world]]\nfriction = 5.0\n")
    with pytest.raises(UsageError, match=r"holds a sweep of other settings \(files.w.toml "):
        check_sweep_dir(tmp_path / "sweep", parse_grid(text))


def test_an_evolve_run_resumed_after_its_mjcf_changed_is_refused(tmp_path, monkeypatch, capsys):
    from sandbox import cli
    from sandbox.evolution import evolve as evolve_module
    from sandbox.sim.morphology import ASSETS_DIR
    from tests.test_checkpoint import ARGS
    from tests.test_evolve import FakeEvaluator

    mjcf = tmp_path / "creature.xml"
    mjcf.write_text((ASSETS_DIR / "quadruped.xml").read_text())
    argv = [*ARGS, "--mjcf", str(mjcf), "--out", str(tmp_path / "run")]
    monkeypatch.setattr(evolve_module, "simulator_evaluator",
                        lambda config: (FakeEvaluator(interrupt_at=3), {"fake": True}))
    assert cli.main(argv) == 130
    monkeypatch.setattr(evolve_module, "simulator_evaluator", lambda config: (FakeEvaluator(), {"fake": True}))
    mjcf.write_text(mjcf.read_text().replace('mass="0.5"', 'mass="0.6"', 1))  # an edited creature
    capsys.readouterr()
    assert cli.main(argv) == 2
    assert "holds an interrupted run of other settings (mjcf_sha256 " in capsys.readouterr().err
