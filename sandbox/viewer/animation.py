"""A meshcat `Animation` of recorded rollouts: body poses, foot contacts, labels and the camera.

One key per recorded sample (every control step), at the trajectory's own rate, so playback is
real time: meshcat clips count time in frames and three.js divides by the clip's `fps`.
Every clip keys the same frames, so all clips have the same duration and loop in step.

The camera follows by moving the world instead of the camera: three.js's OrbitControls keeps the
camera aimed at a fixed world point, so a translated camera would turn away from the creature,
while a translated `/meshcat` keeps the creatures centred and leaves the mouse controls working.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.sim.morphology import BODY_NAMES, LEG_NAMES
from sandbox.sim.trajectory import Trajectory
from sandbox.viewer.scene import LABEL_HEIGHT, CreatureView, build_scene

# meshcat passes `repetitions` to three.js's AnimationAction.setLoop; 0 plays once and meshcat
# has no "forever", so loop a count that outlasts any viewing (10^6 x 8 s is three months).
LOOP_COUNT = 1_000_000
FOLLOW_WINDOW = 0.5  # [s] the camera follows a moving average of the torso, so it does not shake
FOLLOW_HEIGHT = 1.25  # [m] the camera aims this high above the ground, at the creature's middle


def frame_rate(traj: Trajectory) -> float:
    """Samples per second of the recording, 1 / control_dt."""
    if traj.steps < 1:
        raise ValueError("a trajectory needs at least two samples to animate")
    return float(traj.steps / (traj.t[-1] - traj.t[0]))


def pad_to(traj: Trajectory, samples: int) -> Trajectory:
    """Hold the last sample so that a shorter replay ends, and loops, with the longer one."""
    extra = samples - len(traj.t)
    if extra <= 0:
        return traj
    dt = (traj.t[-1] - traj.t[0]) / traj.steps
    hold = lambda a: np.concatenate([a, np.repeat(a[-1:], extra, axis=0)])
    fields = {name: hold(getattr(traj, name)) for name in ("torso_pos", "body_pos", "body_quat", "joint_angle", "touch")}
    return Trajectory(t=np.concatenate([traj.t, traj.t[-1] + dt * np.arange(1, extra + 1)]), **fields)


def follow_point(views: list[CreatureView], fps: float) -> np.ndarray:
    """[m] (T+1, 3): the point the camera looks at, above the smoothed mean torso position."""
    xy = np.mean([v.trajectory.torso_pos[:, :2] + v.offset[:2] for v in views], axis=0)
    half = max(int(round(0.5 * FOLLOW_WINDOW * fps)), 0)
    padded = np.pad(xy, ((half, half), (0, 0)), mode="edge")
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    smooth = np.column_stack([np.convolve(padded[:, k], kernel, mode="valid") for k in range(2)])
    return np.column_stack([smooth, np.full(len(smooth), FOLLOW_HEIGHT)])


def _track(name: str, jstype: str, values) -> "AnimationTrack":
    from meshcat.animation import AnimationTrack

    values = [v.tolist() if isinstance(v, np.ndarray) else bool(v) for v in values]
    return AnimationTrack(name, jstype, frames=list(range(len(values))), values=values)


def _clip(fps: float, *tracks) -> "AnimationClip":
    from meshcat.animation import AnimationClip

    return AnimationClip(tracks={t.name: t for t in tracks}, fps=fps)


def creature_clips(view: CreatureView, fps: float, root) -> dict:
    """Clips of one creature, keyed by meshcat path: body poses, contact shells and the label."""
    traj = view.trajectory
    positions = traj.body_pos.astype(np.float64) + view.offset
    quats = traj.body_quat.astype(np.float64)  # (x, y, z, w): three.js's order too
    clips = {}
    for b, body in enumerate(BODY_NAMES):
        path = root.append(f"{view.name}/bodies/{body}")
        clips[path] = _clip(fps, _track("position", "vector3", positions[:, b]),
                            _track("quaternion", "quaternion", quats[:, b]))
    for l, leg in enumerate(LEG_NAMES):
        path = root.append(f"{view.name}/bodies/{leg}_lower/contact")
        clips[path] = _clip(fps, _track("visible", "boolean", traj.touch[:, l] > 0.5))
    if view.label:
        above = traj.torso_pos.astype(np.float64) + view.offset + np.array([0.0, 0.0, LABEL_HEIGHT])
        clips[root.append(f"{view.name}/label")] = _clip(fps, _track("position", "vector3", above))
    return clips


def equalise(views: list[CreatureView]) -> list[CreatureView]:
    """Copies of the views, every replay padded to the longest, so that all loop together."""
    samples = max(len(v.trajectory.t) for v in views)
    return [dataclasses.replace(v, trajectory=pad_to(v.trajectory, samples)) for v in views]


def build_animation(views: list[CreatureView]) -> "Animation":
    """The whole looping replay of views of equal length (see `equalise`)."""
    from meshcat.animation import Animation
    from meshcat.path import Path

    if len({len(v.trajectory.t) for v in views}) != 1:
        raise ValueError("views must have replays of equal length; pass them through equalise()")
    fps = frame_rate(views[0].trajectory)
    root = Path(("meshcat",))
    clips = {}
    for view in views:
        clips.update(creature_clips(view, fps, root))
    clips[root] = _clip(fps, _track("position", "vector3", -follow_point(views, fps)))
    return Animation(clips=clips, default_framerate=fps)


def first_frame(vis, views: list[CreatureView]) -> None:
    """Pose everything at t = 0, so a viewer shows the creature before the animation starts."""
    for view in views:
        traj = view.trajectory
        for b, body in enumerate(BODY_NAMES):
            vis[f"{view.name}/bodies/{body}"].set_transform(_pose(traj.body_pos[0, b] + view.offset, traj.body_quat[0, b]))
        for l, leg in enumerate(LEG_NAMES):
            vis[f"{view.name}/bodies/{leg}_lower/contact"].set_property("visible", bool(traj.touch[0, l] > 0.5))


def _pose(pos: np.ndarray, quat_xyzw: np.ndarray) -> np.ndarray:
    """4 x 4 transform from a position and an (x, y, z, w) unit quaternion."""
    x, y, z, w = np.asarray(quat_xyzw, dtype=np.float64)
    matrix = np.eye(4)
    matrix[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    matrix[:3, 3] = pos
    return matrix


def play(vis, animation) -> None:
    """Send the animation, playing at once and looping."""
    vis.set_animation(animation, play=True, repetitions=LOOP_COUNT)


def load(vis, views: list[CreatureView], morph) -> None:
    """Everything a viewer needs, in order: the scene, the first frame, the looping animation."""
    views = equalise(views)
    build_scene(vis, views, morph)
    first_frame(vis, views)
    play(vis, build_animation(views))
