"""The shipped MJCF file loads in MuJoCo (a test dependency) and the creature stands on it, as the
file promises its MuJoCo users."""

import mujoco
import numpy as np

from sandbox.sim.morphology import ASSETS_DIR, BODY_NAMES, LEG_NAMES, load_morphology


def test_mujoco_loads_the_same_creature_our_reader_does():
    model = mujoco.MjModel.from_xml_path(str(ASSETS_DIR / "quadruped.xml"))
    morph = load_morphology()
    masses = [model.body_mass[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)] for name in BODY_NAMES]
    assert np.allclose(masses, morph.body_mass)
    assert model.nu == 8 and model.nq == 7 + 8


def test_the_shipped_file_stands_in_mujoco_with_zero_controls():
    """500 steps (about 1 s) with zero target velocities: the torso stays at its height, level,
    and each foot carries a quarter of the weight."""
    model = mujoco.MjModel.from_xml_path(str(ASSETS_DIR / "quadruped.xml"))
    data = mujoco.MjData(model)
    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    start_height = float(data.qpos[2])
    data.ctrl[:] = 0.0
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert abs(data.xpos[torso][2] - start_height) < 0.01, f"torso height {data.xpos[torso][2]:.3f} m"
    assert data.xmat[torso].reshape(3, 3)[2, 2] > 0.999  # its z axis still points up
    touch = np.array([data.sensor(f"{leg}_touch").data[0] for leg in LEG_NAMES])
    weight = float(model.body_subtreemass[torso]) * -model.opt.gravity[2]
    assert np.allclose(touch, weight / 4, rtol=0.05), touch


def test_the_files_friction_and_gravity_are_the_simulators_defaults():
    """The sandbox simulator takes its world from SimConfig, MuJoCo from the file: both engines
    start from the same world only while the file's values are SimConfig's defaults."""
    from sandbox.sim.config import SimConfig

    model = mujoco.MjModel.from_xml_path(str(ASSETS_DIR / "quadruped.xml"))
    default = SimConfig()
    assert np.all(model.geom_friction[:, 0] == default.friction)  # MuJoCo mixes a contact's two geoms by max
    np.testing.assert_allclose(model.opt.gravity, [0.0, 0.0, -default.gravity], rtol=0, atol=1e-12)
