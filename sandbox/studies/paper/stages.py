"""The simulations `sandbox paper` needs, each stage a directory under DIR, skipped when it exists.

DIR/sweep/                 the parameter study (`sandbox.studies.sweep`, resumable cell by cell), unless
                           an existing sweep directory is given
DIR/seeds/                 `seeds` runs at the paper's settings, a sweep of one cell per seed
DIR/typical/               the typical run's front members, one per size, simulated `long_steps`:
                           typical.json (the rule and the pool it took the median of, every seed's
                           best distance and its best member's gait verdict, the members, and
                           `front_motion`: every front member's 5000-step re-simulation,
                           `sandbox.sim.motion`) and records.npz (torso paths, joint angles, touch
                           sensors)
DIR/champion/              the same for the shipped champion
DIR/robustness/<subject>/  the robustness study of the typical run's best member and of the
                           champion: robustness.json (rows, worlds) and paths.npz (torso paths)
Every stage but the two sweeps (which resume by their cells) is built in a temporary sibling and
renamed when complete (`sandbox.files.atomic_dir`), so a kill loses only the stage in flight. The
stages store simulation output only; every measure and verdict is computed from them by the report.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import time

import numpy as np

from sandbox.errors import UsageError
from sandbox.files import atomic_dir, read_json, write_json


def relative(path, out_dir) -> str:
    """`path` as the report writes it: relative to DIR, so that a report names no directory of the
    machine it was made on and still points at its files when DIR and its neighbours move."""
    return os.path.relpath(pathlib.Path(path).resolve(), pathlib.Path(out_dir).resolve())


def check_sweep(sweep_dir) -> dict:
    """An existing sweep directory with a table; returns its sweep.json."""
    from sandbox.studies.sweep.driver import check_sweep_dir

    sweep_dir = pathlib.Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise UsageError(f"sweep {sweep_dir} is not a directory")
    stored = check_sweep_dir(sweep_dir, None)
    if not (sweep_dir / "sweep.csv").is_file():
        raise UsageError(f"sweep {sweep_dir} has no sweep.csv yet; run `sandbox sweep --report {sweep_dir}`")
    from sandbox.studies.sweep.report import load_table

    if len(load_table(sweep_dir)) == 0:
        raise UsageError(f"sweep {sweep_dir} has no finished run yet")
    return stored


def sweep_table(config, out_dir: pathlib.Path, engine, sweep_dir, progress: bool):
    """The parameter study's table (a DataFrame) and where it came from: an existing sweep (read,
    never written) or DIR/sweep, run now (resuming the cells already there)."""
    from sandbox.studies.sweep import parse_grid, run_sweep
    from sandbox.studies.sweep.report import load_table

    if sweep_dir is not None:
        stored = check_sweep(sweep_dir)
        df = load_table(sweep_dir)
        return df, {"dir": relative(sweep_dir, out_dir), "reused": True, "cells": stored.get("cells"), "finished": len(df),
                    "failed": 0}
    summary = run_sweep(parse_grid(config.sweep_grid, "the paper's sweep grid"), out_dir / "sweep", engine,
                        progress=progress)
    return load_table(out_dir / "sweep"), {"dir": "sweep", "reused": False, "cells": summary["cells"],
                                            "finished": summary["finished"], "failed": summary["failed"]}


def check_fits(config, engine, sweep_dir) -> None:
    """The runs at the paper's settings, and the sweep unless an existing one is given, fit in memory
    `engine.workers` at a time (`sandbox.studies.sweep.driver.check_grid_fits`)."""
    from sandbox.studies.sweep import parse_grid
    from sandbox.studies.sweep.driver import check_grid_fits

    check_grid_fits(seeds_grid(config), engine.workers)
    if sweep_dir is None:
        check_grid_fits(parse_grid(config.sweep_grid, "the paper's sweep grid"), engine.workers)


def seeds_grid(config):
    """The runs at the paper's settings as a grid: one cell per seed, named seed=K."""
    from sandbox.studies.sweep import grid_from_dict

    pde = config.pde
    settings = {"population": [pde.population], "generations": [config.generations], "crossover": [pde.crossover],
                "mutation": [pde.mutation], "hidden_max": [pde.hidden_max]}
    return grid_from_dict({"seeds": config.seeds, "grid": {**settings, "steps": [config.steps]}})


def seed_runs(config, out_dir: pathlib.Path, engine, progress: bool) -> dict[int, dict]:
    """seed -> run.json of that seed's run (DIR/seeds/runs/seed=K)."""
    from sandbox.studies.sweep import run_sweep

    summary = run_sweep(seeds_grid(config), out_dir / "seeds", engine, progress=progress, report=False)
    if summary["failed"]:
        raise UsageError(f"{summary['failed']} runs at the paper's settings failed (see {out_dir}/seeds/failures/); "
                         f"run the command again to retry them")
    from sandbox.evolution.evolve import RUN_SHAPE

    return {seed: read_json(run_dir(out_dir, seed) / "run.json", "run file", RUN_SHAPE) for seed in range(config.seeds)}


def run_dir(out_dir: pathlib.Path, seed: int) -> pathlib.Path:
    return out_dir / "seeds" / "runs" / f"seed={seed}"


_MEDIAN = ("the one whose best distance at the runs' episode length is the median (the lower middle one for an "
           "even count), the smaller seed on a tie")
TYPICAL_RULES = {
    "walker": "among the seeds whose best member walks by the gait criterion over steps 1000-5000 of a 5000-step "
              "re-simulation (sandbox.sim.gait); if none walks, among those whose best member still moves over "
              "steps 4000-5000 (sandbox.sim.motion); if none moves, among all seeds: " + _MEDIAN,
    "moving": "among the seeds whose best member still moves over steps 4000-5000 of a 5000-step re-simulation "
              "(sandbox.sim.motion; all seeds if none does), " + _MEDIAN,
    "median": "among all seeds, " + _MEDIAN,
}


def typical_pool(runs: dict[int, dict], rule: str, still_moving: dict[int, bool] | None = None,
                 walks: dict[int, bool] | None = None) -> tuple[list[int], str]:
    """The seeds `TYPICAL_RULES[rule]` takes the median of, and what they share ("walks", "still
    moving" or "all"): the first non-empty of the walkers ("walker" only), the still moving ("walker",
    "moving"), all seeds. `still_moving` and `walks`: seed -> that of its best member."""
    if rule == "walker" and any(walks[s] for s in runs):
        return [s for s in runs if walks[s]], "walks"
    if rule in ("walker", "moving") and any(still_moving[s] for s in runs):
        return [s for s in runs if still_moving[s]], "still moving"
    if rule not in TYPICAL_RULES:
        raise ValueError(f"unknown typical-run rule {rule!r}")
    return list(runs), "all"


def typical_seed(runs: dict[int, dict], rule: str = "median", still_moving: dict[int, bool] | None = None,
                 walks: dict[int, bool] | None = None) -> int:
    """The seed `TYPICAL_RULES[rule]` names: the lower median so that it is a run that happened."""
    pool, _ = typical_pool(runs, rule, still_moving, walks)
    ranked = sorted(pool, key=lambda s: (runs[s]["history"][-1]["best_distance"], s))
    return ranked[(len(ranked) - 1) // 2]


def best_members_gait(out_dir: pathlib.Path, runs: dict[int, dict], threads: int) -> dict[int, dict]:
    """Every seed's farthest front member judged by the gait criterion: run.json's verdict where the
    run recorded one (a sweep cell judges its best), else re-simulated and judged here."""
    from sandbox.genome import Genomes, load_genome
    from sandbox.sim.gait import judge, measure_gaits

    best = {s: max(runs[s]["front"], key=lambda m: m["distance"]) for s in sorted(runs)}
    found = {s: {"walks": bool(m["walks"]), "gait_fails": list(m.get("gait_fails", []))}
             for s, m in best.items() if "walks" in m}
    missing = [s for s in best if s not in found]
    if missing:
        genomes = Genomes.concatenate([load_genome(run_dir(out_dir, s) / best[s]["genome"]) for s in missing])
        for s, gait in zip(missing, measure_gaits(genomes, threads=threads)):
            verdict = judge(gait)
            found[s] = {"walks": verdict.walks, "gait_fails": [p.name for p in verdict.parts if not p.passed]}
    return {s: {"id": best[s]["id"], **found[s]} for s in sorted(found)}


def best_members_motion(out_dir: pathlib.Path, runs: dict[int, dict], threads: int) -> dict[int, dict]:
    """Every seed's farthest front member re-simulated for 5000 steps (one batch): is it still moving?"""
    from sandbox.genome import Genomes, load_genome
    from sandbox.sim.motion import measure_motion

    seeds = sorted(runs)
    best = {s: max(runs[s]["front"], key=lambda m: m["distance"]) for s in seeds}
    motion = measure_motion(Genomes.concatenate([load_genome(run_dir(out_dir, s) / best[s]["genome"]) for s in seeds]),
                            threads=threads)
    return {s: {"id": best[s]["id"], **motion.member(k)} for k, s in enumerate(seeds)}


def one_per_size(front: list[dict]) -> list[dict]:
    """The farthest member of each hidden-unit count (run.json's front is sorted that way)."""
    seen, members = set(), []
    for member in front:
        if member["hidden_units"] not in seen:
            seen.add(member["hidden_units"])
            members.append(member)
    return members


def simulate(genomes, steps: int, threads: int) -> dict:
    """Every genome alone in the paper's world for `steps`, as the worlds of one recorded batch
    (bitwise each one's own rollout): distance and the records the analyses need."""
    from sandbox.sim.config import SimConfig
    from sandbox.sim.simulator import Controller, Simulator

    simulator = Simulator(SimConfig(), world_count=len(genomes), steps=steps, record=True)
    batch = simulator.run(Controller.network(genomes), threads=threads)
    rec = batch.record
    return {"distance": batch.distance, "valid": batch.valid, "torso_path": rec["body_pos"][:, :, 0],
            "joint_angle": rec["joint_angle"], "touch": rec["touch"], "t": rec["t"]}


def _save_records(path: pathlib.Path, records: dict) -> None:
    np.savez(path, **{k: records[k] for k in ("torso_path", "joint_angle", "touch", "t")})


def load_records(path: pathlib.Path) -> dict:
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def typical_stage(config, out_dir: pathlib.Path, runs: dict[int, dict], threads: int) -> pathlib.Path:
    """DIR/typical: the typical run's members (one per size) over `long_steps`."""
    from sandbox.genome import Genomes, load_genome

    stage = out_dir / "typical"
    if stage.is_dir():
        return stage
    start = time.perf_counter()
    best_motion = best_members_motion(out_dir, runs, threads) if config.typical in ("walker", "moving") else None
    best_gait = best_members_gait(out_dir, runs, threads) if config.typical == "walker" else None
    moving = best_motion and {s: m["still_moving"] for s, m in best_motion.items()}
    walks = best_gait and {s: m["walks"] for s, m in best_gait.items()}
    _, pool = typical_pool(runs, config.typical, moving, walks)
    seed = typical_seed(runs, config.typical, moving, walks)
    members = one_per_size(runs[seed]["front"])
    genomes = Genomes.concatenate([load_genome(run_dir(out_dir, seed) / m["genome"]) for m in members])
    records = simulate(genomes, config.long_steps, threads)
    front_motion = _front_motion(out_dir, seed, runs[seed]["front"], threads)
    with atomic_dir(stage) as tmp:
        _save_records(tmp / "records.npz", records)
        write_json(tmp / "typical.json", {
            "rule": TYPICAL_RULES[config.typical], "typical": config.typical, "seed": seed, "pool": pool,
            **({"best_motion": {str(s): m for s, m in best_motion.items()}} if best_motion else {}),
            **({"best_gait": {str(s): m for s, m in best_gait.items()}} if best_gait else {}),
            "run": relative(run_dir(out_dir, seed), out_dir),
            "best_distances": {str(s): runs[s]["history"][-1]["best_distance"] for s in sorted(runs)},
            "members": [{**m, f"distance_{config.long_steps}": float(d), "valid": bool(v)}
                        for m, d, v in zip(members, records["distance"], records["valid"])],
            "steps": config.long_steps, "front_motion": front_motion, "seconds": time.perf_counter() - start})
    return stage


def _front_motion(out_dir: pathlib.Path, seed: int, front: list[dict], threads: int) -> list[dict]:
    """Every front member of the typical run, re-simulated for 5000 steps: is it still moving, and
    does it walk by the gait criterion?"""
    from sandbox.genome import Genomes, load_genome
    from sandbox.sim.gait import judge, measure_gaits
    from sandbox.sim.motion import measure_motion

    genomes = Genomes.concatenate([load_genome(run_dir(out_dir, seed) / m["genome"]) for m in front])
    motion = measure_motion(genomes, threads=threads)
    verdicts = [judge(gait) for gait in measure_gaits(genomes, threads=threads)]
    return [{"id": m["id"], "hidden_units": m["hidden_units"], "distance": m["distance"], **motion.member(k),
             "walks": verdicts[k].walks, "gait_fails": [p.name for p in verdicts[k].parts if not p.passed]}
            for k, m in enumerate(front)]


def champion_stage(config, out_dir: pathlib.Path, threads: int) -> pathlib.Path:
    """DIR/champion: the shipped champion over `long_steps`."""
    from sandbox.genome import load_genome

    stage = out_dir / "champion"
    if stage.is_dir():
        return stage
    start = time.perf_counter()
    genome = load_genome(config.champion_path())
    records = simulate(genome, config.long_steps, threads)
    with atomic_dir(stage) as tmp:
        _save_records(tmp / "records.npz", records)
        write_json(tmp / "champion.json", {
            "genome": config.champion, "genome_sha256": _sha256(config.champion_path()),
            "hidden_units": int(genome.hidden_units[0]), f"distance_{config.long_steps}": float(records["distance"][0]),
            "steps": config.long_steps, "seconds": time.perf_counter() - start})
    return stage


def robustness_stage(subject: str, genome_path, config, out_dir: pathlib.Path, threads: int,
                     name: str | None = None) -> pathlib.Path:
    """DIR/robustness/<subject>: the paper's 14 conditions and the unchanged world, `long_steps` each.
    The genome is recorded as `name` (the champion as configured) or else relative to DIR."""
    from sandbox.genome import load_genome
    from sandbox.studies.robustness import PAPER_CONDITIONS, robustness

    stage = out_dir / "robustness" / subject
    if stage.is_dir():
        return stage
    start = time.perf_counter()
    result = robustness(load_genome(genome_path), steps=config.long_steps, conditions=PAPER_CONDITIONS,
                        threads=threads)
    with atomic_dir(stage) as tmp:
        np.savez(tmp / "paths.npz", torso_path=result.torso_path,
                 conditions=np.array([c.name for c in result.conditions]))
        write_json(tmp / "robustness.json", {
            "genome": name or relative(genome_path, out_dir), "genome_sha256": _sha256(genome_path), "steps": result.steps,
            "rows": result.rows, "worlds": {c.name: cfg.to_dict() for c, cfg in zip(result.conditions, result.configs)},
            "seconds": time.perf_counter() - start})
    return stage


def _sha256(path) -> str:
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()
