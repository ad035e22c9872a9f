"""MuJoCo's own settings (`MujocoOptions`): a tight Newton tolerance, and touch read from the MJCF's
touch-sensor sites instead of the contact list; both give the standing creature's weight on its
feet, and the recorded ground forces add up to the weight."""

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import load_morphology

WEIGHT = load_morphology().total_mass * 9.81


@pytest.mark.parametrize("touch", ["contacts", "site"])
def test_a_standing_creatures_force_touch_reads_a_quarter_weight_per_foot(touch):
    import mujoco

    world = mujoco_engine.build_world(SimConfig(), mujoco_engine.MujocoOptions(touch_sensor=touch))
    data = mujoco.MjData(world.model)
    mujoco.mj_step(world.model, data, nstep=1000)  # about 2 s: settled
    touch_readings = mujoco_engine.read_sensors(world, data)[8:]
    assert np.allclose(touch_readings, 1.0, atol=0.05), touch_readings


def test_the_contact_reading_of_a_site_is_binary():
    import mujoco

    world = mujoco_engine.build_world(SimConfig(touch="contact"), mujoco_engine.MujocoOptions(touch_sensor="site"))
    data = mujoco.MjData(world.model)
    mujoco.mj_step(world.model, data, nstep=1000)
    assert list(mujoco_engine.read_sensors(world, data)[8:]) == [1.0, 1.0, 1.0, 1.0]


def test_the_tight_solver_is_newton_at_a_tight_tolerance_and_the_ground_forces_add_up():
    import mujoco

    world = mujoco_engine.build_world(SimConfig(), mujoco_engine.MujocoOptions(solver="tight"))
    assert world.model.opt.solver == mujoco.mjtSolver.mjSOL_NEWTON
    assert world.model.opt.tolerance == mujoco_engine.TIGHT_TOLERANCE
    result = mujoco_engine.rollout(None, 120, world=world, record=True)
    loads = result.ground_force[60:]  # settled: the weight on the four feet, none elsewhere
    assert np.allclose(loads.sum(1), WEIGHT, rtol=0.02) and loads[:, 4].max() == 0.0


def test_unknown_options_are_one_line():
    with pytest.raises(UsageError, match="solver"):
        mujoco_engine.MujocoOptions(solver="pgs")
    with pytest.raises(UsageError, match="touch sensor"):
        mujoco_engine.MujocoOptions(touch_sensor="skin")


def test_each_touch_source_reads_what_it_names():
    """The site reading comes from the touch sensors' data, the contacts reading from the contact list:
    blanking the sensors' data silences the one and not the other."""
    import mujoco

    readings = {}
    for touch in ("contacts", "site"):
        world = mujoco_engine.build_world(SimConfig(), mujoco_engine.MujocoOptions(touch_sensor=touch))
        data = mujoco.MjData(world.model)
        mujoco.mj_step(world.model, data, nstep=1000)
        data.sensordata[:] = 0.0
        readings[touch] = mujoco_engine.read_sensors(world, data)[8:]
    assert np.allclose(readings["contacts"], 1.0, atol=0.05) and np.all(readings["site"] == 0.0)


def test_a_rollout_that_mujoco_had_to_reset_is_invalid(tmp_path, monkeypatch):
    """A lower limb of a billionth of its mass under the trot: MuJoCo meets a huge acceleration,
    resets the state and goes on with finite, plausible numbers; the rollout must say it blew up,
    not score the reset pose."""
    import mujoco

    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warnings to MUJOCO_LOG.TXT in the working directory

    world = mujoco_engine.build_world(SimConfig())
    body = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, "FL_lower")
    world.model.body_mass[body] *= 1e-9
    world.model.body_inertia[body] *= 1e-9
    result = mujoco_engine.rollout("sine", 200, world=world)
    assert not result.valid and result.distance == 0.0


def test_steps_true_is_not_a_count():
    from sandbox.sim.rollout import check_steps

    with pytest.raises(UsageError, match="steps must be an integer"):
        check_steps(True)


def test_a_contact_material_is_set_on_every_geom_and_a_bad_one_is_one_line():
    world = mujoco_engine.build_world(SimConfig(), mujoco_engine.MujocoOptions(solref=(0.005, 0.4)))
    assert np.allclose(world.model.geom_solref, [0.005, 0.4])
    default = mujoco_engine.build_world(SimConfig())
    assert not np.allclose(default.model.geom_solref, [0.005, 0.4])
    for bad in ((0.0, 1.0), (0.01,), ("a", 1.0)):
        with pytest.raises(UsageError, match="solref"):
            mujoco_engine.MujocoOptions(solref=bad)
