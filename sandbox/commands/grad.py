"""`sandbox grad`: the distance after N steps and its gradient w.r.t. a genome's weights.

The distance is exactly what `sandbox rollout --genome G --steps N` reports with the same options
(smoothed contact included, if --contact-smoothing is set; the JSON says so). With --check, the
tape gradient is compared with central finite differences of ordinary rollouts on a few weights.
With --estimator other than pathwise, the gradient is that estimator's (`sandbox.grad.estimators`) and
the JSON adds its cost and diagnostics.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.grad.timing import GRAD_COST
from sandbox.options import genome_file
from sandbox.sim.config import add_sim_arguments
from sandbox.errors import UsageError

EPS_RANGE = (1e-6, 1.0)  # finite-difference steps on O(1) float32 weights
# JSON has no NaN or infinity; strict parsers reject them, so they are written as null.
NULL_MEANS = ("null stands for a non-finite value (inf or NaN), which strict JSON cannot hold: a gradient "
              "entry or norm that overflowed float32 or came from an undefined adjoint (see 'finite')")


def add_estimator_arguments(parser) -> None:
    from sandbox.grad.estimators import KINDS, EstimatorConfig

    default = EstimatorConfig()
    parser.add_argument("--estimator", choices=KINDS, default=default.kind,
                        help="gradient estimator (default pathwise: the tape's gradient)")
    parser.add_argument("--samples", type=int, default=default.samples,
                        help=f"perturbations (smoothed) or antithetic pairs (zeroth, alpha) (default {default.samples})")
    parser.add_argument("--sigma", type=float, default=default.sigma,
                        help=f"perturbation scale of the weights (default {default.sigma})")
    parser.add_argument("--bias-tolerance", type=float, default=default.bias_tolerance,
                        help=f"alpha: tolerated disagreement in standard errors of the zeroth-order estimate "
                             f"(default {default.bias_tolerance})")


def estimator_from_args(args):
    from sandbox.grad.estimators import EstimatorConfig

    return EstimatorConfig(args.estimator, args.samples, args.sigma, args.bias_tolerance)


def add_arguments(parser) -> None:
    parser.add_argument("--genome", required=True, metavar="FILE.npz", type=genome_file,
                        help="a genome file, or champion: the shipped controller")
    parser.add_argument("--steps", type=int, default=500, help="control steps of 1/60 s (default 500)")
    add_sim_arguments(parser)
    parser.add_argument("--check", type=int, default=0, metavar="K",
                        help="also compare with central finite differences on K random weights")
    parser.add_argument("--eps", type=float, default=1e-3, help="finite-difference step (default 1e-3)")
    add_estimator_arguments(parser)
    parser.add_argument("--seed", type=int, default=0, help="draws of the stochastic estimators (default 0)")
    parser.add_argument("--grad-cost", type=float, default=GRAD_COST,
                        help=f"cost of a differentiated creature-step in forward steps, for 'cost' (default {GRAD_COST})")
    parser.add_argument("--json", action="store_true", help="print JSON (the full gradient arrays included)")


def run(args) -> int:
    from sandbox.commands.output import genome_world
    from sandbox.grad import estimators
    from sandbox.grad import tape
    from sandbox.genome import load_genome
    from sandbox.files import to_json, versions
    from sandbox.sim.memory import check_fits
    from sandbox.sim.simulator import simulator_bytes
    from sandbox.sim.rollout import check_steps, evaluate_genomes

    steps = check_steps(args.steps)
    if args.check < 0:
        raise UsageError(f"--check must be >= 0, got {args.check}")
    if not EPS_RANGE[0] <= args.eps <= EPS_RANGE[1]:  # NaN and inf fail too
        raise UsageError(f"--eps must be in [{EPS_RANGE[0]:g}, {EPS_RANGE[1]:g}] (float32 weights cannot resolve a "
                         f"smaller step; a larger one measures no derivative), got {args.eps}")
    config = estimator_from_args(args)
    genome = load_genome(args.genome)
    sim = genome_world(args, args.genome)
    check_fits(simulator_bytes(sim, 1, steps, differentiable=True), f"the tape of {steps} steps")
    est = estimators.estimate(genome, config, sim, steps, np.random.default_rng(args.seed), grad_cost=args.grad_cost)
    flat = est.flat[0]
    own = evaluate_genomes(genome, steps, sim)  # bit for bit the tape's distance (not in the cost)
    report = {
        "genome": args.genome, "steps": steps, "distance": float(own.distance[0]), "valid": bool(own.valid[0]),
        "smoothed": sim.contact_smoothing > 0, "sim": sim.to_dict(), "precision": "float32",
        "estimator": dataclasses.asdict(config), "seed": args.seed,
        "finite": bool(est.finite[0]), "grad_norm": float(np.sqrt((flat ** 2).sum())),
        "non_finite_share": float(np.mean(~np.isfinite(flat))),
        "forward_steps": est.forward_steps, "differentiated_steps": est.differentiated_steps,
        "grad_cost": args.grad_cost, "cost": est.cost,
        "info": {k: np.asarray(v)[0].item() for k, v in est.info.items()},
        "d_w_ih": est.d_w_ih[0].tolist(), "d_w_ho": est.d_w_ho[0].tolist(), "null_means": NULL_MEANS,
        "versions": versions(),
    }
    if args.check:
        report["check"] = tape.check_grad(genome, steps, sim, entries=args.check, eps=args.eps)
    if args.json:
        print(to_json(report))
        return 0
    print(_line(args.genome, steps, sim, report))
    if args.check:
        c = report["check"]
        figures = (f"relative error {c['relative_error']:.3g}, cosine {c['cosine']:.3f}" if c["finite"]
                   else "the tape's gradient is not finite")
        print(f"finite differences on {len(c['entries'])} weights: {figures}, signs agree {c['sign_agreement']:.0%}")
    return 0


def _line(genome: str, steps: int, sim, report: dict) -> str:
    smoothing = f", contact smoothed over {sim.contact_smoothing} m" if report["smoothed"] else ""
    distance = f"distance {report['distance']:.4f} m after {steps} steps"
    norm = f"{report['grad_norm']:.4g}" if report["finite"] else "not finite"
    return (f"{genome}: {distance}{smoothing}; {report['estimator']['kind']} |grad| {norm}, non-finite share "
            f"{report['non_finite_share']:.3g}; cost {report['cost']:.4g} creature-steps")
