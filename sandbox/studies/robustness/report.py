"""The robustness studies' tables, figures and files: one controller's rows as Markdown, its paths
as the paper's figures, DIR written atomically; and the side-by-side shares as Markdown, a
DataFrame and a heat map (a row per perturbed condition, a column per controller or group)."""

from __future__ import annotations

import numpy as np

from sandbox.files import atomic_dir, save_figure, write_json, write_text
from sandbox.studies.robustness.side_by_side import KEPT
from sandbox.studies.robustness.study import RobustnessResult


def robustness_markdown(result: RobustnessResult) -> str:
    lines = [f"{result.steps} control steps of {result.configs[0].control_dt:.4g} s per condition.", "",
             "| condition | distance [m] | displacement x, y [m] | path length [m] | heading [deg] | valid |",
             "|---|---|---|---|---|---|"]
    for row in result.rows:
        dx, dy = row["displacement"]
        lines.append(f"| {row['condition']} | {row['distance']:.2f} | {dx:.2f}, {dy:.2f} | {row['path_length']:.2f} "
                     f"| {row['heading_deg']:.0f} | {'yes' if row['valid'] else 'no'} |")
    return "\n".join(lines) + "\n"


def plot_robustness(result: RobustnessResult):
    """The paper's path figures: one panel per group, each with the unchanged world for reference."""
    import matplotlib.pyplot as plt

    groups = [g for g in ("friction", "gravity", "mass", "failure") if any(c.group == g for c in result.conditions)]
    fig, axes = plt.subplots(1, max(len(groups), 1), figsize=(4.5 * max(len(groups), 1), 4.2), squeeze=False)
    reference = [k for k, c in enumerate(result.conditions) if c.group == "world"]
    for ax, group in zip(axes[0], groups):
        members = reference + [k for k, c in enumerate(result.conditions) if c.group == group]
        for k in members:
            xy = result.torso_path[k, :, :2]
            (line,) = ax.plot(xy[:, 0], xy[:, 1], label=result.conditions[k].name,
                              linestyle="--" if k in reference else "-")
            ax.plot(*xy[-1], "x", color=line.get_color())
        ax.plot(*result.torso_path[0, 0, :2], "ko", markersize=4)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(group)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def write_results(out_dir, result: RobustnessResult, record: dict) -> None:
    """Write DIR atomically (a temporary sibling, then one rename): robustness.json (the rows and
    `record`: settings, worlds, versions), robustness.md, paths.npz (torso paths) and paths.png."""
    import matplotlib.pyplot as plt  # no backend forced: a notebook that calls this keeps its own

    with atomic_dir(out_dir) as tmp:  # Ctrl-C included: no half-written DIR, no temporary left behind
        write_json(tmp / "robustness.json", {**record, "rows": result.rows})
        write_text(tmp / "robustness.md", robustness_markdown(result))
        np.savez(tmp / "paths.npz", torso_path=result.torso_path, conditions=np.array([c.name for c in result.conditions]))
        fig = plot_robustness(result)
        try:
            save_figure(fig, tmp / "paths.png")
        finally:
            plt.close(fig)


def _columns(result: dict) -> list[tuple[str, float, dict, int]]:
    """The table's columns: (name, unchanged-world distance [m], share per condition, kept count) of
    each controller outside a group, then of each group (its medians)."""
    reference = result["conditions"][0]
    return ([(r["label"], r["distance"][reference], r["share"], r["kept"])
             for r in result["controllers"] if r["group"] is None] +
            [(f"{g['name']} (median of {len(g['members'])})", g["median_unchanged_distance"], g["median_share"],
              g["kept"]) for g in result["groups"]])


def side_by_side_markdown(result: dict) -> str:
    """A table of shares: a column per controller outside a group and per group (the median over its
    members), then each group member's count of kept conditions."""
    columns = _columns(result)
    groups = result["groups"]
    reference, perturbed = result["conditions"][0], result["conditions"][1:]
    lines = [f"{result['steps']} control steps per condition; each controller's distance as a share of its distance "
             f"in the {reference} world; a share of at least {result['kept_share']:g} keeps the condition.", "",
             "| condition | " + " | ".join(c[0] for c in columns) + " |", "|---" * (len(columns) + 1) + "|",
             f"| {reference} [m] | " + " | ".join(f"{c[1]:.2f}" for c in columns) + " |"]
    for name in perturbed:
        lines.append(f"| {name} | " + " | ".join(_share(c[2][name]) for c in columns) + " |")
    lines.append(f"| kept (of {len(perturbed)}) | " + " | ".join(str(c[3]) for c in columns) + " |")
    for g in groups:
        members = [r for r in result["controllers"] if r["group"] == g["name"]]
        lines += ["", f"Group {g['name']}: conditions kept by each member: " +
                  ", ".join(f"{r['label']} {r['kept']}" for r in members) + "."]
    return "\n".join(lines) + "\n"


def side_by_side_frame(result: dict):
    """The markdown table as a pandas DataFrame, indexed by condition: the unchanged world's distance
    [m] first, then each perturbed condition's share (NaN where there is none), then the count kept."""
    import pandas as pd

    reference, perturbed = result["conditions"][0], result["conditions"][1:]
    index = pd.Index([f"{reference} [m]", *perturbed, f"kept (of {len(perturbed)})"], name="condition")
    return pd.DataFrame({name: [unchanged, *(share[c] for c in perturbed), kept]
                         for name, unchanged, share, kept in _columns(result)}, index=index, dtype=float)


def plot_shares(result: dict, ax=None):
    """The shares as a heat map, a row per perturbed condition and a column per controller or group
    (the table's), each cell written out; the colours turn from red to green at KEPT, and a share
    of 2 or more (a perturbation that helps) is as green as 2, so that one does not pale the rest."""
    from matplotlib.colors import TwoSlopeNorm

    shares = side_by_side_frame(result).iloc[1:-1]
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(2.5 + 1.4 * shares.shape[1], 1.2 + 0.32 * len(shares)), layout="constrained")
    values = shares.to_numpy()
    image = ax.imshow(values, cmap="RdYlGn", norm=TwoSlopeNorm(vmin=0.0, vcenter=KEPT, vmax=2.0), aspect="auto")
    for (i, j), value in np.ndenumerate(values):
        ax.text(j, i, "-" if np.isnan(value) else f"{value:.2f}", ha="center", va="center", fontsize=8)
    ax.set_xticks(range(shares.shape[1]), [f"{name}\nkept {kept}" for name, _, _, kept in _columns(result)])
    ax.set_yticks(range(len(shares)), shares.index)
    ax.figure.colorbar(image, ax=ax, label=f"distance / {result['conditions'][0]} world's")
    ax.set_title(f"{result['steps']} control steps; kept: share >= {KEPT:g}")
    return ax


def _share(value) -> str:
    return "-" if value is None else f"{value:.2f}"


def write_side_by_side(out_dir, result: dict, record: dict) -> None:
    """DIR/robustness.json (`record`: settings and versions, and the result) and DIR/robustness.md,
    written atomically (a temporary sibling, then one rename)."""
    with atomic_dir(out_dir) as tmp:
        write_json(tmp / "robustness.json", {**record, **result})
        write_text(tmp / "robustness.md", side_by_side_markdown(result))
