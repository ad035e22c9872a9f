"""`sandbox paper --quick`: the whole pipeline at a toy size writes every section and figure, resumes
stage by stage to the same numbers, reuses an existing sweep, and refuses bad input in one line."""

from __future__ import annotations

import json
import os
import pathlib
import re
import shutil

import pytest

from sandbox.cli import main
from sandbox.studies.paper import QUICK, claims, markdown
from sandbox.studies.paper.report import figure_names

pytestmark = pytest.mark.slow

STAGES = ("seeds", "typical", "champion", "robustness/typical", "robustness/champion")


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper") / "quick"
    assert main(["paper", "--out", str(out), "--quick", "--workers", "2"]) == 0
    return out


def verdict_rows(report: str) -> list[list[str]]:
    table = report.split("## Verdicts", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in table.splitlines() if re.match(r"^\| \d\. ", line)]
    return [[c.strip() for c in re.split(r"(?<!\\)\|", row)[1:-1]] for row in rows]


def test_the_report_has_every_claims_section_and_figure(quick):
    assert not [p for p in quick.rglob(".*")]  # no lock left in a finished DIR or its sweep
    report = (quick / "REPORT.md").read_text()
    for n in range(1, 9):
        assert f"## Claim {n}: {markdown.TITLES[n]}" in report
    for name in figure_names():
        assert (quick / name).stat().st_size > 10_000, name  # a drawn figure, not an empty canvas
        assert f"]({name})" in report
    for header in ("- command: `sandbox paper", "- commit: ", "- versions: ", "- wall time: "):
        assert header in report


def test_the_report_directory_names_no_directory_of_the_machine(quick):
    """Every path written into DIR is relative (to DIR, or for the command to DIR's parent), so a
    report made anywhere names neither its own directory nor the checkout's."""
    checkout = str(pathlib.Path(__file__).resolve().parents[1])
    for path in quick.rglob("*"):
        if path.suffix in (".md", ".json", ".csv", ".toml"):
            text = path.read_text()
            assert str(quick.parent) not in text and checkout not in text, path
    report = (quick / "REPORT.md").read_text()
    assert "- command: `sandbox paper --out quick --workers 2 --quick`" in report
    assert "run directory: `seeds/runs/seed=" in report and "From the sweep `sweep` (" in report


def test_the_verdict_table_has_eight_rows_with_allowed_verdicts(quick):
    rows = verdict_rows((quick / "REPORT.md").read_text())
    assert [row[0].split(".")[0] for row in rows] == [str(n) for n in range(1, 9)]
    assert all(len(row) == 6 for row in rows)
    for n, row in enumerate(rows, 1):
        assert row[3].strip("*") in claims.VERDICTS[:-1]  # the quick grid holds the runs claims 2 and 3 need
        assert (row[5] == "-") == (n < 4)
        if n >= 4:
            assert row[5].strip("*") in claims.VERDICTS[:-1]


def test_paper_json_matches_the_report_and_the_config(quick):
    data = json.loads((quick / "paper.json").read_text())
    rows = verdict_rows((quick / "REPORT.md").read_text())
    assert [data["claims"]["typical"][str(n)]["verdict"] for n in range(1, 9)] == [r[3].strip("*") for r in rows]
    assert sorted(data["claims"]["champion"]) == ["4", "5", "6", "7", "8"]
    assert json.loads((quick / "config.json").read_text())["long_steps"] == QUICK.long_steps
    assert len(data["typical"]["best_distances"]) == QUICK.seeds


def test_a_rerun_skips_finished_stages_redoes_a_lost_one_to_the_same_numbers_and_reuses_a_sweep(quick, tmp_path):
    """DIR without its sweep and one stage: given the first sweep, the re-run reads that sweep (runs none),
    keeps every finished stage and simulates the lost one again, bit for bit."""
    out = tmp_path / "copy"
    shutil.copytree(quick, out, ignore=shutil.ignore_patterns(".lock"))
    shutil.rmtree(out / "sweep")
    shutil.rmtree(out / "robustness" / "typical")
    cells = [f"seeds/runs/seed={seed}" for seed in range(QUICK.seeds)]
    kept = {stage: (out / stage).stat().st_mtime_ns for stage in [*STAGES[1:], *cells] if (out / stage).exists()}
    assert len(kept) == 3 + QUICK.seeds
    assert main(["paper", "--out", str(out), "--quick", "--sweep", str(quick / "sweep")]) == 0
    assert {stage: (out / stage).stat().st_mtime_ns for stage in kept} == kept
    assert not (out / "sweep").exists()
    before, after = (json.loads((d / "paper.json").read_text()) for d in (quick, out))
    assert after["worlds"] == before["worlds"]  # the same genome, the same simulation, bit for bit
    assert after["claims"] == before["claims"]  # claims 2 and 3 included: the same sweep's table
    assert after["sweep"]["reused"] and after["sweep"]["dir"] == os.path.relpath(quick / "sweep", out)
    assert not before["sweep"]["reused"]


@pytest.mark.parametrize("extra, message", [
    (["--seeds", "0"], "--seeds must be at least 1"),
    (["--threads", "0"], "argument --threads: must be a positive integer, not '0'"),
    (["--engine", "spark"], "invalid choice"),
])
def test_bad_options_are_one_line_errors_and_nothing_is_written(tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    assert main(["paper", "--out", str(out), "--quick", *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_a_directory_of_other_settings_or_a_non_sweep_is_refused(quick, tmp_path, capsys):
    other = tmp_path / "other"
    shutil.copytree(quick, other)
    before = sorted(p.name for p in other.iterdir())
    assert main(["paper", "--out", str(other), "--quick", "--seeds", "2"]) == 2
    assert "holds a paper report of other settings" in capsys.readouterr().err
    assert sorted(p.name for p in other.iterdir()) == before
    stranger = tmp_path / "stranger"
    stranger.mkdir()
    (stranger / "notes.txt").write_text("mine")
    assert main(["paper", "--out", str(stranger), "--quick"]) == 2
    assert "not a paper report directory" in capsys.readouterr().err
    assert main(["paper", "--out", str(tmp_path / "new"), "--quick", "--sweep", str(stranger)]) == 2
    assert "not a sweep directory" in capsys.readouterr().err


def test_the_runs_are_checked_against_the_sweeps_cells_of_the_same_settings_and_seed():
    import pandas as pd

    from sandbox.studies.paper import PaperConfig
    from sandbox.studies.paper.report import same_runs_in_sweep

    config = PaperConfig(seeds=3)
    runs = {s: {"history": [{"best_distance": 1.0 + s}]} for s in range(3)}
    paper = {"population": 30, "generations": 20, "crossover": 0.2, "mutation": 0.1, "hidden_max": 15, "steps": 500}
    df = pd.DataFrame([{**paper, "seed": 0, "best_distance": 1.0}, {**paper, "seed": 1, "best_distance": 2.5},
                       {**paper, "mutation": 0.5, "seed": 2, "best_distance": 3.0},  # other settings: not the run
                       {**paper, "seed": 7, "best_distance": 8.0}])  # a seed the runs lack
    assert same_runs_in_sweep(config, runs, df) == {"found": 2, "identical": 1}


def test_the_report_says_which_runs_produce_walkers_over_the_typical_runs_whole_front(quick):
    typical = json.loads((quick / "typical" / "typical.json").read_text())
    run = json.loads((quick / typical["run"] / "run.json").read_text())
    assert [m["id"] for m in typical["front_motion"]] == [m["id"] for m in run["front"]]
    assert all(isinstance(m["still_moving"], bool) and m["distance_5000"] >= 0 for m in typical["front_motion"])
    report = (quick / "REPORT.md").read_text()
    moving = sum(m["still_moving"] for m in typical["front_motion"])
    assert f"| the typical run's final front | {moving} of {len(run['front'])} |" in report
    assert "| each paper-setting seed's best member | " in report and "| each sweep run's best member | " in report


def test_a_quick_report_says_it_is_a_smoke_test_at_its_top_and_on_the_console(quick, capsys):
    from sandbox.studies.paper import PaperConfig
    from sandbox.studies.paper.config import smoke_test_note

    head = (quick / "REPORT.md").read_text().split("- command:", 1)[0]
    assert "> **Smoke test, not the paper's study: population 8, 3 generations, 60-step episodes" in head
    assert main(["paper", "--out", str(quick), "--quick", "--workers", "2"]) == 0  # every stage found complete
    out = capsys.readouterr().out
    assert out.index("sandbox paper: smoke test, not the paper's study") < out.index("claim 1:")
    assert smoke_test_note(PaperConfig(seeds=3).to_dict()) is None  # fewer seeds at the paper's settings: no note


def test_every_claim_shows_its_parts_and_its_verdict_follows_from_them_by_the_rule(quick):
    import types

    data = json.loads((quick / "paper.json").read_text())
    report = (quick / "REPORT.md").read_text()
    for subject, results in data["claims"].items():
        for n, result in results.items():
            parts = [types.SimpleNamespace(**p) for p in result["parts"]]
            assert sum(p.central for p in parts) == 1, (subject, n)
            if result["verdict"] != "cannot be tested":
                assert claims.grade(parts) == result["verdict"], (subject, n)
    for n in range(1, 9):
        section = report.split(f"## Claim {n}: ", 1)[1].split("\n## ", 1)[0]
        assert "| part | the paper's words | measure | threshold | measured | holds |" in section
        assert section.count("(central) |") == (2 if n >= 4 else 1)  # the typical run's, and the champion's


def test_the_typical_run_is_taken_among_the_seeds_whose_best_member_walks_by_the_gait_criterion(quick):
    typical = json.loads((quick / "typical" / "typical.json").read_text())
    gait = typical["best_gait"]
    assert sorted(gait) == [str(s) for s in range(QUICK.seeds)]
    walkers = [s for s, m in gait.items() if m["walks"]]
    assert typical["pool"] == ("walks" if walkers else "still moving" if any(
        m["still_moving"] for m in typical["best_motion"].values()) else "all")
    if walkers:
        assert str(typical["seed"]) in walkers
    assert typical["typical"] == "walker" and "gait criterion" in typical["rule"]
