"""A recorded rollout of one creature, sampled at every control step (T + 1 samples, t = 0 first).

`sandbox rollout --out traj.npz` writes these arrays; the viewer and the plots read them.
Quaternions are (x, y, z, w), Warp's order. Body order is `morphology.BODY_NAMES`.
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
import tempfile

import numpy as np

from sandbox.errors import UsageError

FIELDS = ("t", "torso_pos", "body_pos", "body_quat", "joint_angle", "touch")


@dataclasses.dataclass
class Trajectory:
    t: np.ndarray  # [s], (T+1,)
    torso_pos: np.ndarray  # [m], (T+1, 3): torso centre
    body_pos: np.ndarray  # [m], (T+1, 9, 3): box centres
    body_quat: np.ndarray  # (T+1, 9, 4): box orientations, (x, y, z, w)
    joint_angle: np.ndarray  # [rad], (T+1, 8): true joint angles (also of disabled legs)
    touch: np.ndarray  # (T+1, 4): 1.0 while a lower limb touches the ground (FL, FR, BL, BR)

    @property
    def steps(self) -> int:
        return len(self.t) - 1

    def save(self, path: str | os.PathLike) -> None:
        """Write the arrays to an .npz atomically (temporary file, then rename)."""
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".npz")
        try:
            with os.fdopen(fd, "wb") as handle:
                np.savez(handle, **{name: getattr(self, name) for name in FIELDS})
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    @staticmethod
    def load(path: str | os.PathLike) -> "Trajectory":
        try:
            with np.load(path) as data:
                return Trajectory(**{name: data[name] for name in FIELDS})
        except (OSError, KeyError, ValueError) as exc:
            raise UsageError(f"cannot read trajectory {path}: {exc}") from None
