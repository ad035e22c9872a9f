"""The sensitivity study at its tiny size: the table's shape, each reading changing exactly what it
says in the recorded SimConfig, resuming from cells, bad input; the motor scales' physics; the path
measures behind claims 5 and 7."""

import dataclasses
import json
import math

import numpy as np
import pytest

from sandbox import sensitivity
from sandbox.config import SimConfig
from sandbox.errors import UsageError
from sandbox.path_claims import SEGMENT_METRES, SMOOTH_SECONDS, claim7, shape
from sandbox.robustness import PAPER_CONDITIONS
from sandbox.sim.model import build_model
from sandbox.sim.simulator import Controller, Simulator


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("sens") / "study"
    return out, sensitivity.run_study(out, sensitivity.TINY, threads=2)


def test_the_table_has_one_row_per_reading_over_every_seed(tiny):
    out, summary = tiny
    rows = summary["rows"]
    assert [r["reading"] for r in rows] == list(sensitivity.READING_NAMES)
    for row in rows:
        cells = summary["cells"][row["reading"]]
        best = [c["best_distance"] for c in cells]
        assert row["seeds"] == len(cells) == sensitivity.TINY.seeds and [c["seed"] for c in cells] == [0, 1]
        assert row["best_median"] == pytest.approx(np.median(best)) and row["best_iqr"][0] <= row["best_iqr"][1]
        zero = [c["zero_unit_distance"] for c in cells if c["zero_unit_distance"] is not None]
        assert row["zero_count"] == len(zero)
        for cell in cells:  # the 0-unit distance is the front's 0-unit member's
            members = [m["distance"] for m in cell["front"] if m["hidden_units"] == 0]
            assert cell["zero_unit_distance"] == (members[0] if members else None)
            assert cell["best_distance"] == max(m["distance"] for m in cell["front"])
    assert rows[0]["reading"] == "defaults" and rows[0]["p_vs_defaults"] is None
    assert all(r["p_vs_defaults"] is None or 0 < r["p_vs_defaults"] <= 1 for r in rows[1:])
    assert json.loads((out / "sensitivity.json").read_text())["rows"] == rows
    assert "| box_scaled |" in (out / "sensitivity.md").read_text()


def test_each_reading_changed_exactly_what_it_says_in_the_recorded_config(tiny):
    _, summary = tiny
    defaults = SimConfig().to_dict()
    for name in sensitivity.READING_NAMES:
        changes = dict(sensitivity.reading(name).changes)
        for cell in summary["cells"][name]:
            changed = {k: v for k, v in cell["sim"].items() if v != defaults[k]}
            assert changed == changes, name
    assert dict(sensitivity.reading("step_1/30").changes)["control_dt"] / 16 == pytest.approx(SimConfig().sim_dt)


def test_the_box_and_the_defaults_are_watched_under_the_papers_conditions(tiny):
    out, summary = tiny
    assert {"defaults", "box_scaled"} <= set(summary["watches"])
    assert list(summary["champion"]) == list(sensitivity.CHAMPION_WORLDS)
    assert all(isinstance(w["claim5"]["holds"], bool) for w in summary["champion"].values())
    for name, watch in summary["watches"].items():
        cells = summary["cells"][name]
        assert watch["seed"] == sensitivity.median_seed(cells)["seed"]
        assert set(watch["claim5"]["checks"]) and isinstance(watch["claim7"]["holds"], bool)
        record = json.loads((out / "watch" / name.replace("/", "_") / "robustness.json").read_text())
        assert record["sim"] == sensitivity.reading(name).sim().to_dict()
        assert [r["condition"] for r in record["rows"]] == [c.name for c in PAPER_CONDITIONS]


def test_a_second_run_resumes_from_the_cells_and_other_settings_are_refused(tiny, monkeypatch):
    out, summary = tiny

    def no_simulation(*args):
        raise AssertionError("a written cell was run again")

    monkeypatch.setattr(sensitivity, "run_cell", no_simulation)
    again = sensitivity.run_study(out, sensitivity.TINY, threads=1)
    assert again["rows"] == summary["rows"]
    with pytest.raises(UsageError, match="other settings"):
        sensitivity.run_study(out, dataclasses.replace(sensitivity.TINY, seeds=3))


def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys):
    assert sensitivity.main(["--out", str(tmp_path / "s"), "--readings", "defaults,nope", "--tiny"]) == 2
    assert sensitivity.main(["--out", str(tmp_path / "s"), "--seeds", "0"]) == 2
    assert sensitivity.main(["--out", str(tmp_path / "s"), "--bogus"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and "nope" in err[0] and "seeds" in err[1]
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "other.txt").write_text("x")
    with pytest.raises(UsageError, match="holds no study"):
        sensitivity.run_study(tmp_path / "full", sensitivity.TINY)


def test_motor_scales_multiply_the_mjcfs_speed_and_torque_limits():
    base = build_model(SimConfig())
    scaled = build_model(SimConfig(motor_speed_scale=0.5, motor_torque_scale=2.0))
    assert np.allclose(np.array(scaled.motor_v_max), 0.5 * np.array(base.motor_v_max))
    assert np.allclose(np.array(scaled.motor_tau_max), 2.0 * np.array(base.motor_tau_max))
    # A free-hanging leg driven at +-3 rad/s: the halved speed limit clamps it at 1.5 rad/s, and
    # a doubled torque limit doubles its saturated acceleration from rest (over a first control
    # step of 1/480 s, short enough that the servo stays saturated under both limits).
    target = np.tile(np.tile([-3.0, 3.0], 4), (1, 120, 1))
    rates = {}
    for key, cfg in {"base": SimConfig(), "slow": SimConfig(motor_speed_scale=0.5),
                     "strong": SimConfig(motor_torque_scale=2.0)}.items():
        cfg = cfg.replace(fixed_base=True, ground=False, gravity=0.0, control_dt=1 / 480, substeps=1)
        sim = Simulator(cfg, world_count=1, steps=120, record=True)
        angle = sim.run(Controller.open_loop(target)).record["joint_angle"][0, :, 0]
        rates[key] = np.diff(angle) / cfg.control_dt
    assert abs(rates["slow"][-10:]).max() == pytest.approx(1.5, rel=0.05)
    assert rates["strong"][0] / rates["base"][0] == pytest.approx(2.0, rel=0.05)


def circle(radius, turns, clockwise=False, points=6001, dt=1 / 60):
    angle = np.linspace(0, 2 * math.pi * turns, points) * (-1 if clockwise else 1)
    return np.stack([radius * np.sin(angle), radius * (1 - np.cos(angle)), np.zeros(points)], 1)


def test_path_shape_of_a_line_and_of_left_and_right_circles():
    line = np.stack([np.linspace(0, 10, 3001), np.zeros(3001), np.zeros(3001)], 1)
    assert shape(line, 1 / 60)["straightness"] == pytest.approx(1.0) and shape(line, 1 / 60)["turning_deg"] == 0
    left, right = shape(circle(5.0, 0.75), 1 / 60), shape(circle(5.0, 0.75, clockwise=True), 1 / 60)
    kept = 1 - SMOOTH_SECONDS * 60 / 6000  # the moving average drops one window of the 6000 steps
    ends = math.degrees(1.5 * SEGMENT_METRES / 5.0)  # headings start and end within 1.5 segments of the ends
    assert left["turning_deg"] == pytest.approx(270 * kept, abs=ends)
    assert right["turning_deg"] == pytest.approx(-270 * kept, abs=ends)
    assert left["curvature"] == pytest.approx(1 / 5.0, rel=0.02)  # the mean signed curvature is 1/R
    chord = 2 * math.sin(math.radians(270 * kept) / 2) / math.radians(270 * kept)  # chord / arc
    assert left["straightness"] == pytest.approx(chord, rel=0.02)


def test_claim7_reads_a_flipped_turn_and_nearly_a_circle():
    def m(distance, straightness, turning, half_straightness=0.5, off_axis=30.0):
        return {"distance": distance, "straightness": straightness, "turning_deg": turning,
                "second_half": {"straightness": half_straightness, "off_axis_deg": off_axis}}
    measures = {"unchanged": m(10, 0.5, 180), "front legs mass x2": m(8, 0.8, 90), "back legs mass x2": m(5, 0.1, 330),
                "torso mass x2": m(9, 0.6, 120, 0.9, 5.0), "FL+BR legs mass x2": m(7, 0.5, 120),
                "FR+BL legs mass x2": m(6, 0.4, -150)}
    assert claim7(measures)["holds"]
    measures["FR+BL legs mass x2"] = m(6, 0.4, 150)
    result = claim7(measures)
    assert not result["holds"] and [k for k, ok in result["checks"].items() if not ok] == ["FR+BL: turn flips"]
