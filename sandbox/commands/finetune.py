"""`sandbox finetune`: gradient fine-tuning of a genome's weights (Adam on tape gradients).

Before and after are the ordinary 500-step (--steps) forward distances, unsmoothed, whatever
--contact-smoothing the gradients used. --estimator picks how the gradient is estimated (default
pathwise, the tape's). A non-finite gradient stops the tuning (`stopped_at`); in the JSON, values
that are not finite are null (see `null_means`).
"""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np

from sandbox.commands.grad import NULL_MEANS, add_estimator_arguments, estimator_from_args
from sandbox.options import genome_file
from sandbox.sim.config import add_sim_arguments
from sandbox.errors import UsageError


def add_arguments(parser) -> None:
    parser.add_argument("--genome", required=True, metavar="FILE.npz", type=genome_file,
                        help="the genome to tune (a file, or champion: the shipped controller)")
    parser.add_argument("--iterations", type=int, default=10, help="optimiser steps (default 10)")
    parser.add_argument("--horizon", type=int, default=50,
                        help="window length H: the episode is split into windows of H steps, each differentiated "
                             "from its start state; 0 or >= --steps: the whole episode (default 50)")
    parser.add_argument("--steps", type=int, default=500, help="episode length (default 500)")
    parser.add_argument("--lr", type=float, default=0.01, help="learning rate (default 0.01)")
    parser.add_argument("--optimizer", choices=("adam", "sgd"), default="adam", help="torch optimiser (default adam)")
    parser.add_argument("--clip", type=float, default=1.0, help="max gradient norm, 0 for none (default 1)")
    parser.add_argument("--no-keep-best", action="store_true",
                        help="write the tuned weights even if the 500-step distance got worse")
    add_estimator_arguments(parser)
    parser.add_argument("--seed", type=int, default=0, help="draws of the stochastic estimators (default 0)")
    add_sim_arguments(parser)
    parser.add_argument("--out", required=True, metavar="G2.npz", help="write the tuned genome here")
    parser.add_argument("--json", action="store_true", help="print JSON")


def tape_bytes(sim, steps: int, horizon: int | None) -> int:
    """Memory of one genome's fine-tuning simulators: the forward run to the last window start and
    the tape of every window (see `sandbox.grad.tape.GradientSimulator`)."""
    from sandbox.grad.tape import window_starts
    from sandbox.sim.simulator import simulator_bytes

    starts = window_starts(steps, horizon)
    window = steps if len(starts) == 1 else horizon
    lead = simulator_bytes(sim, 1, starts[-1], differentiable=True) if starts[-1] > 0 else 0
    return lead + simulator_bytes(sim, len(starts), window, differentiable=True)


def run(args) -> int:
    from sandbox.commands.output import genome_world, make_place, output_file
    from sandbox.grad.finetune import FinetuneConfig, finetune
    from sandbox.genome import load_genome, save_genome
    from sandbox.files import to_json, versions
    from sandbox.sim.memory import check_fits
    from sandbox.sim.rollout import check_steps

    out = output_file(args.out, "--out", ".npz")
    if args.horizon < 0 or args.clip < 0:
        raise UsageError("--horizon and --clip must be >= 0")
    steps = check_steps(args.steps)
    genome = load_genome(args.genome)
    sim = genome_world(args, args.genome)
    config = FinetuneConfig(iterations=args.iterations, horizon=args.horizon or None, steps=steps, lr=args.lr,
                            optimizer=args.optimizer, clip=args.clip or None, smoothing=sim.contact_smoothing,
                            keep_best=not args.no_keep_best, estimator=estimator_from_args(args), seed=args.seed)
    check_fits(tape_bytes(sim, steps, config.horizon), f"the tapes of {steps} steps in windows of {config.horizon or steps}")
    make_place(out)
    world = sim.replace(contact_smoothing=0.0)  # tuned smoothed, scored (and replayed) exact
    result = finetune(genome, config, world)
    save_genome(pathlib.Path(args.out), result.genomes, sim=world)
    stopped = int(result.stopped_at[0])
    report = {
        "genome": args.genome, "out": args.out, "config": dataclasses.asdict(config), "sim": sim.to_dict(),
        "before": float(result.before[0]), "after": float(result.after[0]), "kept_tuned": bool(result.kept[0]),
        "grad_norms": result.grad_norms[:, 0].tolist(), "objective": result.objective[:, 0].tolist(),
        "non_finite_share": result.non_finite[:, 0].tolist(),
        # the iteration whose gradient had a non-finite entry: the weights stayed there from then on
        "non_finite_gradient": stopped >= 0, "stopped_at": stopped if stopped >= 0 else None,
        "forward_steps": result.forward_steps, "differentiated_steps": result.differentiated_steps,
        "null_means": NULL_MEANS, "versions": versions(),
    }
    if args.json:
        print(to_json(report))
        return 0
    norms = result.grad_norms[:, 0]
    print(f"{args.genome}: {steps}-step distance {report['before']:.4f} m -> {report['after']:.4f} m after "
          f"{args.iterations} iterations (horizon {config.horizon or steps}, lr {args.lr}); "
          f"{'tuned weights' if report['kept_tuned'] else 'original weights (tuning did not help)'} written to {args.out}; "
          f"median |grad| {np.nanmedian(norms) if np.isfinite(norms).any() else float('nan'):.3g}"
          f"{'' if stopped < 0 else f'; the gradient was not finite at iteration {stopped}: tuning stopped there'}")
    return 0
