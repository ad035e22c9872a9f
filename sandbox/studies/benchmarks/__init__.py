"""Benchmarks, not timed tests: PDE's quality against random search at the same budget
(`sandbox benchmark evolve-vs-random`), and the simulator's throughput (`sandbox bench`).

    evolve_vs_random.py  per seed, a paper-settings PDE run and random search with as many simulations
    report.py            its per-seed lines and summaries
    throughput.py        creature-seconds per second, a generation in many worlds, against MuJoCo

The sweep's own benchmarks (cores split, overhead per cell, the paper grid) are
`sandbox.studies.sweep.benchmark`'s.
"""

from sandbox.studies.benchmarks.evolve_vs_random import (RANDOM_COUNT, TimedEvaluator, TimedPDE, evolve_vs_random,
                                                         one_seed, random_search)
from sandbox.studies.benchmarks.report import benchmark_markdown, five_number_summary, header, row_line
from sandbox.studies.benchmarks.throughput import bench_against_mujoco, bench_forward, bench_worlds

__all__ = ["RANDOM_COUNT", "TimedEvaluator", "TimedPDE", "bench_against_mujoco", "bench_forward", "bench_worlds",
           "benchmark_markdown", "evolve_vs_random", "five_number_summary", "header", "one_seed", "random_search",
           "row_line"]
