"""Benchmarks of PDE's quality against random search and of a run's speed (benchmarks, not timed tests).

    .venv/bin/python -m sandbox.studies.benchmarks evolve-vs-random --seeds 10 --threads 2 --out DIR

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

import argparse
import dataclasses
import os
import pathlib
import sys
import time

import numpy as np

from sandbox import files
from sandbox.errors import UsageError
from sandbox.evolution.methods import pde
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.settings import config_dict
from sandbox.evolution.methods.random_search import RANDOM_SEARCH_KEY
from sandbox.options import add_threads_argument

RANDOM_COUNT = 600  # a fixed budget, above any paper-settings run's ~500 simulations


def random_search(seed: int, count: int, steps: int, sim, threads: int, hidden_max: int = 15) -> np.ndarray:
    """Distances [m] (count,) of `count` genomes from the paper's initial distribution (0 if invalid):
    one generation of the random-search method (`sandbox.evolution.methods.random_search`), in draw order."""
    from sandbox.evolution.driver import Evaluator, run
    from sandbox.evolution.methods import RandomSearch
    from sandbox.evolution.termination import MaxGenerations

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
    from sandbox.evolution.evolve import evolve, simulator_evaluator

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


def five_number_summary(values) -> dict:
    """Median, quartiles (numpy's linear interpolation), IQR, min and max."""
    q25, median, q75 = np.percentile(np.asarray(values, np.float64), [25, 50, 75])
    return {"median": float(median), "q25": float(q25), "q75": float(q75), "iqr": float(q75 - q25),
            "min": float(np.min(values)), "max": float(np.max(values))}


def evolve_vs_random(config, seeds: list[int], out_dir: pathlib.Path, random_count: int = RANDOM_COUNT,
                     log=None) -> dict:
    from sandbox.genome import Genomes
    from sandbox.sim.rollout import evaluate_genomes

    source = files.source_state()  # before the runs: the code they ran
    start = time.perf_counter()  # the warm-up: kernels loaded or compiled once, outside every run
    evaluate_genomes(Genomes.random(np.random.default_rng(0), config.settings.population), steps=config.steps,
                     sim=config.sim, threads=config.threads)
    warmup = time.perf_counter() - start
    rows = []
    for seed in seeds:
        rows.append(one_seed(config, seed, out_dir / "runs" / f"seed-{seed:02d}", random_count))
        if log is not None:
            log(_row_line(rows[-1], random_count))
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


def _row_line(row: dict, random_count: int) -> str:
    return (f"{row['seed']:4d}  {row['simulations']:5d}  {row['pde_best']:8.3f}  {row['random_same_best']:9.3f}  "
            f"{row[f'random_{random_count}_best']:8.3f}  {row['run_seconds']:7.2f}  {row['simulation_seconds']:7.2f}"
            f"  {row['bookkeeping_seconds']:7.3f}")


def header(random_count: int) -> str:
    return (f"seed   sims  PDE best  rand=sims  rand{random_count}   run s    sim s   other s\n"
            "----  -----  --------  ---------  -------  -------  -------  -------")


def benchmark_markdown(result: dict) -> str:
    """The summary lines printed after the per-seed table."""
    n, count = len(result["rows"]), result["settings"]["random_count"]
    lines = []
    for name, label in (("pde_best", "PDE best front distance"),
                        ("random_same_best", "random search, same simulations"),
                        (f"random_{count}_best", f"random search, {count} genomes"),
                        ("simulations", "simulations per run"),
                        ("run_seconds", "wall seconds per run"),
                        ("simulation_seconds", "  of which simulating"),
                        ("bookkeeping_seconds", "  of which PDE and Python"),
                        ("cpu_seconds", "CPU seconds per run (all threads)")):
        s = result["summary"][name]
        lines.append(f"{label:34s} median {s['median']:8.3f}  IQR {s['q25']:.3f}..{s['q75']:.3f} "
                     f"({s['iqr']:.3f})  range {s['min']:.3f}..{s['max']:.3f}")
    lines.append(f"PDE beats random search (same simulations) in {result['pde_beats_random_same']} of {n} seeds, "
                 f"random search ({count}) in {result[f'pde_beats_random_{count}']} of {n}")
    if result["source_changed_during_run"]:
        lines.append("WARNING: the sandbox sources changed during the benchmark; its figures mix versions")
    lines.append(f"warm-up (kernel load) {result['warmup_seconds']:.2f} s, not counted in any run")
    return "\n".join(lines)


def add_evolve_vs_random_arguments(parser: argparse.ArgumentParser) -> None:
    from sandbox.evolution.evolve import GENERATIONS

    d = pde.PDEConfig()
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--first-seed", type=int, default=0, help="start the seeds here (default 0)")
    parser.add_argument("--population", type=int, default=d.population, help=f"M (default {d.population}, the paper's)")
    parser.add_argument("--generations", type=int, default=GENERATIONS,
                        help=f"evaluated populations (default {GENERATIONS})")
    parser.add_argument("--crossover", type=float, default=d.crossover, help=f"CR (default {d.crossover})")
    parser.add_argument("--mutation", type=float, default=d.mutation, help=f"MR (default {d.mutation})")
    parser.add_argument("--steps", type=int, default=500, help="control steps per rollout (default 500)")
    parser.add_argument("--random-count", type=int, default=RANDOM_COUNT,
                        help="the second random-search budget (default 600)")
    add_threads_argument(parser, 2)
    parser.add_argument("--out", required=True, help="benchmark directory to create (new or empty)")


def run_evolve_vs_random(args: argparse.Namespace) -> int:
    from sandbox.sim.config import SimConfig
    from sandbox.evolution.evolve import EvolveConfig

    if args.seeds < 1 or args.first_seed < 0 or args.random_count < 1:
        raise UsageError("--seeds and --random-count must be >= 1 and --first-seed >= 0")
    out_dir = pathlib.Path(args.out)
    files.check_output_dir(out_dir)
    config = EvolveConfig(settings=pde.PDEConfig(population=args.population, crossover=args.crossover,
                                                 mutation=args.mutation), generations=args.generations,
                          steps=args.steps, threads=args.threads, sim=SimConfig())
    print(header(args.random_count), flush=True)
    result = evolve_vs_random(config, list(range(args.first_seed, args.first_seed + args.seeds)), out_dir,
                              args.random_count, log=lambda line: print(line, flush=True))
    files.write_json(out_dir / "benchmark.json", result)
    print(benchmark_markdown(result))
    print(f"wrote {out_dir / 'benchmark.json'}")
    return 0


BENCHMARKS = {"evolve-vs-random": (add_evolve_vs_random_arguments, run_evolve_vs_random,
                                   "PDE at the paper's settings vs random search, over seeds")}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sandbox.studies.benchmarks", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK", required=True)
    for name, (add, _, help_text) in BENCHMARKS.items():
        add(sub.add_parser(name, help=help_text, description=help_text))
    args = parser.parse_args(argv)
    try:
        return BENCHMARKS[args.benchmark][1](args)
    except UsageError as exc:
        print(f"sandbox.studies.benchmarks: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
