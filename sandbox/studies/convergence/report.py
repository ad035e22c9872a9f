"""The convergence study's summary, its targets and its report: DIR/convergence.json, .md and .png.

Targets (each met or not, with the measured value):
- the sine trot at the default step: its first episode within 15 % of the finest sandbox step's
  and of MuJoCo's median over its cells; its mean distance per episode after the first within 5 %
  of the finest step's;
- the reference runs' bests: the median |relative change| of the episode's distance between the
  default step and a 4x finer one at most 10 %, still-moving agreeing in at least 90 %, and for
  every MuJoCo cell at the default step the median sandbox/MuJoCo ratio in [0.85, 1.15] and a
  Spearman correlation of at least 0.8;
- evolved again at the 4x finer step, the median best distance within 10 % of the default step's.
"""

from __future__ import annotations

import pathlib

import numpy as np
from scipy import stats

from sandbox import files
from sandbox.studies.convergence import measure
from sandbox.studies.convergence.cells import PERTURBED, SANDBOX, cell_name
from sandbox.studies.convergence.config import DEFAULT_SUBSTEPS, ConvergenceConfig
from sandbox.studies.convergence.reference import FIXED_MOTIONS

FIXED = tuple(FIXED_MOTIONS) + ("champion",)
COLUMNS = (("distance_episode", "{:.2f}"), ("distance", "{:.2f}"), ("torso_height", "{:.2f}"),
           ("slide_ratio", "{:.2f}"), ("feet_load", "{:.2f}"), ("other_load", "{:.2f}"))


def _fmt(value, pattern="{:.2f}") -> str:
    return "-" if value is None or (isinstance(value, float) and not np.isfinite(value)) else pattern.format(value)


def _value(motion: dict, key: str):
    """A motion's figure; the slide ratio recomputed from the stored slides with the travel floor
    (`measure.slide_ratio`), so that a cell written before the floor reads as a new one."""
    if key == "slide_ratio":
        return measure.slide_ratio(motion.get("foot_slide"), motion.get("torso_travel"))
    return motion[key]


def _reference_rows(cell: dict, names: list[str], key: str) -> np.ndarray:
    values = [_value(cell["motions"][n], key) for n in names]
    return np.array([np.nan if v is None else v for v in values], float)


def ensemble(cell: dict, default: dict, names: list[str]) -> dict:
    """The reference bests in one cell, and against the sandbox's default-step cell."""
    here, there = _reference_rows(cell, names, "distance_episode"), _reference_rows(default, names, "distance_episode")
    moving_here = _reference_rows(cell, names, "still_moving").astype(bool)
    moving_there = _reference_rows(default, names, "still_moving").astype(bool)
    moves = there > 0.5  # ratios only where the sandbox's creature moves at all
    ratio = np.where(moves, here / np.where(moves, there, 1.0), np.nan)
    change = np.abs(here - there) / np.maximum(there, 1e-9)
    rho = stats.spearmanr(here, there).statistic if len(names) > 2 else float("nan")
    return {"median_distance_episode": float(np.median(here)), "median_distance": float(np.median(
        _reference_rows(cell, names, "distance"))), "still_moving": int(moving_here.sum()),
        "median_slide_ratio": float(np.nanmedian(_reference_rows(cell, names, "slide_ratio"))),
        "median_feet_load": float(np.nanmedian(_reference_rows(cell, names, "feet_load"))),
        "median_abs_change": float(np.median(change[moves])) if moves.any() else None,
        "moving_agreement": float(np.mean(moving_here == moving_there)),
        "median_ratio": float(np.nanmedian(ratio)) if moves.any() else None,
        "spearman": None if not np.isfinite(rho) else float(rho)}


def _target(name: str, value, met: bool, rule: str) -> dict:
    return {"target": name, "value": value, "met": bool(met), "rule": rule}


def targets(config: ConvergenceConfig, done: dict, runs: list[dict], fine_runs: list[dict], names: list[str]) -> list:
    default, fine = done[(SANDBOX, DEFAULT_SUBSTEPS)], done[(SANDBOX, 4 * DEFAULT_SUBSTEPS)]
    finest = done[(SANDBOX, max(config.substeps))]
    sine, sine_finest = default["motions"]["sine"], finest["motions"]["sine"]
    mujoco = [c for (engine, _), c in done.items() if engine.startswith("mujoco")]
    rows = []
    rel = lambda a, b: abs(a - b) / b if b > 0 else float("inf")  # noqa: E731
    rows.append(_target("sine trot, first episode vs the finest step", rel(sine["distance_episode"], sine_finest[
        "distance_episode"]), rel(sine["distance_episode"], sine_finest["distance_episode"]) <= 0.15, "<= 0.15"))
    if mujoco:
        median = float(np.median([c["motions"]["sine"]["distance_episode"] for c in mujoco]))
        rows.append(_target("sine trot, first episode vs MuJoCo's median", rel(sine["distance_episode"], median),
                            rel(sine["distance_episode"], median) <= 0.15, "<= 0.15"))
    later, later_finest = _later(sine, config), _later(sine_finest, config)
    rows.append(_target("sine trot, later episodes' mean vs the finest step", rel(later, later_finest),
                        rel(later, later_finest) <= 0.05, "<= 0.05"))
    agreement = ensemble(fine, default, names[1:])
    rows.append(_target("reference bests, median |change| default vs 4x finer", agreement["median_abs_change"],
                        agreement["median_abs_change"] is not None and agreement["median_abs_change"] <= 0.10, "<= 0.10"))
    rows.append(_target("reference bests, still-moving agreement", agreement["moving_agreement"],
                        agreement["moving_agreement"] >= 0.9, ">= 0.90"))
    for (engine, substeps), cell in done.items():
        if engine in (SANDBOX, PERTURBED) or substeps != DEFAULT_SUBSTEPS:
            continue
        pair = ensemble(cell, default, names[1:])
        ratio, rho = pair["median_ratio"], pair["spearman"]
        rows.append(_target(f"{engine} / sandbox, median ratio", ratio,
                            ratio is not None and 0.85 <= ratio <= 1.15, "in [0.85, 1.15]"))
        rows.append(_target(f"{engine} / sandbox, Spearman", rho, rho is not None and rho >= 0.8, ">= 0.80"))
    if fine_runs:
        seeds = {r["seed"] for r in fine_runs}
        coarse = np.median([r["distance"] for r in runs if r["seed"] in seeds])
        finer = np.median([r["distance"] for r in fine_runs])
        rows.append(_target("re-evolved at 4x finer step: median best vs default step's", rel(finer, coarse),
                            rel(finer, coarse) <= 0.10, "<= 0.10"))
    return rows


def _later(motion: dict, config: ConvergenceConfig) -> float:
    """[m] the mean displacement per episode-long window after the first (steps 500-5000 of 5000)."""
    later = motion["windows"][1:]
    return float(np.mean(later)) if later else float("nan")


def summarize(config: ConvergenceConfig, reference, done: dict) -> dict:
    names = reference.names
    cells = {cell_name(e, s): c for (e, s), c in done.items()}
    default = done[(SANDBOX, DEFAULT_SUBSTEPS)]
    return {"cells": cells, "names": names, "runs": reference.runs, "fine_runs": reference.fine_runs,
            "ensembles": {cell_name(e, s): ensemble(c, default, names[1:]) for (e, s), c in done.items()},
            "targets": targets(config, done, reference.runs, reference.fine_runs, names)}


def _fixed_table(summary: dict) -> list[str]:
    lines = ["| motion | cell | " + " | ".join(c for c, _ in COLUMNS) + " | later windows' mean |",
             "|---|---|" + "---:|" * (len(COLUMNS) + 1)]
    for motion in FIXED:
        for name, cell in summary["cells"].items():
            m = cell["motions"][motion]
            later = float(np.mean(m["windows"][1:])) if len(m["windows"]) > 1 else None
            lines.append(f"| {motion} | {name} | " + " | ".join(_fmt(_value(m, c), p) for c, p in COLUMNS)
                         + f" | {_fmt(later)} |")
    return lines


def _ensemble_table(summary: dict) -> list[str]:
    keys = ("median_distance_episode", "median_distance", "still_moving", "median_slide_ratio", "median_feet_load",
            "median_abs_change", "moving_agreement", "median_ratio", "spearman")
    lines = ["| cell | " + " | ".join(keys) + " |", "|---|" + "---:|" * len(keys)]
    for name, row in summary["ensembles"].items():
        lines.append(f"| {name} | " + " | ".join(_fmt(row[k], "{:.3g}") for k in keys) + " |")
    return lines


def markdown(summary: dict) -> str:
    config = summary["config"]
    runs = len(summary["names"]) - 1
    lines = [
        "# Convergence of the physics step", "",
        f"World: integrator `{summary['world']['integrator']}`, {config['steps']} control steps per motion, the "
        f"episode {config['episode']}; cells name the engine and the substeps per 1/60 s control step "
        f"(default {DEFAULT_SUBSTEPS}). Commit {summary['commit'][:7] if summary['commit'] else None}; the runs and "
        f"cells took {summary['computed_seconds']:.0f} s on {summary['threads']} threads; "
        + ", ".join(f"{k} {v}" for k, v in summary["versions"].items()) + ".", "",
        "## Targets", "", "| target | value | rule | met |", "|---|---:|---|---|"]
    lines += [f"| {t['target']} | {_fmt(t['value'], '{:.3f}')} | {t['rule']} | {'yes' if t['met'] else 'no'} |"
              for t in summary["targets"]]
    lines += ["", "## The fixed motions", "",
              "slide_ratio: the worst foot's slide while loaded over steps 1000-5000 (of 5000) per metre of the "
              "torso's travel (- where the torso travelled less than 1 m); feet_load, other_load: the mean normal ground force on the feet, on every other "
              "box, over the creature's weight.", ""] + _fixed_table(summary)
    lines += ["", f"## The {runs} reference runs' bests", "",
              "median_abs_change, moving_agreement, median_ratio (this cell / the sandbox's default step) and "
              "spearman are against the sandbox at the default step, over the episode's distance. The cell "
              f"{cell_name(PERTURBED, DEFAULT_SUBSTEPS)} is the default step in a world whose friction is 1e-4 "
              "larger: what any imperceptible change does to these controllers, against which a change of "
              "step is judged.", ""]
    lines += _ensemble_table(summary)
    return "\n".join(lines) + "\n"


def figure(summary: dict):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (title, pick) in zip(axes, (("sine trot, first episode", lambda c: c["motions"]["sine"]["distance_episode"]),
                                        ("champion, first episode", lambda c: c["motions"]["champion"]["distance_episode"]),
                                        ("reference bests, median", None))):
        for engine in sorted({c["engine"] for c in summary["cells"].values()}):
            points = sorted((c["substeps"], name) for name, c in summary["cells"].items() if c["engine"] == engine)
            x = [s for s, _ in points]
            y = [pick(summary["cells"][n]) if pick else summary["ensembles"][n]["median_distance_episode"]
                 for _, n in points]
            ax.plot(x, y, "o-" if engine == SANDBOX else "s--", label=engine)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("substeps per control step")
        ax.set_ylabel("distance [m]")
        ax.set_title(title)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def write_report(out: pathlib.Path, summary: dict) -> None:
    import matplotlib.pyplot as plt

    files.write_json(out / "convergence.json", summary)
    files.write_text(out / "convergence.md", markdown(summary))
    fig = figure(summary)
    files.save_figure(fig, out / "convergence.png")
    plt.close(fig)
