"""`sandbox gait`: does a controller walk? Its gait card by the gait criterion (`sandbox.sim.gait`).

    sandbox gait assets/champion.npz --out runs/champion-gait.png
    sandbox gait runs/s1 --json                   # a run directory: its farthest front member
    sandbox gait --gait sine --friction 5         # a built-in gait, in a changed world
    sandbox gait traj.npz                         # a recording (sandbox rollout --steps 5000 --out)

The controller is re-simulated for 5000 control steps (the criterion's episode) in the world
saved with its genome, changed by the world options; a trajectory file of 5000 steps or more is
judged as recorded (any engine's). The card gives the footfalls, each leg's duty factor, stride
frequency, joint spans, clearance and slip, and the verdict of every part.
"""

from __future__ import annotations

import hashlib
import pathlib

from sandbox.errors import UsageError

RECORD_COPIES = 4  # the device records, their float64 host copies and the trajectory's slices


def add_arguments(parser) -> None:
    from sandbox.sim.config import add_sim_arguments
    from sandbox.sim.rollout import GAITS

    parser.add_argument("controller", nargs="?", default=None, metavar="GENOME.npz|RUN_DIR|TRAJ.npz",
                        help="a genome file, a run directory (its farthest front member), or a recorded trajectory "
                             "of 5000 steps or more (judged as recorded)")
    parser.add_argument("--gait", choices=GAITS, default=None,
                        help="a built-in gait instead: zero (hold still), off (motors off), sine (the open-loop trot)")
    add_sim_arguments(parser)
    parser.add_argument("--out", default=None, metavar="CARD.png", help="write the card's figure here")
    parser.add_argument("--json", action="store_true", help="print the card as JSON")


def _controller(args):
    """(controller, label, world, extra record fields) named by the command line."""
    from sandbox.commands.output import genome_world
    from sandbox.genome import load_genome
    from sandbox.sim.config import sim_config_from_args
    from sandbox.studies.robustness import genome_of

    if (args.controller is None) == (args.gait is None):
        raise UsageError("name one controller: a genome file, a run directory, or --gait")
    if args.gait is not None:
        return args.gait, f"gait {args.gait}", sim_config_from_args(args), {}
    if not pathlib.Path(args.controller).exists():
        raise UsageError(f"no genome file or run directory {args.controller}")
    path = genome_of(args.controller)
    genome = load_genome(path)
    if len(genome) != 1:
        raise UsageError(f"{path} holds {len(genome)} genomes; the gait card is of one")
    extra = {"genome": str(path), "genome_sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    return genome, str(args.controller), genome_world(args, str(path)), extra


def _recording(path: str):
    """The `Trajectory` in `path` if it is a trajectory file (trajectory arrays, no genome), else None."""
    import numpy as np

    from sandbox.sim.gait import LONG_STEPS
    from sandbox.sim.trajectory import FIELDS, Trajectory

    try:
        with np.load(path) as data:
            if not set(FIELDS) & set(data.files) or "w_ih" in data.files:
                return None
    except Exception:  # not an .npz at all: load_genome will say so
        return None
    traj = Trajectory.load(path)
    if traj.steps < LONG_STEPS:
        raise UsageError(f"trajectory {path} has {traj.steps} steps; the gait criterion reads steps 1000-{LONG_STEPS}")
    return traj


def _judge_recording(args, traj) -> int:
    from sandbox.files import to_json
    from sandbox.sim.config import option_name
    from sandbox.studies.gait_card import card_text, gait_card

    given = [name for name, value in vars(args).items() if name not in ("controller", "gait", "out", "json", "command")
             and value not in (None, [], False)]
    if given:
        raise UsageError(f"a trajectory file is judged as recorded: drop {option_name(given[0])}")
    card = gait_card(traj, args.controller, None)
    print(to_json(card) if args.json else card_text(card, traj), end="\n" if args.json else "")
    return _write_card(args, traj, card)


def _write_card(args, traj, card) -> int:
    if args.out is not None:
        import matplotlib

        matplotlib.use("Agg")  # a file, never a window
        import matplotlib.pyplot as plt

        from sandbox.commands.output import make_place, output_file, wrote
        from sandbox.files import save_figure
        from sandbox.studies.gait_card import plot_card

        out = output_file(args.out, "--out", ".png")
        make_place(out)
        fig = plot_card(traj, card)
        save_figure(fig, out)
        plt.close(fig)
        wrote(f"wrote {out}", args.json)
    return 0


def run(args) -> int:
    from sandbox.commands.output import output_file
    from sandbox.files import to_json
    from sandbox.sim.gait import LONG_STEPS
    from sandbox.sim.memory import check_fits
    from sandbox.sim.simulator import simulator_bytes
    from sandbox.sim.rollout import rollout
    from sandbox.studies.gait_card import card_text, gait_card

    if args.out is not None:
        output_file(args.out, "--out", ".png")  # checked before any simulation
    if args.controller is not None and args.gait is None and pathlib.Path(args.controller).is_file():
        traj = _recording(args.controller)
        if traj is not None:
            return _judge_recording(args, traj)
    controller, label, sim, extra = _controller(args)
    check_fits(RECORD_COPIES * simulator_bytes(sim, 1, LONG_STEPS, record=True), f"recording {LONG_STEPS} steps")
    result = rollout(controller, steps=LONG_STEPS, sim=sim, record=True)
    card = gait_card(result.trajectory, label, result.sim, valid=result.valid, extra=extra)
    print(to_json(card) if args.json else card_text(card, result.trajectory), end="\n" if args.json else "")
    return _write_card(args, result.trajectory, card)
