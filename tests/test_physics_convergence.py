"""The physics step converges: the servos are stable at the default step, friction holds and
slides as Coulomb's law says, a drop comes to rest, and the open-loop trot goes as far at the
default step as at a 4x finer one. Each check also names what the earlier semi-implicit physics did
where that is the point (docs/reference/physics.md, "The integrator")."""

import math

import numpy as np
import pytest

from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import load_morphology
from sandbox.sim.reference import mass_matrix
from sandbox.sim.rollout import rollout
from sandbox.sim.simulator import Controller, Simulator

MORPH = load_morphology()
G = 9.81
FREE = dict(ground=False, gravity=0.0)


def servo_rate_error(integrator: str, substeps: int, steps: int = 6) -> np.ndarray:
    """[rad/s] (8,) joint rate minus target after `steps` control steps of constant targets, in free flight."""
    u = np.tile(np.array([-0.5, 0.5] * 4, np.float32), (1, steps, 1))
    sim = Simulator(SimConfig(substeps=substeps, integrator=integrator, **FREE), world_count=1, steps=steps)
    sim.run(Controller.open_loop(u))
    return sim.state.joint_qd.numpy()[0, (steps * substeps) % sim.slot_count] - u[0, 0]


def test_explicit_servos_are_beyond_their_stability_limit_at_the_default_step():
    """The cause: an explicit servo (torque kv (u - qd)) is stable only while kv dt lambda_max(M^-1)
    < 2 over the joint block of the inverse mass matrix; for this creature (1 m limbs of 0.5 kg,
    kv 50) that product is 2.5 at the standing pose at 8 substeps, 1.25 at 16."""
    M = mass_matrix(MORPH, np.zeros(8))
    lam = np.linalg.eigvalsh(np.linalg.inv(M)[6:, 6:]).max() * MORPH.motor_kv.max()
    dt = SimConfig().control_dt / 8
    assert 2.0 < lam * dt < 3.0
    assert lam * dt / 2 < 2.0  # stable at 16 substeps


def test_semi_implicit_servos_chatter_at_8_substeps_and_settle_at_12():
    assert np.abs(servo_rate_error("semi_implicit", 8)).max() > 0.1  # the torque cap bounds the instability
    assert np.abs(servo_rate_error("semi_implicit", 12)).max() < 1e-3


@pytest.mark.parametrize("substeps", [2, 4, 8])
def test_implicit_servos_settle_at_their_targets_at_any_step(substeps):
    assert np.abs(servo_rate_error("implicit", substeps)).max() < 1e-3


def tilted_run(mu: float, angle: float, seconds: float, integrator: str = "implicit"):
    """The standing creature (every foot flat, zero targets) on ground of friction mu under gravity
    tilted by `angle`: a constant sideways force m g sin(angle) against a normal load m g cos(angle)."""
    steps = int(seconds * 60)
    gravity = G * np.array([[math.sin(angle), 0.0, -math.cos(angle)]])
    sim = Simulator(SimConfig(friction=mu, integrator=integrator), world_count=1, steps=steps, record=True,
                    gravity_vectors=gravity)
    sim.run(Controller.zero())
    return sim


def torso_x(sim) -> np.ndarray:
    return sim.records()["body_pos"][0, :, 0, 0].astype(np.float64)


def test_below_the_friction_limit_the_creature_creeps_less_than_1_mm_in_10_s():
    mu = 0.3
    sim = tilted_run(mu, math.atan(0.8 * mu), 10.0)
    x = torso_x(sim)
    assert abs(x[-1] - x[60]) < 1e-3  # after the first second's settling


@pytest.mark.parametrize("ratio", [1.5, 2.5])
def test_above_the_friction_limit_it_slides_at_the_coulomb_acceleration(ratio):
    """a = g (sin theta - mu cos theta), within 2 %, fitted over seconds 1-3 of the slide."""
    mu = 0.3
    angle = math.atan(ratio * mu)
    sim = tilted_run(mu, angle, 3.0)
    x = torso_x(sim)
    t = np.arange(len(x)) / 60.0
    window = t >= 1.0
    acceleration = 2.0 * np.polyfit(t[window], x[window], 2)[0]
    expected = G * (math.sin(angle) - mu * math.cos(angle))
    assert abs(acceleration - expected) < 0.02 * expected, (acceleration, expected)


def test_a_dropped_creature_comes_to_rest_without_bouncing_on():
    result = rollout("zero", steps=600, sim=SimConfig(drop_height=1.0))
    z = result.trajectory.torso_pos[:, 2]
    settled = z[300:]  # 5 s after the drop
    assert np.ptp(settled) < 1e-3 and abs(settled[-1] - 2.5) < 5e-3


def trot_later_speed(substeps: int, integrator: str = "implicit") -> float:
    """[m per 500 steps] the sine trot's mean displacement per 500-step window over steps 500-5000."""
    traj = rollout("sine", steps=5000, sim=SimConfig(substeps=substeps, integrator=integrator)).trajectory
    xy = traj.torso_pos[::500, :2].astype(np.float64)
    return float(np.linalg.norm(np.diff(xy, axis=0), axis=1)[1:].mean())


@pytest.mark.slow
def test_the_trots_speed_at_the_default_step_is_within_5_percent_of_a_4x_finer_steps():
    default, finer = trot_later_speed(8), trot_later_speed(32)
    assert abs(default - finer) < 0.05 * finer, (default, finer)


@pytest.mark.slow
def test_the_trots_first_episode_at_the_default_step_is_within_15_percent_of_a_4x_finer_steps():
    """The first 500 steps, the paper's fitness; the semi-implicit step went half as far (2.65 against 5.24 m)."""
    episode = lambda s, i: rollout("sine", steps=500, sim=SimConfig(substeps=s, integrator=i)).distance  # noqa: E731
    assert abs(episode(8, "implicit") - episode(32, "implicit")) < 0.15 * episode(32, "implicit")
    assert episode(8, "semi_implicit") < 0.6 * episode(32, "semi_implicit")


@pytest.mark.parametrize("integrator", ["implicit", "semi_implicit"])
def test_the_tape_differentiates_either_integrator_as_central_differences_do(integrator):
    """In free flight (no contact: smooth) the servos drive the legs unsaturated, so the implicit
    servo's diagonal term is on the tape's path; the tape must agree with central differences."""
    from sandbox.genome import Genomes
    from sandbox.grad import tape

    genome = tape.small_weights(Genomes.random(np.random.default_rng(1), 1, 15), 0.1)
    check = tape.check_grad(genome, steps=30, sim=SimConfig(ground=False, integrator=integrator), entries=8)
    assert check["relative_error"] < 0.05 and check["cosine"] > 0.99, check["relative_error"]
