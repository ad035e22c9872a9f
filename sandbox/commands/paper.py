"""`sandbox paper`: every experiment of Teo & Abbass (2002) and DIR/REPORT.md, a verdict per claim.

    sandbox paper --out runs/paper                          # the full study (runs the 480-run sweep)
    sandbox paper --out runs/paper --sweep runs/sweep       # reuse a finished (or partial) sweep
    sandbox paper --out runs/quick --quick                  # the same pipeline at a toy size

Resumable: each stage is a directory of DIR written when complete; run the same command again after
an interruption and it continues. Progress bars go to stderr; stdout gets the verdicts.
"""

from __future__ import annotations

import argparse
import pathlib
import shlex
import sys

from sandbox.errors import UsageError
from sandbox.options import add_threads_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", metavar="DIR", required=True,
                        help="report directory: new, empty, or a report of the same settings (resumes)")
    parser.add_argument("--quick", action="store_true", help="the whole pipeline at a toy size (a minute or less)")
    parser.add_argument("--sweep", metavar="SWEEP_DIR", default=None,
                        help="take claims 2 and 3 from this existing sweep directory instead of running one")
    parser.add_argument("--seeds", metavar="N", type=int, default=None,
                        help="runs at the paper's settings, the typical run among them (default 10; --quick 3)")
    parser.add_argument("--typical", choices=("walker", "moving", "median"), default="walker",
                        help="the typical run: the median of the runs whose best member walks by the gait criterion "
                             "(default; else of those still moving), of those still moving at step 5000, or of all runs")
    parser.add_argument("--engine", choices=("local", "ray"), default="local",
                        help="where the sweep and the runs go: a process pool here (default) or Ray")
    parser.add_argument("--workers", metavar="N", type=int, default=None,
                        help="runs at once (default: the cores)")
    parser.add_argument("--address", metavar="auto|HOST:PORT", default=None, help="join this Ray cluster")
    add_threads_argument(parser, 1, each=" of the analyses' simulations")
    parser.add_argument("--json", action="store_true", help="print the verdicts as JSON on stdout")


def run(args: argparse.Namespace) -> int:
    import dataclasses

    from sandbox.studies.paper import QUICK, PaperConfig, run_paper
    from sandbox.studies.paper.config import smoke_test_note
    from sandbox.files import to_json
    from sandbox.studies.sweep import make_engine

    config = QUICK if args.quick else PaperConfig()
    if args.seeds is not None:
        if args.seeds < 1:
            raise UsageError(f"--seeds must be at least 1, got {args.seeds}")
        config = dataclasses.replace(config, seeds=args.seeds)
    config = dataclasses.replace(config, typical=args.typical)
    engine = make_engine(args.engine, workers=args.workers, address=args.address)
    command = _command(args)
    data = run_paper(config, args.out, engine, sweep_dir=args.sweep, threads=args.threads, command=command)
    verdicts = {subject: {n: c["verdict"] for n, c in claims.items()} for subject, claims in data["claims"].items()}
    note = smoke_test_note(data["config"])
    if note is not None:
        print(f"sandbox paper: {note}", file=sys.stderr if args.json else sys.stdout)
    if args.json:
        print(to_json(verdicts))
    else:
        for n in range(1, 9):
            champion = data["claims"]["champion"].get(str(n))
            print(f"claim {n}: {data['claims']['typical'][str(n)]['verdict']}"
                  + (f" (champion: {champion['verdict']})" if champion else ""))
    where = pathlib.Path(args.out) / "REPORT.md"
    print(f"wrote {where} in {data['made']['wall_seconds']:.0f} s", file=sys.stderr if args.json else sys.stdout)
    return 1 if data["sweep"]["failed"] else 0


def _command(args: argparse.Namespace) -> str:
    """The command as a user would type it again in the directory holding DIR, from the parsed
    options (for the report's header): DIR by its name, --sweep relative to that directory, so that
    the report names no directory of the machine it was made on."""
    import os

    home = pathlib.Path(args.out).resolve().parent
    words = ["sandbox", "paper", "--out", pathlib.Path(args.out).resolve().name]
    if args.sweep is not None:
        words += ["--sweep", os.path.relpath(pathlib.Path(args.sweep).resolve(), home)]
    for option in ("seeds", "workers", "address"):
        if getattr(args, option) is not None:
            words += [f"--{option}", str(getattr(args, option))]
    if args.engine != "local":
        words += ["--engine", args.engine]
    if args.threads != 1:
        words += ["--threads", str(args.threads)]
    return shlex.join(words + (["--quick"] if args.quick else []))
