"""`sandbox compare`: evolution methods (pure PDE, gradient hybrids, random search, ...) at the
same budget, several seeds. Defaults come from `CompareConfig` and each method's `Config`, whose
fields are the method options (`sandbox.evolution.methods.settings`).

Resumable: re-running with the same --out skips the finished (method, seed) cells.
"""

from __future__ import annotations

import sys

from sandbox.errors import UsageError
from sandbox.options import add_objective_argument, add_threads_argument, add_world_arguments


def add_arguments(parser) -> None:
    from sandbox.evolution.methods import METHODS
    from sandbox.evolution.methods.settings import add_method_arguments
    from sandbox.studies.compare import CompareConfig

    d = CompareConfig()
    parser.add_argument("--methods", default=",".join(d.methods),
                        help=f"comma-separated, of {', '.join(METHODS)} (default {','.join(d.methods)})")
    parser.add_argument("--seeds", type=int, default=d.seeds, help=f"seeds 0..N-1 (default {d.seeds})")
    parser.add_argument("--budget", type=float, default=d.budget,
                        help=f"creature-steps per run (default {d.budget:.0f}: the paper's 600 simulations of 500 steps)")
    parser.add_argument("--steps", type=int, default=d.steps, help=f"control steps per simulation (default {d.steps})")
    parser.add_argument("--grad-cost", default=None, metavar="C|measure",
                        help=f"cost of a differentiated step in forward steps (default {d.grad_cost}, as sandbox "
                             "bench --grad measured it); measure: measure it once for DIR (only if a method uses "
                             "gradients)")
    add_objective_argument(parser)
    add_world_arguments(parser)
    parser.add_argument("--no-motion", action="store_true",
                        help="skip re-simulating each run's farthest controller for 5000 steps (whether it still "
                             "moves over steps 4000-5000; under 2 %% of a paper-setting run)")
    add_threads_argument(parser, 1, each=" per cell")
    where = parser.add_argument_group("where the cells run (sandbox.studies.sweep.engines, as for sandbox sweep)")
    where.add_argument("--engine", choices=("serial", "local", "ray"), default="serial",
                       help="serial: one cell after another in this process (default); local: a process per "
                            "core; ray: a Ray cluster (see docs/reference/sweep.md)")
    where.add_argument("--workers", type=int, default=None, help="parallel cells (default: cores / threads)")
    where.add_argument("--address", default=None, help="with --engine ray: join this cluster (auto|HOST:PORT)")
    parser.add_argument("--out", required=True, metavar="DIR", help="comparison directory (resumed if it exists)")
    parser.add_argument("--json", action="store_true", help="print compare.json")
    add_method_arguments(parser, METHODS.values())  # each applies to the methods compared that have it
    from sandbox.sim.config import add_sim_arguments

    add_sim_arguments(parser)  # the world every cell evolves in, as for evolve


def config_from_args(args):
    from sandbox.evolution.methods import METHODS, method_class
    from sandbox.evolution.methods.settings import given_settings, options
    from sandbox.studies.compare import CompareConfig, compare_config

    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    if not methods:
        return CompareConfig(methods=())  # refuses, naming the methods
    classes = [method_class(name) for name in methods]
    given = given_settings(args, METHODS.values())
    unused = [k for k in given if not any(k in options(m.Config) for m in classes)]
    if unused:
        raise UsageError(f"--{unused[0].replace('_', '-')} is a setting of none of the methods compared "
                         f"({', '.join(methods)})")
    from sandbox.sim.config import sim_config_from_args

    return compare_config(methods, seeds=args.seeds, budget=args.budget, steps=args.steps, sim=sim_config_from_args(args),
                          grad_cost=_grad_cost(args.grad_cost), objective=args.objective,
                          motion=not args.no_motion, worlds=args.worlds, aggregate=args.aggregate, **given)


def _grad_cost(text: str | None) -> float | None:
    """None (measure) for 'measure', the default constant when not given, else the number."""
    from sandbox.grad.timing import GRAD_COST

    if text is None:
        return GRAD_COST
    if text == "measure":
        return None
    try:
        return float(text)
    except ValueError:
        raise UsageError(f"--grad-cost must be a number or 'measure', not {text!r}") from None


def run(args) -> int:
    from sandbox import files
    from sandbox.commands.progress import ProgressBar
    from sandbox.studies.compare import CellsFailed, compare, compare_markdown

    config = config_from_args(args)
    engine = None
    if args.engine != "serial":
        from sandbox.studies.sweep.engines import make_engine

        engine = make_engine(args.engine, args.workers, args.threads, args.address)
    elif args.workers is not None or args.address is not None:
        raise UsageError("--workers and --address need --engine local or ray")
    done = 0
    with ProgressBar(config.seeds * len(config.methods), "compare", unit="cell") as bar:
        def progress(cell, skipped):
            nonlocal done
            done += 1
            bar.update(done, f"{cell['method']} seed {cell['seed']}: {'skipped (done), ' if skipped else ''}"
                             f"hypervolume {cell['hypervolume']:.3f}, best {cell['best_distance']:.3f} m, "
                             f"{cell['simulations']:.0f} sims, {cell['wall_seconds']:.1f} s")

        try:
            summary = compare(config, args.out, threads=args.threads, progress=progress, engine=engine)
        except CellsFailed as exc:
            print(f"sandbox: {exc}", file=sys.stderr)
            return 1
    print(files.to_json(summary) if args.json else compare_markdown(summary), end="\n" if args.json else "")
    print(f"wrote {args.out}: compare.md, compare.json, cells/, hypervolume_vs_budget.png, final_metrics.png",
          file=sys.stderr)
    return 0
