"""One cell of the readings study: a reading's PDE run at the paper's settings for one seed (its
front re-simulated for 5000 steps), or its screen of random genomes; each a directory of DIR/cells
written atomically (`files.atomic_dir`), read back, or computed first when DIR does not hold it."""

from __future__ import annotations

import json
import os
import pathlib
import time

import numpy as np

from sandbox import files, study_dir
from sandbox.errors import UsageError
from sandbox.evolution.evolve import build_method, evolve
from sandbox.genome import save_genome
from sandbox.sim import motion as sim_motion
from sandbox.studies.readings.config import Reading, ReadingsConfig, evolve_settings, sim_config


def run_cell(study: ReadingsConfig, r: Reading, seed: int, threads: int) -> tuple[dict, dict, tuple]:
    """One (reading, seed): its record, its timing and (genomes, index) of the best front member.
    Every front member is re-simulated for 5000 steps (`sandbox.sim.motion`, evolve's motion "front")."""
    start = time.perf_counter()
    result = evolve(evolve_settings(study, r, seed, threads))
    total = time.perf_counter() - start
    front, population = result.run["front"], result.population
    best = int(np.argmax([m["distance"] for m in front]))  # the first of equals, in the front's order
    zero = next((m for m in front if m["hidden_units"] == 0), None)
    config = {k: v for k, v in result.run["config"].items() if k != "threads"}  # speed, never the result
    cell = {"reading": r.name, "seed": seed, "settings": r.record(), "config": config,
            "evaluations": result.run["evaluations"], "front": front, "best": front[best], "zero_hidden": zero}
    # the driver's wall time is the evolution's; the rest is the front's re-simulation
    timing = {"evolve_seconds": result.run["wall_seconds"], "resimulate_seconds": total - result.run["wall_seconds"],
              "front_size": len(front), "load_average": os.getloadavg()}
    row = int(np.flatnonzero(population.ids == front[best]["id"])[0])
    return cell, timing, (population.X, row)


def run_screen(study: ReadingsConfig, r: Reading, threads: int) -> tuple[dict, dict]:
    """How many genomes of the reading's initial distribution still move: the method's first draw
    (so a reading that changes the initial distribution is screened on its own), one batch."""
    start = time.perf_counter()
    config = evolve_settings(study, r, study.screen_seed, threads, population=study.screen_genomes, generations=1)
    method = build_method(config)
    rng = method.make_rng(study.screen_seed)
    motion = sim_motion.measure_motion(method.ask(rng, method.init(rng)), sim_config(r), threads)
    screen = {"reading": r.name, "settings": r.record(), "genomes": len(motion),
              "still_moving": int(np.sum(motion.still_moving)), "last_fifth_max": float(np.max(motion.last_fifth)),
              "last_fifth_median": float(np.median(motion.last_fifth)),
              "distance_500_median": float(np.median(motion.distance_500))}
    return screen, {"seconds": time.perf_counter() - start, "load_average": os.getloadavg()}


def cell_dir(out: pathlib.Path, name: str, seed: int | None) -> pathlib.Path:
    return out / "cells" / name.replace("/", "_") / ("screen" if seed is None else f"seed{seed:02d}")


def _write(directory: pathlib.Path, name: str, record: dict, timing: dict, genome=None) -> None:
    directory.parent.mkdir(parents=True, exist_ok=True)
    with files.atomic_dir(directory) as tmp:
        if genome is not None:
            save_genome(tmp / "best.npz", *genome)
        files.write_json(tmp / "timing.json", timing)
        files.write_json(tmp / name, record)  # last: its presence marks the cell complete


def _load(directory: pathlib.Path, name: str, r: Reading) -> tuple[dict, dict]:
    record = files.read_json(directory / name, "cell")
    if record["settings"] != json.loads(files.to_json(r.record())):
        raise UsageError(f"{directory} was computed with other settings of {r.name} "
                         f"({study_dir.differences(record['settings'], r.record())}); use another output")
    return record, files.read_json(directory / "timing.json", "cell timing")


def ensure(out: pathlib.Path, study: ReadingsConfig, r: Reading, seed: int | None, threads: int) -> tuple[dict, dict]:
    """A cell (seed None: the screen) from DIR, computed first if DIR does not hold it."""
    directory = cell_dir(out, r.name, seed)
    name = "screen.json" if seed is None else "cell.json"
    if not (directory / name).exists():
        if seed is None:
            _write(directory, name, *run_screen(study, r, threads))
        else:
            cell, timing, genome = run_cell(study, r, seed, threads)
            _write(directory, name, cell, timing, genome)
    return _load(directory, name, r)
