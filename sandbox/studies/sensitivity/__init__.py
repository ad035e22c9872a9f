"""`sandbox sensitivity`: claim 1's distances under the settings the paper does not give, and what
the robustness study then says of claims 5 and 7.

    from sandbox.studies.sensitivity import TINY, run_sensitivity_study
    summary = run_sensitivity_study("runs/sens-tiny", TINY)

    config.py  the readings of the unknown constants (`ConstantReading`) and the study's sizes
    cells.py   one cell: a reading's PDE run for one seed, a directory written atomically
    study.py   the resumable driver: the cells, then the watches of chosen controllers' robustness
    report.py  a row per reading, the readings closest to the paper, sensitivity.md
"""

from sandbox.studies.sensitivity.cells import CELL_SHAPE, cell_dir, run_sensitivity_cell
from sandbox.studies.sensitivity.config import (CHAMPION, CHAMPION_WORLDS, READING_NAMES, READINGS,
                                                STANDING_CORNER_LOAD, TINY, ConstantReading, SensitivityConfig,
                                                sensitivity_reading)
from sandbox.studies.sensitivity.report import (PAPER_BEST, PAPER_ZERO, closest, median_seed, paired_p,
                                                sensitivity_markdown, summarize_reading)
from sandbox.studies.sensitivity.study import claims, run_sensitivity_study, watch

__all__ = ["CELL_SHAPE", "CHAMPION", "CHAMPION_WORLDS", "PAPER_BEST", "PAPER_ZERO", "READINGS", "READING_NAMES",
           "STANDING_CORNER_LOAD", "TINY", "ConstantReading", "SensitivityConfig", "cell_dir", "claims", "closest",
           "median_seed", "paired_p", "run_sensitivity_cell", "run_sensitivity_study", "sensitivity_markdown",
           "sensitivity_reading", "summarize_reading", "watch"]
