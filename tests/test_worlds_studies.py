"""World sets in the studies: compare and sweep over worlds, and the robustness study of several
controllers side by side."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.genome import Genomes, save_genome
from sandbox.sim.config import SimConfig
from sandbox.sim.worlds import PAPER_CONDITIONS, load_world_set
from sandbox.studies.compare import compare, compare_config
from sandbox.studies.robustness import robustness

BASE = SimConfig(touch="force", hidden_activation="tanh")  # explicit: not whichever readings are the default


def test_a_comparison_over_worlds_pays_for_every_world_and_gives_each_seed_its_worlds(tmp_path):
    config = compare_config(("pde", "random_search"), seeds=2, budget=3000, population=4, steps=25, sim=BASE,
                            worlds="random:3", aggregate="min", motion=False)
    summary = compare(config, tmp_path / "cmp")
    cells = {(c["method"], c["seed"]): json.loads((tmp_path / "cmp" / "cells" / f"{c['method']}-{c['seed']}.json")
                                                  .read_text()) for c in summary["cells"]}
    for (method, seed), cell in cells.items():
        assert cell["forward_steps"] == 3 * 25 * cell["evaluations"] <= 3000
        assert cell["worlds"] == load_world_set("random:3", seed).record()
    assert cells[("pde", 0)]["worlds"] != cells[("pde", 1)]["worlds"]
    assert "the min over them" in (tmp_path / "cmp" / "compare.md").read_text()
    with pytest.raises(UsageError, match="lamarckian takes gradients"):
        compare_config(("pde", "lamarckian"), worlds="paper")


def test_a_sweep_over_worlds_keeps_its_cell_names_and_records_the_set(tmp_path):
    grid = tmp_path / "g.toml"
    grid.write_text("seeds = 1\n[grid]\nbudget = [{population = 4, generations = 2}]\nsteps = [15]\n"
                    'aggregate = ["quantile:0.5"]\n')
    argv = ["sweep", "--grid", str(grid), "--workers", "1", "--worlds", "random:2"]
    assert cli.main([*argv, "--out", str(tmp_path / "sw")]) == 0
    run = json.loads((tmp_path / "sw" / "runs" / "seed=0" / "run.json").read_text())
    assert run["config"]["worlds"] == {**load_world_set("random:2", 0).record(), "aggregate": "quantile:0.5"}
    header, row = (tmp_path / "sw" / "sweep.csv").read_text().splitlines()[:2]
    assert dict(zip(header.split(","), row.split(",")))["worlds"] == "random:2"
    assert cli.main([*argv[:-1], "paper", "--out", str(tmp_path / "sw")]) == 2  # another set: another grid


def genome_files(tmp_path):
    rng = np.random.default_rng(11)
    paths = []
    for k in range(2):
        path = tmp_path / f"g{k}.npz"
        save_genome(path, Genomes.random(rng, 1, hidden_max=4), sim=BASE)
        paths.append(path)
    return paths


def test_two_controllers_side_by_side_are_each_their_own_robustness_study(tmp_path, capsys):
    first, second = genome_files(tmp_path)
    out = tmp_path / "side"
    assert cli.main(["robustness", f"one={first}", "--group", f"pair={tmp_path}/g*.npz", "--steps", "40",
                     "--threads", "2", "--out", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in out.iterdir()) == ["robustness.json", "robustness.md"]
    saved = json.loads((out / "robustness.json").read_text())
    assert saved == printed and saved["conditions"] == [c.name for c in PAPER_CONDITIONS]
    rows = {r["label"]: r for r in saved["controllers"]}
    assert list(rows) == ["one", "g0", "g1"] and rows["g1"]["group"] == "pair" and rows["one"]["group"] is None
    from sandbox.genome import load_genome

    for label, path in (("one", first), ("g0", first), ("g1", second)):
        alone = robustness(load_genome(path), steps=40, base=BASE)  # the single study, in its own batch
        assert [rows[label]["distance"][r["condition"]] for r in alone.rows] == [r["distance"] for r in alone.rows]
        unchanged = alone.rows[0]["distance"]
        assert rows[label]["share"]["moon"] == alone.rows[5]["distance"] / unchanged
        assert rows[label]["kept"] == sum(s >= 0.5 for name, s in rows[label]["share"].items() if name != "unchanged")
    group = saved["groups"][0]
    assert group["members"] == ["g0", "g1"]
    assert group["median_share"]["mars"] == np.median([rows["g0"]["share"]["mars"], rows["g1"]["share"]["mars"]])
    table = (out / "robustness.md").read_text()
    assert "| condition | one | pair (median of 2) |" in table and "Group pair: conditions kept by each member" in table


def test_a_run_directory_stands_for_its_farthest_front_member(tmp_path, capsys):
    first, second = genome_files(tmp_path)
    run = tmp_path / "run"
    (run / "genomes").mkdir(parents=True)
    (run / "genomes" / "000001.npz").write_bytes(second.read_bytes())
    (run / "genomes" / "000002.npz").write_bytes(first.read_bytes())
    (run / "run.json").write_text(json.dumps({
        "config": {"steps": 5, "threads": 1, "method": "pde"}, "evaluations": 2, "wall_seconds": None,
        "history": [{"best_distance": 2.0, "hypervolume": 1.0}],
        "front": [{"hidden_units": 1, "distance": 1.0, "genome": "genomes/000001.npz"},
                  {"hidden_units": 2, "distance": 2.0, "genome": "genomes/000002.npz"}]}))
    assert cli.main(["robustness", str(run), str(first), "--steps", "20", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["controllers"]
    assert rows[0]["genome"] == str(run / "genomes" / "000002.npz") and rows[0]["distance"] == rows[1]["distance"]


@pytest.mark.parametrize("argv, message", [
    (["--group", "plain"], "NAME=PATTERN"),
    (["--group", "plain=nowhere*"], "matches"),
    (["a=assets/champion.npz", "a=assets/champion.npz"], "labelled 'a'"),
    ([], "name a controller"),
])
def test_bad_side_by_side_input_is_one_line(argv, message, capsys):
    assert cli.main(["robustness", *argv, "--steps", "10"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err


def test_bench_times_a_generation_in_one_world_and_in_n_worlds_in_turn(capsys):
    assert cli.main(["bench", "--worlds", "3", "--population", "4", "--steps", "10", "--repeats", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    w = report["worlds"]
    assert w["world_count"] == 3 and [len(t) for t in w["times"].values()] == [2, 2]
    assert w["seconds_per_generation_worlds"] == min(w["times"]["worlds"]) > 0
    assert w["creature_steps_per_second_worlds"] == 4 * 10 * 3 / w["seconds_per_generation_worlds"]
    assert w["target_met"] == (w["worlds_over_one"] <= 3)
    assert len(report["machine"]["load_before"]) == 3 and report["machine"]["cores"] >= 1
