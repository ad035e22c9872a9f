"""The readings that decide between a push and a gait: every open reading of the paper, alone and
in the combinations that help, evolved at the paper's settings and judged by sustained motion.

A `Reading` is a named set of settings (SimConfig changes and PDE-method changes) with a one-line
justification and what the paper's text says of it (`TEXT`; the table and the decision rule in
docs/reference/paper-choices.md). For each reading and seed: one PDE run at the paper's settings (population
30, 20 generations, CR 0.2, MR 0.1, 500-step episodes), its final front re-simulated for 5000
steps; the best member (largest 500-step distance) still moves when its torso travels more than
the threshold over the last fifth. A screen per reading: of 300 genomes of the initial
distribution (one batch, seed 12345), how many still move.

    sandbox readings --out runs/readings --threads 2                      # seeds 0-9, every reading
    sandbox readings --out runs/readings --confirm --readings force_tanh  # seeds 10-29 (+ its baseline)
    sandbox readings --out runs/readings-tiny --tiny                      # seconds: the test's size

DIR/study.json                      the fixed settings (sizes, seeds of the screen); a second
                                    command on DIR must repeat them (its readings and seeds may differ)
DIR/cells/READING/seedKK/           cell.json (the run's settings, the front with 500- and 5000-step
                                    distances), best.npz (the best member), timing.json (wall seconds)
DIR/cells/READING/screen/           screen.json, timing.json
DIR/readings.json, readings.md      the tables, rebuilt from every cell in DIR

A cell is a directory written atomically, so a kill loses only the cells in flight; cell.json is
the same bytes whenever it is recomputed (the timing lives beside it).
"""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import time

import numpy as np

from sandbox import files, study_dir
from sandbox.errors import UsageError
from sandbox.sim.config import ORIGINAL_READINGS, SimConfig
# the readings and their seeds, re-exported as the study's own names
from sandbox.studies.readings_catalog import (CHOICE_SEEDS, CONFIRM_FIRST, CONFIRM_SEEDS, READING_NAMES, READINGS,
                                              SEARCH, SEARCH_KEYS, TEXT, Reading, missing_settings, reading,
                                              screen_source)
from sandbox.studies.readings_report import markdown, summarize

@dataclasses.dataclass(frozen=True)
class ReadingsConfig:
    """What every cell of a study directory shares; the readings and seeds are chosen per command."""

    population: int = 30
    generations: int = 20
    crossover: float = 0.2  # a reading's method changes override the rates
    mutation: float = 0.1
    steps: int = 500  # control steps per evaluation (the fitness; the re-simulation is sandbox.sim.motion's)
    screen_genomes: int = 300  # random genomes of the initial distribution per reading
    screen_seed: int = 12345


TINY = ReadingsConfig(population=6, generations=2, steps=20, screen_genomes=6)


def sim_config(r: Reading) -> SimConfig:
    """A reading's world: its changes on top of the original readings (not the current defaults,
    which are this study's choice), so the study measures the same worlds whatever the defaults."""
    return SimConfig().replace(**{**dict(ORIGINAL_READINGS), **dict(r.sim)})


def evolve_settings(study: ReadingsConfig, r: Reading, seed: int, threads: int, population: int | None = None,
                    generations: int | None = None):
    """The EvolveConfig of a reading's run (`population` for the screen's one draw)."""
    from sandbox.evolution.evolve import evolve_config

    settings = {"population": population or study.population, "crossover": study.crossover,
                "mutation": study.mutation, **dict(r.method)}
    return evolve_config("pde", settings, generations=generations or study.generations, seed=seed,
                         steps=study.steps, threads=threads, sim=sim_config(r), where=f"reading {r.name}",
                         motion="front")


def run_cell(study: ReadingsConfig, r: Reading, seed: int, threads: int) -> tuple[dict, dict, tuple]:
    """One (reading, seed): its record, its timing and (genomes, index) of the best front member.
    Every front member is re-simulated for 5000 steps (`sandbox.sim.motion`, evolve's motion "front")."""
    from sandbox.evolution.evolve import evolve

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
    from sandbox.evolution.evolve import build_method
    from sandbox.sim.motion import measure_motion

    start = time.perf_counter()
    config = evolve_settings(study, r, study.screen_seed, threads, population=study.screen_genomes, generations=1)
    method = build_method(config)
    rng = method.make_rng(study.screen_seed)
    motion = measure_motion(method.ask(rng, method.init(rng)), sim_config(r), threads)
    screen = {"reading": r.name, "settings": r.record(), "genomes": len(motion),
              "still_moving": int(np.sum(motion.still_moving)), "last_fifth_max": float(np.max(motion.last_fifth)),
              "last_fifth_median": float(np.median(motion.last_fifth)),
              "distance_500_median": float(np.median(motion.distance_500))}
    return screen, {"seconds": time.perf_counter() - start, "load_average": os.getloadavg()}


def cell_dir(out: pathlib.Path, name: str, seed: int | None) -> pathlib.Path:
    return out / "cells" / name.replace("/", "_") / ("screen" if seed is None else f"seed{seed:02d}")


def _write(directory: pathlib.Path, name: str, record: dict, timing: dict, genome=None) -> None:
    from sandbox.genome import save_genome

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


def plan(names: tuple[str, ...] | None, seeds: int | None, confirm: bool) -> tuple[tuple[str, ...], range]:
    """The readings (with the baselines their p needs) and seeds a command runs; bad input is a UsageError."""
    if confirm and not names:
        raise UsageError("--confirm needs --readings: the readings chosen on seeds 0-9")
    chosen = [reading(n) for n in (names or READING_NAMES)]
    if seeds is not None and not confirm and not 1 <= seeds <= CHOICE_SEEDS:
        raise UsageError(f"--seeds must be in [1, {CHOICE_SEEDS}] (seeds 0-{CHOICE_SEEDS - 1} choose), not {seeds}")
    if seeds is not None and seeds < 1:
        raise UsageError(f"--seeds must be at least 1, not {seeds}")
    needed = list(dict.fromkeys(["original", *(r.baseline for r in chosen), *(r.name for r in chosen)]))
    lacking = {n: missing_settings(reading(n)) for n in needed}
    for n, missing in lacking.items():
        if missing:
            raise UsageError(f"reading {n} needs the setting {missing[0]}, which this sandbox does not have")
    count = seeds or (CONFIRM_SEEDS if confirm else CHOICE_SEEDS)
    return tuple(needed), range(CONFIRM_FIRST, CONFIRM_FIRST + count) if confirm else range(count)


def run_readings_study(out: str | os.PathLike, study: ReadingsConfig, names: tuple[str, ...], seeds: range, threads: int = 2,
              log=lambda line: None) -> dict:
    """Compute the missing cells of `names` x `seeds` (and their screens), then rebuild the tables
    from every cell in DIR."""

    out = pathlib.Path(out)
    record = dataclasses.asdict(study)
    source = files.source_state()  # the code this run computes with, read before any cell (not at the end)
    with study_dir.study_directory(out, "study.json", record, "a readings study") as opened:
        if opened.stored is None:
            files.write_json(out / "study.json", record)
        total, done = len(names) * (len(seeds) + 1), 0
        for name in names:
            r = reading(name)
            screened = screen_source(r)
            screen, timing = ensure(out, study, screened, None, threads)
            done += 1
            log(f"[{done}/{total}] {name} screen{'' if screened is r else f' (as {screened.name})'}: "
                f"{screen['still_moving']}/{screen['genomes']} still moving ({timing['seconds']:.1f} s)")
            for seed in seeds:
                cell, timing = ensure(out, study, r, seed, threads)
                done += 1
                best = cell["best"]
                log(f"[{done}/{total}] {name} seed {seed}: best {best['distance']:.2f} m, "
                    f"{best['distance_5000']:.2f} m in 5000 steps, "
                    f"{'still moving' if best['still_moving'] else 'stopped'} "
                    f"({timing['evolve_seconds'] + timing['resimulate_seconds']:.1f} s)")
        summary = summarize(out, study)
        summary.update(source=source, versions=files.versions(), threads=threads)  # of this run's cells
        files.write_json(out / "readings.json", summary)
        files.write_text(out / "readings.md", markdown(summary))
    return summary
