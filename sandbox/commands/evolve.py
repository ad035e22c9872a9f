"""`sandbox evolve`: one Pareto-frontier Differential Evolution run into a run directory.

A progress bar on stderr (generation, simulations done, best distance, front size); stdout gets a
short table of the final front, or with `--json` the run's summary.
"""

from __future__ import annotations

import argparse
import json
import sys

from sandbox import pde
from sandbox.config import add_sim_arguments, sim_config_from_args
from sandbox.pareto import DUPLICATES, FILLS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    paper = parser.add_argument_group("the paper's settings")
    paper.add_argument("--population", metavar="M", type=int, default=30, help="M, at least 3 (default 30)")
    paper.add_argument("--generations", metavar="G", type=int, default=20,
                       help="evaluated populations, the initial one included, so M x G = 600 genotypes as "
                            "in the paper; about 500 simulations, since survivors are not re-simulated "
                            "(default 20)")
    paper.add_argument("--crossover", metavar="CR", type=float, default=0.2, help="CR in [0, 1] (default 0.2)")
    paper.add_argument("--mutation", metavar="MR", type=float, default=0.1,
                       help="MR in [0, 1]: probability and noise std (default 0.1)")
    paper.add_argument("--hidden-max", metavar="H", type=int, default=15,
                       help="hidden units in a genome, 1..15 (default 15)")
    paper.add_argument("--steps", metavar="T", type=int, default=500,
                       help="control steps per rollout (default 500)")
    paper.add_argument("--seed", metavar="N", type=int, default=0, help="seed of every random draw (default 0)")
    choices = parser.add_argument_group("choices where the paper is ambiguous (see sandbox/pde.py)")
    choices.add_argument("--step", choices=pde.STEPS, default="unit",
                         help="draw the N(0,1) crossover ratio per unit, child or weight (default unit)")
    choices.add_argument("--force", choices=pde.FORCES, default="nonzero_cr",
                         help="'at least one variable changed': force one unit unless CR=0, always, or never "
                              "(default nonzero_cr)")
    choices.add_argument("--mutation-scope", choices=pde.MUTATION_SCOPES, default="weight",
                         help="MR applies per weight, unit or child (default weight)")
    choices.add_argument("--fill", choices=FILLS, default="one",
                         help="top the survivors up to 3 one at a time or by whole fronts (default one)")
    choices.add_argument("--duplicates", choices=DUPLICATES, default="keep",
                         help="members with identical objectives: keep all (the paper) or drop all but the oldest")
    add_sim_arguments(parser)
    parser.add_argument("--threads", metavar="K", type=int, default=1, help="simulator CPU threads (default 1)")
    parser.add_argument("--out", required=True, metavar="DIR", help="run directory to create (new or empty)")
    parser.add_argument("--json", action="store_true", help="print the run's summary as JSON on stdout")


class ProgressBar:
    """One line on stderr, redrawn in place on a terminal, one line per generation otherwise."""

    def __init__(self, stream=None, width: int = 20):
        self.stream, self.width = stream or sys.stderr, width  # looked up late: tests swap sys.stderr
        self.in_place = self.stream.isatty()
        self.drawn = False

    def __call__(self, info: dict) -> None:
        done = info["generation"] + 1
        filled = self.width * done // info["generations"]
        line = (f"evolve [{'#' * filled}{'.' * (self.width - filled)}] gen {done}/{info['generations']}"
                f"  sims {info['evaluations']}  best {info['best_distance']:.3f} m"
                f"  front {info['front_size']}  survivors {info['survivors']}")
        self.stream.write(("\r\x1b[K" if self.in_place else "") + line + ("" if self.in_place else "\n"))
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        if self.in_place and self.drawn:
            self.stream.write("\n")


def run(args: argparse.Namespace) -> int:
    from sandbox.evolve import EvolveConfig, evolve, summary

    config = EvolveConfig(
        pde=pde.PDEConfig(population=args.population, generations=args.generations, crossover=args.crossover,
                          mutation=args.mutation, hidden_max=args.hidden_max, seed=args.seed, step=args.step,
                          force=args.force, mutation_scope=args.mutation_scope, fill=args.fill,
                          duplicates=args.duplicates),
        steps=args.steps, threads=args.threads, sim=sim_config_from_args(args),
    )
    bar = ProgressBar()
    try:
        result = evolve(config, progress=bar, out_dir=args.out)
    finally:
        bar.close()
    if args.json:
        print(json.dumps({**summary(result.run), "out": str(result.out_dir)}, sort_keys=True, indent=2))
    else:
        run = result.run
        print(f"wrote {result.out_dir}: {run['evaluations']} simulations in {run['wall_seconds']:.1f} s")
        print("hidden_units  distance [m]  genome")
        for member in run["front"]:
            print(f"{member['hidden_units']:12d}  {member['distance']:12.4f}  {result.out_dir / member['genome']}")
    return 0
