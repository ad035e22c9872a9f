"""The readings study's tables from a directory of cells written here by hand: each group's seeds,
each column's value and its Markdown cell, the paired p against the baseline, and the footer.
The cells are small enough to compute every figure by hand, so a changed median, count, seed list,
group boundary or format fails a named assertion."""

from __future__ import annotations

import json
import pathlib

import pytest

from sandbox.studies.readings import report
from sandbox.errors import UsageError
from sandbox.studies.readings.config import TEXT, ReadingsConfig
from sandbox.studies.statistics import wilcoxon_paired

# (reading, seed): best distance, 5000-step distance, still moving, walks, 0-unit member or None,
# front members' still-moving flags, evolve and re-simulate seconds
CELLS = {
    ("original", 0): (3.0, 3.5, False, False, 1.0, [False, False], 1.0, 2.0),
    ("original", 1): (4.0, 4.0, False, False, None, [False], 1.5, 2.5),
    ("original", 2): (5.0, 9.0, True, False, 2.0, [True, False], 1.0, 1.0),
    ("force_tanh", 0): (6.0, 12.0, True, False, 0.5, [True, True, False], 2.0, 3.0),
    ("force_tanh", 1): (8.0, 20.0, True, True, None, [True], 2.0, 2.0),
    ("force_tanh", 2): (7.0, 6.0, False, False, 0.25, [False, True], 1.0, 1.0),
    ("force_tanh", 10): (9.0, 30.0, True, True, 0.75, [True], 4.0, 4.0),
    ("force_tanh", 12): (11.0, 10.0, True, False, None, [True], 4.0, 4.0),
    ("original", 10): (4.0, 4.0, False, False, None, [False], 1.0, 1.0),
    ("original", 12): (3.0, 12.0, False, False, None, [False], 1.0, 1.0),
    ("original", 14): (2.0, 2.0, False, False, None, [False], 1.0, 1.0),  # no force_tanh pair: left out
    ("force_tanh", 50): (10.0, 40.0, True, False, None, [True, False], 5.0, 5.0),
    ("tanh", 0): (5.0, 5.0, False, False, None, [False], 1.0, 1.0),  # its screen was never run
}
SCREENS = {"original": (0, 300, 7.0), "force_tanh": (99, 300, 9.0)}


def write_study(out: pathlib.Path) -> None:
    for (name, seed), (d, d5, moving, walks, zero, front, evolve_s, resim_s) in CELLS.items():
        cell_dir = out / "cells" / name / f"seed{seed:02d}"
        cell_dir.mkdir(parents=True)
        cell = {"reading": name, "seed": seed, "front": [{"still_moving": f} for f in front],
                "best": {"distance": d, "distance_5000": d5, "still_moving": moving, "walks": walks},
                "zero_hidden": None if zero is None else {"distance": zero}}
        (cell_dir / "cell.json").write_text(json.dumps(cell))
        (cell_dir / "timing.json").write_text(json.dumps({"evolve_seconds": evolve_s, "resimulate_seconds": resim_s}))
    for name, (moving, genomes, seconds) in SCREENS.items():
        screen_dir = out / "cells" / name / "screen"
        screen_dir.mkdir(parents=True)
        (screen_dir / "screen.json").write_text(json.dumps({"reading": name, "still_moving": moving, "genomes": genomes}))
        (screen_dir / "timing.json").write_text(json.dumps({"seconds": seconds}))


@pytest.fixture
def summary(tmp_path):
    write_study(tmp_path)
    return report.summarize(tmp_path, ReadingsConfig())


def rows(summary, group):
    return {r["reading"]: r for r in summary[group]}


def test_each_seed_lands_in_its_group(summary):
    assert [r["reading"] for r in summary["choice"]] == ["original", "tanh", "force_tanh"]  # the registry's order
    assert rows(summary, "choice")["force_tanh"]["seeds"] == [0, 1, 2]
    assert [(r["reading"], r["seeds"]) for r in summary["confirm"]] == [("original", [10, 12, 14]),
                                                                           ("force_tanh", [10, 12])]
    assert [(r["reading"], r["seeds"]) for r in summary["unseen"]] == [("force_tanh", [50])]
    assert summary["screen_seconds_median"] == 8.0


def test_a_row_holds_the_medians_counts_and_seed_lists(summary):
    row = rows(summary, "choice")["force_tanh"]
    assert row["best_distance_median"] == 7.0 and row["best_distance_5000_median"] == 12.0
    assert row["still_moving_seeds"] == [0, 1] and row["walking_seeds"] == [1]
    assert row["zero_hidden_median"] == 0.375 and row["zero_hidden_seeds"] == [0, 2]
    assert row["front_moving"] == [4, 6]
    assert row["screen"] == [99, 300]
    assert row["wall_seconds"] == 11.0 and row["cell_seconds_median"] == 4.0
    assert row["baseline"] == "original" and row["text"] == "allowed" and row["text_says"] == TEXT["allowed"]
    assert rows(summary, "choice")["tanh"]["screen"] is None


def test_p_is_paired_by_seed_against_the_baseline_and_absent_for_the_baseline(summary):
    row = rows(summary, "choice")["force_tanh"]
    assert row["p_distance"] == wilcoxon_paired([6.0, 8.0, 7.0], [3.0, 4.0, 5.0])["p"]
    assert row["p_distance_5000"] == wilcoxon_paired([12.0, 20.0, 6.0], [3.5, 4.0, 9.0])["p"]
    assert rows(summary, "choice")["original"]["p_distance"] is None
    # seeds 10 and 12 pair; the baseline's seed 14 has no partner and is left out
    assert rows(summary, "confirm")["force_tanh"]["p_distance"] == wilcoxon_paired([9.0, 11.0], [4.0, 3.0])["p"]
    # one seed of 50-69 and no baseline cell there: no test
    assert rows(summary, "unseen")["force_tanh"]["p_distance"] is None


def test_one_pair_is_no_test(summary):
    one = {12: ({"best": {"distance": 1.0}}, {})}
    assert report._paired(one, one, "distance") is None
    assert report._paired(one, None, "distance") is None


def test_walking_seeds_are_unknown_when_a_cell_predates_the_gait_criterion(tmp_path):
    write_study(tmp_path)
    path = tmp_path / "cells" / "original" / "seed01" / "cell.json"
    cell = json.loads(path.read_text())
    del cell["best"]["walks"]
    path.write_text(json.dumps(cell))
    summary = report.summarize(tmp_path, ReadingsConfig())
    assert rows(summary, "choice")["original"]["walking_seeds"] is None
    line = next(l for l in report.table(summary["choice"]) if l.startswith("| original |"))
    assert line.split(" | ")[5] == "-"


def test_the_table_row_is_each_value_in_its_column(summary):
    lines = report.table(summary["choice"])
    assert lines[0] == ("| reading | text | screen: still moving | median best distance [m] | seeds best still moving | "
                        "seeds best walks | median best 5000-step distance [m] | 0-hidden member [m] | "
                        "front members still moving | p (distance) | p (5000-step distance) | against | wall [s] |")
    assert lines[1] == "|" + "---|" * 13
    assert next(l for l in lines if l.startswith("| tanh |")).split(" | ")[2] == "-"
    cells = next(l for l in lines if l.startswith("| force_tanh |")).strip("| ").split(" | ")
    p, p5 = (f"{rows(summary, 'choice')['force_tanh'][k]:.3g}" for k in ("p_distance", "p_distance_5000"))
    assert cells == ["force_tanh", "allowed", "99/300", "7.00", "2/3 (0, 1)", "1/3 (1)", "12.00",
                     "0.38 (2/3 fronts)", "4/6", p, p5, "original", "11"]
    original = lines[2].strip("| ").split(" | ")
    assert original[4] == "1/3 (2)" and original[5] == "0/3" and original[9:12] == ["-", "-", "-"]


def test_a_row_without_a_zero_unit_member_says_so():
    row = {"zero_hidden_seeds": [], "zero_hidden_median": None, "seeds": [0]}
    assert report._zero(row) == "no front has one"
    assert report._m(None) == "-" and report._p(None) == "-" and report._m(1.005) == "1.00"
    assert report._seeds(None, row) == "-" and report._seeds([], row) == "0/1"


def test_the_markdown_has_every_group_the_readings_and_the_footer(summary):
    summary = {**summary, "source": {"commit": "0123456789abcdef", "dirty": ["x.py"]},
               "versions": {"warp": "1.19.0", "numpy": "2.4.6"}}
    text = report.markdown(summary)
    assert text.startswith("# Readings: a push or a gait\n\nPDE, population 30, 20 generations, CR 0.2, MR 0.1 ")
    assert text.endswith("\nCommit 0123456+dirty; numpy 2.4.6, warp 1.19.0.\n")
    heads = [l for l in text.splitlines() if l.startswith("## ")]
    assert heads == ["## Seeds 0-9 (the choice)", "## Seeds 10-29 (the confirmation)",
                     "## Seeds 50-69 (the confirmation on unseen seeds)", "## The readings"]
    assert "\n| force_tanh | touch = force, hidden_activation = tanh | " in text
    assert "\n## Seeds 0-9 (the choice)\n\n| reading | text |" in text
    assert " |\n\n## Seeds 10-29 (the confirmation)\n\n| reading |" in text
    assert " |\n\n## The readings\n\n| reading | settings | why | text |\n|---|---|---|---|\n| original |" in text
    legend = "Text: " + "; ".join(f"**{k}**, {v}" for k, v in TEXT.items()) + "."
    assert f" |\n\n{legend}\n\nCommit " in text
    assert text.count("\n| original |") == 3  # seeds 0-9, seeds 10-29 and the readings table
    assert "\n| original | - | " in text
    assert "500-step episodes" in text and "(seed 12345)" in text and "of 300 genomes" in text
    assert "between steps 4000 and 5000" in text and "more than 0.1 m" in text


def test_a_group_without_cells_has_no_section(summary):
    text = report.markdown({**summary, "confirm": [], "unseen": []})
    assert "## Seeds 10-29" not in text and "## Seeds 50-69" not in text
    assert "Commit unknown; ." in text


@pytest.mark.parametrize("kind", ["seed00/cell.json", "screen/screen.json"])
def test_a_corrupt_cell_is_named(tmp_path, kind):
    write_study(tmp_path)
    (tmp_path / "cells" / "force_tanh" / kind).write_text("{")
    with pytest.raises(UsageError, match=r"^cell .*force_tanh.* is unreadable or corrupt"):
        report.summarize(tmp_path, ReadingsConfig())


def test_an_older_summary_without_the_unseen_group_and_float_settings_print(summary):
    older = {k: v for k, v in summary.items() if k != "unseen"}
    older["choice"] = [dict(r, settings={"sim": [["touch_filter", 1 / 3]], "method": []}) if r["reading"] == "tanh"
                       else r for r in summary["choice"]]
    text = report.markdown(older)
    assert "## Seeds 50-69" not in text and "\n| tanh | touch_filter = 0.3333 | " in text
    assert "baseline reading.\n\n## Seeds 0-9 (the choice)\n" in text
