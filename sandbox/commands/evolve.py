"""`sandbox evolve`: one Pareto-frontier Differential Evolution run into a run directory.

Progress on stderr (generation, simulations done, best distance, front size); stdout gets a short
table of the final front, or with `--json` the run's summary. Run again after an interruption to
continue it (`sandbox.evolution.evolve`). Defaults come from `PDEConfig` and `EvolveConfig`.
"""

from __future__ import annotations

import argparse
import sys

from sandbox.evolution import pde
from sandbox.sim.config import add_sim_arguments, sim_config_from_args
from sandbox.evolution.pareto import DUPLICATES, FILLS
from sandbox.options import add_threads_argument

PDE = pde.PDEConfig()  # the defaults


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sandbox.evolution.evolve import EvolveConfig

    run = EvolveConfig()
    paper = parser.add_argument_group("the paper's settings")
    paper.add_argument("--population", metavar="M", type=int, default=PDE.population,
                       help=f"M, at least 3 (default {PDE.population})")
    paper.add_argument("--generations", metavar="G", type=int, default=PDE.generations,
                       help="evaluated populations, the initial one included, so M x G = 600 genotypes as "
                            "in the paper; about 500 simulations, since survivors are not re-simulated "
                            f"(default {PDE.generations})")
    paper.add_argument("--crossover", metavar="CR", type=float, default=PDE.crossover,
                       help=f"CR in [0, 1] (default {PDE.crossover})")
    paper.add_argument("--mutation", metavar="MR", type=float, default=PDE.mutation,
                       help=f"MR in [0, 1]: probability and noise std (default {PDE.mutation})")
    paper.add_argument("--hidden-max", metavar="H", type=int, default=PDE.hidden_max,
                       help=f"hidden units in a genome, 1..15 (default {PDE.hidden_max})")
    paper.add_argument("--steps", metavar="T", type=int, default=run.steps,
                       help=f"control steps per rollout (default {run.steps})")
    paper.add_argument("--seed", metavar="N", type=int, default=PDE.seed,
                       help=f"seed of every random draw (default {PDE.seed})")
    choices = parser.add_argument_group("choices where the paper is ambiguous (see sandbox/evolution/pde.py)")
    choices.add_argument("--step", choices=pde.STEPS, default=PDE.step,
                         help=f"draw the N(0,1) crossover ratio per unit, child or weight (default {PDE.step})")
    choices.add_argument("--force", choices=pde.FORCES, default=PDE.force,
                         help="'at least one variable changed': force one unit unless CR=0, always, or never "
                              f"(default {PDE.force})")
    choices.add_argument("--mutation-scope", choices=pde.MUTATION_SCOPES, default=PDE.mutation_scope,
                         help=f"MR applies per weight, unit or child (default {PDE.mutation_scope})")
    choices.add_argument("--fill", choices=FILLS, default=PDE.fill,
                         help=f"top the survivors up to 3 one at a time or by whole fronts (default {PDE.fill})")
    choices.add_argument("--duplicates", choices=DUPLICATES, default=PDE.duplicates,
                         help="members with identical objectives: keep all (the paper) or drop all but the oldest "
                              f"(default {PDE.duplicates})")
    add_sim_arguments(parser)
    add_threads_argument(parser, run.threads)
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="run directory to create (new or empty); an interrupted run into DIR is resumed")
    parser.add_argument("--json", action="store_true", help="print the run's summary as JSON on stdout")


def config_from_args(args: argparse.Namespace):
    from sandbox.evolution.evolve import EvolveConfig

    return EvolveConfig(
        pde=pde.PDEConfig(population=args.population, generations=args.generations, crossover=args.crossover,
                          mutation=args.mutation, hidden_max=args.hidden_max, seed=args.seed, step=args.step,
                          force=args.force, mutation_scope=args.mutation_scope, fill=args.fill,
                          duplicates=args.duplicates),
        steps=args.steps, threads=args.threads, sim=sim_config_from_args(args),
    )


def run(args: argparse.Namespace) -> int:
    from sandbox import files
    from sandbox.commands.progress import Progress
    from sandbox.evolution.evolve import evolve, summary

    config = config_from_args(args)
    with Progress(config.pde.generations, "evolve", unit="gen") as bar:
        def progress(info):
            bar.update(info["generation"] + 1, f"gen {info['generation'] + 1}/{info['generations']}  sims "
                       f"{info['evaluations']}  best {info['best_distance']:.3f} m  front {info['front_size']}  "
                       f"survivors {info['survivors']}")

        result = evolve(config, progress=progress, out_dir=args.out)
    run = result.run
    if args.json:
        print(files.to_json({**summary(run), "out": str(result.out_dir)}))
    else:
        print("hidden_units  distance [m]  genome")
        for member in run["front"]:
            print(f"{member['hidden_units']:12d}  {member['distance']:12.4f}  {result.out_dir / member['genome']}")
    best = max(range(len(run["front"])), key=lambda k: run["front"][k]["distance"])
    print(f"wrote {result.out_dir} ({run['evaluations']} simulations in {run['wall_seconds']:.1f} s; front.png "
          f"shows the front); watch the farthest walker: sandbox view {result.out_dir} --member {best}",
          file=sys.stderr)
    return 0
