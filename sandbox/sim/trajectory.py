"""A recorded rollout of one creature, sampled at every control step (T + 1 samples, t = 0 first).

`sandbox rollout --out traj.npz` writes these arrays; the viewer and the plots read them.
Quaternions are (x, y, z, w), Warp's order. Body order is `morphology.BODY_NAMES`.
A file is checked on load (shapes, real finite numbers, increasing times), so a malformed one is a
one-line error naming the file and the field, not a traceback in the viewer.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from sandbox.errors import UsageError

FIELDS = ("t", "torso_pos", "body_pos", "body_quat", "joint_angle", "touch")
BODY_COUNT = 9  # morphology.BODY_NAMES, not imported: reading a file needs no MJCF
# each field's shape after the leading (T+1,) sample axis
SAMPLE_SHAPES = {"t": (), "torso_pos": (3,), "body_pos": (BODY_COUNT, 3), "body_quat": (BODY_COUNT, 4),
                 "joint_angle": (8,), "touch": (4,)}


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

    @staticmethod
    def from_record(record: dict, world: int) -> "Trajectory":
        """World `world`'s trajectory from a recording simulator's `records()` (the torso is body 0)."""
        return Trajectory(t=record["t"], torso_pos=record["body_pos"][world, :, 0], body_pos=record["body_pos"][world],
                          body_quat=record["body_quat"][world], joint_angle=record["joint_angle"][world],
                          touch=record["touch"][world])

    def save(self, path: str | os.PathLike) -> None:
        """Write the arrays to an .npz atomically (temporary file, then rename)."""
        from sandbox.files import atomic_file

        with atomic_file(path, "wb") as handle:
            np.savez(handle, **{name: getattr(self, name) for name in FIELDS})

    @staticmethod
    def load(path: str | os.PathLike) -> "Trajectory":
        try:
            with np.load(path) as data:
                missing = [name for name in FIELDS if name not in data.files]
                arrays = {name: data[name] for name in FIELDS if name not in missing}
        except Exception as exc:  # a missing, corrupt or pickled file, a directory
            raise UsageError(f"cannot read trajectory {path}: {exc}") from None
        if missing:
            raise UsageError(f"trajectory {path} lacks array {', '.join(missing)}")
        check_arrays(arrays, f"trajectory {path}")
        return Trajectory(**arrays)


def check_arrays(arrays: dict, where: str) -> None:
    """Every field real, finite and shaped (T+1, ...) with one T, two samples or more, t increasing,
    unit quaternions."""
    samples = None
    for name in FIELDS:
        array = arrays[name]
        if array.dtype.kind not in "biuf":
            raise UsageError(f"{where}: {name} holds {array.dtype} values, not real numbers")
        if array.ndim != 1 + len(SAMPLE_SHAPES[name]) or array.shape[1:] != SAMPLE_SHAPES[name]:
            want = "(T+1" + "".join(f", {size}" for size in SAMPLE_SHAPES[name]) + ")"
            raise UsageError(f"{where}: {name} has shape {array.shape}, not {want}")
        samples = len(array) if samples is None else samples
        if len(array) != samples:
            raise UsageError(f"{where}: {name} has {len(array)} samples, t has {samples}")
        if not np.isfinite(array).all():
            raise UsageError(f"{where}: {name} holds non-finite values")
    if samples < 2:
        raise UsageError(f"{where} has {samples} samples; a replay needs at least 2")
    if np.any(np.diff(arrays["t"]) <= 0):
        raise UsageError(f"{where}: t must increase from sample to sample")
    norms = np.linalg.norm(arrays["body_quat"].astype(np.float64), axis=-1)
    if np.any(np.abs(norms - 1.0) > 1e-3):
        raise UsageError(f"{where}: body_quat holds quaternions that are not of unit length")
