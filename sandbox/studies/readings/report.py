"""The readings study's tables (`sandbox.studies.readings.study`), rebuilt from the cells of its directory:
one row per reading and seed group (seeds 0-9 choose, seeds 10-29 confirm), as JSON and Markdown."""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np

from sandbox import files
from sandbox.studies.readings.config import CONFIRM_FIRST, READING_NAMES, TEXT, UNSEEN_FIRST, reading, screen_source
from sandbox.studies.statistics import wilcoxon_paired


def _cells(out: pathlib.Path) -> tuple[dict, dict]:
    """{reading: {seed: (cell, timing)}} and {reading: (screen, timing)} of every cell in DIR."""
    runs, screens = {}, {}
    for path in sorted(out.glob("cells/*/*/*.json")):
        if path.name == "cell.json":
            cell = files.read_json(path, "cell")
            runs.setdefault(cell["reading"], {})[cell["seed"]] = (cell, files.read_json(path.parent / "timing.json"))
        elif path.name == "screen.json":
            screen = files.read_json(path, "cell")
            screens[screen["reading"]] = (screen, files.read_json(path.parent / "timing.json"))
    return runs, screens


def _median(values) -> float | None:
    return float(np.median(values)) if len(values) else None


def _paired(cells: dict, reference: dict | None, key: str) -> float | None:
    """The paired Wilcoxon p of the best member's `key` against the reference reading's, seed by
    seed (a seed fixes the initial population whatever the reading): None without two pairs."""
    if reference is None:
        return None
    seeds = sorted(set(cells) & set(reference))
    if len(seeds) < 2:
        return None
    ours, theirs = ([table[s][0]["best"][key] for s in seeds] for table in (cells, reference))
    return wilcoxon_paired(ours, theirs)["p"]


def reading_row(name: str, cells: dict, reference: dict | None, screen) -> dict:

    r = reading(name)
    seeds = sorted(cells)
    best = [cells[s][0]["best"] for s in seeds]
    zero = [cells[s][0]["zero_hidden"] for s in seeds]
    front = [m for s in seeds for m in cells[s][0]["front"]]
    wall = [t["evolve_seconds"] + t["resimulate_seconds"] for _, t in cells.values()]
    return {
        "reading": name, "why": r.why, "text": r.text, "text_says": TEXT[r.text], "baseline": r.baseline,
        "settings": r.record(), "seeds": seeds,
        "best_distance_median": _median([b["distance"] for b in best]),
        "still_moving_seeds": [s for s, b in zip(seeds, best) if b["still_moving"]],
        # by the gait criterion (sandbox.sim.gait); None for cells made before it was recorded
        "walking_seeds": ([s for s, b in zip(seeds, best) if b["walks"]] if all("walks" in b for b in best) else None),
        "best_distance_5000_median": _median([b["distance_5000"] for b in best]),
        "zero_hidden_median": _median([z["distance"] for z in zero if z is not None]),
        "zero_hidden_seeds": [s for s, z in zip(seeds, zero) if z is not None],
        "front_moving": [sum(m["still_moving"] for m in front), len(front)],
        "p_distance": None if name == r.baseline else _paired(cells, reference, "distance"),
        "p_distance_5000": None if name == r.baseline else _paired(cells, reference, "distance_5000"),
        "screen": None if screen is None else [screen[0]["still_moving"], screen[0]["genomes"]],
        "wall_seconds": float(sum(wall)), "cell_seconds_median": _median(wall),
    }


def summarize(out: pathlib.Path, study) -> dict:
    """Every reading with cells in DIR, in the registry's order, for the seeds that choose and the
    seeds that confirm; each p against the same group's baseline cells."""

    runs, screens = _cells(out)
    groups = {"choice": lambda s: s < CONFIRM_FIRST, "confirm": lambda s: CONFIRM_FIRST <= s < UNSEEN_FIRST,
              "unseen": lambda s: s >= UNSEEN_FIRST}
    tables = {}
    for group, member in groups.items():
        picked = {n: {s: c for s, c in runs.get(n, {}).items() if member(s)} for n in READING_NAMES}
        tables[group] = [reading_row(n, picked[n], picked[reading(n).baseline] or None,
                             screens.get(screen_source(reading(n)).name)) for n in READING_NAMES if picked[n]]
    screen_seconds = [t["seconds"] for _, t in screens.values()]
    return {"study": dataclasses.asdict(study), "choice": tables["choice"], "confirm": tables["confirm"],
            "unseen": tables["unseen"], "screen_seconds_median": _median(screen_seconds)}


def _m(value) -> str:
    return "-" if value is None else f"{value:.2f}"


def _p(value) -> str:
    return "-" if value is None else f"{value:.3g}"


def _zero(r: dict) -> str:
    if not r["zero_hidden_seeds"]:
        return "no front has one"
    return f"{_m(r['zero_hidden_median'])} ({len(r['zero_hidden_seeds'])}/{len(r['seeds'])} fronts)"


def _seeds(picked: list[int] | None, r: dict) -> str:
    if picked is None:
        return "-"
    return f"{len(picked)}/{len(r['seeds'])}" + (f" ({', '.join(map(str, picked))})" if picked else "")


def table(rows: list[dict]) -> list[str]:
    lines = ["| reading | text | screen: still moving | median best distance [m] | seeds best still moving | "
             "seeds best walks | median best 5000-step distance [m] | 0-hidden member [m] | front members still moving | "
             "p (distance) | p (5000-step distance) | against | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        seeds, walking = _seeds(r["still_moving_seeds"], r), _seeds(r.get("walking_seeds"), r)
        screen = "-" if r["screen"] is None else f"{r['screen'][0]}/{r['screen'][1]}"
        lines.append(f"| {r['reading']} | {r['text']} | {screen} | {_m(r['best_distance_median'])} | {seeds} | {walking} | "
                     f"{_m(r['best_distance_5000_median'])} | {_zero(r)} | "
                     f"{r['front_moving'][0]}/{r['front_moving'][1]} | "
                     f"{_p(r['p_distance'])} | {_p(r['p_distance_5000'])} | "
                     f"{'-' if r['reading'] == r['baseline'] else r['baseline']} | {r['wall_seconds']:.0f} |")
    return lines


def markdown(summary: dict) -> str:
    from sandbox.sim.motion import LAST_FIFTH, LONG_STEPS, STILL_MOVING_M

    study = summary["study"]
    lines = ["# Readings: a push or a gait", "",
             f"PDE, population {study['population']}, {study['generations']} generations, CR {study['crossover']}, "
             f"MR {study['mutation']} (unless a reading sets them), {study['steps']}-step episodes. The best member "
             f"is the front's farthest in {study['steps']} steps; re-simulated for {LONG_STEPS} steps, it still moves "
             f"when its torso travels more than {STILL_MOVING_M} m between steps {LAST_FIFTH[0]} and {LAST_FIFTH[1]}. "
             f"Screen: of "
             f"{study['screen_genomes']} genomes of the reading's initial distribution (seed {study['screen_seed']}), "
             f"how many still move. Walks: the best member meets the gait criterion (sandbox.sim.gait) over the "
             f"re-simulation. p: paired Wilcoxon signed-rank over seeds against the baseline reading.", ""]
    groups = (("choice", "Seeds 0-9 (the choice)"), ("confirm", "Seeds 10-29 (the confirmation)"),
              ("unseen", "Seeds 50-69 (the confirmation on unseen seeds)"))
    for group, title in groups:
        if summary.get(group):
            lines += [f"## {title}", "", *table(summary[group]), ""]
    rows = {r["reading"]: r for group, _ in groups for r in summary.get(group, [])}
    lines += ["## The readings", "", "| reading | settings | why | text |", "|---|---|---|---|"]
    for name, r in rows.items():
        changes = [f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                   for k, v in r["settings"]["sim"] + r["settings"]["method"]]
        lines.append(f"| {name} | {', '.join(changes) or '-'} | {r['why']} | {r['text']} |")
    lines += ["", "Text: " + "; ".join(f"**{k}**, {v}" for k, v in TEXT.items()) + ".", ""]
    source = summary.get("source") or {}
    commit = (source.get("commit") or "unknown")[:7] + ("+dirty" if source.get("dirty") else "")
    versions = summary.get("versions") or {}
    lines.append(f"Commit {commit}; " + ", ".join(f"{k} {v}" for k, v in sorted(versions.items())) + ".")
    return "\n".join(lines) + "\n"
