"""The sensitivity study at its tiny size: the table's shape, each reading changing exactly what it
says in the recorded SimConfig, resuming from cells, bad input; the motor scales' physics; the path
measures behind claims 5 and 7."""

import dataclasses
import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.studies import sensitivity
from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError
from sandbox.studies.robustness import PAPER_CONDITIONS
from sandbox.sim.model import build_model
from sandbox.sim.simulator import Controller, Simulator

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("sens") / "study"
    return out, sensitivity.run_sensitivity_study(out, sensitivity.TINY, threads=2)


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
        changes = dict(sensitivity.sensitivity_reading(name).changes)
        for cell in summary["cells"][name]:
            changed = {k: v for k, v in cell["sim"].items() if v != defaults[k]}
            assert changed == changes, name
    assert dict(sensitivity.sensitivity_reading("step_1/30").changes)["control_dt"] / 16 == pytest.approx(SimConfig().sim_dt)


def test_the_box_and_the_defaults_are_watched_under_the_papers_conditions(tiny):
    out, summary = tiny
    assert {"defaults", "box_scaled"} <= set(summary["watches"])
    assert list(summary["champion"]) == list(sensitivity.CHAMPION_WORLDS)
    verdicts = ("holds", "partly", "does not hold")
    assert all(w["claim5"]["verdict"] in verdicts for w in summary["champion"].values())
    for name, watch in summary["watches"].items():
        cells = summary["cells"][name]
        assert watch["seed"] == sensitivity.median_seed(cells)["seed"]
        assert watch["claim5"]["parts"] and watch["claim7"]["verdict"] in verdicts  # judged as `sandbox paper` judges
        record = json.loads((out / "watch" / name.replace("/", "_") / "robustness.json").read_text())
        assert record["sim"] == sensitivity.sensitivity_reading(name).sim().to_dict()
        assert [r["condition"] for r in record["rows"]] == [c.name for c in PAPER_CONDITIONS]


def test_a_second_run_resumes_from_the_cells_and_other_settings_are_refused(tiny, monkeypatch):
    out, summary = tiny

    def no_simulation(*args):
        raise AssertionError("a written cell was run again")

    monkeypatch.setattr(sensitivity.study, "run_sensitivity_cell", no_simulation)
    again = sensitivity.run_sensitivity_study(out, sensitivity.TINY, threads=1)
    assert again["rows"] == summary["rows"]
    with pytest.raises(UsageError, match="other settings"):
        sensitivity.run_sensitivity_study(out, dataclasses.replace(sensitivity.TINY, seeds=3))


def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys):
    assert cli.main(["sensitivity", "--out", str(tmp_path / "s"), "--readings", "defaults,nope", "--tiny"]) == 2
    assert cli.main(["sensitivity", "--out", str(tmp_path / "s"), "--seeds", "0"]) == 2
    assert cli.main(["sensitivity", "--out", str(tmp_path / "s"), "--bogus"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and "nope" in err[0] and "seeds" in err[1]
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "other.txt").write_text("x")
    with pytest.raises(UsageError, match="not a study directory"):
        sensitivity.run_sensitivity_study(tmp_path / "full", sensitivity.TINY)


def test_motor_scales_multiply_the_mjcfs_speed_and_torque_limits():
    base = build_model(SimConfig())
    scaled = build_model(SimConfig(motor_speed_scale=0.5, motor_torque_scale=2.0))
    assert np.allclose(np.array(scaled.motor_v_max), 0.5 * np.array(base.motor_v_max))
    assert np.allclose(scaled.motor_tau_max.numpy(), 2.0 * base.motor_tau_max.numpy())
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
