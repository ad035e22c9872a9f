"""The simulator against physics: analytic free fall, statics, conservation laws, friction, limits."""

import math

import numpy as np
import pytest

from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import load_morphology
from sandbox.sim.rollout import rollout
from sandbox.sim.reference import quat_to_matrix, spatial_momentum
from sandbox.sim.simulator import Controller, Simulator

MORPH = load_morphology()
G = 9.81


def first_touch_time(result) -> float:
    touch = result.trajectory.touch.max(axis=1)
    return float(result.trajectory.t[np.argmax(touch > 0)])


@pytest.mark.parametrize("height, control_dt, substeps", [(5.0, 1 / 60, 8), (1.0, 1 / 480, 1)])
def test_free_fall_first_contact_at_sqrt_2h_over_g(height, control_dt, substeps):
    cfg = SimConfig(drop_height=height, control_dt=control_dt, substeps=substeps)
    result = rollout("zero", steps=int(2.0 / control_dt), sim=cfg)
    expected = math.sqrt(2 * height / G)
    assert abs(first_touch_time(result) - expected) <= 0.02 * expected
    # Before contact the torso follows z0 - g t^2 / 2.
    t = result.trajectory.t
    falling = t < 0.9 * expected
    z = result.trajectory.torso_pos[falling, 2]
    analytic = 2.5 + height - 0.5 * G * t[falling] ** 2
    assert np.max(np.abs(z - analytic)) < 0.01 * height


def test_standing_with_zero_targets_settles_and_holds():
    result = rollout("zero", steps=600)  # 10 s
    traj = result.trajectory
    after_1s = traj.t >= 1.0
    z = traj.torso_pos[:, 2]
    # the weight rests on the four bottom corners of each foot, each a spring: it sinks M g / (16 k), 0.6 mm
    cfg = SimConfig()
    sink = load_morphology().body_mass.sum() * cfg.gravity / (16 * cfg.contact_stiffness)
    assert z[-1] == pytest.approx(2.5 - sink, abs=0.02 * sink)
    assert np.ptp(z[after_1s]) < 1e-4  # settled within 1 s
    drift = np.linalg.norm(traj.torso_pos[-1, :2] - traj.torso_pos[0, :2])
    assert drift < 1e-3
    assert np.all(traj.touch[after_1s] == 1.0)
    assert result.valid


def test_motors_off_legs_fold_to_limits_and_torso_rests_upright_near_1_5():
    result = rollout("off", steps=600)
    traj = result.trajectory
    q = traj.joint_angle[-1]
    assert np.allclose(q[0::2], -1.57, atol=0.05) and np.allclose(q[1::2], 1.57, atol=0.05)
    assert abs(traj.torso_pos[-1, 2] - 1.5) < 0.05
    up = quat_to_matrix(traj.body_quat[-1, 0])[:, 2]
    assert up[2] > 0.99
    last_second = traj.t >= traj.t[-1] - 1.0
    assert np.ptp(traj.torso_pos[last_second], axis=0).max() < 1e-3  # at rest


def test_momentum_conserved_in_free_flight_with_motors_driving():
    cfg = SimConfig(gravity=0.0, ground=False)
    steps = 1000
    sim = Simulator(cfg, world_count=1, steps=steps, differentiable=True)  # keeps every state
    start_q = np.tile([-0.7, 0.7], 4)[None]
    base_velocity = np.array([[0.3, -0.2, 0.4, 0.5, -0.3, 0.2]])
    sim.reset(joint_q=start_q, base_velocity=base_velocity)
    sim.simulate(sim.upload(Controller.sine()))
    pos, rot, q = sim.state.base_pos.numpy()[0], sim.state.base_rot.numpy()[0], sim.state.joint_q.numpy()[0]
    qd, vel = sim.state.joint_qd.numpy()[0], sim.state.base_vel.numpy()[0]
    assert np.ptp(q[:, 0]) > 0.5  # the motors really moved the legs

    def momentum(slot):
        omega, v_origin = vel[slot, :3].astype(float), vel[slot, 3:].astype(float)
        v_centre = v_origin + np.cross(omega, pos[slot])
        return spatial_momentum(MORPH, pos[slot], rot[slot], q[slot], np.concatenate([omega, v_centre]), qd[slot])

    h0 = spatial_momentum(MORPH, pos[0], rot[0], q[0], base_velocity[0], np.zeros(8))  # as given
    for slot in range(0, steps * cfg.substeps, 400):
        h = momentum(slot)
        assert np.linalg.norm(h[3:] - h0[3:]) < 1e-4 * np.linalg.norm(h0[3:])
        assert np.linalg.norm(h[:3] - h0[:3]) < 1e-4 * np.linalg.norm(h0[:3])


def test_friction_holds_below_tan_theta_mu_and_slides_above():
    mu = 0.3
    angles = np.radians([8.0, 14.0, 19.0, 25.0])
    gravity = G * np.stack([np.sin(angles), np.zeros(4), -np.cos(angles)], axis=1)
    sim = Simulator(SimConfig(friction=mu), world_count=4, steps=120, record=True, gravity_vectors=gravity)
    batch = sim.run(Controller.zero())
    slide = batch.record["body_pos"][:, -1, 0, 0] - batch.record["body_pos"][:, 30, 0, 0]
    for angle, dx in zip(angles, slide):
        if math.tan(angle) < mu:
            assert abs(dx) < 0.01, (math.degrees(angle), dx)
        else:
            expected = 0.5 * G * (math.sin(angle) - mu * math.cos(angle)) * (1.5**2)
            assert dx > 0.5 * expected, (math.degrees(angle), dx)


def test_joint_limits_hold_under_full_motor_torque():
    steps = 120
    push_in = np.tile([-3.0, 3.0], 4)  # hips to -1.57, knees to +1.57
    targets = np.stack([np.tile(push_in, (steps, 1)), np.tile(-push_in, (steps, 1))])
    sim = Simulator(SimConfig(fixed_base=True, ground=False), world_count=2, steps=steps, record=True)
    batch = sim.run(Controller.open_loop(targets))
    q = batch.record["joint_angle"]
    lower, upper = MORPH.joint_range[:, 0], MORPH.joint_range[:, 1]
    assert np.max(lower - q) < 0.05 and np.max(q - upper) < 0.05
    assert np.allclose(q[0, -1], np.tile([-1.57, 1.57], 4), atol=0.05)  # it did reach them


def test_free_hanging_leg_tracks_target_velocity():
    steps = 20
    target = np.tile([-1.5, 1.5], 4)
    sim = Simulator(SimConfig(fixed_base=True, ground=False, gravity=0.0), world_count=1, steps=steps, record=True)
    batch = sim.run(Controller.open_loop(np.tile(target, (1, steps, 1))))
    q = batch.record["joint_angle"][0]
    rate = (q[-1] - q[5]) / ((steps - 5) * sim.config.control_dt)
    assert np.all(np.abs(rate - target) < 0.05 * np.abs(target))
