"""The sensitivity study's summary: a row per reading (the median and IQR of the best distance, its
paired p against the defaults, the 0-hidden-unit member's distance), the readings closest to the
paper's claim 1, and as Markdown the table, the claims' parts per watched controller (judged by
`sandbox.studies.paper.claims`) and the path measures behind them."""

from __future__ import annotations

import math

import numpy as np

from sandbox.studies.sensitivity.config import sensitivity_reading
from sandbox.studies.statistics import wilcoxon_paired

PAPER_BEST, PAPER_ZERO = 10.0, 0.5  # [m] claim 1


def paired_p(cells: list[dict], reference: list[dict]) -> float | None:
    """Two-sided Wilcoxon signed-rank p of the best distances against the reference reading's, seed
    by seed: a seed fixes the initial population whatever the physics, so the runs are paired."""
    pairs = {c["seed"]: c["best_distance"] for c in reference}
    paired = [(c["best_distance"], pairs[c["seed"]]) for c in cells if c["seed"] in pairs]
    if len(paired) < 2 or all(x == y for x, y in paired):
        return None
    return wilcoxon_paired(*zip(*paired))["p"]


def summarize_reading(name: str, cells: list[dict], reference: list[dict] | None = None) -> dict:
    """A table row: median and IQR of the best distance, its paired p against `reference` (the
    defaults), median 0-unit distance and its count."""
    best = np.array([c["best_distance"] for c in cells])
    zero = np.array([c["zero_unit_distance"] for c in cells if c["zero_unit_distance"] is not None])
    q25, q50, q75 = np.percentile(best, [25, 50, 75])
    return {"reading": name, "setting": sensitivity_reading(name).setting, "seeds": len(cells),
            "best_median": float(q50), "best_iqr": [float(q25), float(q75)],
            "p_vs_defaults": paired_p(cells, reference) if reference and name != "defaults" else None,
            "zero_median": float(np.median(zero)) if len(zero) else None, "zero_count": int(len(zero)),
            "wall_seconds": float(sum(c["wall_seconds"] for c in cells))}


def median_seed(cells: list[dict]) -> dict:
    """The cell of the lower-median best distance (a real run, not an average of two)."""
    ranked = sorted(cells, key=lambda c: (c["best_distance"], c["seed"]))
    return ranked[(len(ranked) - 1) // 2]


def closest(rows: list[dict]) -> dict:
    """The readings whose medians are nearest the paper's 10 m and 0.5 m, by ratio (log distance)."""
    def nearest(key, target):
        scored = [(abs(math.log(r[key] / target)), r["reading"]) for r in rows if r[key] is not None and r[key] > 0]
        return min(scored)[1] if scored else None
    return {"best": nearest("best_median", PAPER_BEST), "zero": nearest("zero_median", PAPER_ZERO)}


def _m(value) -> str:
    return "-" if value is None else f"{value:.2f}"


def readings_table(summary: dict) -> list[str]:
    study = summary["study"]
    lines = [f"{study['seeds']} seeds per reading; PDE population {study['population']}, {study['generations']} "
             f"generations, CR {study['crossover']}, MR {study['mutation']}, {study['steps']} steps.", "",
             "| reading | setting | best distance, median [m] | IQR [m] | p vs defaults | 0-unit distance, median [m] | seeds with a 0-unit member | run time [s] |",
             "|---|---|---|---|---|---|---|---|"]
    for row in summary["rows"]:
        q25, q75 = row["best_iqr"]
        p = "-" if row["p_vs_defaults"] is None else f"{row['p_vs_defaults']:.2f}"
        lines.append(f"| {row['reading']} | {row['setting']} | {_m(row['best_median'])} | {q25:.2f} - {q75:.2f} | {p} | "
                     f"{_m(row['zero_median'])} | {row['zero_count']} / {row['seeds']} | {row['wall_seconds']:.0f} |")
    near = summary["closest"]
    lines += ["", f"Closest to the paper's almost 10 m: **{near['best'] or '-'}**; to its about 0.5 m: "
                  f"**{near['zero'] or '-'}** (by ratio of the medians)."]
    return lines


def claims_table(watches: dict) -> list[str]:
    if not watches:
        return []
    names = list(watches)
    lines = ["| check | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for claim in ("claim5", "claim7"):
        for k, part in enumerate(watches[names[0]][claim]["parts"]):
            cells = ["yes" if watches[n][claim]["parts"][k]["holds"] else "no" for n in names]
            lines.append(f"| {claim[-1]}: {part['words']} | " + " | ".join(cells) + " |")
        lines.append(f"| **claim {claim[-1]}** | " + " | ".join(f"**{watches[n][claim]['verdict']}**" for n in names) + " |")
    if "seed" in watches[names[0]]:
        lines.append("| controller: seed, 500-step distance [m] | " +
                     " | ".join(f"{watches[n]['seed']}, {watches[n]['distance_500']:.2f}" for n in names) + " |")
    return lines


def measures_table(name: str, watch: dict) -> list[str]:
    who = f"seed {watch['seed']}'s farthest member" if "seed" in watch else "the shipped champion"
    lines = [f"**{name}** ({who}):", "",
             "| condition | distance [m] | straightness | turning [deg] | curvature [1/m] | 2nd half straightness | "
             "pattern similarity |", "|---|---|---|---|---|---|---|"]
    for condition, m in watch["measures"].items():
        lines.append(f"| {condition} | {m['distance']:.2f} | {_number(m['straightness'])} | {m['turn_deg']:.0f} | "
                     f"{m['curvature']:.3f} | {_number(m['second_half_straightness'])} | {_number(m['similarity'])} |")
    return lines


def sensitivity_markdown(summary: dict) -> str:
    lines = ["# Sensitivity of claim 1 to the unknown constants", "", *readings_table(summary), ""]
    steps = summary["study"]["watch_steps"]
    if summary["watches"]:
        lines += [f"## Claims 5 and 7: the median seed's farthest member ({steps} steps)", "",
                  *claims_table(summary["watches"]), ""]
        for name, watch in summary["watches"].items():
            lines += [*measures_table(name, watch), ""]
    if summary.get("champion"):
        lines += [f"## Claims 5 and 7: the shipped champion ({steps} steps)", "", *claims_table(summary["champion"]), ""]
        for name, watch in summary["champion"].items():
            lines += [*measures_table(name, watch), ""]
    load = summary["load_average"]
    lines += [f"Commit {summary['commit']}, {summary['threads']} threads, {summary['wall_seconds']:.0f} s wall; "
              f"load average (1, 5, 15 min) {', '.join(f'{x:.1f}' for x in load[0])} at the start, "
              f"{', '.join(f'{x:.1f}' for x in load[1])} at the end."]
    return "\n".join(lines) + "\n"


def _number(value) -> str:
    return "n/a" if value is None or value != value else f"{value:.2f}"  # a path too short has no shape
