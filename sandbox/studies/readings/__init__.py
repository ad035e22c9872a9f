"""`sandbox readings`: the readings that decide between a push and a gait, each evolved at the
paper's settings over seeds and judged by sustained motion, with a screen of random genomes.

    from sandbox.studies.readings import TINY, plan, run_readings_study
    run_readings_study("runs/readings-tiny", TINY, *plan(("force_tanh",), 2, confirm=False))

    config.py  the readings (`Reading`, READINGS), their seeds and screens, the settings every cell shares
    cells.py   one cell: a reading's run for one seed, or its screen; a directory written atomically
    study.py   which readings and seeds a command runs, and the resumable driver
    report.py  readings.json and readings.md, rebuilt from every cell in DIR
"""

from sandbox.studies.readings.cells import cell_dir, ensure, run_cell, run_screen
from sandbox.studies.readings.config import (CHOICE_SEEDS, CONFIRM_FIRST, CONFIRM_SEEDS, READING_NAMES, READINGS,
                                             SEARCH, SEARCH_KEYS, TEXT, TINY, Reading, ReadingsConfig, evolve_settings,
                                             missing_settings, reading, screen_source, sim_config)
from sandbox.studies.readings.report import markdown, summarize
from sandbox.studies.readings.study import plan, run_readings_study

__all__ = ["CHOICE_SEEDS", "CONFIRM_FIRST", "CONFIRM_SEEDS", "READINGS", "READING_NAMES", "SEARCH", "SEARCH_KEYS",
           "TEXT", "TINY", "Reading", "ReadingsConfig", "cell_dir", "ensure", "evolve_settings", "markdown",
           "missing_settings", "plan", "reading", "run_cell", "run_readings_study", "run_screen", "screen_source",
           "sim_config", "summarize"]
