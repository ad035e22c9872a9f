"""The readings that decide between a push and a gait: every open reading of the paper, alone and
in the combinations that help, evolved at the paper's settings and judged by sustained motion.

A `Reading` is a named set of settings (SimConfig changes and PDE-method changes) with a one-line
justification and what the paper's text says of it (`TEXT`; the table and the decision rule in
docs/paper-choices.md). For each reading and seed: one PDE run at the paper's settings (population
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

TEXT = {  # what the paper's text says of a reading (docs/paper-choices.md, decision rule 1)
    "original": "the sandbox's original reading",
    "allowed": "the text allows it (says nothing against it)",
    "adds": "the text has no such thing (eqs 1-8 list no such weights): a setting, never a default",
    "excluded": "the text excludes it: measured for comparison only",
    "beyond": "beyond the paper: for comparing reactive and rhythmic controllers",
}


@dataclasses.dataclass(frozen=True)
class Reading:
    name: str  # also its directory name
    why: str  # the one-line justification
    text: str  # a key of TEXT
    sim: tuple[tuple[str, object], ...] = ()  # SimConfig fields and their values
    method: tuple[tuple[str, object], ...] = ()  # PDE settings (option keys) and their values
    baseline: str = "original"  # the reading its paired p is taken against

    def record(self) -> dict:
        return {"sim": [list(c) for c in self.sim], "method": [list(c) for c in self.method],
                "text": self.text, "baseline": self.baseline}


SEARCH = (("crossover", 0.5), ("mutation", 0.2))  # the champion's rates, inside the paper's band
FORCE, TANH, DIRECT = ("touch", "force"), ("hidden_activation", "tanh"), ("connectivity", "direct")
CLOCK, CLOCK_INPUTS = ("clock_frequency", 1.0), ("clock_inputs", "on")  # the clock's signal and its weights
READINGS = (
    Reading("original", "the original readings: binary touch, logistic hidden units, layered network", "original"),
    Reading("search_cr0.5_mr0.2", "CR 0.5, MR 0.2: another point of the paper's high-quality band", "allowed",
            method=SEARCH),
    Reading("touch_force", "touch reads the foot's normal force over a quarter of the standing weight", "allowed",
            sim=(FORCE,)),
    Reading("tanh", "hidden units tanh: no activation is named", "allowed", sim=(TANH,)),
    Reading("direct", "input-to-output weights (the authors' later thesis)", "adds", method=(DIRECT,)),
    Reading("angle_unit", "joint angles scaled to [-1, 1] over their range: a sensor's units are free",
            "allowed", sim=(("angle_encoding", "unit"),)),
    Reading("orient_front_back", "front and back legs mirrored, as a real quadruped's", "allowed",
            sim=(("joint_orientation", "front_back"),)),
    Reading("orient_left_right", "left and right legs mirrored", "allowed", sim=(("joint_orientation", "left_right"),)),
    Reading("orient_both", "front-back and left-right mirrored", "allowed", sim=(("joint_orientation", "both"),)),
    Reading("delay_5", "sensors lag 5 control steps (83 ms): a lag can make a loop oscillate", "allowed",
            sim=(("sensor_delay", 5),)),
    Reading("limit_bounce", "joint limits without damping: restitution at the stops", "allowed",
            sim=(("limit_damping", 0.0),)),
    Reading("torque_5nm", "torque limit 5 N m instead of 30: a servo sized to the 5 kg body", "allowed",
            sim=(("motor_torque_scale", 1.0 / 6.0),)),
    Reading("step_1/30", "one timestep 1/30 s (16 substeps): the timestep's length is not given", "allowed",
            sim=(("control_dt", 1.0 / 30.0), ("substeps", 16))),
    Reading("init_scale_3", "initial weights N(0, 3^2): the text says N(0, 1)", "excluded",
            method=(("init_scale", 3.0),)),
    Reading("clock_1hz", "a 1 Hz sine and cosine input to the hidden units (a CPG's clock)", "beyond",
            sim=(CLOCK,), method=(CLOCK_INPUTS,)),
    Reading("force_tanh", "force touch with tanh hidden units: both allowed", "allowed", sim=(FORCE, TANH)),
    Reading("force_tanh_cr0.5_mr0.2", "force touch, tanh, at CR 0.5, MR 0.2", "allowed", sim=(FORCE, TANH),
            method=SEARCH, baseline="search_cr0.5_mr0.2"),
    Reading("force_direct", "force touch with input-to-output weights", "adds", sim=(FORCE,), method=(DIRECT,)),
    Reading("force_direct_tanh", "force touch, tanh, input-to-output weights", "adds", sim=(FORCE, TANH),
            method=(DIRECT,)),
    Reading("direct_tanh", "tanh with input-to-output weights", "adds", sim=(TANH,), method=(DIRECT,)),
    Reading("clock_direct", "the 1 Hz clock with input-to-output weights", "beyond",
            sim=(CLOCK,), method=(DIRECT, CLOCK_INPUTS)),
)
READING_NAMES = tuple(r.name for r in READINGS)
CHOICE_SEEDS, CONFIRM_FIRST, CONFIRM_SEEDS = 10, 10, 20  # seeds 0-9 choose, 10-29 confirm


def reading(name: str) -> Reading:
    if name not in READING_NAMES:
        raise UsageError(f"unknown reading {name!r}; choose from {', '.join(READING_NAMES)}")
    return READINGS[READING_NAMES.index(name)]


SEARCH_KEYS = ("crossover", "mutation")  # what changes the search, not the initial distribution


def screen_source(r: Reading) -> Reading:
    """The first reading with the same initial distribution and physics as `r`: the one whose
    screen `r` shares (the rates decide nothing before the first generation)."""
    def start(x: Reading):
        return x.sim, tuple(c for c in x.method if c[0] not in SEARCH_KEYS)
    return next(x for x in READINGS if start(x) == start(r))


def missing_settings(r: Reading) -> list[str]:
    """The settings a reading needs that this sandbox does not have (so the study cannot run it)."""
    from sandbox.evolution.methods.pde import PDE
    from sandbox.evolution.methods.settings import options

    sim_fields = {f.name for f in dataclasses.fields(SimConfig)}
    return ([k for k, _ in r.sim if k not in sim_fields] +
            [k for k, _ in r.method if k not in options(PDE.Config)])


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
    from sandbox.studies.readings_report import markdown, summarize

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
