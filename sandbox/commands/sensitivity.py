"""`sandbox sensitivity`: claim 1's distances under the settings the paper does not give
(`sandbox.studies.sensitivity`), and the robustness of chosen controllers for claims 5 and 7;
resumable, cell by cell.

    sandbox sensitivity --out runs/sensitivity --threads 2     # the study, ~20 min
    sandbox sensitivity --out runs/sens-tiny --tiny            # seconds (the test's size)
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import sys

from sandbox.options import add_threads_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, metavar="DIR", help="the study's directory (resumed if it holds one)")
    parser.add_argument("--seeds", type=int, default=None, help="seeds per reading (default 10; --tiny: 2)")
    add_threads_argument(parser, 2)
    parser.add_argument("--readings", default=None, metavar="NAMES",
                        help="comma-separated subset of the readings (default all; an unknown name is refused "
                             "with the list)")
    parser.add_argument("--tiny", action="store_true", help="population 6, 2 generations, 20 steps: a smoke test")


def run(args: argparse.Namespace) -> int:
    # the study's package is imported when it runs, not by `sandbox --help`'s parser
    from sandbox.studies.sensitivity import TINY, SensitivityConfig, run_sensitivity_study

    study = TINY if args.tiny else SensitivityConfig()
    changes = {}
    if args.seeds is not None:
        changes["seeds"] = args.seeds
    if args.readings is not None:
        changes["readings"] = tuple(n.strip() for n in args.readings.split(",") if n.strip())
    study = dataclasses.replace(study, **changes)  # checked by SensitivityConfig
    summary = run_sensitivity_study(args.out, study, args.threads,
                                    log=lambda line: print(line, file=sys.stderr, flush=True))
    print(f"wrote {pathlib.Path(args.out) / 'sensitivity.md'} ({summary['wall_seconds']:.0f} s)")
    return 0
