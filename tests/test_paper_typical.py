"""Which run `sandbox paper` judges the claims on: by default the median run among those whose best
member walks by the gait criterion, falling back to the still moving, then to all runs."""

from __future__ import annotations

import json
import shutil

import pytest

from sandbox.studies.paper import stages


def runs_of(best: dict) -> dict:
    return {seed: {"history": [{"best_distance": d}]} for seed, d in best.items()}


BEST = {0: 3.0, 1: 1.0, 2: 4.0, 3: 2.0, 4: 5.0}
MOVING = {0: True, 1: True, 2: True, 3: False, 4: True}


@pytest.mark.parametrize("walks, pool, typical", [
    ({0: False, 1: True, 2: True, 3: False, 4: False}, "walks", 1),  # walkers at 1 and 4 m: the lower middle
    ({0: False, 1: False, 2: False, 3: False, 4: True}, "walks", 4),  # one walker, the farthest run
    ({0: False, 1: False, 2: False, 3: False, 4: False}, "still moving", 0),  # none walks: 1, 3, 4, 5 m move
])
def test_the_typical_walker_is_the_median_among_the_runs_whose_best_member_walks(walks, pool, typical):
    assert stages.typical_pool(runs_of(BEST), "walker", MOVING, walks)[1] == pool
    assert stages.typical_seed(runs_of(BEST), "walker", MOVING, walks) == typical


def test_with_neither_walkers_nor_moving_runs_the_typical_run_is_the_median_of_all():
    nothing = {s: False for s in BEST}
    assert stages.typical_pool(runs_of(BEST), "walker", nothing, nothing) == (list(BEST), "all")
    assert stages.typical_seed(runs_of(BEST), "walker", nothing, nothing) == 0  # 3.0 m, the median of five


def test_the_moving_rule_ignores_the_gait_criterion_and_median_ignores_both():
    walks = {s: s == 4 for s in BEST}
    assert stages.typical_seed(runs_of(BEST), "moving", MOVING, walks) == 0  # moving: 1, 3, 4, 5 m
    assert stages.typical_seed(runs_of(BEST), "median", MOVING, walks) == 0
    with pytest.raises(ValueError):
        stages.typical_pool(runs_of(BEST), "walking", MOVING, walks)


def test_every_rule_and_only_those_is_a_choice_of_the_command(tmp_path, capsys):
    import re

    from sandbox.cli import main

    assert main(["paper", "--out", str(tmp_path / "out"), "--quick", "--typical", "walking"]) == 2
    choices = re.search(r"invalid choice: 'walking' \(choose from (.*)\)", capsys.readouterr().err).group(1)
    assert [c.strip(" '") for c in choices.split(",")] == list(stages.TYPICAL_RULES)
    assert not (tmp_path / "out").exists()


def test_best_members_gait_reads_run_json_verdicts_and_judges_the_rest(tmp_path):
    """A run that recorded its best member's verdict is not re-simulated (the verdict is taken as
    written, here a deliberately wrong one); one that did not is judged as `sandbox.sim.gait` judges it."""
    from sandbox.genome import load_genome
    from sandbox.sim.gait import judge, measure_gaits
    from sandbox.studies.paper.config import PaperConfig

    champion = PaperConfig().champion_path()
    for seed in (0, 1):
        stages.run_dir(tmp_path, seed).mkdir(parents=True)
        shutil.copy(champion, stages.run_dir(tmp_path, seed) / "best.npz")
    recorded = {"id": 7, "distance": 6.5, "genome": "best.npz", "walks": True, "gait_fails": []}
    runs = {0: {"front": [recorded]}, 1: {"front": [{**recorded, "id": 8}]}}
    del runs[1]["front"][0]["walks"], runs[1]["front"][0]["gait_fails"]
    found = stages.best_members_gait(tmp_path, runs, threads=1)
    assert found[0] == {"id": 7, "walks": True, "gait_fails": []}
    expected = judge(measure_gaits(load_genome(champion))[0])
    assert found[1] == {"id": 8, "walks": expected.walks,
                        "gait_fails": [p.name for p in expected.parts if not p.passed]}
    json.dumps(found)  # typical.json holds it
