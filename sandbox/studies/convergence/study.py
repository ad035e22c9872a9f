"""The convergence study's driver: the reference set, then every (engine, step) cell, each a file
in DIR/cells (written atomically, so a killed study resumes at the first missing cell), then the
report (`report.write_report`)."""

from __future__ import annotations

import os
import pathlib
import time

from sandbox import files, study_dir
from sandbox.sim.config import SimConfig
from sandbox.studies.convergence import cells, report
from sandbox.studies.convergence.config import DEFAULT_SUBSTEPS, ConvergenceConfig
from sandbox.studies.convergence.reference import reference_set

CELL_SHAPE = {"engine": str, "substeps": int, "motions": dict, "wall_seconds": files.NUMBER}


def study_record(config: ConvergenceConfig, base: SimConfig) -> dict:
    return {"config": config.to_dict(), "world": base.to_dict()}


def plan(config: ConvergenceConfig) -> list[tuple[str, int]]:
    """(engine, substeps) of every cell: the sandbox at every step and in the perturbed world at the
    default step, MuJoCo's defaults at its steps, its other option pairs at the default step."""
    planned = [(cells.SANDBOX, s) for s in config.substeps] + [(cells.PERTURBED, DEFAULT_SUBSTEPS)]
    for k, engine in enumerate(cells.engines(config.mujoco)[1:]):
        planned += [(engine, s) for s in (config.mujoco_substeps if k == 0 else (DEFAULT_SUBSTEPS,))]
    return planned


def run_convergence_study(out: str | os.PathLike, config: ConvergenceConfig = ConvergenceConfig(),
                          base: SimConfig | None = None, threads: int = 2, log=lambda line: None) -> dict:
    out = pathlib.Path(out)
    base = base or SimConfig()
    if config.mujoco:
        from sandbox.sim.mujoco_engine import check_world

        check_world(base)  # before any run: a world MuJoCo cannot rebuild is refused at once
    start, load_start, commit = time.perf_counter(), os.getloadavg(), files.source_state()["commit"]
    record = study_record(config, base)
    with study_dir.study_directory(out, "study.json", record, "a convergence study") as opened:
        if opened.stored is None:
            files.write_json(out / "study.json", record)
        reference = reference_set(out, config, base, threads, log)
        done = {}
        for engine, substeps in plan(config):
            path = out / "cells" / f"{cells.cell_name(engine, substeps)}.json"
            if not path.exists():
                path.parent.mkdir(parents=True, exist_ok=True)
                files.write_json(path, cells.run_cell(engine, reference, base, substeps, config.steps,
                                                      config.episode, threads))
            cell = files.read_json(path, "convergence cell", CELL_SHAPE)
            done[(engine, substeps)] = cell
            sine = cell["motions"]["sine"]
            log(f"{engine} at {substeps} substeps: sine trot {sine['distance_episode']:.2f} m in {config.episode} "
                f"steps ({cell['wall_seconds']:.1f} s)")
        summary = report.summarize(config, reference, done)
        versions = files.versions()
        if config.mujoco:
            import mujoco

            versions["mujoco"] = mujoco.__version__
        computed = sum(c["wall_seconds"] for c in done.values()) + sum(
            r["wall_seconds"] for r in reference.runs + reference.fine_runs)
        summary.update({"world": base.to_dict(), "config": config.to_dict(), "commit": commit, "threads": threads,
                        "wall_seconds": time.perf_counter() - start, "computed_seconds": computed,
                        "load_average": [load_start, os.getloadavg()], "versions": versions})
        report.write_report(out, summary)
    return summary
