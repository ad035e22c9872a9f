"""PDE's quality against random search, and a run's speed (a benchmark, not a timed test).

    .venv/bin/sandbox benchmark evolve-vs-random --seeds 10 --threads 2 --out DIR

evolve-vs-random: for each seed, one `sandbox evolve` run with the paper's settings (population
30, 20 generations, CR 0.2, MR 0.1, 500 steps; see `sandbox.evolution.evolve` on how generations count),
then random search: genomes drawn from the paper's initial distribution (`Genomes.random`:
weights N(0, 1), each rho_h = 1 with probability 0.5) from a stream of its own, best distance
kept. Random search gets exactly as many simulations as that seed's run used (`run.json`'s
`evaluations`, about 500) and, as a second figure, a fixed 600; both come from one
batch of max(600, N) genomes, whose rows are independent draws, so its first N are a sample of N.

Reported per seed: the best front distance, both random-search bests, the run's wall time split
into simulation (time inside the evaluator) and the rest (PDE bookkeeping, Python), and the time
to write the run directory. A warm-up batch first loads (or compiles) the kernels, so no run pays
for that. DIR gets `benchmark.json` (settings, per-seed rows, summaries) and `runs/seed-NN/`.
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
import time

import numpy as np

from sandbox import files
from sandbox.evolution.driver import Evaluator, run
from sandbox.evolution.evolve import evolve, simulator_evaluator
from sandbox.evolution.methods import RandomSearch
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.random_search import RANDOM_SEARCH_KEY
from sandbox.evolution.methods.settings import config_dict
from sandbox.evolution.termination import MaxGenerations
from sandbox.genome import Genomes
from sandbox.sim.rollout import evaluate_genomes
from sandbox.studies.benchmarks.report import five_number_summary, row_line

RANDOM_COUNT = 600  # a fixed budget, above any paper-settings run's ~500 simulations


def random_search(seed: int, count: int, steps: int, sim, threads: int, hidden_max: int = 15) -> np.ndarray:
    """Distances [m] (count,) of `count` genomes from the paper's initial distribution (0 if invalid):
    one generation of the random-search method (`sandbox.evolution.methods.random_search`), in draw order."""
    final = run(RandomSearch(count, hidden_max, seed), Evaluator(steps=steps, sim=sim, threads=threads),
                MaxGenerations(1), seed)
    return np.array(final.method_state.distances)


class TimedEvaluator:
    """Wraps an evaluator and adds up the wall time spent inside it."""

    def __init__(self, evaluate):
        self.evaluate, self.seconds = evaluate, 0.0

    def __call__(self, X):
        start = time.perf_counter()
        try:
            return self.evaluate(X)
        finally:
            self.seconds += time.perf_counter() - start


class TimedPDE(PDE):
    """PDE that adds up the wall time of its own ask and tell: the algorithm's bookkeeping."""

    seconds = 0.0

    def ask(self, rng, state):
        start = time.perf_counter()
        try:
            return super().ask(rng, state)
        finally:
            self.seconds += time.perf_counter() - start

    def tell(self, rng, state, X, scores, evaluator):
        start = time.perf_counter()
        try:
            return super().tell(rng, state, X, scores, evaluator)
        finally:
            self.seconds += time.perf_counter() - start


def one_seed(config, seed: int, out_dir: pathlib.Path, random_count: int) -> dict:
    """One PDE run and its random-search baselines; a row of the per-seed table."""
    config = dataclasses.replace(config, seed=seed)
    evaluator = TimedEvaluator(simulator_evaluator(config)[0])
    method = TimedPDE(config.settings)
    start, cpu = time.perf_counter(), time.process_time()
    result = evolve(config, evaluator, out_dir=out_dir, method=method)
    total, cpu = time.perf_counter() - start, time.process_time() - cpu
    run = result.run
    sims = run["evaluations"]
    start = time.perf_counter()
    random = random_search(seed, max(random_count, sims), config.steps, config.sim, config.threads,
                           config.settings.hidden_max)
    return {
        "seed": seed,
        "simulations": sims,
        "pde_best": max(m["distance"] for m in run["front"]),
        "front_size": len(run["front"]),
        "hypervolume": run["history"][-1]["hypervolume"],
        "random_same_best": float(random[:sims].max()),
        f"random_{random_count}_best": float(random[:random_count].max()),
        "run_seconds": run["wall_seconds"],
        "simulation_seconds": evaluator.seconds,
        "bookkeeping_seconds": method.seconds,  # PDE's ask and tell; the rest of run_seconds is the driver's
        "write_seconds": total - run["wall_seconds"],
        "cpu_seconds": cpu,  # of this process, all threads, the writing included: less load-sensitive
        "random_seconds": time.perf_counter() - start,
    }


def evolve_vs_random(config, seeds: list[int], out_dir: pathlib.Path, random_count: int = RANDOM_COUNT,
                     log=None) -> dict:
    """Every seed's row (`one_seed`, each run into DIR/runs/seed-NN), their summaries and the
    machine's record: benchmark.json's content."""
    source = files.source_state()  # before the runs: the code they ran
    start = time.perf_counter()  # the warm-up: kernels loaded or compiled once, outside every run
    evaluate_genomes(Genomes.random(np.random.default_rng(0), config.settings.population), steps=config.steps,
                     sim=config.sim, threads=config.threads)
    warmup = time.perf_counter() - start
    rows = []
    for seed in seeds:
        rows.append(one_seed(config, seed, out_dir / "runs" / f"seed-{seed:02d}", random_count))
        if log is not None:
            log(row_line(rows[-1], random_count))
    columns = ("pde_best", "random_same_best", f"random_{random_count}_best", "simulations", "run_seconds",
               "simulation_seconds", "bookkeeping_seconds", "cpu_seconds")
    return {
        "settings": {"pde": {**config_dict(config.settings), "generations": config.generations}, "steps": config.steps,
                     "threads": config.threads, "sim": config.sim.to_dict(), "seeds": seeds,
                     "random_count": random_count, "random_search_key": RANDOM_SEARCH_KEY},
        "rows": rows,
        "summary": {name: five_number_summary([r[name] for r in rows]) for name in columns},
        "pde_beats_random_same": sum(r["pde_best"] > r["random_same_best"] for r in rows),
        f"pde_beats_random_{random_count}": sum(r["pde_best"] > r[f"random_{random_count}_best"] for r in rows),
        "warmup_seconds": warmup,
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,  # others' CPU use
        "source": source,
        "source_changed_during_run": files.source_state() != source,  # someone edited the code meanwhile
        "versions": files.versions(),
    }
