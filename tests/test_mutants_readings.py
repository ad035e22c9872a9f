"""The readings study's driver with its two kinds of cell faked: the progress lines, the files of a
study directory, a resumed study recomputing nothing, a cell of other settings refused, and the
settings each run and screen is given. The real runs are the slow tier's (tests/test_readings_study.py)."""

import dataclasses
import json

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.genome import Genomes, load_genome
from sandbox.sim.motion import Motion
from sandbox.studies import readings
from sandbox.studies.readings import cells as readings_cells

NAMES = ("original", "search_cr0.5_mr0.2")  # the second shares the first's screen


def genome(marker: float) -> Genomes:
    g = Genomes.random(np.random.default_rng(0), 1, hidden_max=2)
    w_ih = g.w_ih.copy()
    w_ih[0, 0, 0] = marker
    return g.replace(w_ih=w_ih)


def fake_cell(study, r, seed, threads):
    assert isinstance(study, readings.ReadingsConfig) and threads in (1, 2)
    member = {"id": 3, "hidden_units": 1, "distance": 1.0 + seed + (0.5 if r.name != "original" else 0.0),
              "distance_5000": 2.0 * (seed + 1), "last_fifth": 0.5, "still_moving": seed == 0}
    cell = {"reading": r.name, "seed": seed, "settings": r.record(), "config": {"seed": seed}, "evaluations": 6,
            "front": [member], "best": member, "zero_hidden": None}
    timing = {"evolve_seconds": 1.0, "resimulate_seconds": 0.5, "front_size": 1, "load_average": [0.0] * 3}
    return cell, timing, (genome(seed + 0.25), 0)


def fake_screen(study, r, threads):
    assert isinstance(study, readings.ReadingsConfig) and threads in (1, 2)
    screen = {"reading": r.name, "settings": r.record(), "genomes": study.screen_genomes, "still_moving": 2,
              "last_fifth_max": 1.0, "last_fifth_median": 0.0, "distance_500_median": 0.5}
    return screen, {"seconds": 0.5, "load_average": [0.0] * 3}


EXPECTED_LOG = [
    "[1/6] original screen: 2/6 still moving (0.5 s)",
    "[2/6] original seed 0: best 1.00 m, 2.00 m in 5000 steps, still moving (1.5 s)",
    "[3/6] original seed 1: best 2.00 m, 4.00 m in 5000 steps, stopped (1.5 s)",
    "[4/6] search_cr0.5_mr0.2 screen (as original): 2/6 still moving (0.5 s)",
    "[5/6] search_cr0.5_mr0.2 seed 0: best 1.50 m, 2.00 m in 5000 steps, still moving (1.5 s)",
    "[6/6] search_cr0.5_mr0.2 seed 1: best 2.50 m, 4.00 m in 5000 steps, stopped (1.5 s)",
]


@pytest.fixture
def faked(monkeypatch):
    monkeypatch.setattr(readings_cells, "run_cell", fake_cell)
    monkeypatch.setattr(readings_cells, "run_screen", fake_screen)


def test_a_study_logs_each_cell_and_writes_its_directory(faked, tmp_path):
    from sandbox.studies.readings.report import markdown

    out = tmp_path / "study"
    lines = []
    summary = readings.run_readings_study(out, readings.TINY, NAMES, range(2), threads=1, log=lines.append)
    assert lines == EXPECTED_LOG
    assert json.loads((out / "study.json").read_text()) == dataclasses.asdict(readings.TINY)
    written = json.loads((out / "readings.json").read_text())
    assert written == json.loads(json.dumps(summary)) and written["threads"] == 1
    from sandbox import files

    assert written["source"] == json.loads(json.dumps(files.source_state()))
    assert written["versions"] == json.loads(json.dumps(files.versions()))
    assert [row["reading"] for row in written["choice"]] == list(NAMES) and written["confirm"] == []
    assert (out / "readings.md").read_text() == markdown(summary)
    cells = sorted(str(p.relative_to(out)) for p in out.glob("cells/*/*/*"))
    assert cells == [f"cells/{name}/{cell}/{f}" for name in NAMES for cell, fs in
                     ([("screen", ["screen.json", "timing.json"])] if name == "original" else []) +
                     [(f"seed0{s}", ["best.npz", "cell.json", "timing.json"]) for s in range(2)] for f in fs]
    assert load_genome(out / "cells/original/seed01/best.npz").w_ih[0, 0, 0] == np.float32(1.25)


def test_a_resumed_study_recomputes_nothing_and_logs_the_same(faked, tmp_path, monkeypatch):
    out = tmp_path / "study"
    readings.run_readings_study(out, readings.TINY, NAMES, range(2), threads=1)

    def never(*args):
        raise AssertionError("a stored cell was recomputed")

    monkeypatch.setattr(readings_cells, "run_cell", never)
    monkeypatch.setattr(readings_cells, "run_screen", never)
    lines = []
    readings.run_readings_study(out, readings.TINY, NAMES, range(2), threads=2, log=lines.append)
    assert lines == EXPECTED_LOG


def test_a_cell_of_other_settings_is_refused_naming_it(faked, tmp_path):
    out = tmp_path / "study"
    readings.run_readings_study(out, readings.TINY, ("original",), range(1), threads=1)
    path = readings.cell_dir(out, "original", 0) / "cell.json"
    cell = json.loads(path.read_text())
    cell["settings"]["text"] = "allowed"
    path.write_text(json.dumps(cell))
    with pytest.raises(UsageError, match=rf"^{readings.cell_dir(out, 'original', 0)} was computed with other "
                                         r"settings of original \(.*text.*\); use another output$"):
        readings.run_readings_study(out, readings.TINY, ("original",), range(1), threads=1)


def test_a_study_directory_of_other_sizes_is_refused(faked, tmp_path):
    out = tmp_path / "study"
    readings.run_readings_study(out, readings.TINY, ("original",), range(1), threads=1)
    with pytest.raises(UsageError):
        readings.run_readings_study(out, dataclasses.replace(readings.TINY, steps=21), ("original",), range(1))


def test_a_cells_directory_is_named_after_its_reading_and_seed(tmp_path):
    assert readings.cell_dir(tmp_path, "step_1/30", 3) == tmp_path / "cells" / "step_1_30" / "seed03"
    assert readings.cell_dir(tmp_path, "original", None) == tmp_path / "cells" / "original" / "screen"
    assert readings.cell_dir(tmp_path, "original", 12) == tmp_path / "cells" / "original" / "seed12"


def test_a_reading_records_its_settings_as_lists():
    r = readings.reading("force_tanh_cr0.5_mr0.2")
    assert r.record() == {"sim": [["touch", "force"], ["hidden_activation", "tanh"]],
                          "method": [["crossover", 0.5], ["mutation", 0.2]], "text": "allowed",
                          "baseline": "search_cr0.5_mr0.2"}


def test_a_runs_settings_are_the_studys_with_the_readings_changes():
    study = dataclasses.replace(readings.TINY, crossover=0.3, mutation=0.4)
    plain = readings.evolve_settings(study, readings.reading("original"), seed=4, threads=2)
    assert (plain.settings.population, plain.generations, plain.seed) == (6, 2, 4)
    assert (plain.settings.crossover, plain.settings.mutation) == (0.3, 0.4)
    assert plain.steps == 20 and plain.threads == 2 and plain.motion == "front"
    assert plain.sim == readings.sim_config(readings.reading("original"))
    searched = readings.evolve_settings(study, readings.reading("search_cr0.5_mr0.2"), seed=4, threads=1,
                                        population=9, generations=1)
    assert (searched.settings.crossover, searched.settings.mutation) == (0.5, 0.2)  # the reading's rates win
    assert (searched.settings.population, searched.generations) == (9, 1)
    direct = readings.evolve_settings(study, readings.reading("force_direct"), seed=0, threads=1)
    assert direct.settings.connectivity == "direct" and direct.sim.touch == "force"


def test_a_cells_run_records_its_figures_and_times(monkeypatch):
    seen = []
    front = [{"id": 11, "distance": 1.0, "hidden_units": 0}, {"id": 7, "distance": 3.0, "hidden_units": 2}]
    run = {"front": front, "config": {"threads": 2, "seed": 5}, "evaluations": 12, "wall_seconds": 0.0}
    population = type("Population", (), {"X": Genomes.concatenate([genome(0.5), genome(0.7)]), "ids": np.array([7, 11])})

    def fake_evolve(config):
        seen.append(config)
        return type("Result", (), {"run": run, "population": population})()

    monkeypatch.setattr(readings_cells, "evolve", fake_evolve)
    r = readings.reading("tanh")
    cell, timing, (X, row) = readings.run_cell(readings.TINY, r, 5, threads=2)
    assert seen[0].seed == 5 and seen[0].threads == 2 and seen[0].sim.hidden_activation == "tanh"
    assert cell == {"reading": "tanh", "seed": 5, "settings": r.record(), "config": {"seed": 5}, "evaluations": 12,
                    "front": front, "best": front[1], "zero_hidden": front[0]}
    assert row == 0 and X is population.X
    assert timing["evolve_seconds"] == 0.0 and timing["resimulate_seconds"] >= 0.0 and timing["front_size"] == 2
    assert len(timing["load_average"]) == 3
    front[0]["hidden_units"] = 1  # no member without hidden units: none to record
    assert readings.run_cell(readings.TINY, r, 5, threads=2)[0]["zero_hidden"] is None


def test_a_screen_measures_the_readings_first_draw(monkeypatch):
    from sandbox.evolution.evolve import build_method
    from sandbox.sim import motion

    seen = []

    def measure(genomes, sim, threads):
        seen.append((genomes, sim, threads))
        n = len(genomes)
        return Motion(np.full(n, 2.0), np.zeros(n), np.linspace(0.0, 1.0, n), np.ones(n, bool))

    monkeypatch.setattr(motion, "measure_motion", measure)
    r = readings.reading("init_scale_3")
    study = dataclasses.replace(readings.TINY, screen_genomes=7)  # not the runs' population (6)
    screen, timing = readings.run_screen(study, r, threads=2)
    genomes, sim, threads = seen[0]
    assert len(genomes) == 7
    config = readings.evolve_settings(study, r, study.screen_seed, 2, population=7, generations=1)
    method = build_method(config)
    rng = method.make_rng(readings.TINY.screen_seed)
    np.testing.assert_array_equal(genomes.w_ih, method.ask(rng, method.init(rng)).w_ih)
    assert sim == readings.sim_config(r) and threads == 2
    assert screen == {"reading": "init_scale_3", "settings": r.record(), "genomes": 7, "still_moving": 6,
                      "last_fifth_max": 1.0, "last_fifth_median": 0.5, "distance_500_median": 2.0}
    assert timing["seconds"] >= 0.0 and len(timing["load_average"]) == 3


def test_the_plan_names_its_readings_with_their_baselines_and_its_seeds():
    assert readings.plan(("search_cr0.5_mr0.2",), None, confirm=False) == (("original", "search_cr0.5_mr0.2"),
                                                                           range(10))
    names, seeds = readings.plan(("force_tanh_cr0.5_mr0.2", "tanh"), 3, confirm=True)
    assert names == ("original", "search_cr0.5_mr0.2", "force_tanh_cr0.5_mr0.2", "tanh") and seeds == range(10, 13)
    names, seeds = readings.plan(None, 10, confirm=False)
    assert sorted(names) == sorted(readings.READING_NAMES) and seeds == range(10)
    for name in names:  # every baseline is computed before the readings judged against it
        assert names.index(readings.reading(name).baseline) <= names.index(name)
    assert readings.plan(("tanh",), 1, confirm=False)[1] == range(1)
    names, seeds = readings.plan(("force_tanh_filter",), None, confirm=True, first=50)
    assert names == ("original", "force_tanh", "force_tanh_filter") and seeds == range(50, 70)
    with pytest.raises(UsageError, match="starts at seed 10 or 50"):
        readings.plan(("force_tanh_filter",), None, confirm=True, first=30)


@pytest.mark.parametrize("names, seeds, confirm, message", [
    (None, None, True, r"^--confirm needs --readings: the readings chosen on seeds 0-9$"),
    (("tanh",), 11, False, r"^--seeds must be in \[1, 10\] \(seeds 0-9 choose\), not 11$"),
    (("tanh",), 0, False, r"^--seeds must be in \[1, 10\] \(seeds 0-9 choose\), not 0$"),
    (("tanh",), 0, True, r"^--seeds must be at least 1, not 0$"),
    (("nope",), None, False, r"^unknown reading 'nope'; choose from original, "),
])
def test_a_bad_plan_is_refused_in_words(names, seeds, confirm, message):
    with pytest.raises(UsageError, match=message):
        readings.plan(names, seeds, confirm)


def test_a_reading_the_sandbox_cannot_run_is_refused_by_name(monkeypatch):
    lacking = readings.Reading("lacking", "needs what is not there", "allowed", sim=(("no_such_field", 1),))
    from sandbox.studies.readings import config

    monkeypatch.setattr(config, "READINGS", (*readings.READINGS, lacking))  # the catalog holds them
    monkeypatch.setattr(config, "READING_NAMES", (*readings.READING_NAMES, "lacking"))
    with pytest.raises(UsageError, match=r"^reading lacking needs the setting no_such_field, which this sandbox "
                                         r"does not have$"):
        readings.plan(("lacking",), None, confirm=False)


def test_a_foreign_directory_is_refused_as_not_a_readings_study(tmp_path):
    out = tmp_path / "study"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(UsageError, match=r"exists and is not a readings study directory \(no study.json"):
        readings.run_readings_study(out, readings.TINY, ("original",), range(1), threads=1)
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
