"""`sandbox grad`: the distance after N steps and its gradient w.r.t. a genome's weights.

The distance is exactly what `sandbox rollout --genome G --steps N` reports with the same options
(smoothed contact included, if --contact-smoothing is set; the JSON says so). With --check, the
tape gradient is compared with central finite differences of ordinary rollouts on a few weights.
"""

from __future__ import annotations

import json

import numpy as np

from sandbox.config import add_sim_arguments, sim_config_from_args
from sandbox.errors import UsageError

EPS_RANGE = (1e-6, 1.0)  # finite-difference steps on O(1) float32 weights


def add_arguments(parser) -> None:
    parser.add_argument("--genome", required=True, metavar="FILE.npz", help="a genome file")
    parser.add_argument("--steps", type=int, default=500, help="control steps of 1/60 s (default 500)")
    add_sim_arguments(parser)
    parser.add_argument("--check", type=int, default=0, metavar="K",
                        help="also compare with central finite differences on K random weights")
    parser.add_argument("--eps", type=float, default=1e-3, help="finite-difference step (default 1e-3)")
    parser.add_argument("--json", action="store_true", help="print JSON (the full gradient arrays included)")


def run(args) -> int:
    from sandbox import gradients
    from sandbox.genome import load_genome
    from sandbox.io import versions
    from sandbox.memory import check_fits, simulator_bytes
    from sandbox.rollout import check_steps

    steps = check_steps(args.steps)
    if args.check < 0:
        raise UsageError(f"--check must be >= 0, got {args.check}")
    if not EPS_RANGE[0] <= args.eps <= EPS_RANGE[1]:  # NaN and inf fail too
        raise UsageError(f"--eps must be in [{EPS_RANGE[0]:g}, {EPS_RANGE[1]:g}] (float32 weights cannot resolve a "
                         f"smaller step; a larger one measures no derivative), got {args.eps}")
    sim = sim_config_from_args(args)
    genome = load_genome(args.genome)
    check_fits(simulator_bytes(sim, 1, steps, differentiable=True), f"the tape of {steps} steps")
    result = gradients.distance_grad(genome, steps, sim)
    finite = np.isfinite(result.d_w_ih).all() and np.isfinite(result.d_w_ho).all()
    report = {
        "genome": args.genome, "steps": steps, "distance": float(result.distance[0]), "valid": bool(result.valid[0]),
        "smoothed": sim.contact_smoothing > 0, "sim": sim.to_dict(), "precision": "float32",
        "grad_norm": float(result.norm[0]),
        "non_finite_share": float(np.mean(~np.isfinite(np.concatenate([result.d_w_ih.ravel(), result.d_w_ho.ravel()])))),
        "d_w_ih": result.d_w_ih[0].tolist(), "d_w_ho": result.d_w_ho[0].tolist(), "versions": versions(),
    }
    if args.check:
        report["check"] = gradients.check_grad(genome, steps, sim, entries=args.check, eps=args.eps)
    if args.json:
        print(json.dumps(report, indent=2, sort_keys=True))
        return 0
    smoothing = f", contact smoothed over {sim.contact_smoothing} m" if report["smoothed"] else ""
    print(f"{args.genome}: distance {report['distance']:.4f} m after {steps} steps{smoothing}; "
          f"|grad| {report['grad_norm']:.4g}, non-finite share {report['non_finite_share']:.3g}"
          f"{'' if finite else ' (gradient not finite)'}")
    if args.check:
        c = report["check"]
        print(f"finite differences on {len(c['entries'])} weights: relative error {c['relative_error']:.3g}, "
              f"cosine {c['cosine']:.3f}, signs agree {c['sign_agreement']:.0%}")
    return 0
