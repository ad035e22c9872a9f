"""`sandbox compare`: evolution methods (pure PDE, gradient hybrids, random search, ...) at the
same budget, several seeds. Defaults come from `CompareConfig`.

Resumable: re-running with the same --out skips the finished (method, seed) cells.
"""

from __future__ import annotations

import sys

from sandbox.errors import UsageError
from sandbox.options import add_threads_argument


def add_arguments(parser) -> None:
    from sandbox.studies.compare import CompareConfig
    from sandbox.evolution.methods import METHODS

    d = CompareConfig()
    ft = d.finetune
    parser.add_argument("--methods", default=",".join(d.methods),
                        help=f"comma-separated, of {', '.join(METHODS)} (default {','.join(d.methods)})")
    parser.add_argument("--seeds", type=int, default=d.seeds, help=f"seeds 0..N-1 (default {d.seeds})")
    parser.add_argument("--budget", type=float, default=d.budget,
                        help=f"creature-steps per run (default {d.budget:.0f}: the paper's 600 simulations of 500 steps)")
    parser.add_argument("--population", type=int, default=d.population, help=f"M (default {d.population})")
    parser.add_argument("--crossover", type=float, default=d.crossover, help=f"CR (default {d.crossover})")
    parser.add_argument("--mutation", type=float, default=d.mutation, help=f"MR (default {d.mutation})")
    parser.add_argument("--steps", type=int, default=d.steps, help=f"control steps per simulation (default {d.steps})")
    hyb = parser.add_argument_group("hybrids")
    hyb.add_argument("--tune-count", type=int, default=d.tune_count,
                     help=f"children fine-tuned per tuning generation (default {d.tune_count})")
    hyb.add_argument("--every", type=int, default=d.every, help=f"tune every N generations (default {d.every})")
    hyb.add_argument("--iterations", type=int, default=ft.iterations,
                     help=f"fine-tuning iterations (default {ft.iterations})")
    hyb.add_argument("--horizon", type=int, default=ft.horizon or 0,
                     help=f"fine-tuning window, 0 = whole episode (default {ft.horizon or 0})")
    hyb.add_argument("--lr", type=float, default=ft.lr, help=f"Adam learning rate (default {ft.lr})")
    hyb.add_argument("--clip", type=float, default=ft.clip or 0.0,
                     help=f"gradient norm clip, 0 for none (default {ft.clip or 0:g})")
    hyb.add_argument("--smoothing", type=float, default=ft.smoothing,
                     help=f"contact smoothing [m] of the gradients (default {ft.smoothing:g})")
    est = d.finetune.estimator
    hyb.add_argument("--estimator", choices=("pathwise", "smoothed", "zeroth", "alpha"), default=est.kind,
                     help=f"gradient estimator of lamarckian, baldwinian, gradients_early (default {est.kind}; the "
                          "*_smoothed, *_zeroth, *_alpha methods fix their own)")
    hyb.add_argument("--samples", type=int, default=est.samples,
                     help=f"perturbations or antithetic pairs per estimate (default {est.samples})")
    hyb.add_argument("--sigma", type=float, default=est.sigma,
                     help=f"perturbation scale of the weights (default {est.sigma})")
    hyb.add_argument("--tune-until", type=int, default=d.tune_until,
                     help=f"gradients_early: tune only in generations below this (default {d.tune_until})")
    other = parser.add_argument_group("guided and nsga2")
    other.add_argument("--guided-alpha", type=float, default=d.guided.alpha,
                       help=f"guided: noise share outside the gradient subspace (default {d.guided.alpha})")
    other.add_argument("--guided-sigma", type=float, default=d.guided.sigma,
                       help=f"guided: noise scale (default {d.guided.sigma})")
    other.add_argument("--guided-k", type=int, default=d.guided.k,
                       help=f"guided: gradients spanning the subspace (default {d.guided.k})")
    other.add_argument("--nsga2-bound", type=float, default=d.nsga2.weight_bound,
                       help=f"nsga2: weights lie in [-b, b] (default {d.nsga2.weight_bound:g})")
    parser.add_argument("--grad-cost", type=float, default=d.grad_cost,
                        help="cost of a differentiated step in forward steps (default: measure once per DIR)")
    add_threads_argument(parser, 1, each=" per cell")
    where = parser.add_argument_group("where the cells run (sandbox.studies.sweep.engines, as for sandbox sweep)")
    where.add_argument("--engine", choices=("serial", "local", "ray"), default="serial",
                       help="serial: one cell after another in this process (default); local: a process per "
                            "core; ray: a Ray cluster (see docs/sweep.md)")
    where.add_argument("--workers", type=int, default=None, help="parallel cells (default: cores / threads)")
    where.add_argument("--address", default=None, help="with --engine ray: join this cluster (auto|HOST:PORT)")
    parser.add_argument("--out", required=True, metavar="DIR", help="comparison directory (resumed if it exists)")
    parser.add_argument("--json", action="store_true", help="print compare.json")


def config_from_args(args):
    import dataclasses

    from sandbox.studies.compare import CompareConfig

    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    if args.horizon < 0 or args.clip < 0:
        raise UsageError("--horizon and --clip must be >= 0")
    default = CompareConfig().finetune
    estimator = dataclasses.replace(default.estimator, kind=args.estimator, samples=args.samples, sigma=args.sigma)
    finetune = dataclasses.replace(default, iterations=args.iterations, horizon=args.horizon or None, lr=args.lr,
                                   clip=args.clip or None, smoothing=args.smoothing, estimator=estimator)
    d = CompareConfig()
    guided = dataclasses.replace(d.guided, alpha=args.guided_alpha, sigma=args.guided_sigma, k=args.guided_k)
    return CompareConfig(methods=methods, seeds=args.seeds, budget=args.budget, population=args.population,
                         crossover=args.crossover, mutation=args.mutation, steps=args.steps,
                         tune_count=args.tune_count, every=args.every, finetune=finetune, grad_cost=args.grad_cost,
                         tune_until=args.tune_until, guided=guided,
                         nsga2=dataclasses.replace(d.nsga2, weight_bound=args.nsga2_bound))


def run(args) -> int:
    from sandbox import files
    from sandbox.commands.progress import Progress
    from sandbox.studies.compare import CellsFailed, compare, compare_markdown

    config = config_from_args(args)
    engine = None
    if args.engine != "serial":
        from sandbox.studies.sweep.engines import make_engine

        engine = make_engine(args.engine, args.workers, args.threads, args.address)
    elif args.workers is not None or args.address is not None:
        raise UsageError("--workers and --address need --engine local or ray")
    done = 0
    with Progress(config.seeds * len(config.methods), "compare", unit="cell") as bar:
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
