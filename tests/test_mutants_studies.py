"""The studies' bookkeeping, with the evolution and the simulation replaced by fakes whose answers
are known: the readings study's worlds, screen, best member and its file; the paper's typical run
(the walker judged on the farthest member, and `--typical` reaching the stage); the side-by-side
robustness table's medians, counts and threshold."""

import argparse
import dataclasses
import json

import numpy as np
import pytest

from sandbox.genome import Genomes, load_genome, save_genome
from sandbox.sim import motion as motion_module
from sandbox.sim.config import ORIGINAL_READINGS, SimConfig
from sandbox.sim.motion import STILL_MOVING_M, Motion
from sandbox.sim.worlds import PAPER_CONDITIONS
from sandbox.studies import readings
from sandbox.studies import robustness as rc


def marked(markers) -> Genomes:
    """One genome per marker, told apart by w_ih[0, 0] = marker (the fakes read it back)."""
    g = Genomes.random(np.random.default_rng(1), len(markers), hidden_max=2)
    w_ih = g.w_ih.copy()
    w_ih[:, 0, 0] = markers
    return g.replace(w_ih=w_ih)


def motion_from_markers(genomes, sim=None, threads=1) -> Motion:
    """A fake `measure_motion`: a genome's last-fifth displacement is its marker [m]."""
    last = np.asarray(genomes.w_ih[:, 0, 0], np.float64)
    n = len(last)
    return Motion(distance_500=np.full(n, 1.0), distance_5000=10 * last, last_fifth=last, valid=np.ones(n, bool))


# -- the readings study

@pytest.mark.parametrize("r", readings.READINGS, ids=readings.READING_NAMES)
def test_a_readings_world_is_the_original_readings_changed_by_its_own_settings(r):
    sim = readings.sim_config(r)
    own = dict(r.sim)
    for name, value in own.items():
        assert getattr(sim, name) == value, name
    for name, value in ORIGINAL_READINGS:
        if name not in own:
            assert getattr(sim, name) == value, name


def test_the_force_and_tanh_readings_run_their_own_readings_not_the_original_ones():
    assert readings.sim_config(readings.reading("touch_force")).touch == "force"
    assert readings.sim_config(readings.reading("tanh")).hidden_activation == "tanh"
    original = readings.sim_config(readings.reading("original"))
    assert (original.touch, original.hidden_activation) == ("contact", "logistic")


def test_the_screen_counts_the_genomes_still_moving_not_those_that_moved_at_all(monkeypatch):
    last = np.array([0.0, 0.5 * STILL_MOVING_M, 2.0 * STILL_MOVING_M, STILL_MOVING_M, 5.0 * STILL_MOVING_M, 1e-7])
    monkeypatch.setattr(motion_module, "measure_motion", lambda genomes, sim, threads: Motion(
        np.arange(len(last), dtype=float), np.zeros(len(last)), last, np.ones(len(last), bool)))
    study = dataclasses.replace(readings.TINY, screen_genomes=len(last))
    screen, _ = readings.run_screen(study, readings.reading("original"), threads=1)
    assert screen["genomes"] == len(last)
    assert screen["still_moving"] == 2  # over the threshold, not merely above 0 (4) or at it (3)
    assert screen["last_fifth_max"] == 5.0 * STILL_MOVING_M
    assert screen["distance_500_median"] == pytest.approx(2.5)


class FakeRun:
    """What `evolve` returns, with a front whose farthest member is neither first in the front nor in
    the population."""

    def __init__(self):
        self.front = [{"id": 11, "distance": 1.0, "hidden_units": 0},
                      {"id": 7, "distance": 3.0, "hidden_units": 2},
                      {"id": 5, "distance": 2.0, "hidden_units": 3}]
        self.run = {"front": self.front, "config": {"threads": 2, "seed": 0}, "evaluations": 12, "wall_seconds": 0.5}
        self.population = type("Population", (), {"X": marked([0.9, 0.5, 0.11, 0.7]),
                                                   "ids": np.array([9, 5, 11, 7])})()


def test_a_cells_best_member_is_the_farthest_and_its_genome_is_saved(monkeypatch, tmp_path):
    from sandbox.studies.readings import cells

    monkeypatch.setattr(cells, "evolve", lambda config: FakeRun())
    cell, timing = readings.ensure(tmp_path, readings.TINY, readings.reading("original"), 0, threads=1)
    assert cell["best"] == FakeRun().front[1] and cell["zero_hidden"] == FakeRun().front[0]
    assert "threads" not in cell["config"]
    saved = load_genome(readings.cell_dir(tmp_path, "original", 0) / "best.npz")
    assert saved.w_ih[0, 0, 0] == np.float32(0.7)  # the population's row of id 7 (row 3; front index 1)
    np.testing.assert_array_equal(saved.w_ih, FakeRun().population.X[3].w_ih)


# -- the paper's typical run

def write_runs(out_dir, fronts: dict[int, list[tuple[float, float]]]) -> dict:
    """Run directories under out_dir/seeds/runs: per seed a front of (distance, marker) members, in
    the hidden-unit order run.json keeps (so the farthest need not be first)."""
    from sandbox.studies.paper import stages

    runs = {}
    for seed, members in fronts.items():
        directory = stages.run_dir(out_dir, seed) / "genomes"
        directory.mkdir(parents=True)
        front = []
        for k, (distance, marker) in enumerate(members):
            save_genome(directory / f"{k}.npz", marked([marker]))
            front.append({"id": 100 * seed + k, "distance": distance, "hidden_units": k, "genome": f"genomes/{k}.npz"})
        runs[seed] = {"front": front, "history": [{"best_distance": max(d for d, _ in members)}]}
    return runs


# seed: (distance, marker) per front member; the marker is the fake last-fifth displacement. The
# farthest member of seeds 0 and 2 still moves, seed 1's does not (its first member does).
FRONTS = {0: [(0.5, 0.0), (1.0, 1.0)], 1: [(0.5, 1.0), (2.0, 0.0)], 2: [(3.0, 1.0), (0.2, 0.0)]}


def test_the_walker_is_judged_on_each_seeds_farthest_member(monkeypatch, tmp_path):
    from sandbox.studies.paper import stages

    monkeypatch.setattr(motion_module, "measure_motion", motion_from_markers)
    motion = stages.best_members_motion(tmp_path, write_runs(tmp_path, FRONTS), threads=1)
    assert {s: m["id"] for s, m in motion.items()} == {0: 1, 1: 101, 2: 200}
    assert {s: m["still_moving"] for s, m in motion.items()} == {0: True, 1: False, 2: True}


@pytest.mark.parametrize("rule, seed", [("walker", 0), ("median", 1)])
def test_the_typical_stage_follows_its_rule(monkeypatch, tmp_path, rule, seed):
    """Best distances 1, 2, 3 m; seeds 0 and 2 walk. median: seed 1; walker: the lower middle of the
    walkers, seed 0."""
    from sandbox.studies.paper import stages
    from sandbox.studies.paper.config import QUICK

    monkeypatch.setattr(motion_module, "measure_motion", motion_from_markers)
    monkeypatch.setattr(stages, "simulate", lambda genomes, steps, threads: {
        "distance": np.ones(len(genomes)), "valid": np.ones(len(genomes), bool),
        "torso_path": np.zeros((len(genomes), steps + 1, 3)), "joint_angle": np.zeros((len(genomes), steps + 1, 8)),
        "touch": np.zeros((len(genomes), steps + 1, 4)), "t": np.arange(steps + 1) / 60})
    runs = write_runs(tmp_path, FRONTS)
    stage = stages.typical_stage(dataclasses.replace(QUICK, typical=rule), tmp_path, runs, threads=1)
    typical = json.loads((stage / "typical.json").read_text())
    assert typical["seed"] == seed and typical["typical"] == rule
    assert typical["rule"] == stages.TYPICAL_RULES[rule]
    assert ("best_motion" in typical) == (rule == "walker")


@pytest.mark.parametrize("given, expected", [([], "walker"), (["--typical", "median"], "median"),
                                             (["--typical", "walker"], "walker")])
def test_the_typical_option_reaches_the_studys_settings(monkeypatch, tmp_path, given, expected):
    import sandbox.studies.paper as paper_study
    from sandbox.commands import paper

    class Reached(Exception):
        pass

    def run_paper(config, *args, **kwargs):
        raise Reached(config)

    monkeypatch.setattr(paper_study, "run_paper", run_paper)
    parser = argparse.ArgumentParser()
    paper.add_arguments(parser)
    with pytest.raises(Reached) as reached:
        paper.run(parser.parse_args(["--out", str(tmp_path / "p"), "--quick", *given]))
    assert reached.value.args[0].typical == expected


# -- the side-by-side robustness table

NAMES = [c.name for c in PAPER_CONDITIONS]


def row(label, group, shares: dict) -> dict:
    share = {name: shares.get(name, 1.0) for name in NAMES}
    share["unchanged"] = 1.0
    return {"label": label, "group": group, "share": share, "distance": {n: 10.0 * s for n, s in share.items()},
            "kept": rc.kept_count(share, PAPER_CONDITIONS)}


def test_a_share_of_exactly_a_half_is_kept_and_just_below_it_is_not():
    assert rc.KEPT == 0.5  # "a half", as the module and docs/reference/worlds.md define keeping a condition
    just_below = float(np.nextafter(0.5, 0.0))
    share = {name: 0.0 for name in NAMES}
    share.update({"friction 0": 0.5, "friction 5": just_below, "friction 10": 0.47, "moon": None, "mars": 3.0})
    assert rc.kept_count(share, PAPER_CONDITIONS) == 2  # friction 0 and mars; the unchanged world never counts
    assert rc.kept_count({name: 1.0 for name in NAMES}, PAPER_CONDITIONS) == len(NAMES) - 1


def test_a_groups_share_is_the_median_of_its_members_and_its_count_is_the_medians():
    """Three members: the median of (0.1, 0.6, 0.65) is 0.6 (kept), their mean 0.45 (not); the first
    member keeps nothing, the group's medians keep two conditions."""
    bad = {name: 0.0 for name in NAMES[1:]}
    rows = [row("a", "g", {**bad, "friction 0": 0.1, "moon": 0.2}),
            row("b", "g", {**bad, "friction 0": 0.6, "moon": 0.9}),
            row("c", "g", {**bad, "friction 0": 0.65, "moon": 0.95}),
            row("alone", None, {})]
    assert rows[0]["kept"] == 0
    (group,) = rc.group_medians(rows, PAPER_CONDITIONS)
    assert group["members"] == ["a", "b", "c"]
    assert group["median_share"]["friction 0"] == pytest.approx(0.6)
    assert group["median_share"]["moon"] == pytest.approx(0.9)
    assert group["kept"] == 2
    assert group["median_unchanged_distance"] == 10.0


def test_a_groups_median_leaves_out_members_without_a_share():
    rows = [row("a", "g", {}), row("b", "g", {}), row("c", "g", {})]
    rows[0]["share"]["mars"] = None
    rows[1]["share"]["mars"], rows[2]["share"]["mars"] = 0.2, 0.4
    (group,) = rc.group_medians(rows, PAPER_CONDITIONS)
    assert group["median_share"]["mars"] == pytest.approx(0.3)
    rows[1]["share"]["mars"] = rows[2]["share"]["mars"] = None
    assert rc.group_medians(rows, PAPER_CONDITIONS)[0]["median_share"]["mars"] is None


def test_side_by_side_shares_are_distances_over_the_unchanged_worlds(monkeypatch, tmp_path):
    from sandbox.genome import Scores
    from sandbox.sim import rollout

    distances = np.linspace(4.0, 0.0, len(NAMES))  # the unchanged world first: 4 m

    def in_worlds(genome, worlds, steps, threads):
        assert len(worlds) == len(NAMES) and steps == 30
        return Scores(distances[None], np.ones((1, len(NAMES)), bool))

    monkeypatch.setattr(rollout, "evaluate_in_worlds", in_worlds)
    for k in range(2):
        save_genome(tmp_path / f"g{k}.npz", marked([0.1 * k]))
    result = rc.side_by_side([rc.Controller("g0", str(tmp_path / "g0.npz"), "pair"),
                              rc.Controller("g1", str(tmp_path / "g1.npz"), "pair")], steps=30,
                             bases=[SimConfig(), SimConfig()])
    first = result["controllers"][0]
    assert first["share"] == {n: pytest.approx(d / 4.0) for n, d in zip(NAMES, distances)}
    assert first["kept"] == int(np.sum(distances[1:] / 4.0 >= 0.5))
    assert result["groups"][0]["kept"] == first["kept"] and result["kept_share"] == rc.KEPT
