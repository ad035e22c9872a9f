"""`sandbox sweep`: a grid of `evolve` runs into DIR, resumably, then the paper's analysis.

    sandbox sweep --grid paper --out runs/paper                 # the paper's 480 runs, all cores
    sandbox sweep --grid my.toml --out runs/my --engine ray --address auto
    sandbox sweep --report runs/paper                           # report.md of a (partial) sweep
    sandbox sweep --grid paper --friction 5 --out runs/slippery # every cell in another world

A progress bar (cells done of total, failures, elapsed, ETA) goes to stderr; stdout gets a short
summary, or with `--json` the summary as JSON. Exit status 1 when a cell failed (re-run to retry).
"""

from __future__ import annotations

import argparse
import pathlib
import sys

from sandbox.errors import UsageError
from sandbox.files import to_json
from sandbox.options import add_threads_argument, add_world_arguments


def add_arguments(parser: argparse.ArgumentParser) -> None:
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--grid", metavar="paper|FILE.toml", help="the built-in paper grid or a TOML grid file")
    what.add_argument("--report", metavar="DIR", help="only (re)write DIR's sweep.csv, report.md and figures")
    parser.add_argument("--out", metavar="DIR", help="sweep directory: new, empty, or a sweep of the same grid")
    parser.add_argument("--engine", choices=("local", "ray"), default="local",
                        help="local: a process pool on this machine (default); ray: a Ray cluster")
    parser.add_argument("--workers", metavar="N", type=int, default=None,
                        help="runs at once (default: the cores divided by --threads-per-run)")
    parser.add_argument("--address", metavar="auto|HOST:PORT", default=None,
                        help="join this Ray cluster (default: start a local Ray instance)")
    add_threads_argument(parser, 1, "--threads-per-run",
                         each=" of each run (1 measured fastest: docs/studies/sweep-speed.md)")
    add_world_arguments(parser)  # every cell's, unless the grid has worlds or aggregate axes
    parser.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    from sandbox.sim.config import add_sim_arguments

    add_sim_arguments(parser)  # every cell's world, as for evolve, unless the grid has an axis of the setting


def run(args: argparse.Namespace) -> int:
    from sandbox.studies.sweep import load_grid, make_engine, run_sweep

    if args.report is not None:
        return _report(pathlib.Path(args.report), args)
    if args.out is None:
        raise UsageError("--out DIR is required with --grid")
    fixed = {"worlds": args.worlds, "aggregate": None if args.aggregate == "mean" else args.aggregate}
    fixed = {**{k: v for k, v in fixed.items() if v is not None}, **_world_axes(args)}
    grid = load_grid(args.grid, fixed)  # every cell's
    engine = make_engine(args.engine, workers=args.workers, threads_per_task=args.threads_per_run,
                         address=args.address)
    summary = run_sweep(grid, args.out, engine, threads_per_run=args.threads_per_run)
    if args.json:
        print(to_json(summary))
    else:
        print(f"{args.out}: {summary['finished']} of {summary['cells']} cells finished ({summary['ran']} now, "
              f"{summary['skipped']} before), {summary['failed']} failed, {summary['wall_seconds']:.1f} s; "
              f"report {pathlib.Path(args.out) / 'report.md'}")
    if summary["failed"]:
        print(f"sandbox: {summary['failed']} cells failed (see {args.out}/failures/); re-run the command to retry them",
              file=sys.stderr)
        return 1
    return 0


def _world_axes(args) -> dict:
    """The world options given, as a grid spells their values (mass_scale a table, legs a list):
    one-value axes, so the cells keep their names and sweep.json records them. They are checked
    first by the validator of every world, so a bad one is named by its option."""
    from sandbox.sim import world_options
    from sandbox.sim.config import SimConfig, option_name, sim_config_from_args

    sim = sim_config_from_args(args)
    axes = {}
    for name in world_options.given_names(args, SimConfig):
        value = getattr(sim, name)
        if name == "mass_scale":
            if len(dict(value)) < len(value):
                raise UsageError(f"{option_name(name)} names a part twice; a grid's mass_scale is a table of "
                                 "parts, each once")
            value = dict(value)
        axes[name] = list(value) if isinstance(value, tuple) else value
    return axes


def _report(out_dir: pathlib.Path, args) -> int:
    from sandbox.studies.sweep.driver import report_sweep

    if args.out is not None:
        raise UsageError("--report DIR takes no --out")
    if args.worlds is not None or args.aggregate != "mean":
        raise UsageError("--report DIR takes no --worlds or --aggregate (the cells record theirs)")
    from sandbox.sim import world_options
    from sandbox.sim.config import SimConfig, option_name

    given = world_options.given_names(args, SimConfig)
    if given:
        raise UsageError(f"--report DIR takes no world option such as {option_name(given[0])} "
                         "(the cells record theirs)")
    summary = report_sweep(out_dir)
    if args.json:
        print(to_json(summary))
    else:
        print(f"{out_dir}: {summary['finished']} of {summary['cells']} cells finished; report {summary['report']}")
    return 0
