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
    plot_shares(result)             # and as a heat map (both in `report`)
"""

from __future__ import annotations

import dataclasses
import hashlib
import pathlib

import numpy as np

from sandbox.errors import UsageError
from sandbox.evolution.results import RUN_SHAPE
from sandbox.files import read_json
from sandbox.genome import load_genome
from sandbox.sim import rollout
from sandbox.sim.config import SimConfig
from sandbox.sim.genome_files import load_genome_world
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
    run = read_json(path / "run.json", "run file", RUN_SHAPE)
    best = max(run["front"], key=lambda m: m["distance"])  # the first of equals: the front's order
    return path / best["genome"]


def side_by_side(controllers: list[Controller], steps: int = 5000, bases=None, threads: int = 1,
                 conditions=PAPER_CONDITIONS) -> dict:
    """Every controller in every condition; `bases` (one SimConfig per controller; None: each one's
    saved world) is the world its conditions change. Returns robustness.json's rows."""
    steps = rollout.check_steps(steps)
    conditions = tuple(conditions)
    if conditions[0].group != "world":
        raise UsageError("the first condition must be the unchanged world, which the shares are of")
    rows = []
    for k, controller in enumerate(controllers):
        path = controller.genome_path
        genome = load_genome(path)
        base = bases[k] if bases is not None else (load_genome_world(path) or SimConfig())
        worlds = [c.apply(base) for c in conditions]
        in_worlds = rollout.evaluate_in_worlds(genome, worlds, steps, threads)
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
