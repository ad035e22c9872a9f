"""One contact material for both engines, identified from a drop: does it bring the trots together?

The standing creature, servos holding zero targets, is dropped 2 cm and its torso's vertical
bounce is fitted as a damped oscillator (natural frequency from the zero crossings, damping ratio
from the logarithmic decrement of successive extrema), in the sandbox and in MuJoCo at several
contact materials (solref: time constant, damping ratio). The material whose bounce matches the
sandbox's is then given the built-in sine trot, as `scripts/mujoco_contact.py` does for others.

    .venv/bin/python scripts/contact_bounce.py     # about 30 s
"""

from __future__ import annotations

import numpy as np

from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.rollout import rollout

DROP = SimConfig(control_dt=1.0 / 480.0, substeps=1, drop_height=0.02)  # one physics step per sample
DROP_STEPS = 480
MATERIALS = (None, (0.015, 0.26), (0.02, 0.26), (0.02, 0.3), (0.025, 0.26), (0.025, 0.34))
TROT_STEPS, WINDOW = 5000, 500


def bounce(z: np.ndarray, dt: float) -> tuple[float, float]:
    """(natural frequency [rad/s], damping ratio) of the oscillation of `z` about its final value,
    from the first landing on; (nan, nan) when it does not oscillate (critically damped or more)."""
    x = np.asarray(z, np.float64) - np.mean(z[-50:])
    x = x[int(np.argmax(x < 0)):]  # from the first landing
    crossings = np.where(np.diff(np.sign(x)) != 0)[0]
    if len(crossings) < 5:
        return float("nan"), float("nan")
    extrema = np.array([np.abs(x[a + 1:b + 1]).max() for a, b in zip(crossings[:4], crossings[1:5])])
    decrement = -np.log(extrema[1:] / extrema[:-1]).mean()  # per half period
    zeta = decrement / np.hypot(np.pi, decrement)
    damped = np.pi / (np.diff(crossings[:5]).mean() * dt)
    return float(damped / np.sqrt(1.0 - zeta**2)), float(zeta)


def trot_windows(torso_pos: np.ndarray) -> tuple[float, float]:
    """(first 500-step distance, mean of the later 500-step windows) [m]."""
    xy = np.asarray(torso_pos[::WINDOW, :2], np.float64)
    w = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    return float(w[0]), float(w[1:].mean())


def mujoco_world(sim: SimConfig, solref):
    return mujoco_engine.build_world(sim, mujoco_engine.MujocoOptions(solref=solref))


def main() -> None:
    print("| engine, contact | bounce frequency [rad/s] | bounce damping ratio | trot, first 500 steps [m] |"
          " trot, later 500-step windows [m] | the same at 32 substeps [m] |")
    print("|---|---:|---:|---:|---:|---:|")
    w, zeta = bounce(rollout("zero", DROP_STEPS, DROP).trajectory.torso_pos[:, 2], DROP.control_dt)
    trot = [trot_windows(rollout("sine", TROT_STEPS, SimConfig(substeps=s)).trajectory.torso_pos) for s in (8, 32)]
    print(f"| sandbox (5000 N/m, 20 N s/m per corner) | {w:.0f} | {zeta:.2f} | {trot[0][0]:.2f} | {trot[0][1]:.2f} |"
          f" {trot[1][0]:.2f} / {trot[1][1]:.2f} |")
    for solref in MATERIALS:
        r = mujoco_engine.rollout("zero", DROP_STEPS, world=mujoco_world(DROP, solref), record=True)
        w, zeta = bounce(r.trajectory.torso_pos[:, 2], DROP.control_dt)
        trot = [trot_windows(mujoco_engine.rollout("sine", TROT_STEPS, world=mujoco_world(SimConfig(substeps=s), solref),
                                                   record=True).trajectory.torso_pos) for s in (8, 32)]
        label = "MuJoCo, the MJCF's (0.02 s, 1)" if solref is None else f"MuJoCo, solref {solref[0]:g} s, {solref[1]:g}"
        print(f"| {label} | {w:.0f} | {zeta:.2f} | {trot[0][0]:.2f} | {trot[0][1]:.2f} | {trot[1][0]:.2f} / {trot[1][1]:.2f} |")


if __name__ == "__main__":
    main()
