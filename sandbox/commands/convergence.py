"""`sandbox convergence`: the reference set of motions at every physics step, in the sandbox and in
MuJoCo (`sandbox.studies.convergence`); resumable, cell by cell.

    sandbox convergence --out runs/convergence --threads 2
    sandbox convergence --out runs/convergence-old --integrator semi_implicit   # the earlier physics
"""

from __future__ import annotations

import argparse
import sys

from sandbox.options import add_threads_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sandbox.sim.config import add_sim_arguments

    parser.add_argument("--out", required=True, metavar="DIR",
                        help="the study's directory (new, empty, or a convergence study of the same settings to resume)")
    parser.add_argument("--runs", type=int, default=None, metavar="N",
                        help="paper-setting PDE runs whose bests join the reference set (default 50)")
    parser.add_argument("--no-mujoco", action="store_true", help="the sandbox's cells only")
    parser.add_argument("--tiny", action="store_true",
                        help="two tiny runs, 120-step motions, substeps 8, 16, 32 and MuJoCo at 8: a smoke test")
    add_threads_argument(parser, 2)
    add_sim_arguments(parser)  # the world every motion is simulated in; --substeps is the study's own


def run(args: argparse.Namespace) -> int:
    import dataclasses

    from sandbox.errors import UsageError
    from sandbox.sim.config import sim_config_from_args
    from sandbox.studies.convergence.config import TINY, ConvergenceConfig
    from sandbox.studies.convergence.study import run_convergence_study

    if args.substeps is not None:
        raise UsageError("convergence: --substeps is the study's own (it simulates every step of its list)")
    config = TINY if args.tiny else ConvergenceConfig()
    changes = {}
    if args.runs is not None:
        changes["runs"] = args.runs
        changes["fine_runs"] = max(0, min(config.fine_runs, args.runs))
    if args.no_mujoco:
        changes["mujoco"] = False
    config = dataclasses.replace(config, **changes)
    base = sim_config_from_args(args)
    summary = run_convergence_study(args.out, config, base, args.threads,
                                    log=lambda line: print(line, file=sys.stderr, flush=True))
    met = sum(t["met"] for t in summary["targets"])
    print(f"wrote {args.out}/convergence.md, convergence.json and convergence.png "
          f"({met} of {len(summary['targets'])} targets met)")
    return 0
