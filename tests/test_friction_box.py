"""Vortex-style box friction (`friction_model="box"`) against statics on an incline, its anisotropy
against the cone, the constant limit, its gradients, and its settings' checks.

An incline is a flat ground under tilted gravity (as in tests/test_physics.py): the creature
stands with zero motor targets; slope angle theta, downhill azimuth phi from +x.
"""

import argparse
import math

import numpy as np
import pytest

from sandbox.grad import tape
from sandbox.sim.config import SimConfig, add_sim_arguments, sim_config_from_args
from sandbox.errors import UsageError
from sandbox.genome import Genomes
from sandbox.sim.morphology import load_morphology
from sandbox.sim.simulator import Controller, Simulator

G = 9.81
MU = 0.3
MASS = load_morphology().body_mass.sum()  # 5 kg
STEPS = 120  # 2 s at 1/60 s


def incline(tan_theta, azimuth_deg=0.0, g_normal=None) -> np.ndarray:
    """Gravity vectors (n, 3) of slopes with these tangents, downhill at azimuth_deg from +x;
    `g_normal` replaces the normal part (to change the load without changing the pull)."""
    theta = np.arctan(np.asarray(tan_theta, dtype=float))
    phi = math.radians(azimuth_deg)
    normal = G * np.cos(theta) if g_normal is None else np.asarray(g_normal, dtype=float)
    return np.stack([G * np.sin(theta) * math.cos(phi), G * np.sin(theta) * math.sin(phi), -normal], axis=1)


def slide(cfg: SimConfig, gravity: np.ndarray):
    """Torso displacement (n, 2) from 0.5 s to 2 s (after settling) and its record."""
    sim = Simulator(cfg, world_count=len(gravity), steps=STEPS, record=True, gravity_vectors=gravity)
    record = sim.run(Controller.zero()).record
    torso = record["body_pos"][:, :, 0, :2]
    return torso[:, -1] - torso[:, 30], record


def downhill_acceleration(record) -> np.ndarray:
    """[m/s^2] (n,) from a quadratic fit of the distance slid over the last second."""
    torso = record["body_pos"][:, :, 0, :2]
    s = np.linalg.norm(torso[:, 60:] - torso[:, :1], axis=2)
    return np.array([2.0 * np.polyfit(record["t"][60:], row, 2)[0] for row in s])


@pytest.mark.parametrize("azimuth", [0.0, 90.0])
def test_box_holds_below_tan_theta_mu_along_an_axis_and_slides_above(azimuth):
    angles = np.radians([8.0, 14.0, 19.0, 25.0])  # tan: 0.14, 0.25 (hold); 0.34, 0.47 (slide)
    moved, _ = slide(SimConfig(friction=MU, friction_model="box"), incline(np.tan(angles), azimuth))
    for angle, d in zip(angles, moved):
        along = d @ np.array([math.cos(math.radians(azimuth)), math.sin(math.radians(azimuth))])
        if math.tan(angle) < MU:
            assert np.linalg.norm(d) < 0.01, (math.degrees(angle), d)
        else:
            expected = 0.5 * G * (math.sin(angle) - MU * math.cos(angle)) * 1.5**2
            assert along > 0.5 * expected, (math.degrees(angle), d)
            assert abs(along) > 50 * abs(d[1 if azimuth == 0.0 else 0]), d  # straight down the axis


def test_box_at_45_degrees_to_the_axes_resists_sqrt2_times_the_cones_force():
    """Sliding steeply downhill at 45 degrees, the friction force (M g sin - M a) of the box is
    sqrt(2) times the cone's, which is mu M g cos theta."""
    tan_theta = 0.8
    theta = math.atan(tan_theta)
    gravity = incline([tan_theta], 45.0)
    force = {}
    for model in ("cone", "box"):
        _, record = slide(SimConfig(friction=MU, friction_model=model), gravity)
        force[model] = MASS * (G * math.sin(theta) - downhill_acceleration(record)[0])
    assert force["cone"] == pytest.approx(MU * MASS * G * math.cos(theta), rel=0.01)
    assert force["box"] / force["cone"] == pytest.approx(math.sqrt(2.0), rel=0.01)


def test_between_the_two_thresholds_at_45_degrees_the_cone_slides_and_the_box_holds():
    gravity = incline([0.36], 45.0)  # mu = 0.3 < 0.36 < sqrt(2) mu = 0.42
    cone, _ = slide(SimConfig(friction=MU), gravity)
    box, _ = slide(SimConfig(friction=MU, friction_model="box"), gravity)
    assert np.linalg.norm(cone[0]) > 0.5 and np.linalg.norm(box[0]) < 0.01, (cone, box)


def test_off_the_diagonal_the_box_slides_along_the_loaded_axis_only():
    """Downhill at 30 degrees from +x with mu / cos 30 < tan theta < mu / sin 30: the x pull exceeds
    its limit, the y pull does not, so the box slides along x while the cone slides downhill."""
    gravity = incline([0.45], 30.0)
    box, _ = slide(SimConfig(friction=MU, friction_model="box"), gravity)
    cone, _ = slide(SimConfig(friction=MU), gravity)
    assert box[0, 0] > 0.2 and abs(box[0, 1]) < 0.01 * box[0, 0], box
    assert math.degrees(math.atan2(cone[0, 1], cone[0, 0])) == pytest.approx(30.0, abs=1.0)


def test_a_constant_box_limit_does_not_depend_on_the_normal_force():
    """With a reference load L the limit is mu L per corner: the creature holds while M g_t < 16 mu L
    (16 foot corners touch) under any load, where the scaled box (mu f_n) holds or slides with it."""
    reference = MASS * G / 16  # the standing load: holds up to a pull of mu M g = 0.3 M g
    loads = [0.5 * G, G, 2.0 * G]
    pulls = {0.2 * G: "holds", 0.4 * G: "slides"}
    constant = SimConfig(friction_model="box", friction_reference_load=reference, friction=MU)
    for pull, expect in pulls.items():
        gravity = np.array([[pull, 0.0, -n] for n in loads])
        moved, _ = slide(constant, gravity)
        distance = np.linalg.norm(moved, axis=1)
        assert np.all(distance < 0.01) if expect == "holds" else np.all(distance > 0.1), (pull, distance)
    gravity = np.array([[0.25 * G, 0.0, -n] for n in loads])  # mu = 0.3: slides at 0.5 g load only
    scaled = np.linalg.norm(slide(SimConfig(friction_model="box", friction=MU), gravity)[0], axis=1)
    assert scaled[0] > 0.1 and scaled[1] < 0.01 and scaled[2] < 0.01, scaled


def test_the_per_world_friction_scales_the_constant_limit():
    """Worlds of one batch with friction 0.3 and 0.1 and the same reference load, under a pull of
    0.2 M g: the first holds, the second slides (so the robustness study's friction conditions
    apply to the constant box too)."""
    base = SimConfig(friction_model="box", friction_reference_load=MASS * G / 16)
    configs = [base.replace(friction=0.3), base.replace(friction=0.1)]
    gravity = np.array([[0.2 * G, 0.0, -G]] * 2)
    sim = Simulator(configs, world_count=2, steps=STEPS, record=True, gravity_vectors=gravity)
    torso = sim.run(Controller.zero()).record["body_pos"][:, :, 0, :2]
    moved = np.linalg.norm(torso[:, -1] - torso[:, 30], axis=1)
    assert moved[0] < 0.01 and moved[1] > 0.1, moved


@pytest.mark.parametrize("mu", [0.2, 20.0])
def test_box_gradients_agree_with_central_differences_on_smoothed_contact(mu):
    """The box's clamps keep the tape finite and, with softened contact, it agrees with central
    differences as well as the cone does (a cone at the same settings: relative error 0.11-0.14)."""
    genome = tape.small_weights(Genomes.random(np.random.default_rng(1), 1, 15), 0.1)
    # binary touch: force touch feeds 1 mm of depth back as about 0.4 of a touch input, a loop whose
    # central differences are noise at any eps (docs/studies/force-touch-gradients.md); this test is the friction's
    # and the semi-implicit servos: the implicit servo's switch where it saturates (MuJoCo's rule: a
    # clamped servo has no velocity derivative) is a jump that central differences straddle
    cfg = SimConfig(friction_model="box", friction=mu, contact_smoothing=0.01, touch="contact",
                    hidden_activation="logistic", integrator="semi_implicit")
    check = tape.check_grad(genome, steps=30, sim=cfg, entries=8)
    assert np.isfinite(check["relative_error"]) and check["relative_error"] < 0.2 and check["cosine"] > 0.99


def test_friction_settings_are_checked_and_reach_the_config_from_the_command_line():
    with pytest.raises(UsageError, match="friction_model must be one of cone, box"):
        SimConfig().replace(friction_model="pyramid")
    with pytest.raises(UsageError, match="box friction model only"):
        SimConfig().replace(friction_reference_load=5.0)
    with pytest.raises(UsageError, match="friction_reference_load"):
        SimConfig().replace(friction_model="box", friction_reference_load=-1.0)
    parser = argparse.ArgumentParser()
    add_sim_arguments(parser)
    cfg = sim_config_from_args(parser.parse_args(["--friction-model", "box", "--friction-reference-load", "4"]))
    assert (cfg.friction_model, cfg.friction_reference_load) == ("box", 4.0)
    assert sim_config_from_args(parser.parse_args([])) == SimConfig()
    assert SimConfig.from_dict(cfg.to_dict()) == cfg
