"""Studies of many runs: a grid of `evolve` settings run cell by cell on all cores or a Ray cluster.

    from sandbox.studies.sweep import load_grid, make_engine, run_sweep
    run_sweep(load_grid("paper"), "runs/paper", make_engine("local"))

`grid` reads grids (TOML, or the built-in `paper` grid of Teo & Abbass's 480 runs), `engines` runs
picklable tasks locally or on Ray, `cells` writes and reads the cell directories that are the
sweep's source of truth, `driver` ties them together resumably, `claims` and `report` give the
paper's analysis. Heavy imports (warp, ray, matplotlib, pandas) happen where they are needed.
"""

from sandbox.studies.sweep.driver import run_sweep
from sandbox.studies.sweep.engines import Task, TaskResult, make_engine
from sandbox.studies.sweep.grid import Grid, grid_from_dict, load_grid, parse_grid

__all__ = ["Grid", "Task", "TaskResult", "grid_from_dict", "load_grid", "make_engine", "parse_grid", "run_sweep"]
