"""`sandbox robustness`: the paper's robustness study (friction, gravity, masses, disabled legs) of
one controller, or of several side by side as shares of their unchanged world's distance.

    from sandbox.studies.robustness import robustness, side_by_side, Controller

    study.py         one controller in every condition, as the worlds of one batched simulation
    side_by_side.py  several controllers (genome files, run directories), groups summarised by medians
    report.py        tables, figures and the files of DIR, of either
"""

from sandbox.sim.worlds import PAPER_CONDITIONS, Condition
from sandbox.studies.robustness.report import (plot_robustness, plot_shares, robustness_markdown,
                                               side_by_side_frame, side_by_side_markdown, write_results,
                                               write_side_by_side)
from sandbox.studies.robustness.side_by_side import KEPT, Controller, genome_of, group_medians, kept_count, side_by_side
from sandbox.studies.robustness.study import RobustnessResult, path_measures, robustness

__all__ = ["KEPT", "PAPER_CONDITIONS", "Condition", "Controller", "RobustnessResult", "genome_of", "group_medians",
           "kept_count", "path_measures", "plot_robustness", "plot_shares", "robustness", "robustness_markdown",
           "side_by_side", "side_by_side_frame", "side_by_side_markdown", "write_results", "write_side_by_side"]
