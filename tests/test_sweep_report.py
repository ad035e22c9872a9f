"""The sweep report: medians over seeds per (crossover, mutation), figures, verdict lines."""

import numpy as np
import pandas as pd
import pytest

from sandbox.studies.sweep import cells, report

from sweep_helpers import paper_like_quality, paper_like_spread, synthetic_table


def test_the_median_grid_is_the_median_over_seeds_with_gaps_where_no_run_is():
    df = synthetic_table(paper_like_quality, paper_like_spread)
    grid = report.median_grid(df, "quality", 30, 20)
    assert list(grid.index) == list(grid.columns) == [0.0, 0.1, 0.2, 0.5, 1.0]
    assert np.isnan(grid.loc[0.0, 0.0])
    part = df[(df["population"] == 30) & (df["crossover"] == 0.5) & (df["mutation"] == 1.0)]
    assert grid.loc[0.5, 1.0] == np.median(part["quality"])
    assert report.populations(df) == [(20, 30), (30, 20)]


@pytest.mark.slow
def test_the_report_writes_figures_tables_and_one_verdict_per_claim(tmp_path):
    df = synthetic_table(paper_like_quality, paper_like_spread)
    df["cell"] = [f"c{k}" for k in range(len(df))]
    (tmp_path / "sweep.csv").write_text(df.to_csv(index=False))
    text = report.write_sweep_report(tmp_path).read_text()
    assert all((tmp_path / name).stat().st_size > 1000 for name in report.FIGURES)
    assert "480 runs finished" in text
    assert text.count("## Median quality, population") == 2 and text.count("## Median spread, population") == 2
    verdicts = [line for line in text.splitlines() if line.startswith("- Claim ")]
    assert len(verdicts) == 2 and "holds here" in verdicts[1]
    median = np.median(df[(df["population"] == 20) & (df["crossover"] == 1.0) & (df["mutation"] == 0.1)]["quality"])
    assert f"| 1 | {np.median(df[(df.population == 20) & (df.crossover == 1) & (df.mutation == 0)].quality):.3f} | {median:.3f} |" in text


def test_an_empty_table_gives_a_report_that_says_so(tmp_path):
    (tmp_path / "sweep.csv").write_text(cells.csv_text([]))
    assert "No run has finished yet" in report.write_sweep_report(tmp_path).read_text()
    # the columns of the methods' own settings, and of a world set, appear only when a cell has them
    assert pd.read_csv(tmp_path / "sweep.csv").columns.tolist() == [
        c for c in cells.COLUMNS if c not in cells.METHOD_SETTINGS and c not in cells.WORLD_SETTINGS]


@pytest.mark.slow
def test_the_walker_share_per_setting_is_the_share_of_measured_runs_and_old_cells_are_not_measured(tmp_path):
    """A tiny real sweep: each cell's best member re-simulated for 5000 steps, the report's share per
    setting; a cell written before the measurement (no motion keys) is left out and said so."""
    import json

    from sandbox.studies.sweep import make_engine, parse_grid, run_sweep
    from sandbox.studies.sweep.driver import report_sweep

    grid = parse_grid("seeds = 2\n[grid]\nbudget = [{population = 4, generations = 2}]\nmutation = [0.5]\n"
                      "steps = [20]\n")
    run_sweep(grid, tmp_path, make_engine("local", workers=1), progress=False)
    df = report.load_table(tmp_path)
    assert set(df["best_still_moving"]) <= {0, 1} and (df["best_distance_5000"] > 0).all()
    assert set(df["best_walks"]) <= {0, 1}  # the gait criterion's verdict beside it
    assert report.median_grid(df, "walks", 4, 2).iloc[0, 0] == df["best_walks"].mean()
    assert (tmp_path / report.GAIT_FIGURE).is_file()
    assert f"{int(df['best_walks'].sum())} of 2 judged runs." in (tmp_path / "report.md").read_text()
    share = report.median_grid(df, "walkers", 4, 2)
    assert share.iloc[0, 0] == df["best_still_moving"].mean()
    assert (tmp_path / report.WALKER_FIGURE).is_file()
    assert f"{int(df['best_still_moving'].sum())} of 2 measured runs have one." in (tmp_path / "report.md").read_text()
    old = tmp_path / "runs" / df["cell"][0] / "run.json"
    run = json.loads(old.read_text())
    for member in run["front"]:
        for key in ("distance_500", "distance_5000", "last_fifth", "still_moving", "walks", "gait_fails"):
            member.pop(key, None)
    old.write_text(json.dumps(run))
    report_sweep(tmp_path)
    df = report.load_table(tmp_path)
    assert df["best_still_moving"].tolist()[0] == "" and df["best_walks"].tolist()[0] == ""
    assert "1 runs were not measured" in (tmp_path / "report.md").read_text()


def test_a_table_without_the_motion_columns_reports_walkers_as_not_measured(tmp_path):
    df = synthetic_table(paper_like_quality, paper_like_spread)
    df["cell"] = [f"c{k}" for k in range(len(df))]
    (tmp_path / "sweep.csv").write_text(df.to_csv(index=False))
    text = report.write_sweep_report(tmp_path).read_text()
    assert "Not measured in any of the 480 runs" in text
    assert not (tmp_path / report.WALKER_FIGURE).exists()
