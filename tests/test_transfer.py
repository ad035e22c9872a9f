"""The second engine: controllers re-simulated in MuJoCo (`sandbox.sim.mujoco_engine`, `sandbox transfer`).

Measured first (MuJoCo 4.0.1, the shipped MJCF, the default world): the shipped champion walks
5.557 m in 500 steps in MuJoCo against 8.053 m in the sandbox (ratio 0.690), along the same
heading (-x, the headings' cosine 0.999); over 5000 steps it walks 8.08 m in MuJoCo against
33.25 m (ratio 0.243): it goes on past the first 500 steps but slows down far more than in the
sandbox (0.12 m over the last 1000 steps against 2.70 m), its torso up at 1.81 m (1.78 m in
the sandbox; standing: 2.5 m).
docs/reference/physics.md, "A second engine: MuJoCo".
"""

import json
import pathlib

import numpy as np
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.genome import load_genome
from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.rollout import rollout

CHAMPION = pathlib.Path(__file__).resolve().parents[1] / "assets" / "champion.npz"
# The champion's 500-step MuJoCo distance must be at least this share of the sandbox's: measured
# 0.690; 0.5 leaves room for another platform's rounding (the gait is chaotic over hundreds of
# steps) but fails a controller that merely shuffles or walks off in another engine's way.
CHAMPION_SHARE_500 = 0.5


def test_the_champion_walks_in_mujoco_most_of_its_sandbox_distance_in_500_steps():
    genome = load_genome(CHAMPION)
    sandbox = rollout(genome, 500, record=True)
    mujoco = mujoco_engine.rollout(genome, 500)
    assert mujoco.valid
    assert mujoco.distance >= CHAMPION_SHARE_500 * sandbox.distance, (mujoco.distance, sandbox.distance)
    heading = lambda path: (path[-1, :2] - path[0, :2]) / np.linalg.norm(path[-1, :2] - path[0, :2])  # noqa: E731
    assert heading(mujoco.torso_path) @ heading(sandbox.trajectory.torso_pos) > 0.95  # the same way


@pytest.mark.slow
def test_the_champion_keeps_walking_in_mujoco_over_5000_steps_at_a_slower_pace():
    """Measured 8.08 m in MuJoCo against 33.25 m in the sandbox (0.243) and against its own 5.56 m
    at 500 steps: it goes on, slower; 0.2 is the share asserted (the measurement less a margin)."""
    genome = load_genome(CHAMPION)
    mujoco = mujoco_engine.rollout(genome, 5000)
    sandbox = rollout(genome, 5000, record=False)
    assert mujoco.valid and mujoco.distance >= 0.2 * sandbox.distance, (mujoco.distance, sandbox.distance)
    assert mujoco.distance > 1.2 * mujoco_engine.rollout(genome, 500).distance  # farther than at 500 steps
    assert np.nanmin(mujoco.torso_path[-1000:, 2]) > 1.5  # on its legs (standing: 2.5 m; lying: 0.5 m)


@pytest.mark.parametrize("activation", ["tanh", "logistic"])
def test_the_network_gives_the_sandboxs_motor_targets_from_the_same_readings(activation):
    """The NumPy float64 network against the simulator's float32 one, fed the sandbox's recorded
    readings of the first control steps (binary touch, which the record holds, so the recorded
    touch is the sensor the network read)."""
    genome = load_genome(CHAMPION)
    sim = SimConfig(touch="contact", hidden_activation=activation)
    sandbox = rollout(genome, 3, sim=sim, record=True)
    world = mujoco_engine.build_world(sim)
    for t in range(3):
        s = np.concatenate([sandbox.trajectory.joint_angle[t], sandbox.trajectory.touch[t]])
        u = mujoco_engine.network(genome, sim, world.v_max, s, t / 60)
        np.testing.assert_allclose(u, sandbox.motor_u[t], rtol=0, atol=1e-4)


def test_the_start_pose_reads_no_touch_in_either_engine():
    """The feet start exactly on the ground, not below it: both engines' first touch reading is 0."""
    import mujoco

    world = mujoco_engine.build_world(SimConfig())
    data = mujoco.MjData(world.model)
    mujoco.mj_forward(world.model, data)
    assert np.all(mujoco_engine.read_sensors(world, data)[8:] == 0)
    assert np.all(rollout(load_genome(CHAMPION), 1, record=True).trajectory.touch[0] == 0)


def test_the_standing_creature_reads_every_touch_in_both_readings():
    import mujoco

    for touch in ("contact", "force"):
        world = mujoco_engine.build_world(SimConfig(touch=touch))
        data = mujoco.MjData(world.model)
        mujoco.mj_step(world.model, data, nstep=100)
        s = mujoco_engine.read_sensors(world, data)
        np.testing.assert_allclose(s[8:], 1.0, atol=0.01 if touch == "force" else 0)
        assert np.abs(s[:8]).max() < 1e-3


def test_dropped_and_with_motors_off_both_engines_end_at_the_same_height():
    """Zero targets after a 1 m drop: both stand at 2.5 m; motors off (the off gait's 0.01 rad
    fold): both collapse to about 1.5 m (measured 1.508 m sandbox, 1.500 m MuJoCo)."""
    dropped = SimConfig(drop_height=1.0)
    assert abs(mujoco_engine.rollout(None, 500, dropped).torso_path[-1, 2] - 2.5) < 0.01
    assert abs(rollout("zero", 500, dropped).final_torso[2] - 2.5) < 0.01
    off_mujoco = mujoco_engine.rollout(None, 500, SimConfig(motors=False, start_fold=0.01)).torso_path[-1, 2]
    off_sandbox = rollout("off", 500).final_torso[2]
    assert off_mujoco < 2.0 and abs(off_mujoco - off_sandbox) < 0.05, (off_mujoco, off_sandbox)


def test_world_settings_beyond_mujoco_are_refused():
    for change in ({"joint_orientation": "both"}, {"contact_stiffness": 1000.0}, {"fixed_base": True}):
        with pytest.raises(UsageError, match="cannot reproduce"):
            mujoco_engine.check_world(SimConfig(**change))
    mujoco_engine.check_world(SimConfig(gravity=3.71, mass_scale=(("front_legs", 2.0),), disabled_legs=("BL",)))


@pytest.mark.slow
def test_a_fronts_transfer_table_from_a_tiny_run(tmp_path, capsys):
    run = tmp_path / "run"
    assert cli.main(["evolve", "--population", "6", "--generations", "2", "--steps", "20", "--out", str(run)]) == 0
    out = tmp_path / "transfer"
    assert cli.main(["transfer", str(run), "--out", str(out)]) == 0
    front = json.loads((run / "run.json").read_text())["front"]
    table = json.loads((out / "transfer.json").read_text())
    assert table["steps"] == 20 and len(table["members"]) == len(front)
    by_genome = {m["genome"]: m["distance"] for m in front}
    for row in table["members"]:
        assert row["sandbox_distance"] == pytest.approx(by_genome[row["member"]], rel=1e-6)
        assert row["mujoco_valid"] and row["mujoco_distance"] >= 0
        if row["sandbox_distance"] > 0:
            assert row["ratio"] == pytest.approx(row["mujoco_distance"] / row["sandbox_distance"])
    assert (out / "paths.png").stat().st_size > 0 and "| member |" in (out / "transfer.md").read_text()


def test_the_sine_gait_gives_the_sandboxs_targets():
    sandbox = rollout("sine", 5, record=True)
    v_max = mujoco_engine.build_world(SimConfig()).v_max
    expected = np.array([mujoco_engine.sine_gait(v_max, t / 60) for t in range(5)])
    np.testing.assert_allclose(expected, sandbox.motor_u, rtol=0, atol=1e-5)


@pytest.mark.slow
def test_the_agreement_script_prints_its_table(capsys):
    import runpy

    script = pathlib.Path(__file__).resolve().parents[1] / "scripts" / "engine_agreement.py"
    main = runpy.run_path(str(script))["main"]
    assert main(["--genomes", "4", "--steps", "20", "--runs", "1"]) == 0
    out = capsys.readouterr().out
    assert "| shipped champion |" in out and "4 random genomes: Spearman rank correlation" in out
    assert "| 0 | 30 |" in out and "pooled over 30 creatures" in out


def test_a_disabled_leg_reads_zero_and_its_servos_give_no_torque_in_mujoco():
    import mujoco

    world = mujoco_engine.build_world(SimConfig(disabled_legs=("FR",)))
    data = mujoco.MjData(world.model)
    data.qpos[world.joint_qpos] = 0.1
    data.ctrl[:] = 3.0
    mujoco.mj_step(world.model, data, nstep=10)
    s = mujoco_engine.read_sensors(world, data)
    assert np.all(s[2:4] == 0) and s[9] == 0 and np.all(s[[0, 1, 4, 5, 6, 7]] != 0)
    assert np.all(data.actuator_force[world.actuators[2:4]] == 0)
    assert np.all(np.abs(data.actuator_force[world.actuators[[0, 1, 4, 5, 6, 7]]]) > 0)


def test_mujoco_is_imported_only_when_transfer_runs():
    import subprocess
    import sys

    code = ("import sys; from sandbox import cli; cli.build_parser(); import sandbox.commands.transfer; "
            "assert 'mujoco' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_without_mujoco_transfer_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "mujoco", None)  # `import mujoco` raises ImportError
    assert cli.main(["transfer", str(CHAMPION), "--out", str(tmp_path / "t")]) == 2
    assert "pip install 'sandbox[mujoco]'" in capsys.readouterr().err
    assert not (tmp_path / "t").exists()
