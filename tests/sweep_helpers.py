"""Shared by the sweep tests: tiny grids, and module-level task functions that spawned workers can
import (a test's own functions would drag pytest's fixtures along)."""

import os
import pathlib

import numpy as np
import pandas as pd

from sandbox.studies.sweep.cells import PLACEMENT, run_sweep_cell

TINY_TOML = """\
seeds = 2
[grid]
budget = [{population = 4, generations = 2}, {population = 5, generations = 3}]
crossover = [0, 0.5]
mutation = [0, 1]
steps = [20]
[[exclude]]
crossover = 0
mutation = 0
"""  # 2 x 3 x 2 = 12 cells


def write_grid(directory: pathlib.Path, text: str = TINY_TOML) -> pathlib.Path:
    path = directory / "grid.toml"
    path.write_text(text)
    return path


def results_table(out_dir) -> pd.DataFrame:
    """sweep.csv without the columns that say where and how fast a cell ran."""
    return pd.read_csv(pathlib.Path(out_dir) / "sweep.csv", keep_default_na=False).drop(columns=list(PLACEMENT))


def square(x):
    return x * x


def raise_on_three(x):
    if x == 3:
        raise RuntimeError("planted failure")
    return x


def die_on_three(x):
    if x == 3:
        os._exit(7)  # the worker process vanishes mid-task
    return x


def cell_failing_for_seed_1(cell, threads):
    if cell.seed == 1:
        raise RuntimeError(f"planted failure in {cell.name}")
    return run_sweep_cell(cell, threads)


RATES = (0.0, 0.1, 0.2, 0.5, 1.0)  # the paper's crossover and mutation rates


def synthetic_table(quality, spread, seeds: int = 10, rng_seed: int = 0) -> pd.DataFrame:
    """The paper grid's layout with quality(population, cr, mr) and spread(cr, mr) plus seeded noise."""
    rng = np.random.default_rng(rng_seed)
    rows = [{"population": p, "generations": 600 // p, "crossover": cr, "mutation": mr, "seed": s,
             "steps": 500, "quality": quality(p, cr, mr) + rng.normal(0, 0.1),
             "spread": max(1, round(spread(cr, mr) + rng.normal(0, 0.5)))}
            for p in (20, 30) for cr in RATES for mr in RATES if (cr, mr) != (0, 0) for s in range(seeds)]
    return pd.DataFrame(rows)


def paper_like_quality(p, cr, mr):
    return 3.0 - 1.5 * (mr == 1.0)


def paper_like_spread(cr, mr):
    return 6 if mr == 1.0 else 2


def sleep_busy(started_dir):
    """A long task that first says it has started (a file named by its worker's pid)."""
    import time

    (pathlib.Path(started_dir) / str(os.getpid())).touch()
    time.sleep(120)
