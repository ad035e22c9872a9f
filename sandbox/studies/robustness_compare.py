"""The robustness study of several controllers side by side: plain and robust-evolved, several seeds.

Each controller (a genome file, or a run directory's farthest front member) walks in every
condition of the paper's study (`PAPER_CONDITIONS`: its 14 perturbed worlds and the unchanged one),
changed from the world saved with its genome; a controller's conditions are the worlds of one
batched simulation. Per condition c its share is

    share_c = d_c / d_unchanged

(d: the distance after `steps` control steps; no share when d_unchanged is 0). A group of
controllers (one per seed, say) is summarised by the median over its members of share_c; a
controller, or a group's median, *keeps* a condition when share_c >= KEPT (a half).

    result = side_by_side([Controller("plain0", "runs/plain0"), ...], steps=5000)
    side_by_side_markdown(result)   # the table as text; side_by_side_frame(result) as a DataFrame
    plot_shares(result)             # and as a heat map
"""

from __future__ import annotations

import dataclasses
import hashlib
import pathlib

import numpy as np

from sandbox.errors import UsageError
from sandbox.sim.worlds import PAPER_CONDITIONS

KEPT = 0.5  # a share at least this large keeps the condition (the paper's "keeps walking", made a number)


@dataclasses.dataclass(frozen=True)
class Controller:
    label: str  # its column and JSON name
    source: str  # as given: a genome file or a run directory
    group: str | None = None  # the group it is summarised in, if any

    @property
    def genome_path(self) -> pathlib.Path:
        """The genome file: the source, or a run directory's farthest front member's."""
        return genome_of(self.source)


def genome_of(source: str) -> pathlib.Path:
    """A genome file as given, or the farthest front member of the run directory `source`."""
    path = pathlib.Path(source)
    if not path.is_dir():
        return path
    from sandbox.evolution.results import RUN_SHAPE
    from sandbox.files import read_json

    run = read_json(path / "run.json", "run file", RUN_SHAPE)
    best = max(run["front"], key=lambda m: m["distance"])  # the first of equals: the front's order
    return path / best["genome"]


def side_by_side(controllers: list[Controller], steps: int = 5000, bases=None, threads: int = 1,
                 conditions=PAPER_CONDITIONS) -> dict:
    """Every controller in every condition; `bases` (one SimConfig per controller; None: each one's
    saved world) is the world its conditions change. Returns robustness.json's rows."""
    from sandbox.genome import load_genome
    from sandbox.sim.genome_files import load_genome_world
    from sandbox.sim.config import SimConfig
    from sandbox.sim.rollout import check_steps, evaluate_in_worlds

    steps = check_steps(steps)
    conditions = tuple(conditions)
    if conditions[0].group != "world":
        raise UsageError("the first condition must be the unchanged world, which the shares are of")
    rows = []
    for k, controller in enumerate(controllers):
        path = controller.genome_path
        genome = load_genome(path)
        base = bases[k] if bases is not None else (load_genome_world(path) or SimConfig())
        worlds = [c.apply(base) for c in conditions]
        in_worlds = evaluate_in_worlds(genome, worlds, steps, threads)
        distances, valid = in_worlds.distance[0], in_worlds.valid[0]
        distance = {c.name: float(d) for c, d in zip(conditions, distances)}
        reference = distances[0]
        share = {c.name: (float(d / reference) if reference > 0 else None) for c, d in zip(conditions, distances)}
        rows.append({"label": controller.label, "group": controller.group, "source": controller.source,
                     "genome": str(path), "genome_sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                     "world": base.to_dict(), "distance": distance, "share": share,
                     "valid": {c.name: bool(v) for c, v in zip(conditions, valid)},
                     "kept": kept_count(share, conditions)})
    return {"steps": steps, "kept_share": KEPT, "conditions": [c.name for c in conditions],
            "controllers": rows, "groups": group_medians(rows, conditions)}


def kept_count(share: dict, conditions) -> int:
    """Perturbed conditions whose share is at least KEPT."""
    return sum(share[c.name] is not None and share[c.name] >= KEPT for c in conditions if c.group != "world")


def group_medians(rows: list[dict], conditions) -> list[dict]:
    """Per group, in the order first named: its members and the median of their shares per condition."""
    groups = []
    for name in dict.fromkeys(r["group"] for r in rows if r["group"] is not None):
        members = [r for r in rows if r["group"] == name]
        median = {}
        for c in conditions:
            shares = [r["share"][c.name] for r in members if r["share"][c.name] is not None]
            median[c.name] = float(np.median(shares)) if shares else None
        groups.append({"name": name, "members": [r["label"] for r in members], "median_share": median,
                       "median_unchanged_distance": float(np.median([r["distance"][conditions[0].name]
                                                                     for r in members])),
                       "kept": kept_count(median, conditions)})
    return groups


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
    from sandbox.files import atomic_dir, write_json, write_text

    with atomic_dir(out_dir) as tmp:
        write_json(tmp / "robustness.json", {**record, **result})
        write_text(tmp / "robustness.md", side_by_side_markdown(result))
