"""Command-line options that the commands and the studies' own entry points share, defined once.

Below both (no import but argparse), so a study's `main` needs no upward import and a command's
parser no Warp. A bad value is argparse's one line naming the option, which `sandbox` and the
studies turn into `...: error: argument --threads: must be a positive integer, not '0'`, exit 2.
"""

from __future__ import annotations

import argparse


def positive_int(text: str) -> int:
    """An argparse type: a positive integer, else argparse's one-line error naming the option."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, not {text!r}")
    return value


def add_threads_argument(parser, default: int, option: str = "--threads", each: str = "") -> None:
    """The simulator's CPU threads, asked for alike by every command (`each`: " per cell", ...)."""
    parser.add_argument(option, metavar="K", type=positive_int, default=default,
                        help=f"simulator CPU threads{each} (default {default})")


def genome_file(text: str) -> str:
    """An argparse type: a genome file's path, or the name of a shipped controller (`champion`)."""
    from sandbox.sim.genome_files import shipped_genome  # numpy and the SimConfig only: no Warp

    return shipped_genome(text)


def objective_spec(text: str) -> str:
    """An argparse type: an objective of `sandbox.sim.objectives` (NAME or NAME:N), checked there."""
    from sandbox.errors import UsageError
    from sandbox.sim.objectives import Objective  # numpy only: no Warp

    try:
        return Objective.parse(text).spec
    except UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_objective_argument(parser) -> None:
    """What a rollout scores, asked for alike by evolve and compare."""
    parser.add_argument("--objective", metavar="NAME[:N]", type=objective_spec, default="distance",
                        help="what a rollout scores: distance (default: the paper's), last_window[:L] (displacement "
                             "over the last L steps, default 100), weighted_windows[:K] (K windows, later ones weighted "
                             "more, default 5), min_windows[:K] (K times the smallest of K windows' displacements), "
                             "long_episode[:S] (distance over S steps, default 2500; costs S creature-steps), "
                             "transfer_min (also transfer-min: the smaller of the sandbox's and MuJoCo's distances; "
                             "needs sandbox[mujoco]); formulas in docs/reference/evolution.md")


def aggregate_spec(text: str) -> str:
    """An argparse type: an aggregate of `sandbox.sim.worlds` (mean, min, quantile:Q), checked there."""
    from sandbox.errors import UsageError
    from sandbox.sim.worlds import Aggregate  # numpy and the SimConfig only: no Warp

    try:
        return Aggregate.parse(text).spec
    except UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_world_arguments(parser, test: bool = False) -> None:
    """Evolution over a set of worlds, asked for alike by evolve, compare and sweep (`test`: and the
    held-out set the final front is re-scored in)."""
    group = parser.add_argument_group("a set of worlds (docs/reference/worlds.md)")
    group.add_argument("--worlds", metavar="SET", default=None,
                       help="score every genome in each world of SET, in one batch, changed from the run's world: "
                            "paper (the robustness study's 14 perturbed worlds), random:N (N worlds drawn from the "
                            "seed), or a TOML file of [[world]] tables; every world's creature-steps count")
    group.add_argument("--aggregate", metavar="mean|min|quantile:Q", type=aggregate_spec, default="mean",
                       help="a genome's fitness over the worlds: their mean (default), their min, or their Q-quantile")
    if test:
        group.add_argument("--test-worlds", metavar="SET", default=None,
                           help="re-score every final front member in each world of SET (held out: no world of "
                                "--worlds), over the run's episode; run.json gets each one's distances")
