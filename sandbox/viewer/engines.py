"""One genome in two engines, one scene: the sandbox's creature and MuJoCo's beside it, tinted.

    sandbox_traj, mujoco_traj = engine_trajectories(genome, steps=500, sim=SimConfig())
    views = engine_views(sandbox_traj, mujoco_traj)   # for html.views_html or serve.serve

Both replays are recorded trajectories (`sandbox.sim.trajectory`; MuJoCo's from
`mujoco_engine.rollout(record=True)`, its boxes' centres and orientations in the sandbox's layout)
sampled at the same control steps, so their animation clips key the same frames and play in step.
The two creatures start from the same pose `ENGINE_SPACING` apart sideways (the sandbox's at +y,
MuJoCo's at -y, nearer the camera), MuJoCo's boxes mixed half and half with `MUJOCO_TINT`, each
with its label and path. A MuJoCo creature that becomes invalid stops there and holds its last pose.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.sim.trajectory import Trajectory
from sandbox.viewer.scene import PATH_COLOURS, SIDE_BY_SIDE_SPACING, CreatureView

MUJOCO_TINT = 0x80C0FF  # a pale blue: the MuJoCo creature reads as the other one, its legs still told apart
ENGINE_SPACING = SIDE_BY_SIDE_SPACING  # [m] between the two creatures' start points, sideways


def engine_trajectories(genome, steps: int, sim) -> tuple[Trajectory, Trajectory]:
    """(sandbox, MuJoCo) recordings of genome 0 of `genome` in the world `sim`, MuJoCo's held to the
    sandbox's length."""
    from sandbox.sim import mujoco_engine
    from sandbox.sim.rollout import rollout

    sandbox = rollout(genome, steps=steps, sim=sim, record=True).trajectory
    mujoco = mujoco_engine.rollout(genome, steps, sim, record=True).trajectory
    return sandbox, held_to(mujoco, sandbox.t)


def held_to(traj: Trajectory, t: np.ndarray) -> Trajectory:
    """`traj` at the times `t` (it holds the first len(traj.t) of them), its last sample held after."""
    extra = len(t) - len(traj.t)
    if extra <= 0:
        return traj
    hold = lambda a: np.concatenate([a, np.repeat(a[-1:], extra, axis=0)])  # noqa: E731
    fields = {f.name: hold(getattr(traj, f.name)) for f in dataclasses.fields(Trajectory) if f.name != "t"}
    return Trajectory(t=np.asarray(t, dtype=np.float64).copy(), **fields)


def engine_views(sandbox: Trajectory, mujoco: Trajectory, labels: tuple[str, str] = ("sandbox", "MuJoCo")
                 ) -> list[CreatureView]:
    """The sandbox's creature and MuJoCo's, tinted, `ENGINE_SPACING` apart along y."""
    if len(sandbox.t) != len(mujoco.t):
        raise ValueError("the two engines' replays must have equal length; pass MuJoCo's through held_to()")
    half = 0.5 * ENGINE_SPACING
    return [CreatureView("sandbox", sandbox, PATH_COLOURS[0], labels[0], np.array([0.0, half, 0.0])),
            CreatureView("mujoco", mujoco, PATH_COLOURS[2], labels[1], np.array([0.0, -half, 0.0]), MUJOCO_TINT)]
