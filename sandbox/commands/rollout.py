"""`sandbox rollout`: simulate one creature with a built-in gait or a genome."""

from __future__ import annotations


from sandbox.options import genome_file
from sandbox.sim.config import add_sim_arguments, sim_config_from_args
from sandbox.sim.rollout import GAITS

RECORD_COPIES = 4  # the device records, their float64 host copies and the trajectory's slices


def add_arguments(parser) -> None:
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--gait", choices=GAITS, default=None,
                        help="zero: hold zero targets; off: motors off; sine: the built-in open-loop trot")
    source.add_argument("--genome", default=None, metavar="FILE.npz", type=genome_file,
                        help="a genome file, or champion: the shipped controller")
    parser.add_argument("--steps", type=int, default=500, help="control steps of 1/60 s (default 500)")
    add_sim_arguments(parser)
    parser.add_argument("--out", default=None, metavar="traj.npz", help="write the trajectory here")
    parser.add_argument("--json", action="store_true", help="print a JSON summary")


def run(args) -> int:
    from sandbox.commands.output import genome_world, make_place, output_file, wrote
    from sandbox.files import to_json
    from sandbox.genome import load_genome
    from sandbox.sim.memory import check_fits
    from sandbox.sim.simulator import simulator_bytes
    from sandbox.sim.rollout import check_steps, rollout

    out = output_file(args.out, "--out", ".npz") if args.out is not None else None
    steps = check_steps(args.steps)
    controller = load_genome(args.genome) if args.genome is not None else (args.gait or "zero")
    sim = genome_world(args, args.genome) if args.genome is not None else sim_config_from_args(args)
    if out is not None:
        check_fits(RECORD_COPIES * simulator_bytes(sim, 1, steps, record=True), f"recording {steps} steps")
        make_place(out)
    result = rollout(controller, steps=steps, sim=sim, record=out is not None)
    if out is not None:
        result.trajectory.save(out)
    summary = result.summary()
    summary["controller"] = args.genome if args.genome is not None else controller
    if args.json:
        print(to_json(summary))
    else:
        x, y, z = result.final_torso
        print(f"{summary['controller']}: distance {result.distance:.4f} m after {result.steps} steps "
              f"({result.steps * result.dt:.2f} s simulated), torso at ({x:.3f}, {y:.3f}, {z:.3f}), valid {result.valid}")
    if out is not None:
        wrote(f"wrote {out} ({steps + 1} samples); watch it with: sandbox view {out} --html {out.with_suffix('.html')}",
              args.json)
    return 0
