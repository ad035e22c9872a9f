"""The gait criterion beside still-moving in a run: run.json's front entries, the closing line,
front.png's title."""

import json

from sandbox.cli import main
from sandbox.genome import Genomes, load_genome
from sandbox.sim.gait import judge, measure_gaits


def test_evolve_records_each_front_members_verdict_and_says_how_many_walk(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["evolve", "--population", "6", "--generations", "2", "--steps", "40", "--seed", "0",
                 "--out", str(out)]) == 0
    err = capsys.readouterr().err
    run = json.loads((out / "run.json").read_text())
    front = run["front"]
    assert front and all({"still_moving", "walks", "gait_fails"} <= set(m) for m in front)
    genomes = Genomes.concatenate([load_genome(out / m["genome"]) for m in front])
    verdicts = [judge(gait) for gait in measure_gaits(genomes)]
    assert [m["walks"] for m in front] == [v.walks for v in verdicts]
    assert [m["gait_fails"] for m in front] == [[p.name for p in v.parts if not p.passed] for v in verdicts]
    assert all(m["walks"] == (m["gait_fails"] == []) for m in front)
    walking = sum(m["walks"] for m in front)
    assert f"{walking} of {len(front)} walk by the gait criterion over steps 1000-5000" in err
    assert f"sandbox gait {out}" in err


def test_a_run_written_before_the_criterion_has_no_walking_count():
    from sandbox.evolution.evolve import walking_count

    assert walking_count({"front": [{"still_moving": True}]}) is None
    assert walking_count({"front": [{"walks": True}, {"walks": False}, {}]}) == (1, 2)


def test_compare_judges_each_cells_farthest_controller_and_counts_walkers(tmp_path):
    from sandbox.studies.compare import compare, compare_config

    config = compare_config(("pde",), seeds=1, budget=1200, steps=20)
    summary = compare(config, tmp_path / "cmp")
    cell = json.loads((tmp_path / "cmp" / "cells" / "pde-0.json").read_text())
    assert isinstance(cell["best_walks"], bool)
    assert summary["walkers"]["pde"]["judged"] == 1 and summary["walkers"]["pde"]["walks"] == int(cell["best_walks"])
    text = (tmp_path / "cmp" / "compare.md").read_text()
    assert "runs whose best walks (gait criterion)" in text
    assert f"| pde | {int(cell['best_still_moving'])} of 1 | {int(cell['best_walks'])} of 1 |" in text


def test_compare_cells_written_before_the_criterion_are_not_judged():
    from sandbox.studies.compare.report import _walker_lines, compare_walkers

    old = [{"best_still_moving": True, "best_distance_5000": 9.0},
           {"best_still_moving": False, "best_distance_5000": 1.0}]
    walkers = compare_walkers(old)
    assert walkers["measured"] == 2 and walkers["judged"] == 0
    lines = _walker_lines({"methods": ["pde"], "walkers": {"pde": walkers}})
    assert "| pde | 1 of 2 | not judged | 5 |" in lines


def test_the_paper_report_counts_walkers_by_the_criterion_beside_the_still_moving():
    import pandas as pd

    from sandbox.studies.paper import markdown
    from sandbox.studies.paper.report import paper_gait_walkers

    runs = {0: {"front": [{"distance": 3.0, "walks": True}, {"distance": 1.0, "walks": False}]},
            1: {"front": [{"distance": 2.0, "walks": False}]}, 2: {"front": [{"distance": 2.0}]}}  # 2: older
    typical = {"front_motion": [{"hidden_units": 1, "distance": 2.0, "distance_5000": 9.0, "last_fifth": 1.0,
                                 "still_moving": True, "walks": False, "gait_fails": ["legs_cycle", "feet_grip"]}]}
    sweep = pd.DataFrame({"best_walks": [1, 0, ""]})
    counts = paper_gait_walkers(typical, runs, sweep)
    assert counts == {"typical_front": [0, 1, 1], "seeds": [1, 2, 3], "sweep": [1, 2, 3]}
    text = "\n".join(markdown.paper_walker_lines({"walkers": {}, "gait_walkers": counts, "typical": typical}))
    assert "| each paper-setting seed's best member | not measured | 1 of 2 (1 not judged) |" in text
    assert "| 1 hidden units | 2.00 | 9.00 | 1.000 | yes | no (legs_cycle, feet_grip) |" in text


def test_a_sweep_table_judged_in_part_says_how_many_runs_were_not_judged():
    import pandas as pd

    from sandbox.studies.sweep.report import median_grid, sweep_gait_lines

    df = pd.DataFrame({"population": [20] * 3, "generations": [20] * 3, "crossover": [0.1] * 3,
                       "mutation": [0.1] * 3, "best_walks": [1, 0, ""]})
    text = "\n".join(sweep_gait_lines(df))
    assert "1 of 2 judged runs; 1 runs were not judged" in text
    assert median_grid(df, "walks", 20, 20).iloc[0, 0] == 0.5
    assert sweep_gait_lines(df.drop(columns="best_walks")) == []  # a sweep from before the criterion


def test_front_png_rings_the_walkers_and_counts_them_in_its_title():
    from sandbox.evolution.results import evolution_figure

    front = [{"hidden_units": 1, "distance": 2.0, "still_moving": True, "walks": False},
             {"hidden_units": 3, "distance": 5.0, "still_moving": True, "walks": True}]
    run = {"front": front, "config": {"steps": 500}, "history": [{"generation": 0, "best_distance": 5.0}]}
    ax = evolution_figure(run).axes[0]
    assert ax.get_title() == "final front (2 members, 2 still moving, 1 walk)"
    ringed = [line for line in ax.get_lines() if line.get_label() == "walks (gait criterion)"]
    assert len(ringed) == 1 and list(ringed[0].get_xdata()) == [3]
    run["front"] = [{k: v for k, v in m.items() if k != "walks"} for m in front]  # a run from before the criterion
    assert evolution_figure(run).axes[0].get_title() == "final front (2 members, 2 still moving)"
