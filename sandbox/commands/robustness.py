"""`sandbox robustness`: the paper's robustness study of one controller (friction, gravity,
masses, disabled legs), all conditions in one batched simulation."""

from __future__ import annotations

import hashlib
import pathlib

from sandbox.sim.config import add_sim_arguments
from sandbox.errors import UsageError
from sandbox.options import add_threads_argument

RECORD_COPIES = 4  # the device records, their float64 host copies and the torso paths


def add_arguments(parser) -> None:
    parser.add_argument("genome", metavar="GENOME.npz", help="the controller (a genome file)")
    parser.add_argument("--steps", type=int, default=5000, help="control steps per condition (default 5000, the paper's)")
    add_threads_argument(parser, 1)
    add_sim_arguments(parser)  # the base world that every condition changes
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="write robustness.json, robustness.md, paths.npz and paths.png into this new directory")
    parser.add_argument("--json", action="store_true", help="print robustness.json's content")


def run(args) -> int:
    from sandbox.commands.output import genome_world, wrote
    from sandbox.genome import load_genome
    from sandbox.files import check_output_dir
    from sandbox.sim.memory import check_fits, simulator_bytes
    from sandbox.studies.robustness import PAPER_CONDITIONS, robustness, robustness_markdown, write_results
    from sandbox.files import to_json, versions
    from sandbox.sim.rollout import check_steps

    if args.out is not None:
        check_output_dir(pathlib.Path(args.out))  # before the simulation, not after it
    steps = check_steps(args.steps)
    genome = load_genome(args.genome)
    base = genome_world(args, args.genome)  # the conditions perturb the genome's own world
    check_fits(RECORD_COPIES * simulator_bytes(base, len(PAPER_CONDITIONS), steps, record=True),
               f"recording {len(PAPER_CONDITIONS)} conditions of {steps} steps")
    result = robustness(genome, steps=steps, base=base, conditions=PAPER_CONDITIONS, threads=args.threads)
    record = {
        "genome": args.genome, "genome_sha256": hashlib.sha256(pathlib.Path(args.genome).read_bytes()).hexdigest(),
        "steps": result.steps, "base": base.to_dict(),
        "worlds": {c.name: cfg.to_dict() for c, cfg in zip(result.conditions, result.configs)},
        "versions": versions(),
    }
    if args.out is not None:
        write_results(args.out, result, record)
    if args.json:
        print(to_json({**record, "rows": result.rows}))
    else:
        print(robustness_markdown(result), end="")
    if args.out is not None:
        wrote(f"wrote {args.out}/ (robustness.json, robustness.md, paths.npz, paths.png); "
              f"the table: {pathlib.Path(args.out) / 'robustness.md'}", args.json)
    return 0
