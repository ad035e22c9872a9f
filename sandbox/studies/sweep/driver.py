"""Run a grid's cells through an engine into DIR, resumably; the driver alone writes.

    summary = run_sweep(load_grid("paper"), "runs/paper", make_engine("local"))

DIR/sweep.json  the grid (canonical form), its cell count, the versions, the engine of the latest
                invocation; a re-run with another grid is refused before any cell runs, and DIR is
                locked for the command's lifetime (`sandbox.study_dir.study_directory`)
The cells, failures and sweep.csv: see `sandbox.studies.sweep.cells`; report.md and PNGs:
`sandbox.studies.sweep.report`.

A re-run skips finished cells and runs the rest, failed ones included. Results arrive in any
order; sweep.csv is rewritten after each (it is small) in grid order, so it is the same table
whatever the engine, the worker count or the interruptions, apart from the placement columns.
"""

from __future__ import annotations

import pathlib
import sys
import time

from sandbox.errors import UsageError
from sandbox.files import versions, write_json
from sandbox.study_dir import check_study_dir, study_directory
from sandbox.studies.sweep import cells as cell_io
from sandbox.studies.sweep.engines import Task, TaskResult
from sandbox.studies.sweep.grid import Grid, grid_from_canonical


def check_sweep_dir(out_dir: pathlib.Path, grid: Grid | None) -> dict | None:
    """DIR is new, empty or a sweep of this grid (any grid if None); returns its sweep.json."""
    return check_study_dir(out_dir, "sweep.json", None if grid is None else grid.to_dict(), "a sweep", key="grid")


def run_sweep(grid: Grid, out_dir, engine, threads_per_run: int = 1, progress: bool = True,
              cell_fn=cell_io.run_sweep_cell, report: bool = True) -> dict:
    """Run every unfinished cell; return counts and timings. `cell_fn(cell, threads)` is the worker's job."""
    out_dir = pathlib.Path(out_dir)
    start = time.perf_counter()
    if cell_fn is cell_io.run_sweep_cell:  # real simulations (a test's fake cell needs no memory)
        check_grid_fits(grid, engine.workers)
    with study_directory(out_dir, "sweep.json", grid.to_dict(), "a sweep", key="grid"):
        write_json(out_dir / "sweep.json", {"grid": grid.to_dict(), "cells": len(grid.cells()), "versions": versions(),
                                            "engine": {"name": engine.name, "workers": engine.workers,
                                                       "threads_per_run": threads_per_run}})
        cell_io.remove_temporaries(out_dir)
        cells = grid.cells()
        rows = cell_io.finished_rows(out_dir)
        todo = [c for c in cells if c.name not in rows]
        counts = _run_cells(out_dir, cells, todo, rows, engine, threads_per_run, progress, cell_fn)
        cell_io.write_csv(out_dir, [rows[c.name] for c in cells if c.name in rows])
        if report:
            from sandbox.studies.sweep.report import write_sweep_report

            write_sweep_report(out_dir)
    return {"out": str(out_dir), "cells": len(cells), "finished": len(rows), "skipped": len(cells) - len(todo),
            **counts, "engine": engine.name, "workers": engine.workers, "threads_per_run": threads_per_run,
            "wall_seconds": time.perf_counter() - start}


def check_grid_fits(grid: Grid, workers: int) -> None:
    """Refuse, before anything is written, a grid whose runs `workers` at a time would not fit in memory."""
    from sandbox.evolution.evolve import check_fits_memory
    from sandbox.sim.morphology import MorphologyError
    from sandbox.studies.sweep.grid import cell_evolve_config

    cells = grid.cells()
    at_once = min(workers, len(cells))
    largest = max(cells, key=lambda c: (c.settings.get("population", 0), c.settings.get("steps", 0)))
    for cell in {largest.name: largest, cells[0].name: cells[0]}.values():  # the biggest, and the defaults'
        config = cell_evolve_config(cell, threads=1)
        try:
            check_fits_memory(config, f"{at_once} runs at once of population {config.settings.population}",
                              at_once)
        except MorphologyError:  # no simulator to measure: the cell fails by itself, into failures/
            continue


def _run_cells(out_dir, cells, todo, rows, engine, threads, progress, cell_fn) -> dict:
    from tqdm import tqdm

    by_name = {c.name: c for c in todo}
    counts = {"ran": 0, "failed": 0, "driver_seconds": 0.0, "driver_cpu_seconds": 0.0}
    bar = tqdm(total=len(cells), initial=len(cells) - len(todo), desc="sweep", unit="run", file=sys.stderr,
               disable=not progress, mininterval=0.5, dynamic_ncols=True)

    def on_result(result: TaskResult) -> None:
        handled, handled_cpu = time.perf_counter(), time.process_time()
        cell = by_name[result.key]
        if result.ok:
            rows[cell.name] = cell_io.write_cell(out_dir, cell, result.value, engine.name)
            cell_io.write_csv(out_dir, [rows[c.name] for c in cells if c.name in rows])
            counts["ran"] += 1
        else:
            cell_io.write_failure(out_dir, cell, result.error, result.traceback, result.host, result.worker)
            counts["failed"] += 1
            bar.write(f"sweep: cell {cell.name} failed: {result.error}", file=sys.stderr)
        counts["driver_seconds"] += time.perf_counter() - handled
        counts["driver_cpu_seconds"] += time.process_time() - handled_cpu  # on a loaded machine: << wall
        bar.set_postfix_str(f"failed {counts['failed']}", refresh=False)
        bar.update()

    try:
        engine.run([Task(c.name, cell_fn, (c, threads)) for c in todo], on_result)
    finally:
        bar.close()
    handled = max(1, counts["ran"] + counts["failed"])
    counts["driver_seconds_per_cell"] = counts["driver_seconds"] / handled
    counts["driver_cpu_seconds_per_cell"] = counts["driver_cpu_seconds"] / handled
    return counts


def report_sweep(out_dir) -> dict:
    """Rebuild sweep.csv from the cell directories and write the report, for a finished or partial sweep."""
    from sandbox.studies.sweep.report import write_sweep_report

    out_dir = pathlib.Path(out_dir)
    with study_directory(out_dir, "sweep.json", None, "a sweep", key="grid") as study:
        stored = study.stored
        rows = cell_io.finished_rows(out_dir)
        try:
            order = [c.name for c in grid_from_canonical(stored["grid"]).cells()]
        except (KeyError, TypeError, ValueError) as exc:
            raise UsageError(f"{out_dir}/sweep.json holds no grid this version can read ({exc!r})") from None
        cell_io.write_csv(out_dir, [rows[name] for name in order if name in rows])
        path = write_sweep_report(out_dir)
    return {"out": str(out_dir), "cells": len(order), "finished": len(rows), "report": str(path)}
