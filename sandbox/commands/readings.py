"""`sandbox readings`: the study of the readings that decide between a push and a gait
(`sandbox.studies.readings`): per reading, PDE at the paper's settings over seeds 0-9, each best
member re-simulated for 5000 steps, and a screen of random genomes; resumable, cell by cell."""

from __future__ import annotations

import argparse
import sys

from sandbox.errors import UsageError
from sandbox.options import add_threads_argument, positive_int


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sandbox.studies.readings import READING_NAMES

    parser.add_argument("--out", required=True, metavar="DIR",
                        help="the study's directory (new, empty, or a readings study to resume and extend)")
    parser.add_argument("--readings", default=None, metavar="NAMES",
                        help="comma-separated subset (default all; original is always included): "
                             f"{', '.join(READING_NAMES)}")
    parser.add_argument("--seeds", type=positive_int, default=None, metavar="N",
                        help="seeds 0..N-1 per reading, N <= 10 (default 10; --tiny 2); with --confirm, seeds 10..9+N "
                             "(default 20)")
    parser.add_argument("--confirm", action="store_true",
                        help="seeds 10-29, which the choice never saw, for the named --readings and their baselines")
    parser.add_argument("--unseen", action="store_true",
                        help="with --confirm: seeds 50-69 instead, which no earlier study used")
    add_threads_argument(parser, 2)
    parser.add_argument("--tiny", action="store_true",
                        help="population 6, 2 generations, 20 steps, 100-step re-simulation, a 6-genome screen: "
                             "a smoke test")


def run(args: argparse.Namespace) -> int:
    from sandbox.studies.readings import TINY, ReadingsConfig, plan, run_readings_study

    names = None if args.readings is None else tuple(n.strip() for n in args.readings.split(",") if n.strip())
    if names == ():  # an empty subset is not "all": it would run the whole study
        raise UsageError(f"--readings {args.readings!r} names no reading; leave it out for all of them")
    seeds = args.seeds if args.seeds is not None or not args.tiny else 2
    if args.unseen and not args.confirm:
        raise UsageError("--unseen applies to a confirmation: add --confirm and --readings")
    readings, seed_range = plan(names, seeds, args.confirm, 50 if args.unseen else 10)
    study = TINY if args.tiny else ReadingsConfig()
    summary = run_readings_study(args.out, study, readings, seed_range, args.threads,
                        log=lambda line: print(line, file=sys.stderr, flush=True))
    rows = len(summary["choice"]) + len(summary["confirm"]) + len(summary["unseen"])
    seeds = f"seeds {seed_range.start}-{seed_range.stop - 1}"
    print(f"wrote {args.out}/readings.md and readings.json ({rows} rows, {seeds})")
    return 0
