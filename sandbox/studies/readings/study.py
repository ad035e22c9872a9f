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
import os
import pathlib

from sandbox import files, study_dir
from sandbox.errors import UsageError
from sandbox.studies.readings.cells import ensure
from sandbox.studies.readings.config import (CHOICE_SEEDS, CONFIRM_FIRST, CONFIRM_SEEDS, READING_NAMES, UNSEEN_FIRST,
                                             ReadingsConfig, missing_settings, reading, screen_source)
from sandbox.studies.readings.report import markdown, summarize


def plan(names: tuple[str, ...] | None, seeds: int | None, confirm: bool,
         first: int = CONFIRM_FIRST) -> tuple[tuple[str, ...], range]:
    """The readings (with the baselines their p needs) and seeds a command runs (a confirmation's
    from `first`: 10, or the unseen 50); bad input is a UsageError."""
    if confirm and not names:
        raise UsageError("--confirm needs --readings: the readings chosen on seeds 0-9")
    if first not in (CONFIRM_FIRST, UNSEEN_FIRST):
        raise UsageError(f"a confirmation starts at seed {CONFIRM_FIRST} or {UNSEEN_FIRST}, not {first}")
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
    return tuple(needed), range(first, first + count) if confirm else range(count)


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
