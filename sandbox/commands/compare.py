"""`sandbox compare`: pure PDE against its gradient hybrids at the same budget, several seeds.

Resumable: re-running with the same --out skips the finished (method, seed) cells.
"""

from __future__ import annotations

import sys

from sandbox.errors import UsageError


def add_arguments(parser) -> None:
    parser.add_argument("--methods", default="pde,lamarckian,baldwinian", help="comma-separated (default all three)")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--budget", type=float, default=None,
                        help="creature-steps per run (default 300000: the paper's 600 simulations of 500 steps)")
    parser.add_argument("--population", type=int, default=30, help="M (default 30)")
    parser.add_argument("--steps", type=int, default=500, help="control steps per simulation (default 500)")
    hyb = parser.add_argument_group("hybrids")
    hyb.add_argument("--tune-count", type=int, default=2, help="children fine-tuned per tuning generation (default 2)")
    hyb.add_argument("--every", type=int, default=2, help="tune every N generations (default 2)")
    hyb.add_argument("--iterations", type=int, default=3, help="fine-tuning iterations (default 3)")
    hyb.add_argument("--horizon", type=int, default=50, help="fine-tuning window, 0 = whole episode (default 50)")
    hyb.add_argument("--lr", type=float, default=0.02, help="Adam learning rate (default 0.02)")
    hyb.add_argument("--clip", type=float, default=1.0, help="gradient norm clip, 0 for none (default 1)")
    hyb.add_argument("--smoothing", type=float, default=0.0, help="contact smoothing [m] of the gradients (default 0)")
    parser.add_argument("--grad-cost", type=float, default=None,
                        help="cost of a differentiated step in forward steps (default: measure once per DIR)")
    parser.add_argument("--threads", type=int, default=1, help="simulator threads (default 1)")
    parser.add_argument("--out", required=True, metavar="DIR", help="comparison directory (resumed if it exists)")
    parser.add_argument("--json", action="store_true", help="print compare.json")


def run(args) -> int:
    import json

    from sandbox.compare import PAPER_BUDGET, CompareConfig, compare
    from sandbox.finetune import FinetuneConfig

    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    if args.threads < 1 or args.horizon < 0 or args.clip < 0:
        raise UsageError("--threads must be >= 1, --horizon and --clip >= 0")
    config = CompareConfig(
        methods=methods, seeds=args.seeds, budget=PAPER_BUDGET if args.budget is None else args.budget,
        population=args.population, steps=args.steps, tune_count=args.tune_count, every=args.every,
        finetune=FinetuneConfig(iterations=args.iterations, horizon=args.horizon or None, lr=args.lr,
                                clip=args.clip or None, smoothing=args.smoothing),
        grad_cost=args.grad_cost)

    def progress(cell, skipped):
        print(f"compare {cell['method']} seed {cell['seed']}: {'skipped (done), ' if skipped else ''}"
              f"hypervolume {cell['hypervolume']:.3f}, best {cell['best_distance']:.3f} m, "
              f"{cell['simulations']:.0f} sims, {cell['wall_seconds']:.1f} s", file=sys.stderr, flush=True)

    summary = compare(config, args.out, threads=args.threads, progress=progress)
    if args.json:
        print(json.dumps(summary, indent=2, sort_keys=True))
    else:
        from sandbox.compare import markdown

        print(markdown(summary), end="")
    return 0
