"""Two readings the gait audit points at: a low-passed touch sensor (`SimConfig.touch_filter`) and
outputs as joint-angle targets (`SimConfig.motor_targets = "position"`, beyond the paper). Each
reads what it says, in the sandbox and in MuJoCo's mirror, and the tape differentiates it.

Sensor values are read back through the motors, as in tests/test_readings.py.
"""

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.genome import OUTPUT_COUNT, Genomes
from sandbox.grad import tape
from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.model import build_model
from sandbox.sim.rollout import rollout
from tests.test_readings import probe, read_back, run

TOUCH = 8  # the first touch sensor, FL's


def test_touch_filter_is_a_first_order_low_pass_of_the_touch_and_leaves_the_angles():
    gain, tau = 0.3, 0.05  # small enough that the outputs do not saturate at the landing's load
    # Passive joints: the motion is the same whatever the outputs, so the raw and filtered runs
    # see the same touches. The drop makes the FL foot's load rise from 0 and ring.
    world = SimConfig(motors=False, drop_height=0.2)
    links = {TOUCH: 0, 1: 1}  # FL touch -> output 0, FL knee angle -> output 1
    raw_rec, v_max = run(world, probe(links, gain), 90)
    filt_rec, _ = run(world.replace(touch_filter=tau), probe(links, gain), 90)
    raw = read_back(raw_rec["motor_u"][0, :, 0], v_max[0], gain)
    filtered = read_back(filt_rec["motor_u"][0, :, 0], v_max[0], gain)
    a = world.control_dt / (tau + world.control_dt)
    expected = np.empty_like(raw)
    expected[0] = raw[0]
    for t in range(1, len(raw)):
        expected[t] = expected[t - 1] + a * (raw[t] - expected[t - 1])
    assert raw.max() > 0.5  # the foot did land
    assert np.allclose(filtered, expected, atol=2e-4)
    assert np.abs(filtered - raw).max() > 0.1  # it filters
    knee_raw = read_back(raw_rec["motor_u"][0, :, 1], v_max[1], gain)
    knee_filtered = read_back(filt_rec["motor_u"][0, :, 1], v_max[1], gain)
    assert np.allclose(knee_filtered, knee_raw, atol=1e-5)


def test_touch_filter_composes_with_the_delay_line():
    gain, tau, k = 0.3, 0.05, 3
    world = SimConfig(motors=False, drop_height=0.2, touch_filter=tau)
    only_filter, v_max = run(world, probe({TOUCH: 0}, gain), 60)
    both, _ = run(world.replace(sensor_delay=k), probe({TOUCH: 0}, gain), 60)
    f = read_back(only_filter["motor_u"][0, :, 0], v_max[0], gain)
    d = read_back(both["motor_u"][0, :, 0], v_max[0], gain)
    assert np.allclose(d, f[np.maximum(np.arange(60) - k, 0)], atol=1e-5)


def biased(bias: np.ndarray) -> Genomes:
    """No hidden unit, no weight: output o is logistic(bias_o), a constant."""
    w_ho = np.zeros((1, 2, OUTPUT_COUNT))
    w_ho[0, 1] = bias
    return Genomes(np.zeros((1, 13, 1)), w_ho, np.zeros((1, 1)))


BIAS = np.array([0.8, -0.9, 1.1, -0.7, 0.9, -1.2, 0.6, -1.0])


def test_position_targets_ask_the_servo_for_gain_times_the_error_capped_at_v_max():
    gain = 6.0  # errors of 0.36-0.56 rad: some joints under the cap, some at it
    sim = SimConfig(motors=False, drop_height=0.3, motor_targets="position", position_gain=gain)
    record, v_max = run(sim, biased(BIAS), 60)
    model = build_model(sim)
    lo, hi = np.array(model.joint_lower, np.float64), np.array(model.joint_upper, np.float64)
    target = lo + (hi - lo) / (1.0 + np.exp(-BIAS))
    q = record["joint_angle"][0, :60]  # the angle at the start of each control step
    expected = np.clip(gain * (target - q), -v_max, v_max)
    assert np.allclose(record["motor_u"][0], expected, atol=1e-4)
    assert (np.abs(expected) < v_max - 1e-3).any() and (np.abs(expected) >= v_max - 1e-6).any()


def test_position_targets_hold_each_joint_at_its_target():
    sim = SimConfig(fixed_base=True, ground=False, motor_targets="position")  # legs in the air: nothing resists
    record, _ = run(sim, biased(BIAS), 240)
    model = build_model(sim)
    lo, hi = np.array(model.joint_lower, np.float64), np.array(model.joint_upper, np.float64)
    target = lo + (hi - lo) / (1.0 + np.exp(-BIAS))
    assert np.abs(record["joint_angle"][0, -1] - target).max() < 0.02
    velocity, _ = run(sim.replace(motor_targets="velocity"), biased(BIAS), 240)
    assert np.abs(velocity["joint_angle"][0, -1] - target).max() > 0.2  # velocity outputs run to the limits


@pytest.mark.parametrize("reading", [dict(touch_filter=0.05), dict(motor_targets="position")])
def test_mujoco_mirrors_the_reading_over_the_first_second(reading, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT in the working directory on warnings
    genome = tape.small_weights(Genomes.random(np.random.default_rng(3), 1, 15, connectivity="direct"), 0.5)
    sim = SimConfig(**reading)
    plain = SimConfig()
    ours = [rollout(genome, 60, s).trajectory.joint_angle for s in (plain, sim)]
    theirs = [mujoco_engine.rollout(genome, 60, s, record=True).trajectory.joint_angle for s in (plain, sim)]
    # the reading changes the motion in both engines, and the engines agree on it as on the plain one
    assert np.abs(ours[1] - ours[0]).max() > 0.05 and np.abs(theirs[1] - theirs[0]).max() > 0.05
    plain_gap = np.abs(theirs[0] - ours[0]).max()
    assert np.abs(theirs[1] - ours[1]).max() < max(3 * plain_gap, 0.05)


@pytest.mark.parametrize("reading", [dict(touch_filter=0.05), dict(motor_targets="position")])
def test_tape_gradient_covers_the_reading(reading):
    genome = tape.small_weights(Genomes.random(np.random.default_rng(7), 1, 3, connectivity="direct"), 0.3)
    check = tape.check_grad(genome, steps=30, sim=SimConfig(ground=False, **reading), entries=10)
    assert check["relative_error"] < 0.05 and check["cosine"] > 0.99


@pytest.mark.parametrize("changes, message", [
    (dict(touch_filter=-0.1), r"touch_filter must be a non-negative number \[s\]"),
    (dict(touch_filter=11.0), r"touch_filter must be in \[0, 10\]"),
    (dict(motor_targets="torque"), "motor_targets must be one of velocity, position"),
    (dict(position_gain=0.0), r"position_gain must be a positive number \[1/s\]"),
    (dict(position_gain=1e4), r"position_gain must be in \[0.001, 1000\]"),
])
def test_bad_values_are_one_line_usage_errors(changes, message):
    with pytest.raises(UsageError, match=message):
        SimConfig(**changes)
