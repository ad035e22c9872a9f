"""One cell of a sweep: run it (in a worker), write it (in the driver), read it back as a row.

DIR/runs/<cell>/           an ordinary `sandbox evolve` run directory (run.json, genomes/,
                           evaluations.csv) plus cell.json (the cell's name, grid settings, seed and
                           where it ran); built in a temporary sibling and renamed when complete
DIR/failures/<cell>.json   a cell that failed: its error and traceback; removed when it succeeds
DIR/sweep.csv              one row per finished cell, in grid order, rebuilt from DIR/runs/

The cells are the source of truth: sweep.csv is only ever derived from them, so a kill loses at
most the cells in flight and a re-run rebuilds the table.
"""

from __future__ import annotations

import csv
import io
import os
import pathlib
import socket
import time

from sandbox.files import TEMP_MARK, atomic_dir, atomic_file, check_real, check_shape, read_json, remove, write_json
from sandbox.studies.sweep.grid import (DEFAULT_SETTINGS, METHOD_SETTINGS, SETTINGS, SIM_SETTINGS, WORLD_SETTINGS, Cell,
                                        cell_evolve_config, jsonable)

RESULTS = ("front_size", "spread", "quality", "best_distance", "hypervolume", "simulations")
# the best member's 5000-step re-simulations (sandbox.sim.motion; the gait criterion, sandbox.sim.gait);
# empty where not measured (older cells)
MOTION = ("best_distance_5000", "best_last_fifth", "best_still_moving", "best_walks")
PLACEMENT = ("wall_seconds", "host", "worker", "engine", "threads")  # differ between engines and runs
COLUMNS = ("cell", *SETTINGS, "seed", *RESULTS, *MOTION, *PLACEMENT)  # a method or world setting only when a cell has it
CELL_SHAPE = {"cell": str, "engine": str, "host": (str, type(None)), "worker": (int, str, type(None))}  # cell.json


def run_sweep_cell(cell: Cell, threads: int) -> dict:
    """The worker's job: one `evolve` run, its farthest member re-simulated for 5000 steps, nothing
    written (the driver writes what comes back)."""
    import dataclasses

    from sandbox.evolution.evolve import evolve

    result = evolve(dataclasses.replace(cell_evolve_config(cell, threads), motion="best"))
    return {"run": result.run, "population": result.population, "host": socket.gethostname(), "worker": os.getpid()}


def runs_dir(out_dir: pathlib.Path) -> pathlib.Path:
    return out_dir / "runs"


def failure_path(out_dir: pathlib.Path, name: str) -> pathlib.Path:
    return out_dir / "failures" / f"{name}.json"


def write_cell(out_dir: pathlib.Path, cell: Cell, output: dict, engine: str) -> dict:
    """Write the cell's run directory atomically; return its sweep.csv row."""
    from sandbox.evolution.evolve import write_run

    placement = {"cell": cell.name, "settings": jsonable(cell.settings), "seed": cell.seed, "engine": engine,
                 "host": output["host"], "worker": output["worker"]}
    with atomic_dir(runs_dir(out_dir) / cell.name) as tmp:
        write_run(tmp, output["run"], output["population"])  # an empty directory: write_run renames onto it
        write_json(tmp / "cell.json", placement)
    failure_path(out_dir, cell.name).unlink(missing_ok=True)
    return sweep_row(output["run"], placement)


def write_failure(out_dir: pathlib.Path, cell: Cell, error: str, traceback: str, host: str, worker) -> None:
    write_json(failure_path(out_dir, cell.name), {"cell": cell.name, "settings": jsonable(cell.settings),
                                                  "seed": cell.seed, "error": error, "traceback": traceback,
                                                  "host": host, "worker": worker, "time": time.time()})


def remove_temporaries(out_dir: pathlib.Path) -> None:
    """Delete half-built cells of a killed sweep (the temporaries of DIR/runs/, `.CELL.tmp-...`);
    call under the lock. Nothing else there is touched: the sandbox made only those."""
    runs = runs_dir(out_dir)
    check_real(runs, "the sweep's runs directory")
    if runs.is_dir():
        for entry in runs.glob(f".*{TEMP_MARK}*"):
            remove(entry, "a half-built cell")


def finished_rows(out_dir: pathlib.Path) -> dict[str, dict]:
    """cell name -> sweep.csv row, for every complete cell directory."""
    runs = runs_dir(out_dir)
    if not runs.is_dir():
        return {}
    rows = {}
    for path in sorted(runs.iterdir()):
        if path.name.startswith(".") or not (path / "cell.json").is_file():
            continue
        rows[path.name] = sweep_row(_read_run(path / "run.json"), read_json(path / "cell.json", "cell file", CELL_SHAPE))
    return rows


def _read_run(path: pathlib.Path) -> dict:
    """A cell's run.json, checked for what `row` reads (the method's own settings and the world's)."""
    from sandbox.evolution.evolve import RUN_SHAPE

    run = read_json(path, "run file", RUN_SHAPE)
    method = run["config"]["method"]
    return check_shape(run, {"config": {method: {"seed": int}, "sim": {k: object for k in SIM_SETTINGS}}}, path,
                       "run file")


def sweep_row(run: dict, placement: dict) -> dict:
    """Every setting (from run.json's config; empty where the cell's method has none), the seed, the
    results and where it ran."""
    config = run["config"]
    front = run["front"]
    last = run["history"][-1]
    method = config.get("method", "pde")
    own = config[method]  # the method's settings with the run's generations and seed
    settings = {"method": method, "generations": own["generations"], **{k: own.get(k, "") for k in DEFAULT_SETTINGS},
                **{k: own[k] for k in METHOD_SETTINGS if k in own}, "steps": config["steps"],
                "objective": config.get("objective", "distance"),
                **({"worlds": config["worlds"]["set"], "aggregate": config["worlds"]["aggregate"]} if "worlds" in config
                   else {}),
                **{k: _cell_text(config["sim"][k]) for k in SIM_SETTINGS}}
    results = {"front_size": len(front), "spread": len({m["hidden_units"] for m in front}),
               "quality": sum(m["distance"] for m in front) / len(front), "best_distance": last["best_distance"],
               "hypervolume": last["hypervolume"], "simulations": run["evaluations"]}
    results.update(best_motion(front))
    where = {"wall_seconds": run["wall_seconds"], "host": placement["host"], "worker": placement["worker"],
             "engine": placement["engine"], "threads": config["threads"]}
    return {"cell": placement["cell"], **settings, "seed": own["seed"], **results, **where}


def best_motion(front: list[dict]) -> dict:
    """MOTION's columns from the farthest member's re-simulation; empty text if it was not measured."""
    best = max(front, key=lambda m: m["distance"]) if front else {}
    if "last_fifth" not in best:
        return {k: "" for k in MOTION}
    return {"best_distance_5000": best["distance_5000"], "best_last_fifth": best["last_fifth"],
            "best_still_moving": int(best["still_moving"]), "best_walks": int(best["walks"]) if "walks" in best else ""}


def _cell_text(value):
    """Lists (mass_scale pairs, disabled legs) as space-separated text; the rest unchanged."""
    if isinstance(value, list):
        return " ".join("=".join(str(x) for x in v) if isinstance(v, list) else str(v) for v in value)
    return value


def csv_text(rows: list[dict]) -> str:
    handle = io.StringIO()
    unused = {k for k in (*METHOD_SETTINGS, *WORLD_SETTINGS) if not any(k in r for r in rows)}
    writer = csv.DictWriter(handle, fieldnames=[c for c in COLUMNS if c not in unused], lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    return handle.getvalue()


def write_csv(out_dir: pathlib.Path, rows: list[dict]) -> None:
    with atomic_file(out_dir / "sweep.csv") as handle:
        handle.write(csv_text(rows))
