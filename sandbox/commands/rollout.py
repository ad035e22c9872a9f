"""`sandbox rollout`: simulate one creature with a built-in gait or a genome."""

from __future__ import annotations

import json

from sandbox.config import add_sim_arguments, sim_config_from_args
from sandbox.errors import UsageError
from sandbox.rollout import GAITS


def add_arguments(parser) -> None:
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--gait", choices=GAITS, default=None,
                        help="zero: hold zero targets; off: motors off; sine: the built-in open-loop trot")
    source.add_argument("--genome", default=None, metavar="FILE.npz", help="a genome file")
    parser.add_argument("--steps", type=int, default=500, help="control steps of 1/60 s (default 500)")
    add_sim_arguments(parser)
    parser.add_argument("--out", default=None, metavar="traj.npz", help="write the trajectory here")
    parser.add_argument("--json", action="store_true", help="print a JSON summary")


def run(args) -> int:
    from sandbox.genome import load_genome
    from sandbox.rollout import rollout

    if args.out is not None and not args.out.endswith(".npz"):
        raise UsageError(f"--out must name an .npz file, got {args.out!r}")
    sim = sim_config_from_args(args)
    if args.genome is not None:
        controller = load_genome(args.genome)
    else:
        controller = args.gait or "zero"
    result = rollout(controller, steps=args.steps, sim=sim, record=args.out is not None)
    if args.out is not None:
        result.trajectory.save(args.out)
    summary = result.summary()
    summary["controller"] = args.genome if args.genome is not None else controller
    if args.json:
        print(json.dumps(summary, indent=2, sort_keys=True))
    else:
        x, y, z = result.final_torso
        print(f"{summary['controller']}: distance {result.distance:.4f} m after {result.steps} steps "
              f"({result.steps * result.dt:.2f} s), torso at ({x:.3f}, {y:.3f}, {z:.3f}), valid {result.valid}")
    return 0
