"""A comparison's summary, rebuilt from its cells (`sandbox.studies.compare`): per method the
median and quartiles of each metric over seeds, hypervolume-vs-budget curves, two-sided
Mann-Whitney U of each method against pure PDE (Holm-corrected), how many runs ended with a
sustained walker; compare.md's tables and the two figures."""

from __future__ import annotations

import pathlib

import numpy as np

from sandbox import files
from sandbox.studies.statistics import holm, mann_whitney, quartiles

METRICS = ("hypervolume", "best_distance", "front_spread", "simulations", "wall_seconds")
TESTED = ("hypervolume", "best_distance", "wall_seconds")  # metrics tested against pde


def budget_curve(cells: list[dict], grid: np.ndarray) -> dict:
    """Median and quartiles over seeds of the hypervolume reached by each budget in `grid`."""
    curves = []
    for cell in cells:
        spent = np.array([h["spent"] for h in cell["history"]])
        hv = np.array([h["hypervolume"] for h in cell["history"]])
        index = np.searchsorted(spent, grid, side="right") - 1  # last generation finished by then
        curves.append(np.where(index >= 0, hv[np.maximum(index, 0)], 0.0))
    curves = np.array(curves)
    q1, median, q3 = np.percentile(curves, [25, 50, 75], axis=0)
    return {"budget": grid.tolist(), "median": median.tolist(), "q1": q1.tolist(), "q3": q3.tolist()}


def summarize_cells(cells: list[dict], config, settings: dict) -> dict:
    """compare.json's content from the cells of `config` (a CompareConfig) and DIR/settings.json's `settings`."""
    methods = [m for m in config.methods if any(c["method"] == m for c in cells)]
    by_method = {m: [c for c in cells if c["method"] == m] for m in methods}
    table = {m: {metric: quartiles([c[metric] for c in group]) for metric in METRICS} for m, group in by_method.items()}
    tests = {}
    if "pde" in by_method:
        for m in methods:
            if m != "pde":
                tests[m] = {metric: mann_whitney(table[m][metric]["values"], table["pde"][metric]["values"])
                            for metric in TESTED}
        for metric in TESTED:  # Holm over the methods compared with pde, one family per metric
            adjusted = holm({m: t[metric]["p"] for m, t in tests.items()})
            for m in tests:
                tests[m][metric]["p_holm"] = adjusted[m]
    grid = np.linspace(0, config.budget, 41)
    return {
        "settings": settings, "seeds": config.seeds, "methods": methods, "grad_cost": settings["grad_cost"],
        "summary": table, "mann_whitney_vs_pde": tests,
        "hypervolume_vs_budget": {m: budget_curve(g, grid) for m, g in by_method.items()},
        "cells": [{k: c.get(k) for k in ("method", "seed", "hypervolume", "best_distance", "front_spread",
                                         "simulations", "wall_seconds", "generations", "tuned", "improved", "non_finite", "front",
                                         *MOTION_FIELDS)}
                  for c in cells],
        "walkers": {m: compare_walkers(g) for m, g in by_method.items()},
    }


MOTION_FIELDS = ("best_distance_5000", "best_last_fifth", "best_still_moving")


def compare_walkers(cells: list[dict]) -> dict:
    """How many of a method's runs ended with a sustained walker, over those measured."""
    measured = [c for c in cells if c.get("best_still_moving") is not None]
    long = [c["best_distance_5000"] for c in measured]
    return {"still_moving": sum(bool(c["best_still_moving"]) for c in measured), "measured": len(measured),
            "runs": len(cells), "median_distance_5000": float(np.median(long)) if long else None}


def compare_markdown(summary: dict) -> str:
    lines = [f"Budget {summary['settings']['config']['budget']:.0f} creature-steps per run; a differentiated step "
             f"costs {summary['grad_cost']:.2f} forward steps; {summary['seeds']} seeds; median [Q1, Q3]." +
             _worlds_text(summary['settings']['config']), "",
             "| method | hypervolume | best distance [m] | front spread | simulations | wall [s] |",
             "|---|---|---|---|---|---|"]
    for m in summary["methods"]:
        row = summary["summary"][m]
        cells = [f"{row[k]['median']:.3g} [{row[k]['q1']:.3g}, {row[k]['q3']:.3g}]" for k in METRICS]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    lines += _walker_lines(summary)
    tuned = {m: [c for c in summary["cells"] if c["method"] == m and c["tuned"]] for m in summary["methods"]}
    counts = [f"{m} {sum(c['improved'] for c in g)} of {sum(c['tuned'] for c in g)}"
              for m, g in tuned.items() if g and all(c["improved"] is not None for c in g)]
    stopped = [f"{m} {sum(c.get('non_finite') or 0 for c in g)} of {sum(c['tuned'] for c in g)}"
               for m, g in tuned.items() if g]
    if counts:
        steps = summary["settings"]["config"]["steps"]
        lines += ["", f"Fine-tunings that raised the {steps}-step distance: " + ", ".join(counts) + ".",
                  "Fine-tunings stopped at a non-finite gradient: " + ", ".join(stopped) + "."]
    if summary["mann_whitney_vs_pde"]:
        lines += ["", "Two-sided Mann-Whitney U against pde: p, Holm-corrected p over the methods, and the "
                  "rank-biserial effect r (+1: every run of the method beats every run of pde):", "",
                  "| method | hypervolume | best distance | wall time |", "|---|---|---|---|"]
        for m, t in summary["mann_whitney_vs_pde"].items():
            fmt = [f"p={t[k]['p']:.3g}, Holm {t[k].get('p_holm', t[k]['p']):.3g}, r={t[k].get('effect', 0):+.2f}"
                   if t[k]["p"] is not None else "n/a" for k in TESTED]
            lines.append(f"| {m} | " + " | ".join(fmt) + " |")
    return "\n".join(lines) + "\n"


def _worlds_text(config: dict) -> str:
    """The world set a comparison scored its genomes in, if any."""
    worlds = config.get("worlds")
    if not worlds:
        return ""
    return (f" Every genome is scored in each world of {worlds['set']} (the {worlds['aggregate']} over them), and "
            "the budget pays for every world; distances are that aggregate.")


def _walker_lines(summary: dict) -> list[str]:
    """Which methods produce walkers: the farthest controller of each run re-simulated for 5000 steps."""
    from sandbox.sim.motion import STILL_MOVING_M

    table = summary.get("walkers") or {}
    lines = ["", f"Sustained walkers: runs whose farthest controller, re-simulated for 5000 steps, still moves "
             f"more than {STILL_MOVING_M} m over steps 4000-5000, and that controller's median 5000-step distance:", "",
             "| method | runs with a walker | median 5000-step distance [m] |", "|---|---|---|"]
    for m in summary["methods"]:
        w = table.get(m)
        if not w or not w["measured"]:
            lines.append(f"| {m} | not measured | not measured |")
            continue
        lines.append(f"| {m} | {w['still_moving']} of {w['measured']}" +
                     (f" ({w['runs'] - w['measured']} not measured)" if w["measured"] < w["runs"] else "") +
                     f" | {w['median_distance_5000']:.3g} |")
    return lines


def plot_comparison(summary: dict, cells: list[dict], out: pathlib.Path) -> None:
    from matplotlib.figure import Figure  # no pyplot: a notebook keeps its own backend

    fig = Figure(figsize=(6, 4))
    ax = fig.add_subplot()
    for m, curve in summary["hypervolume_vs_budget"].items():
        x = np.array(curve["budget"]) / summary["settings"]["config"]["steps"]
        ax.plot(x, curve["median"], label=m)
        ax.fill_between(x, curve["q1"], curve["q3"], alpha=0.2)
    ax.set_xlabel(f"budget spent [{summary['settings']['config']['steps']}-step simulation equivalents]")
    ax.set_ylabel("hypervolume (median, IQR)")
    ax.legend()
    fig.tight_layout()
    files.save_figure(fig, out / "hypervolume_vs_budget.png")
    fig = Figure(figsize=(10, 3.5))
    for k, metric in enumerate(("hypervolume", "best_distance", "wall_seconds")):
        ax = fig.add_subplot(1, 3, k + 1)
        ax.boxplot([summary["summary"][m][metric]["values"] for m in summary["methods"]])
        ax.set_xticks(range(1, len(summary["methods"]) + 1), summary["methods"])
        ax.set_title(metric)
    fig.tight_layout()
    files.save_figure(fig, out / "final_metrics.png")
