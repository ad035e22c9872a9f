"""The built-in sine trot in MuJoCo at several contact materials (solref: time constant, damping
ratio), against the sandbox's: how much of the two engines' difference is the contact's softness.

    .venv/bin/python scripts/mujoco_contact.py            # about 20 s
"""

from __future__ import annotations

import numpy as np

from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.rollout import rollout

STEPS, WINDOW = 5000, 500
MATERIALS = (None, (0.01, 1.0), (0.005, 1.0), (0.005, 0.4), (0.01, 0.4))


def windows(torso_pos: np.ndarray) -> np.ndarray:
    xy = np.asarray(torso_pos[::WINDOW, :2], np.float64)
    return np.linalg.norm(np.diff(xy, axis=0), axis=1)


def row(label: str, torso_pos: np.ndarray) -> str:
    w = windows(torso_pos)
    return (f"| {label} | {w[0]:.2f} | {w[1:].mean():.2f} | {np.mean(torso_pos[WINDOW:, 2]):.2f} |")


def main() -> None:
    print("| engine, contact | first 500 steps [m] | later 500-step windows, mean [m] | torso height [m] |")
    print("|---|---:|---:|---:|")
    print(row("sandbox (5000 N/m, 20 N s/m per corner)", rollout("sine", steps=STEPS).trajectory.torso_pos))
    for solref in MATERIALS:
        options = mujoco_engine.MujocoOptions(solref=solref)
        world = mujoco_engine.build_world(SimConfig(), options)
        result = mujoco_engine.rollout("sine", STEPS, world=world, record=True)
        label = "MuJoCo, the MJCF's (0.02 s, 1)" if solref is None else f"MuJoCo, solref {solref[0]:g} s, {solref[1]:g}"
        print(row(label, result.trajectory.torso_pos))


if __name__ == "__main__":
    main()
