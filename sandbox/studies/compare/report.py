"""A comparison's summary, rebuilt from its cells (`sandbox.studies.compare.cells`): per method the
median and quartiles of each metric over seeds, hypervolume-vs-budget curves, each method against
pure PDE paired by seed (Wilcoxon signed-rank, Holm-corrected; Hodges-Lehmann shifts with exact
95 % intervals; the power of each test: `sandbox.studies.statistics`), how many runs ended with a
sustained walker; compare.md's tables, the verdict's sentences that follow from them, and the two
figures."""

from __future__ import annotations

import math
import pathlib

import numpy as np

from sandbox import files
from sandbox.studies.statistics import holm, mcnemar_exact, paired_effect, quartiles

METRICS = ("hypervolume", "best_distance", "front_spread", "simulations", "wall_seconds")
# metrics tested against pde, higher being better but for wall time; best_distance_5000 where measured
TESTED = ("hypervolume", "best_distance", "best_distance_5000", "wall_seconds")
LABELS = {"hypervolume": "hypervolume", "best_distance": "best distance [m]",
          "best_distance_5000": "best member's 5000-step distance [m]", "wall_seconds": "wall time [s]"}
# yes/no outcomes of a run's farthest controller, tested against pde's on the same seed where recorded
WALKER_OUTCOMES = {"best_still_moving": "is still moving", "best_walks": "walks by the gait criterion"}
ALPHA, POWER, TARGET = 0.05, 0.8, 0.10  # the tests' level, the power asked of them, the relative difference to plan for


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


def seed_pairs(cells: list[dict], reference: list[dict], metric: str) -> tuple[list, list, list]:
    """The metric of a method's cells and of the reference's, pair k being the k-th seed both ran with
    a value (a cell without the 5000-step re-simulation has none)."""
    mine = {c["seed"]: c.get(metric) for c in cells}
    theirs = {c["seed"]: c.get(metric) for c in reference}
    seeds = sorted(s for s in mine.keys() & theirs.keys() if mine[s] is not None and theirs[s] is not None)
    return [mine[s] for s in seeds], [theirs[s] for s in seeds], seeds


def paired_tests(by_method: dict, methods: list[str]) -> dict:
    """Each method against pde on each TESTED metric, paired by seed (`statistics.paired_effect`), and
    Holm's correction over the methods, one family per metric. A metric no pair has is left out."""
    tests = {m: {} for m in methods if m != "pde"}
    for metric in TESTED:
        for m in tests:
            x, y, seeds = seed_pairs(by_method[m], by_method["pde"], metric)
            if seeds:
                tests[m][metric] = {**paired_effect(x, y, ALPHA, POWER, TARGET, 1 - ALPHA), "seeds": seeds}
        adjusted = holm({m: t[metric]["p"] for m, t in tests.items() if metric in t})
        for m, p in adjusted.items():
            tests[m][metric]["p_holm"] = p
    return tests


def walker_tests(by_method: dict, methods: list[str]) -> dict:
    """Each method's runs with a walker against pde's, paired by seed (exact McNemar,
    `statistics.mcnemar_exact`), Holm over the methods, one family per outcome."""
    tests = {m: {} for m in methods if m != "pde"}
    for outcome in WALKER_OUTCOMES:
        for m in tests:
            x, y, seeds = seed_pairs(by_method[m], by_method["pde"], outcome)
            if seeds:
                tests[m][outcome] = {**mcnemar_exact(x, y), "seeds": seeds}
        adjusted = holm({m: t[outcome]["p"] for m, t in tests.items() if outcome in t})
        for m, p in adjusted.items():
            tests[m][outcome]["p_holm"] = p
    return tests


def summarize_cells(cells: list[dict], config, settings: dict) -> dict:
    """compare.json's content from the cells of `config` (a CompareConfig) and DIR/settings.json's `settings`."""
    methods = [m for m in config.methods if any(c["method"] == m for c in cells)]
    by_method = {m: [c for c in cells if c["method"] == m] for m in methods}
    table = {m: {metric: quartiles([c[metric] for c in group]) for metric in METRICS} for m, group in by_method.items()}
    tests = paired_tests(by_method, methods) if "pde" in by_method else {}
    walker = walker_tests(by_method, methods) if "pde" in by_method else {}
    grid = np.linspace(0, config.budget, 41)
    return {
        "settings": settings, "seeds": config.seeds, "methods": methods, "grad_cost": settings["grad_cost"],
        "summary": table, "paired_vs_pde": tests, "walkers_vs_pde": walker,
        "hypervolume_vs_budget": {m: budget_curve(g, grid) for m, g in by_method.items()},
        "cells": [{k: c.get(k) for k in ("method", "seed", "hypervolume", "best_distance", "front_spread",
                                         "simulations", "wall_seconds", "generations", "tuned", "improved", "non_finite", "front",
                                         *MOTION_FIELDS)}
                  for c in cells],
        "walkers": {m: compare_walkers(g) for m, g in by_method.items()},
    }


MOTION_FIELDS = ("best_distance_5000", "best_last_fifth", "best_still_moving", "best_walks")


def compare_walkers(cells: list[dict]) -> dict:
    """How many of a method's runs ended with a sustained walker, over those measured."""
    measured = [c for c in cells if c.get("best_still_moving") is not None]
    judged = [c for c in cells if c.get("best_walks") is not None]  # none in cells written before the criterion
    long = [c["best_distance_5000"] for c in measured]
    return {"still_moving": sum(bool(c["best_still_moving"]) for c in measured), "measured": len(measured),
            "walks": sum(bool(c["best_walks"]) for c in judged), "judged": len(judged),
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
    lines += _paired_lines(summary.get("paired_vs_pde") or {})
    lines += _walker_test_lines(summary.get("walkers_vs_pde") or {})
    return "\n".join(lines) + "\n"


def _paired_lines(tests: dict) -> list[str]:
    """compare.md's paired tests: one table per metric, then the sentences that follow from them."""
    if not tests:
        return []
    lines = ["", f"Each method against pde, paired by seed (method - pde on the same seed): the Hodges-Lehmann "
             f"estimate of the difference with its exact {100 * (1 - ALPHA):.0f} % interval; the same as a relative "
             "difference in % (from the per-seed ratios); two-sided Wilcoxon signed-rank p, Holm-corrected over "
             "the methods; the matched-pairs rank-biserial r (+1: the method is ahead on every seed); and the "
             f"test's power at its seeds: the smallest difference it detects {POWER * 100:.0f} % of the time at alpha "
             f"{ALPHA} (before Holm's correction, from the spread of the per-seed differences), and the seeds "
             f"a {TARGET * 100:.0f} % difference would take at that spread."]
    level = f"{100 * (1 - ALPHA):.0f} % CI"  # the interval excludes 0 where p < ALPHA
    for metric in TESTED:
        rows = {m: t[metric] for m, t in tests.items() if metric in t}
        if not rows:
            continue
        lines += ["", f"**{LABELS[metric]}**", "",
                  f"| method | seeds | difference [{level}] | relative [{level}] | p | Holm p | r | "
                  f"detectable | seeds for {TARGET * 100:.0f} % |", "|---|---|---|---|---|---|---|---|---|"]
        for m, t in rows.items():
            rel = t["relative"]
            relative = _interval(rel, " %") if rel else "n/a"
            detectable = _bound(t["detectable_difference"])
            detectable += f" ({_bound(t['detectable_relative'], ' %')})" if rel else ""
            lines.append(f"| {m} | {t['n']} | {_interval(t['difference'])} | {relative} | {t['p']:.3g} | "
                         f"{t['p_holm']:.3g} | {t['effect_size']:+.2f} | {detectable} | "
                         f"{t['seeds_for_target'] if t['seeds_for_target'] is not None else 'n/a'} |")
    return lines + ["", "What these tests say:", "", *(f"- {sentence}" for sentence in verdict_sentences(tests))]


def _walker_test_lines(tests: dict) -> list[str]:
    """The walker counts against pde's, seed by seed: on how many seeds the method's run has a walker
    and pde's not (ahead) and the reverse (behind), and whether the difference is significant."""
    lines = []
    for outcome, label in WALKER_OUTCOMES.items():
        rows = {m: t[outcome] for m, t in tests.items() if outcome in t}
        if not rows:
            continue
        lines += ["", f"Runs whose farthest controller {label}, against pde's on the same seed (exact McNemar "
                  "test of the seeds where one has a walker and the other not, Holm over the methods):", "",
                  "| method | seeds | ahead | behind | difference in share | p | Holm p |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {m} | {t['n']} | {t['ahead']} | {t['behind']} | {100 * t['difference']:+.0f} % | {t['p']:.3g} | "
                  f"{t['p_holm']:.3g} |" for m, t in rows.items()]
        more = [m for m, t in rows.items() if t["p_holm"] < ALPHA and t["ahead"] > t["behind"]]
        sentence = (f"Significantly more runs whose farthest controller {label} than pde's (Holm p < {ALPHA}): "
                    f"{', '.join(more)}." if more else f"No method has significantly more runs whose farthest "
                    f"controller {label} than pde (Holm p < {ALPHA}).")
        if all(t["smallest_p"] > ALPHA for t in rows.values()):
            sentence += (" No test here could: below 0.05 takes at least 6 seeds where one has a walker and "
                         "the other not, all the same way.")
        lines += ["", sentence]
    return lines


def verdict_sentences(tests: dict) -> list[str]:
    """What the paired tables say of each metric where higher is better: the methods significantly
    better and worse than pde (Holm p < ALPHA, the side of r), and how small a difference the tests
    could have seen, so that "not significantly better" is never read as "no better"."""
    sentences = []
    for metric in TESTED[:-1]:  # wall time is not a question of quality
        rows = {m: t[metric] for m, t in tests.items() if metric in t}
        if not rows:
            continue
        better, worse = _significant(rows, +1), _significant(rows, -1)
        text = (f"{_title(metric)}: significantly better than pde (Holm p < {ALPHA}): {', '.join(better)}" if better
                else f"{_title(metric)}: no method is significantly better than pde (Holm p < {ALPHA})")
        text += f"; significantly worse: {', '.join(worse)}" if worse else ""
        sentences.append(text + "; " + _power_clause(rows) + ".")
    return sentences


def _significant(rows: dict, side: int) -> list[str]:
    """The methods whose Holm p is below ALPHA on `side` of pde (+1 ahead, -1 behind), each with its effect."""
    return [f"{m} ({_relative_or_difference(t)})" for m, t in rows.items()
            if t["p_holm"] is not None and t["p_holm"] < ALPHA and side * t["effect_size"] > 0]


def _power_clause(rows: dict) -> str:
    """The range of the smallest detectable differences over the methods, and of the seeds a TARGET difference needs."""
    seeds = sorted({t["n"] for t in rows.values()})
    at = f"{seeds[0]}" if len(seeds) == 1 else f"{seeds[0]}-{seeds[-1]}"
    relative = all(t["relative"] for t in rows.values())
    key, unit = ("detectable_relative", " %") if relative else ("detectable_difference", "")
    finite = {m: t[key] for m, t in rows.items() if _finite(t[key])}
    if not finite:
        return (f"at {at} seeds no test can reach p < {ALPHA} (the exact signed-rank test's smallest p is "
                f"{min(t['smallest_p'] for t in rows.values()):.3g})")
    low, high = min(finite, key=finite.get), max(finite, key=finite.get)
    clause = (f"the smallest difference these tests could detect (power {POWER}, alpha {ALPHA}, {at} seeds) was "
              f"{finite[low]:.3g}{unit} ({low})" + (f" to {finite[high]:.3g}{unit} ({high})" if high != low else ""))
    needed = {m: t["seeds_for_target"] for m, t in rows.items() if t["seeds_for_target"] is not None}
    if needed:
        fewest, most = min(needed, key=needed.get), max(needed, key=needed.get)
        clause += (f"; a {TARGET * 100:.0f} % difference would take {needed[fewest]} ({fewest})" +
                   (f" to {needed[most]} ({most})" if most != fewest else "") + " seeds at the observed spread")
    return clause


def _relative_or_difference(t: dict) -> str:
    return _interval(t["relative"], " %") if t["relative"] else _interval(t["difference"])


def _title(metric: str) -> str:
    label = LABELS[metric].split(" [")[0]
    return label[0].upper() + label[1:]


def _finite(value) -> bool:
    return value is not None and math.isfinite(value)  # compare.json holds an infinity as null


def _interval(e: dict, unit: str = "") -> str:
    if not (_finite(e["low"]) and _finite(e["high"])):
        return f"{e['estimate']:+.3g}{unit} [unbounded]"
    return f"{e['estimate']:+.3g}{unit} [{e['low']:+.3g}, {e['high']:+.3g}]"


def _bound(value, unit: str = "") -> str:
    """A detectable difference; none when no p can reach alpha at these seeds."""
    return f"{value:.3g}{unit}" if _finite(value) else "none"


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
             f"more than {STILL_MOVING_M} m over steps 4000-5000; runs whose farthest controller walks by the gait "
             "criterion over steps 1000-5000 (docs/reference/gait.md); and that controller's median 5000-step distance:", "",
             "| method | runs with a walker (still moving) | runs whose best walks (gait criterion) | "
             "median 5000-step distance [m] |", "|---|---|---|---|"]
    for m in summary["methods"]:
        w = table.get(m)
        if not w or not w["measured"]:
            lines.append(f"| {m} | not measured | not measured | not measured |")
            continue
        walks = f"{w['walks']} of {w['judged']}" if w.get("judged") else "not judged"
        lines.append(f"| {m} | {w['still_moving']} of {w['measured']}" +
                     (f" ({w['runs'] - w['measured']} not measured)" if w["measured"] < w["runs"] else "") +
                     f" | {walks} | {w['median_distance_5000']:.3g} |")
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
