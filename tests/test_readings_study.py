"""The readings study (`sandbox readings`) at its tiny size: the table rebuilt from its cells, a
removed cell recomputed alone to the same bytes, a reading's settings reaching the simulation, the
saved best member re-simulating to its recorded distances; the registry and bad input."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.genome import load_genome
from sandbox.sim.motion import LONG_STEPS, STILL_MOVING_M
from sandbox.sim.rollout import evaluate_genomes
from sandbox.studies import readings

# torque_5nm changes a SimConfig field that exists on every branch of the sandbox, so its cells
# differ from the defaults' only by the physics
CHANGED = "torque_5nm"


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("readings") / "study"
    status = cli.main(["readings", "--tiny", "--readings", CHANGED, "--threads", "2", "--out", str(out)])
    assert status == 0
    return out, json.loads((out / "readings.json").read_text())


def _cell(out, name, seed):
    return json.loads((readings.cell_dir(out, name, seed) / "cell.json").read_text())


@pytest.mark.slow
def test_the_tiny_study_writes_one_row_per_reading_from_its_cells(tiny):
    out, summary = tiny
    rows = summary["choice"]
    assert [r["reading"] for r in rows] == ["original", CHANGED] and summary["confirm"] == []
    for row in rows:
        assert row["seeds"] == [0, 1]
        cells = [_cell(out, row["reading"], s) for s in (0, 1)]
        for cell in cells:  # the best is the front's farthest; moving is the last fifth against the threshold
            assert cell["best"]["distance"] == max(m["distance"] for m in cell["front"])
            assert all(m["still_moving"] == (m["last_fifth"] > STILL_MOVING_M) for m in cell["front"])
            zero = [m for m in cell["front"] if m["hidden_units"] == 0]
            assert cell["zero_hidden"] == (zero[0] if zero else None)
        assert row["best_distance_median"] == pytest.approx(np.median([c["best"]["distance"] for c in cells]))
        assert row["still_moving_seeds"] == [c["seed"] for c in cells if c["best"]["still_moving"]]
        assert row["screen"][1] == readings.TINY.screen_genomes
    assert rows[0]["p_distance"] is None and 0 < rows[1]["p_distance"] <= 1
    table = (out / "readings.md").read_text()
    assert f"| {CHANGED} | allowed |" in table and "| original | original |" in table


@pytest.mark.slow
def test_a_readings_settings_reach_the_simulation(tiny):
    out, _ = tiny
    for seed in (0, 1):
        original, changed = _cell(out, "original", seed), _cell(out, CHANGED, seed)
        assert changed["config"]["sim"]["motor_torque_scale"] == pytest.approx(1 / 6)
        assert original["config"]["sim"]["motor_torque_scale"] == 1.0
        # the same seed draws the same initial population, so only the physics can differ
        assert [m["distance"] for m in changed["front"]] != [m["distance"] for m in original["front"]]


@pytest.mark.slow
def test_the_saved_best_member_resimulates_to_its_recorded_distances(tiny):
    out, _ = tiny
    study, r = readings.TINY, readings.reading(CHANGED)
    cell = _cell(out, CHANGED, 1)
    genome = load_genome(readings.cell_dir(out, CHANGED, 1) / "best.npz")
    sim = readings.sim_config(r)
    assert evaluate_genomes(genome, study.steps, sim).distance[0] == pytest.approx(cell["best"]["distance"], abs=1e-6)
    assert evaluate_genomes(genome, LONG_STEPS, sim).distance[0] == pytest.approx(
        cell["best"]["distance_5000"], abs=1e-6)


@pytest.mark.slow
def test_a_removed_cell_is_recomputed_alone_to_the_same_bytes(tiny):
    out, summary = tiny
    removed = readings.cell_dir(out, CHANGED, 1)
    before = (removed / "cell.json").read_bytes()
    kept = {p: p.stat().st_mtime_ns for p in out.glob("cells/*/*/*.json") if removed not in p.parents}
    for path in removed.iterdir():
        path.unlink()
    removed.rmdir()
    assert cli.main(["readings", "--tiny", "--readings", CHANGED, "--threads", "1", "--out", str(out)]) == 0
    assert (removed / "cell.json").read_bytes() == before  # other threads, same result
    assert {p: p.stat().st_mtime_ns for p in kept} == kept  # nothing else recomputed
    again = json.loads((out / "readings.json").read_text())
    timeless = [{k: v for k, v in r.items() if "seconds" not in k} for r in summary["choice"]]
    assert [{k: v for k, v in r.items() if "seconds" not in k} for r in again["choice"]] == timeless


def test_the_registry_names_each_reading_once_with_its_text_and_a_baseline_it_holds():
    names = readings.READING_NAMES
    assert len(set(names)) == len(names) and names[0] == "original"
    assert readings.reading("original").sim == () and readings.reading("original").method == ()
    for r in readings.READINGS:
        assert r.text in readings.TEXT and r.baseline in names and r.why
    for combination in ("force_tanh", "force_direct", "force_direct_tanh", "direct_tanh", "clock_direct"):
        assert combination in names
    assert readings.reading("init_scale_3").text == "excluded" and readings.reading("clock_direct").text == "beyond"
    # the rates decide nothing before the first generation: a search reading shares its start's screen
    assert readings.screen_source(readings.reading("search_cr0.5_mr0.2")).name == "original"
    assert readings.screen_source(readings.reading("force_tanh_cr0.5_mr0.2")).name == "force_tanh"
    assert readings.screen_source(readings.reading("init_scale_3")).name == "init_scale_3"


def test_a_reading_whose_setting_the_sandbox_lacks_is_named_before_any_work():
    fake = readings.Reading("x", "a setting nobody has", "allowed", sim=(("no_such_field", 1),),
                            method=(("no_such_option", 2),))
    assert readings.missing_settings(fake) == ["no_such_field", "no_such_option"]
    assert readings.missing_settings(readings.reading(CHANGED)) == []


def test_confirmation_runs_seeds_10_to_29_with_the_baselines():
    names, seeds = readings.plan((CHANGED,), None, confirm=True)
    assert names == ("original", CHANGED) and seeds == range(10, 30)
    assert readings.plan(("search_cr0.5_mr0.2",), 3, confirm=False)[1] == range(3)
    with pytest.raises(UsageError, match="unknown reading 'nope'"):
        readings.plan(("nope",), None, confirm=False)


def test_an_unknown_reading_is_one_line_and_exit_2(tmp_path, capsys):
    status = cli.main(["readings", "--tiny", "--readings", "nope", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and err[0].startswith("sandbox: error: unknown reading 'nope'")
    assert not (tmp_path / "r").exists()
