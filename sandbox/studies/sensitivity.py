"""The unknown constants: claim 1's distances under the settings the paper does not give.

Teo & Abbass (2002) do not give the motors' speed and torque limits, the length of a timestep or
Vortex's contact settings. Each `ConstantReading` changes one of them from the defaults; for each, `seeds`
runs of PDE at the paper's settings (population 30, 20 generations, CR 0.2, MR 0.1, 500 steps)
give the median (IQR) of the best front distance and the median distance of the front's
0-hidden-unit member, over the seeds whose front has one (claim 1: almost 10 m and about 0.5 m).
Then the robustness study (`sandbox.studies.robustness`, 5000 steps) of the median seed's farthest member
tests claims 5 and 7 (as `sandbox paper` does: `sandbox.studies.paper.claims`) for the defaults, the box friction and the readings
closest to the paper's distances.

    python -m sandbox.studies.sensitivity --out runs/sensitivity --threads 2     # the study, ~20 min
    python -m sandbox.studies.sensitivity --out runs/sens-tiny --tiny                # seconds (the test's size)

DIR/study.json                   the study's settings; a second command on DIR must repeat them
DIR/cells/READING/seedK/         cell.json (the run's SimConfig, front, distances), best.npz
DIR/watch/READING/               `sandbox.studies.robustness.write_results` of that reading's controller
DIR/sensitivity.json, .md        the table and the claims, rebuilt from the cells

A cell is a directory written atomically, so an interrupted study resumes where it stopped.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import pathlib
import sys
import time

import numpy as np

from sandbox import files, study_dir
from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError
from sandbox.genome import load_genome
from sandbox.sim.morphology import ASSETS_DIR, load_morphology
from sandbox.options import add_threads_argument


@dataclasses.dataclass(frozen=True)
class ConstantReading:
    name: str  # also its directory name
    setting: str  # what it changes, for the table
    changes: tuple[tuple[str, object], ...] = ()  # SimConfig fields and their values

    def sim(self) -> SimConfig:
        return SimConfig().replace(**dict(self.changes))


def _standing_corner_load() -> float:
    """[N] the normal force on each of the 16 foot corners of the creature standing still."""
    return float(load_morphology().body_mass.sum() * SimConfig().gravity / 16)


# Vortex's box friction (and OpenPLX's DryBoxFriction) sets the constant limit from the normal
# force at rest: mu times the standing load of a corner, 3.07 N (61 N at friction 20).
STANDING_CORNER_LOAD = _standing_corner_load()

READINGS = (
    ConstantReading("defaults", "none (speed 3 rad/s, torque 30 N m, 1/60 s, 5000 N/m, cone)"),
    ConstantReading("speed_x0.5", "motor speed limit 1.5 rad/s", (("motor_speed_scale", 0.5),)),
    ConstantReading("speed_x2", "motor speed limit 6 rad/s", (("motor_speed_scale", 2.0),)),
    ConstantReading("torque_x0.5", "torque limit 15 N m", (("motor_torque_scale", 0.5),)),
    ConstantReading("torque_x2", "torque limit 60 N m", (("motor_torque_scale", 2.0),)),
    ConstantReading("step_1/30", "control step 1/30 s (16 substeps)", (("control_dt", 1.0 / 30.0), ("substeps", 16))),
    ConstantReading("stiffness_x0.5", "contact stiffness 2500 N/m", (("contact_stiffness", 2500.0),)),
    ConstantReading("stiffness_x4", "contact stiffness 20000 N/m", (("contact_stiffness", 20000.0),)),
    ConstantReading("box_scaled", "box friction, limit mu f_n per axis", (("friction_model", "box"),)),
    ConstantReading("box_constant", f"box friction, constant mu x {STANDING_CORNER_LOAD:.2f} N "
            f"({SimConfig().friction * STANDING_CORNER_LOAD:.0f} N) per axis",
            (("friction_model", "box"), ("friction_reference_load", STANDING_CORNER_LOAD))),
)
READING_NAMES = tuple(r.name for r in READINGS)
CHAMPION = ASSETS_DIR / "champion.npz"  # evolved with other settings, but a controller that walks
CHAMPION_WORLDS = ("defaults", "box_scaled", "box_constant")
PAPER_BEST, PAPER_ZERO = 10.0, 0.5  # [m] claim 1


@dataclasses.dataclass(frozen=True)
class SensitivityConfig:
    seeds: int = 10  # seeds 0 .. seeds-1 per reading, >= 1
    population: int = 30
    generations: int = 20
    crossover: float = 0.2
    mutation: float = 0.1
    steps: int = 500  # control steps per evaluation
    watch_steps: int = 5000  # control steps of the robustness study
    readings: tuple[str, ...] = READING_NAMES

    def __post_init__(self):
        if self.seeds < 1:
            raise UsageError(f"seeds must be at least 1, got {self.seeds}")
        unknown = [name for name in self.readings if name not in READING_NAMES]
        if unknown or not self.readings:
            raise UsageError(f"unknown readings {unknown}; choose from {', '.join(READING_NAMES)}")


TINY = SensitivityConfig(seeds=2, population=6, generations=2, steps=20, watch_steps=300)
# what the study reads back from a cell.json (files.read_json's check)
CELL_SHAPE = {"seed": int, "best_distance": files.NUMBER, "zero_unit_distance": files.MAYBE_NUMBER,
              "wall_seconds": files.MAYBE_NUMBER}


def sensitivity_reading(name: str) -> ConstantReading:
    return READINGS[READING_NAMES.index(name)]


def _cell_dir(out: pathlib.Path, name: str, seed: int) -> pathlib.Path:
    return out / "cells" / name.replace("/", "_") / f"seed{seed:02d}"


def run_sensitivity_cell(study: SensitivityConfig, name: str, seed: int, threads: int) -> tuple[dict, object]:
    """One PDE run of a reading: its record and the population's genomes (sorted as the state)."""
    from sandbox.evolution.methods import pde
    from sandbox.evolution.evolve import EvolveConfig, evolve

    config = EvolveConfig(settings=pde.PDEConfig(population=study.population, crossover=study.crossover,
                                                 mutation=study.mutation), generations=study.generations, seed=seed,
                          steps=study.steps, threads=threads, sim=sensitivity_reading(name).sim())
    result = evolve(config)
    front = result.run["front"]
    zero = [m["distance"] for m in front if m["hidden_units"] == 0]
    best = int(np.argmax(result.state.distance))
    cell = {"reading": name, "seed": seed, "sim": result.run["config"]["sim"], "front": front,
            "best_distance": float(result.state.distance[best]), "best_hidden_units": int(result.state.X.hidden_units[best]),
            "zero_unit_distance": zero[0] if zero else None, "evaluations": result.run["evaluations"],
            "wall_seconds": result.run["wall_seconds"]}
    return cell, (result.state.X, best)


def _write_cell(directory: pathlib.Path, cell: dict, genome) -> None:
    from sandbox.genome import save_genome

    directory.parent.mkdir(parents=True, exist_ok=True)
    with files.atomic_dir(directory) as tmp:
        save_genome(tmp / "best.npz", genome[0], genome[1], sim=SimConfig.from_dict(cell["sim"]) if cell["sim"] else None)
        files.write_json(tmp / "cell.json", cell)


def paired_p(cells: list[dict], reference: list[dict]) -> float | None:
    """Two-sided Wilcoxon signed-rank p of the best distances against the reference reading's, seed
    by seed: a seed fixes the initial population whatever the physics, so the runs are paired."""
    from sandbox.studies.statistics import wilcoxon_paired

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


def claims(genome, sim: SimConfig, steps: int = 5000, threads: int = 2):
    """The robustness study of one genome in the world `sim` and what it says of claims 5 and 7,
    judged exactly as `sandbox paper` judges them (`sandbox.studies.paper.claims`, its measures and
    thresholds): (RobustnessResult, {measures, claim5, claim7})."""
    from sandbox.studies.paper.claims import claim_5, claim_7
    from sandbox.studies.paper.evidence import world_measures
    from sandbox.studies.robustness import robustness

    result = robustness(genome, steps=steps, base=sim, threads=threads)
    measures = world_measures({c.name: result.torso_path[k] for k, c in enumerate(result.conditions)})
    return result, {"measures": measures, "claim5": claim_5(measures), "claim7": claim_7(measures)}


def watch(out: pathlib.Path, study: SensitivityConfig, name: str, cell: dict, threads: int) -> dict:
    """`claims` of a reading's median-seed controller; the robustness files go to DIR/watch/NAME."""
    from sandbox.studies.robustness import write_results

    sim = sensitivity_reading(name).sim()
    genome = load_genome(_cell_dir(out, name, cell["seed"]) / "best.npz")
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
                directory = _cell_dir(out, name, seed)
                if not (directory / "cell.json").exists():
                    cell, genome = run_sensitivity_cell(study, name, seed, threads)
                    _write_cell(directory, cell, genome)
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


def sensitivity_markdown(summary: dict) -> str:
    from sandbox.studies.sensitivity_report import render_sensitivity_report

    return render_sensitivity_report(summary)


class _SensitivityParser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as for every other bad input
        raise UsageError(message)


def main(argv: list[str] | None = None) -> int:
    parser = _SensitivityParser(prog="python -m sandbox.studies.sensitivity", description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, metavar="DIR", help="the study's directory (resumed if it holds one)")
    parser.add_argument("--seeds", type=int, default=None, help="seeds per reading (default 10; --tiny: 2)")
    add_threads_argument(parser, 2)
    parser.add_argument("--readings", default=None, help=f"comma-separated subset of {','.join(READING_NAMES)}")
    parser.add_argument("--tiny", action="store_true", help="population 6, 2 generations, 20 steps: a smoke test")
    try:
        args = parser.parse_args(argv)
        study = TINY if args.tiny else SensitivityConfig()
        changes = {}
        if args.seeds is not None:
            changes["seeds"] = args.seeds
        if args.readings is not None:
            changes["readings"] = tuple(n.strip() for n in args.readings.split(",") if n.strip())
        study = dataclasses.replace(study, **changes)  # checked by SensitivityConfig
        summary = run_sensitivity_study(args.out, study, args.threads, log=lambda line: print(line, file=sys.stderr, flush=True))
    except UsageError as exc:
        print(f"sensitivity: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sensitivity: interrupted; run the same command again to resume", file=sys.stderr)
        return 130
    print(f"wrote {pathlib.Path(args.out) / 'sensitivity.md'} ({summary['wall_seconds']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
