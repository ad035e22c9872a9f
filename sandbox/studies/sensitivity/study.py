"""The unknown constants: claim 1's distances under the settings the paper does not give.

Teo & Abbass (2002) do not give the motors' speed and torque limits, the length of a timestep or
Vortex's contact settings. Each `ConstantReading` changes one of them from the defaults; for each, `seeds`
runs of PDE at the paper's settings (population 30, 20 generations, CR 0.2, MR 0.1, 500 steps)
give the median (IQR) of the best front distance and the median distance of the front's
0-hidden-unit member, over the seeds whose front has one (claim 1: almost 10 m and about 0.5 m).
Then the robustness study (`sandbox.studies.robustness`, 5000 steps) of the median seed's farthest member
tests claims 5 and 7 (as `sandbox paper` does: `sandbox.studies.paper.claims`) for the defaults, the box friction and the readings
closest to the paper's distances.

    sandbox sensitivity --out runs/sensitivity --threads 2     # the study, ~20 min
    sandbox sensitivity --out runs/sens-tiny --tiny            # seconds (the test's size)

DIR/study.json                   the study's settings; a second command on DIR must repeat them
DIR/cells/READING/seedK/         cell.json (the run's SimConfig, front, distances), best.npz
DIR/watch/READING/               `sandbox.studies.robustness.write_results` of that reading's controller
DIR/sensitivity.json, .md        the table and the claims, rebuilt from the cells

A cell is a directory written atomically, so an interrupted study resumes where it stopped.
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
import time

from sandbox import files, study_dir
from sandbox.genome import load_genome
from sandbox.sim.config import SimConfig
from sandbox.studies.paper.claims import claim_5, claim_7
from sandbox.studies.paper.evidence import world_measures
from sandbox.studies.robustness import robustness, write_results
from sandbox.studies.sensitivity.cells import CELL_SHAPE, cell_dir, run_sensitivity_cell, write_cell
from sandbox.studies.sensitivity.config import CHAMPION, CHAMPION_WORLDS, SensitivityConfig, sensitivity_reading
from sandbox.studies.sensitivity.report import closest, median_seed, sensitivity_markdown, summarize_reading


def claims(genome, sim: SimConfig, steps: int = 5000, threads: int = 2):
    """The robustness study of one genome in the world `sim` and what it says of claims 5 and 7,
    judged exactly as `sandbox paper` judges them (`sandbox.studies.paper.claims`, its measures and
    thresholds): (RobustnessResult, {measures, claim5, claim7})."""
    result = robustness(genome, steps=steps, base=sim, threads=threads)
    measures = world_measures({c.name: result.torso_path[k] for k, c in enumerate(result.conditions)})
    return result, {"measures": measures, "claim5": claim_5(measures), "claim7": claim_7(measures)}


def watch(out: pathlib.Path, study: SensitivityConfig, name: str, cell: dict, threads: int) -> dict:
    """`claims` of a reading's median-seed controller; the robustness files go to DIR/watch/NAME."""
    sim = sensitivity_reading(name).sim()
    genome = load_genome(cell_dir(out, name, cell["seed"]) / "best.npz")
    result, found = claims(genome, sim, study.watch_steps, threads)
    directory = out / "watch" / name.replace("/", "_")
    if not directory.exists():
        directory.parent.mkdir(parents=True, exist_ok=True)
        write_results(directory, result, {"reading": name, "seed": cell["seed"], "sim": sim.to_dict(),
                                          "steps": study.watch_steps, "versions": files.versions()})
    return {"seed": cell["seed"], "distance_500": cell["best_distance"], **found}


def _study_record(study: SensitivityConfig) -> dict:
    fields = dataclasses.asdict(study)
    fields["readings"] = [{"name": n, "changes": [list(c) for c in sensitivity_reading(n).changes]} for n in study.readings]
    return fields


def run_sensitivity_study(out: str | os.PathLike, study: SensitivityConfig = SensitivityConfig(), threads: int = 2,
              log=lambda line: None) -> dict:
    """Run (or resume) every cell, then the watches; write and return the summary."""
    out = pathlib.Path(out)
    start, load_start, commit = time.perf_counter(), os.getloadavg(), _commit()  # the code that runs
    with study_dir.study_directory(out, "study.json", _study_record(study), "a study") as opened:
        if opened.stored is None:
            files.write_json(out / "study.json", _study_record(study))
        cells = {name: [] for name in study.readings}
        total, done = len(study.readings) * study.seeds, 0
        for name in study.readings:
            for seed in range(study.seeds):
                directory = cell_dir(out, name, seed)
                if not (directory / "cell.json").exists():
                    cell, genome = run_sensitivity_cell(study, name, seed, threads)
                    write_cell(directory, cell, genome)
                cell = files.read_json(directory / "cell.json", "cell", CELL_SHAPE)
                cells[name].append(cell)
                done += 1
                zero = cell["zero_unit_distance"]
                log(f"[{done}/{total}] {name} seed {seed}: best {cell['best_distance']:.2f} m, "
                    f"0-unit {'-' if zero is None else f'{zero:.2f} m'} ({cell['wall_seconds']:.1f} s)")
        rows = [summarize_reading(name, cells[name], cells.get("defaults")) for name in study.readings]
        near = closest(rows)
        watched = [n for n in ("defaults", "box_scaled", near["best"], near["zero"]) if n in study.readings]
        watches = {}
        for name in dict.fromkeys(watched):
            watches[name] = watch(out, study, name, median_seed(cells[name]), threads)
            log(f"watched {name}: claim 5 {watches[name]['claim5']['verdict']}, "
                f"claim 7 {watches[name]['claim7']['verdict']}")
        champion = {}  # a controller that walks (docs/studies/champion.md), for paths worth measuring
        for name in (n for n in CHAMPION_WORLDS if n in study.readings):
            champion[name] = claims(load_genome(CHAMPION), sensitivity_reading(name).sim(), study.watch_steps, threads)[1]
            log(f"champion in {name}: claim 5 {champion[name]['claim5']['verdict']}, "
                f"claim 7 {champion[name]['claim7']['verdict']}")
        summary = {"study": _study_record(study), "rows": rows, "closest": near, "watches": watches,
                   "champion": champion,
                   "cells": cells, "commit": commit, "threads": threads,
                   "wall_seconds": time.perf_counter() - start, "load_average": [load_start, os.getloadavg()],
                   "versions": files.versions()}
        files.write_json(out / "sensitivity.json", summary)
        files.write_text(out / "sensitivity.md", sensitivity_markdown(summary))
    return summary


def _commit() -> str | None:
    """The short commit, "+dirty" when the package's sources differ from it (`files.source_state`)."""
    state = files.source_state()
    if state["commit"] is None:
        return None
    return state["commit"][:7] + ("+dirty" if state["dirty"] else "")
