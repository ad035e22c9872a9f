"""Matplotlib plots of replays, the paper's ways of reading a gait: top-view path, joint angles,
foot contacts.

Every function draws on a given `Axes` (or makes one) and returns it, so notebooks can compose
figures; `plot_replay` makes the three-panel summary of one replay.
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.morphology import JOINT_NAMES, LEG_NAMES
from sandbox.sim.trajectory import Trajectory


def _axes(ax, **subplot):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(**subplot)[1]


def plot_paths(trajectories: list[Trajectory], labels: list[str] | None = None, ax=None):
    """Top view of the torso paths (x forward, y left), start marked with a dot, end with a cross."""
    ax = _axes(ax)
    labels = labels or [None] * len(trajectories)
    for traj, label in zip(trajectories, labels):
        xy = traj.torso_pos[:, :2]
        (line,) = ax.plot(xy[:, 0], xy[:, 1], label=label)
        ax.plot(*xy[0], "o", color=line.get_color())
        ax.plot(*xy[-1], "x", color=line.get_color())
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("torso path (top view)")
    if any(labels):
        ax.legend()
    return ax


def plot_joint_angles(traj: Trajectory, ax=None):
    """The eight joint angles over time; hips solid, knees dashed, one colour per leg."""
    ax = _axes(ax)
    colours = [f"C{l}" for l in range(len(LEG_NAMES))]
    for j, name in enumerate(JOINT_NAMES):
        ax.plot(traj.t, traj.joint_angle[:, j], color=colours[j // 2], linestyle="-" if j % 2 == 0 else "--", label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("joint angle [rad]")
    ax.set_title("joint angles")
    ax.legend(ncol=4, fontsize="small")
    return ax


def contact_intervals(touch: np.ndarray, t: np.ndarray) -> list[tuple[float, float]]:
    """(start, duration) of each run of contact in one foot's touch signal, in seconds."""
    on = np.asarray(touch) > 0.5
    edges = np.diff(np.concatenate([[False], on, [False]]).astype(np.int8))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    dt = (t[-1] - t[0]) / max(len(t) - 1, 1)
    return [(float(t[s]), float((e - s) * dt)) for s, e in zip(starts, ends)]


def plot_contacts(traj: Trajectory, ax=None):
    """Foot-contact timeline (a gait diagram): one bar row per foot, filled while it touches."""
    ax = _axes(ax)
    for l, leg in enumerate(LEG_NAMES):
        ax.broken_barh(contact_intervals(traj.touch[:, l], traj.t), (l - 0.4, 0.8), color=f"C{l}")
    ax.set_yticks(range(len(LEG_NAMES)), LEG_NAMES)
    ax.set_ylim(len(LEG_NAMES) - 0.5, -0.5)  # FL on top, as in gait diagrams
    ax.set_xlim(traj.t[0], traj.t[-1])
    ax.set_xlabel("t [s]")
    ax.set_title("foot contacts")
    return ax


def plot_replay(traj: Trajectory, title: str | None = None):
    """The figure of one replay: path, joint angles and contacts, side by side."""
    import matplotlib.pyplot as plt

    fig, (ax_path, ax_joints, ax_contacts) = plt.subplots(1, 3, figsize=(15, 4), layout="constrained")
    plot_paths([traj], ax=ax_path)
    plot_joint_angles(traj, ax=ax_joints)
    plot_contacts(traj, ax=ax_contacts)
    if title:
        fig.suptitle(title)
    return fig
