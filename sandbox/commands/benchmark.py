"""`sandbox benchmark NAME`: benchmarks of evolution and of sweeps, not timed tests (`sandbox bench`
times the simulator itself).

    sandbox benchmark evolve-vs-random --seeds 10 --threads 2 --out bench/   # PDE against random search
    sandbox benchmark sweep-split --cells 16 --rounds 2                      # runs x threads on the cores
    sandbox benchmark sweep-overhead --cells 480                             # a cell's cost but its run's
    sandbox benchmark sweep-paper --engine local                             # the paper grid's wall time
    sandbox benchmark sweep-engines --cells 48 --rounds 2                    # local processes against Ray

evolve-vs-random is `sandbox.studies.benchmarks.evolve_vs_random`; the sweep's benchmarks are
`sandbox.studies.sweep.benchmark`'s and print one JSON object each.
"""

from __future__ import annotations

import argparse
import pathlib
import tempfile

from sandbox import files
from sandbox.errors import UsageError
from sandbox.evolution.evolve import GENERATIONS, EvolveConfig
from sandbox.evolution.methods import pde
from sandbox.options import add_threads_argument
from sandbox.sim.config import SimConfig
from sandbox.studies.benchmarks import RANDOM_COUNT, benchmark_markdown, evolve_vs_random, header

EVOLVE_VS_RANDOM = "PDE at the paper's settings against random search with as many simulations, over seeds"
SWEEP = {  # command name: (sandbox.studies.sweep.benchmark.BENCHMARKS key, what it measures)
    "sweep-split": ("split", "a sweep's wall time for every split of the cores into runs x simulator threads"),
    "sweep-overhead": ("overhead", "a sweep cell's cost but its run's: start-up, transfer, cell directory, table"),
    "sweep-paper": ("paper", "the paper grid's 480 runs, timed"),
    "sweep-engines": ("engines", "the same cells on local processes and on Ray, alternating (starts Ray)"),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK", required=True)
    add_evolve_vs_random_arguments(sub.add_parser("evolve-vs-random", help=EVOLVE_VS_RANDOM,
                                                  description=EVOLVE_VS_RANDOM))
    for name, (_, text) in SWEEP.items():
        add_sweep_arguments(sub.add_parser(name, help=text, description=text))


def add_evolve_vs_random_arguments(parser: argparse.ArgumentParser) -> None:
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
                        help=f"the second random-search budget (default {RANDOM_COUNT})")
    add_threads_argument(parser, 2)
    parser.add_argument("--out", required=True, help="benchmark directory to create (new or empty)")


def add_sweep_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--cells", type=int, default=16, help="cells of the paper grid timed (default 16)")
    parser.add_argument("--rounds", type=int, default=2, help="rounds of interleaved candidates (default 2)")
    parser.add_argument("--engine", choices=("local", "ray"), default="local", help="sweep-paper's engine")
    parser.add_argument("--workers", type=int, default=None, help="sweep-paper's runs at once (default: cores / threads)")
    add_threads_argument(parser, 1)
    parser.add_argument("--work", type=pathlib.Path, default=pathlib.Path(tempfile.gettempdir()),
                        help="where the timed sweeps are written and removed (default: the temporary directory)")


def run(args: argparse.Namespace) -> int:
    if args.benchmark == "evolve-vs-random":
        return run_evolve_vs_random(args)
    from sandbox.studies.sweep.benchmark import BENCHMARKS  # the sweep package, when a sweep benchmark runs

    args.work.mkdir(parents=True, exist_ok=True)
    print(files.to_json(BENCHMARKS[SWEEP[args.benchmark][0]](args)))
    return 0


def run_evolve_vs_random(args: argparse.Namespace) -> int:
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
