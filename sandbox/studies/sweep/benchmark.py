"""Sweep benchmarks: the split of cores between runs and simulator threads, the per-cell overhead,
and the paper grid's wall time.

    sandbox benchmark sweep-split --cells 16 --rounds 2      # workers x threads, interleaved
    sandbox benchmark sweep-overhead --cells 480             # everything but the run itself
    sandbox benchmark sweep-paper --engine local             # the whole 480-run grid, timed
    sandbox benchmark sweep-engines --cells 48 --rounds 2    # local against ray, interleaved

`sweep-engines` and `sweep-paper --engine ray` start Ray: run them only inside a loopback-only network
namespace (docs/reference/sweep.md shows the `unshare` line).

Each prints one JSON object with the settings, the `uptime` load averages before and after, and
the figures. The machine may be shared: `split` alternates its candidates round by round and
reports every round, so compare ratios within a round and the best of each.
"""

from __future__ import annotations

import functools
import os
import pathlib
import pickle
import shutil
import tempfile
import time

from sandbox.studies.sweep import cells as cell_io
from sandbox.studies.sweep.driver import run_sweep
from sandbox.studies.sweep.engines import available_cores, make_engine
from sandbox.studies.sweep.grid import load_grid


def _load() -> list[float]:
    return list(os.getloadavg())


def paper_subset(count: int):
    """The first `count` cells of the paper grid (seed 0 first: every crossover x mutation pair)."""
    grid = load_grid("paper")
    chosen = grid.cells()[:count]

    class Subset:  # a grid whose cells are the chosen ones
        def cells(self):
            return chosen

        def to_dict(self):
            return {**grid.to_dict(), "subset": [c.name for c in chosen]}

    return Subset()


def time_sweep(grid, engine_name: str, workers: int, threads: int, work: pathlib.Path) -> dict:
    out = pathlib.Path(tempfile.mkdtemp(dir=work, prefix=f"{engine_name}-{workers}x{threads}-"))
    shutil.rmtree(out)
    start = time.perf_counter()
    summary = run_sweep(grid, out, make_engine(engine_name, workers=workers, threads_per_task=threads),
                        threads_per_run=threads, progress=False, report=False)
    wall = time.perf_counter() - start
    rows = cell_io.finished_rows(out)
    run_seconds = sum(r["wall_seconds"] for r in rows.values())
    shutil.rmtree(out)
    return {"workers": workers, "threads": threads, "cells": len(rows), "wall_seconds": wall,
            "run_seconds": run_seconds, "failed": summary["failed"],
            "driver_seconds_per_cell": summary["driver_seconds_per_cell"],
            "driver_cpu_seconds_per_cell": summary["driver_cpu_seconds_per_cell"],
            "overhead_seconds_per_cell": (wall * workers - run_seconds) / max(1, len(rows))}


def split(args) -> dict:
    cores = available_cores()
    candidates = [(cores // t, t) for t in range(1, cores + 1) if cores % t == 0]
    grid, rounds = paper_subset(args.cells), []
    load_before = _load()
    for _ in range(args.rounds):
        rounds.append([time_sweep(grid, "local", w, t, args.work) for w, t in candidates])
    best = {f"{w}x{t}": min(r[k]["wall_seconds"] for r in rounds) for k, (w, t) in enumerate(candidates)}
    return {"benchmark": "split", "cells": args.cells, "cores": cores, "rounds": rounds, "best_wall_seconds": best,
            "load_before": load_before, "load_after": _load()}


def _replay(path: str, cell, threads):
    """A stand-in for a run: the stored output of a real paper-size run, read back."""
    with open(path, "rb") as handle:
        return pickle.load(handle)


def overhead(args) -> dict:
    """Per cell, everything but the run: worker start-up, transfer, the cell directory, the table."""
    output = cell_io.run_sweep_cell(load_grid("paper").cells()[-1], threads=1)  # population 30, 20 generations
    path = pathlib.Path(tempfile.mkdtemp(dir=args.work)) / "output.pickle"
    path.write_bytes(pickle.dumps(output))
    grid, out = paper_subset(args.cells), pathlib.Path(tempfile.mkdtemp(dir=args.work)) / "sweep"
    load_before = _load()
    start = time.perf_counter()
    summary = run_sweep(grid, out, make_engine("local", workers=1), progress=False, report=False,
                        cell_fn=functools.partial(_replay, str(path)))
    wall = time.perf_counter() - start
    shutil.rmtree(path.parent)
    shutil.rmtree(out.parent)
    return {"benchmark": "overhead", "cells": args.cells, "workers": 1, "wall_seconds": wall,
            "seconds_per_cell": wall / args.cells, "driver_seconds_per_cell": summary["driver_seconds_per_cell"],
            "driver_cpu_seconds_per_cell": summary["driver_cpu_seconds_per_cell"],
            "result_bytes": len(pickle.dumps(output)), "load_before": load_before, "load_after": _load()}


def paper(args) -> dict:
    load_before = _load()
    cores = available_cores()
    result = time_sweep(load_grid("paper"), args.engine, args.workers or cores // args.threads, args.threads,
                        args.work)
    return {"benchmark": "paper", "engine": args.engine, **result, "load_before": load_before, "load_after": _load()}


def engines(args) -> dict:
    """The same subset on both engines, alternating; Ray's time includes starting its instance."""
    cores, grid, rounds = available_cores(), paper_subset(args.cells), []
    load_before = _load()
    for k in range(args.rounds):  # the order alternates too: the load drifts within a round
        order = ("local", "ray") if k % 2 == 0 else ("ray", "local")
        rounds.append({name: time_sweep(grid, name, cores // args.threads, args.threads, args.work) for name in order})
    best = {name: min(r[name]["wall_seconds"] for r in rounds) for name in ("local", "ray")}
    return {"benchmark": "engines", "cells": args.cells, "rounds": rounds, "best_wall_seconds": best,
            "ray_over_local": best["ray"] / best["local"], "load_before": load_before, "load_after": _load()}


BENCHMARKS = {"split": split, "overhead": overhead, "paper": paper, "engines": engines}
