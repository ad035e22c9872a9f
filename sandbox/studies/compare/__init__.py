"""`sandbox compare`: evolution methods at the same budget of creature-steps, several seeds.

    from sandbox.studies.compare import compare, compare_config
    summary = compare(compare_config(("pde", "lamarckian"), seeds=3), out_dir="cmp")

    config.py  what is compared: methods and their settings, seeds, budget, episode, objective, worlds
    cells.py   one (method, seed): run under the budget, re-score, summarize; the cell file's shape
    study.py   the resumable driver: DIR's settings, the cells (here or on a sweep engine), the summary
    report.py  compare.json and compare.md rebuilt from the cells: paired tests, walkers, figures
"""

from sandbox.studies.compare.cells import run_compare_cell
from sandbox.studies.compare.config import MAX_STEPS, PAPER_BUDGET, CompareConfig, compare_config
from sandbox.studies.compare.report import (METRICS, MOTION_FIELDS, budget_curve, compare_markdown, compare_walkers,
                                            plot_comparison, summarize_cells)
from sandbox.studies.compare.study import CellsFailed, check_before_writing, compare, measure_grad_cost

__all__ = ["CellsFailed", "CompareConfig", "MAX_STEPS", "METRICS", "MOTION_FIELDS", "PAPER_BUDGET", "budget_curve",
           "check_before_writing", "compare", "compare_config", "compare_markdown", "compare_walkers",
           "measure_grad_cost", "plot_comparison", "run_compare_cell", "summarize_cells"]
