"""The MuJoCo engine's world and readings, by relations that hold whatever its contact model:
the force touch's scale is the creature's, not the world's; the unit angle encoding maps each
joint's range onto [-1, 1]; a mass factor scales the inertia too; every joint gets the damping;
the distance is measured from the first sample; an invalid state is invalid; and transfer_min
counts a genome valid only when it is valid in both engines."""

import numpy as np
import pytest

from sandbox.genome import Genomes, Scores
from sandbox.sim import mujoco_engine
from sandbox.sim.config import GRAVITY_PRESETS, SimConfig
from sandbox.sim.morphology import BODY_NAMES, LEG_NAMES

SETTLE_STEPS = 1500  # physics steps (3 s at the default timestep): the standing creature at rest


def standing_touch(sim: SimConfig) -> np.ndarray:
    import mujoco

    world = mujoco_engine.build_world(sim)
    data = mujoco.MjData(world.model)
    mujoco.mj_step(world.model, data, nstep=SETTLE_STEPS)
    return mujoco_engine.read_sensors(world, data)[8:]


def test_the_force_touch_scale_is_the_creatures_whatever_the_worlds_gravity():
    """At rest the feet carry the weight m g, which the touches read over m 9.81 / 4: they sum to
    4 g / 9.81 (4 on Earth, 0.66 on the Moon), and the scale itself is the same in every world."""
    scales = {body: mujoco_engine.build_world(SimConfig(gravity=GRAVITY_PRESETS[body])).touch_scale
              for body in ("moon", "earth", "jupiter")}
    assert scales["moon"] == scales["earth"] == scales["jupiter"]
    for body in ("moon", "earth"):
        g = GRAVITY_PRESETS[body]
        total = standing_touch(SimConfig(gravity=g, touch="force")).sum()
        assert total == pytest.approx(4.0 * g / mujoco_engine.STANDARD_GRAVITY, rel=0.03), (body, total)


def test_the_unit_angle_encoding_maps_each_joints_range_onto_minus_one_to_one():
    import mujoco

    world = mujoco_engine.build_world(SimConfig(angle_encoding="unit"))
    lo, hi = world.joint_range[:, 0], world.joint_range[:, 1]
    assert np.all(hi > lo)
    for q, expected in ((lo, -1.0), (hi, 1.0), ((lo + hi) / 2, 0.0), (lo + 0.25 * (hi - lo), -0.5)):
        data = mujoco.MjData(world.model)
        data.qpos[world.joint_qpos] = q
        mujoco.mj_forward(world.model, data)
        np.testing.assert_allclose(mujoco_engine.read_sensors(world, data)[:8], expected, rtol=0, atol=1e-12)


def test_a_mass_factor_scales_the_bodys_mass_and_inertia_and_no_other_bodys():
    import mujoco

    plain = mujoco_engine.build_world(SimConfig()).model
    scaled = mujoco_engine.build_world(SimConfig(mass_scale=(("torso", 2.0), ("FL", 3.0), ("FL_lower", 0.5)))).model
    expected = {"torso": 2.0, "FL_upper": 3.0, "FL_lower": 1.5}
    for body in BODY_NAMES:
        b = mujoco.mj_name2id(plain, mujoco.mjtObj.mjOBJ_BODY, body)
        factor = expected.get(body, 1.0)
        assert scaled.body_mass[b] == pytest.approx(factor * plain.body_mass[b], rel=1e-12), body
        np.testing.assert_allclose(scaled.body_inertia[b], factor * plain.body_inertia[b], rtol=1e-12, err_msg=body)


def test_every_joint_gets_the_worlds_damping():
    import mujoco

    model = mujoco_engine.build_world(SimConfig(joint_damping=0.7)).model
    for leg in LEG_NAMES:
        for joint in ("hip", "knee"):
            j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{leg}_{joint}")
            assert model.dof_damping[model.jnt_dofadr[j]] == 0.7, f"{leg}_{joint}"
    assert np.all(model.dof_damping[:6] == 0.0)  # the free joint of the torso is not a servo's


def test_the_distance_is_the_torsos_horizontal_displacement_from_its_start():
    import mujoco

    world = mujoco_engine.build_world(SimConfig())
    data = mujoco.MjData(world.model)
    mujoco.mj_forward(world.model, data)
    start = data.xpos[mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, "torso")].copy()
    run = mujoco_engine.rollout("sine", 60, world=world)
    assert run.valid
    np.testing.assert_array_equal(run.torso_path[0], start)
    assert run.distance == float(np.hypot(*(run.torso_path[-1, :2] - start[:2])))
    assert run.distance > 0


def test_a_state_beyond_the_worlds_limits_is_invalid_and_scores_nothing():
    run = mujoco_engine.rollout("sine", 60, SimConfig(max_speed=1e-3))
    assert not run.valid and run.distance == 0.0
    assert np.isnan(run.torso_path[-1]).all()


def _genomes(n: int) -> Genomes:
    return Genomes.random(np.random.default_rng(0), n)


def test_transfer_min_is_the_smaller_distance_and_valid_only_when_valid_in_both_engines(monkeypatch):
    from sandbox.sim import rollout, transfer_min

    sandbox = Scores(np.array([1.0, 2.0, 3.0, 4.0]), np.array([True, True, False, True]))
    mujoco = [(3.0, True), (1.5, True), (1.0, True), (2.0, False)]
    world = SimConfig(gravity=GRAVITY_PRESETS["moon"])
    seen = []

    def evaluate(genomes, steps, sim, threads):
        seen.append(("sandbox", steps, sim))
        return sandbox

    def rollouts(genomes, steps, sim, threads):
        seen.append(("mujoco", steps, sim))
        return [mujoco_engine.MujocoRollout(d, v, np.zeros((steps + 1, 3))) for d, v in mujoco]

    monkeypatch.setattr(rollout, "evaluate_genomes", evaluate)
    monkeypatch.setattr(mujoco_engine, "rollouts", rollouts)
    scores = transfer_min.transfer_min_scores(_genomes(4), 20, world, threads=1)
    assert seen == [("sandbox", 20, world), ("mujoco", 20, world)]  # both engines in the run's world
    np.testing.assert_array_equal(scores.valid, [True, True, False, False])
    np.testing.assert_array_equal(scores.distance, [1.0, 1.5, 0.0, 0.0])


def test_mujoco_distances_carry_each_rollouts_validity(monkeypatch):
    from sandbox.sim import transfer_min

    runs = [(0.5, True), (0.0, False)]
    monkeypatch.setattr(mujoco_engine, "rollouts", lambda genomes, steps, sim, threads: [
        mujoco_engine.MujocoRollout(d, v, np.zeros((steps + 1, 3))) for d, v in runs])
    scores = transfer_min.mujoco_distances(_genomes(2), 20, SimConfig())
    np.testing.assert_array_equal(scores.valid, [True, False])
    np.testing.assert_array_equal(scores.distance, [0.5, 0.0])


def test_transfer_min_is_available_in_the_default_world_and_refused_in_one_mujoco_cannot_rebuild():
    from sandbox.errors import UsageError
    from sandbox.sim import transfer_min

    transfer_min.check_available()
    transfer_min.check_available(SimConfig(gravity=3.71))
    with pytest.raises(UsageError, match="cannot reproduce the world setting fixed_base"):
        transfer_min.check_available(SimConfig(fixed_base=True))
