"""`sandbox robustness`: the paper's robustness study of one controller (friction, gravity,
masses, disabled legs), all conditions in one batched simulation; or of several side by side
(`sandbox.studies.robustness.side_by_side`): genome files and run directories, labelled, and groups of
them (a method's seeds) summarised by their median.

    sandbox robustness assets/champion.npz --out robust/champion
    sandbox robustness champion=assets/champion.npz --group plain='runs/plain*' --group robust='runs/robust*'
"""

from __future__ import annotations

import hashlib
import pathlib

from sandbox.sim.config import add_sim_arguments
from sandbox.errors import UsageError
from sandbox.options import add_threads_argument

RECORD_COPIES = 4  # the device records, their float64 host copies and the torso paths


def add_arguments(parser) -> None:
    parser.add_argument("controllers", nargs="*", metavar="[LABEL=]GENOME.npz|RUN_DIR",
                        help="the controller: a genome file (champion: the shipped one) or a run directory (its "
                             "farthest front member); several (or a LABEL=, or any --group) compare them side by side")
    parser.add_argument("--group", action="append", default=[], metavar="NAME=PATTERN",
                        help="every genome file or run directory PATTERN (a glob; quote it) matches, as a group "
                             "NAME whose median share per condition is reported; may be repeated")
    parser.add_argument("--steps", type=int, default=5000, help="control steps per condition (default 5000, the paper's)")
    add_threads_argument(parser, 1)
    add_sim_arguments(parser)  # the base world that every condition changes
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="write robustness.json, robustness.md, paths.npz and paths.png (side by side: "
                             "robustness.json and robustness.md) into this new directory")
    parser.add_argument("--json", action="store_true", help="print robustness.json's content")


def run(args) -> int:
    from sandbox.commands.output import genome_world, wrote
    from sandbox.genome import load_genome
    from sandbox.files import check_output_dir
    from sandbox.sim.memory import check_fits
    from sandbox.sim.simulator import simulator_bytes
    from sandbox.studies.robustness import PAPER_CONDITIONS, robustness, robustness_markdown, write_results
    from sandbox.files import to_json, versions
    from sandbox.sim.rollout import check_steps

    if args.out is not None:
        check_output_dir(pathlib.Path(args.out))  # before the simulation, not after it
    steps = check_steps(args.steps)
    controllers = controllers_from_args(args)
    if len(controllers) > 1 or any(_labelled(text)[2] for text in args.controllers):
        return _side_by_side(args, controllers, steps)
    genome_file = str(controllers[0].genome_path)
    genome = load_genome(genome_file)
    base = genome_world(args, genome_file)  # the conditions perturb the genome's own world
    check_fits(RECORD_COPIES * simulator_bytes(base, len(PAPER_CONDITIONS), steps, record=True),
               f"recording {len(PAPER_CONDITIONS)} conditions of {steps} steps")
    result = robustness(genome, steps=steps, base=base, conditions=PAPER_CONDITIONS, threads=args.threads)
    record = {
        "genome": genome_file, "genome_sha256": hashlib.sha256(pathlib.Path(genome_file).read_bytes()).hexdigest(),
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


def controllers_from_args(args) -> list:
    """The controllers named: positional [LABEL=]PATH ones, then each group's matches in name order."""
    import glob

    from sandbox.studies.robustness import Controller

    controllers = [Controller(*_labelled(text)[:2]) for text in args.controllers]
    for text in args.group:
        name, sep, pattern = text.partition("=")
        if not (sep and name and pattern):
            raise UsageError(f"--group must look like NAME=PATTERN, got {text!r}")
        matches = sorted(glob.glob(pattern))
        if not matches:
            raise UsageError(f"--group {text}: no genome file or run directory matches {pattern!r}")
        other = [m for m in matches if not (m.endswith(".npz") or pathlib.Path(m).is_dir())]
        if other:
            raise UsageError(f"--group {text}: {other[0]} is neither a genome file (.npz) nor a run directory; "
                             "narrow the pattern")
        controllers += [Controller(_default_label(path), path, name) for path in matches]
    if not controllers:
        raise UsageError("name a controller: a genome file, a run directory or a --group")
    labels = [c.label for c in controllers]
    twice = sorted({label for label in labels if labels.count(label) > 1})
    if twice:
        raise UsageError(f"two controllers are labelled {twice[0]!r}; name them LABEL=PATH")
    return controllers


def _labelled(text: str) -> tuple[str, str, bool]:
    """(label, path, whether the label was given) of LABEL=PATH, or of a bare PATH (an existing path
    with '=' in it is a path); a PATH `champion` names the shipped controller."""
    from sandbox.sim.genome_files import shipped_genome

    label, sep, path = text.partition("=")
    if sep and label and path and "/" not in label and not pathlib.Path(text).exists():
        return label, shipped_genome(path), True
    return _default_label(text), shipped_genome(text), False


def _default_label(path: str) -> str:
    name = pathlib.Path(path).name
    return name[:-4] if name.endswith(".npz") else name


def _side_by_side(args, controllers: list, steps: int) -> int:
    from sandbox.commands.output import genome_world, wrote
    from sandbox.files import to_json, versions
    from sandbox.sim.memory import check_fits
    from sandbox.sim.simulator import simulator_bytes
    from sandbox.studies.robustness import PAPER_CONDITIONS, side_by_side, side_by_side_markdown, write_side_by_side

    bases = [genome_world(args, str(c.genome_path)) for c in controllers]  # each in its own world, changed alike
    check_fits(simulator_bytes(bases[0], len(PAPER_CONDITIONS), steps), f"{len(PAPER_CONDITIONS)} conditions of {steps} steps")
    result = side_by_side(controllers, steps=steps, bases=bases, threads=args.threads)
    record = {"versions": versions()}
    if args.out is not None:
        write_side_by_side(args.out, result, record)
    print(to_json({**record, **result}) if args.json else side_by_side_markdown(result), end="\n" if args.json else "")
    if args.out is not None:
        wrote(f"wrote {args.out}/ (robustness.json, robustness.md); the table: {pathlib.Path(args.out) / 'robustness.md'}",
              args.json)
    return 0
