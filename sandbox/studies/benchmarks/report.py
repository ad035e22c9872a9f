"""The evolve-vs-random benchmark's lines: the per-seed table's header and rows as it runs, and the
summaries printed after it (median, quartiles, IQR and range of each figure over the seeds)."""

from __future__ import annotations

import numpy as np


def five_number_summary(values) -> dict:
    """Median, quartiles (numpy's linear interpolation), IQR, min and max."""
    q25, median, q75 = np.percentile(np.asarray(values, np.float64), [25, 50, 75])
    return {"median": float(median), "q25": float(q25), "q75": float(q75), "iqr": float(q75 - q25),
            "min": float(np.min(values)), "max": float(np.max(values))}


def row_line(row: dict, random_count: int) -> str:
    return (f"{row['seed']:4d}  {row['simulations']:5d}  {row['pde_best']:8.3f}  {row['random_same_best']:9.3f}  "
            f"{row[f'random_{random_count}_best']:8.3f}  {row['run_seconds']:7.2f}  {row['simulation_seconds']:7.2f}"
            f"  {row['bookkeeping_seconds']:7.3f}")


def header(random_count: int) -> str:
    return (f"seed   sims  PDE best  rand=sims  rand{random_count}   run s    sim s   other s\n"
            "----  -----  --------  ---------  -------  -------  -------  -------")


def benchmark_markdown(result: dict) -> str:
    """The summary lines printed after the per-seed table."""
    n, count = len(result["rows"]), result["settings"]["random_count"]
    lines = []
    for name, label in (("pde_best", "PDE best front distance"),
                        ("random_same_best", "random search, same simulations"),
                        (f"random_{count}_best", f"random search, {count} genomes"),
                        ("simulations", "simulations per run"),
                        ("run_seconds", "wall seconds per run"),
                        ("simulation_seconds", "  of which simulating"),
                        ("bookkeeping_seconds", "  of which PDE and Python"),
                        ("cpu_seconds", "CPU seconds per run (all threads)")):
        s = result["summary"][name]
        lines.append(f"{label:34s} median {s['median']:8.3f}  IQR {s['q25']:.3f}..{s['q75']:.3f} "
                     f"({s['iqr']:.3f})  range {s['min']:.3f}..{s['max']:.3f}")
    lines.append(f"PDE beats random search (same simulations) in {result['pde_beats_random_same']} of {n} seeds, "
                 f"random search ({count}) in {result[f'pde_beats_random_{count}']} of {n}")
    if result["source_changed_during_run"]:
        lines.append("WARNING: the sandbox sources changed during the benchmark; its figures mix versions")
    lines.append(f"warm-up (kernel load) {result['warmup_seconds']:.2f} s, not counted in any run")
    return "\n".join(lines)
