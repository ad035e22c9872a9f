"""The paper's figures, redrawn from this sandbox's numbers (matplotlib's object API, no pyplot).

figure_3     per controller: the creature from above with its 8 limbs, a solid line for each
             correlation > 0.7, a dashed one for each < -0.8, and each leg's touch-down count
figure_4     the paths of the typical run's front members, one panel per size
paths_figure one panel per condition of a robustness group (Figure 5 is the mass group), each with
             the unchanged world's path dashed for reference
Paths are seen from above: x forward, y to the creature's left, the start a dot, the end a cross.
"""

from __future__ import annotations

import math

import numpy as np

from sandbox.studies.analysis import LIMB_NAMES, STRONG_NEGATIVE, STRONG_POSITIVE
from sandbox.sim.morphology import LEG_NAMES

TORSO_HALF = 2.0  # [m] the torso is 4 x 4 from above
LEG_ANCHOR = 1.5  # [m] hips sit at (+-1.5, +-1.5)
# The lower limb is drawn outside its upper limb, sideways and fore or aft, so both can be seen and
# no three limbs sit on one line (a line would then pass through a limb it does not join).
LOWER_OUT = (1.5, 0.8)  # [m] sideways, fore-aft: not 45 degrees, or a diagonal would join four limbs


def _grid(count: int, columns: int = 3, size: float = 3.6):
    import matplotlib.figure

    columns = max(1, min(columns, count))
    rows = max(1, math.ceil(count / columns))
    fig = matplotlib.figure.Figure(figsize=(size * columns, size * rows), layout="constrained")
    axes = fig.subplots(rows, columns, squeeze=False).ravel()
    for ax in axes[count:]:
        ax.set_axis_off()
    return fig, axes[:count]


def limb_positions() -> dict[str, tuple[float, float]]:
    """Where each limb is drawn, in plot coordinates (right = the creature's right, up = forward)."""
    places = {}
    for leg in LEG_NAMES:
        x = LEG_ANCHOR if leg[0] == "F" else -LEG_ANCHOR  # forward
        y = LEG_ANCHOR if leg[1] == "L" else -LEG_ANCHOR  # left
        places[f"U{leg}"] = (-y, x)
        places[f"L{leg}"] = (-(y + math.copysign(LOWER_OUT[0], y)), x + math.copysign(LOWER_OUT[1], x))
    return places


def _creature(ax, coordination: dict, title: str) -> None:
    import matplotlib.patches

    places = limb_positions()
    ax.add_patch(matplotlib.patches.Rectangle((-TORSO_HALF, -TORSO_HALF), 2 * TORSO_HALF, 2 * TORSO_HALF,
                                              fill=False, linewidth=1.5, color="0.3"))
    C = np.array(coordination["correlations"], dtype=np.float64)  # null (a limb that never moved) -> NaN
    for a in range(8):
        for b in range(a + 1, 8):
            r = C[a, b]
            if np.isfinite(r) and (r > STRONG_POSITIVE or r < STRONG_NEGATIVE):
                (xa, ya), (xb, yb) = places[LIMB_NAMES[a]], places[LIMB_NAMES[b]]
                ax.plot([xa, xb], [ya, yb], linestyle="-" if r > 0 else "--", linewidth=1.6,
                        color="tab:blue" if r > 0 else "tab:red")
                ax.text((xa + xb) / 2, (ya + yb) / 2, f"{r:.2f}", fontsize=6, ha="center", va="center",
                        color="0.15", bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7})
    for name, (x, y) in places.items():
        ax.add_patch(matplotlib.patches.Rectangle((x - 0.45, y - 0.45), 0.9, 0.9, color="0.85", zorder=0))
        ax.text(x, y, name, fontsize=7, ha="center", va="center")
    for leg, count in coordination["touchdowns"].items():
        x, y = places[f"L{leg}"]
        ax.text(x, y + (0.8 if y > 0 else -0.8), f"{count} touches", fontsize=7, ha="center",
                va="bottom" if y > 0 else "top", color="tab:green")
    ax.set_xlim(-4.6, 4.6)
    ax.set_ylim(-4.4, 4.4)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)


def figure_3(panels: list[tuple[str, dict]]):
    """`panels`: (title, coordination) per controller."""
    fig, axes = _grid(len(panels))
    for ax, (title, report) in zip(axes, panels):
        _creature(ax, report, title)
    fig.suptitle(f"limb correlations over the run: solid > {STRONG_POSITIVE}, dashed < {STRONG_NEGATIVE}; "
                 "forward is up", fontsize=9)
    return fig


def _path(ax, path: np.ndarray, label: str, reference: bool = False) -> None:
    xy = np.asarray(path)[:, :2] - np.asarray(path)[0, :2]
    style = {"linestyle": "--", "color": "0.6", "linewidth": 1.0} if reference else {"linewidth": 1.2}
    (line,) = ax.plot(xy[:, 0], xy[:, 1], label=label, **style)
    ax.plot(*xy[-1], "x", color=line.get_color())


def _frame(ax, title: str) -> None:
    ax.plot(0.0, 0.0, "ko", markersize=3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def figure_4(panels: list[tuple[str, np.ndarray]]):
    """`panels`: (title, torso path (T + 1, 3)) per front member."""
    fig, axes = _grid(len(panels))
    for ax, (title, path) in zip(axes, panels):
        _path(ax, path, title)
        _frame(ax, title)
    return fig


def _zoom(ax, path: np.ndarray, min_span: float = 1.0) -> None:
    """Limits that fit `path` (the changed world's), so a short path is not a dot beside a long reference."""
    xy = np.asarray(path)[:, :2] - np.asarray(path)[0, :2]
    low, high = xy.min(axis=0), xy.max(axis=0)
    centre, span = (low + high) / 2, max(min_span, float(np.max(high - low))) * 1.15
    ax.set_xlim(centre[0] - span / 2, centre[0] + span / 2)
    ax.set_ylim(centre[1] - span / 2, centre[1] + span / 2)


def paths_figure(panels: list[tuple[str, np.ndarray]], reference: np.ndarray, suptitle: str):
    """`panels`: (title, torso path) per condition, each panel fitted to its path; `reference`: the
    unchanged world's path, dashed (it may run off the panel)."""
    fig, axes = _grid(len(panels))
    for ax, (title, path) in zip(axes, panels):
        _path(ax, reference, "unchanged", reference=True)
        _path(ax, path, "changed")
        _frame(ax, title)
        ax.set_aspect("equal", adjustable="box")
        _zoom(ax, path)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle(suptitle, fontsize=10)
    return fig
