"""`sandbox evolve`: one evolution run (Pareto-frontier Differential Evolution unless `--method`
names another) into a run directory.

Progress on stderr (generation, simulations done, best distance, front size); stdout gets a short
table of the final front, or with `--json` the run's summary. Run again after an interruption to
continue it (`sandbox.evolution.evolve`). Defaults come from `EvolveConfig` and the method's
`Config`, whose fields are the method options (`sandbox.evolution.methods.settings`).
"""

from __future__ import annotations

import argparse
import sys

from sandbox.sim.config import add_sim_arguments, sim_config_from_args
from sandbox.options import add_objective_argument, add_threads_argument, add_world_arguments


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sandbox.evolution.evolve import EvolveConfig
    from sandbox.evolution.methods import METHODS
    from sandbox.evolution.methods.settings import add_method_arguments

    run = EvolveConfig()
    parser.add_argument("--method", choices=tuple(METHODS), default=run.method, metavar="NAME",
                        help=f"the evolution method, one of {', '.join(METHODS)} (default {run.method}: the paper's "
                             "PDE); its settings are the options below")
    paper = parser.add_argument_group("the run")
    paper.add_argument("--generations", metavar="G", type=int, default=run.generations,
                       help="evaluated populations, the initial one included, so M x G = 600 genotypes as "
                            "in the paper; about 500 simulations, since survivors are not re-simulated "
                            f"(default {run.generations})")
    paper.add_argument("--steps", metavar="T", type=int, default=run.steps,
                       help=f"control steps per rollout (default {run.steps})")
    paper.add_argument("--seed", metavar="N", type=int, default=run.seed,
                       help=f"seed of every random draw (default {run.seed})")
    add_objective_argument(paper)
    paper.add_argument("--motion", choices=("front", "best", "none"), default="front",
                       help="re-simulate every final front member (front, the default), the farthest (best) or none "
                            "for 5000 steps and record its 5000-step distance and whether it still moves over steps "
                            "4000-5000 (about 2 %% of a paper-setting run per member)")
    add_method_arguments(parser, METHODS.values())  # pde's are the paper's settings and its ambiguous choices
    add_sim_arguments(parser)
    add_world_arguments(parser, test=True)
    add_threads_argument(parser, run.threads)
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="run directory to create (new or empty); an interrupted run into DIR is resumed")
    parser.add_argument("--json", action="store_true", help="print the run's summary as JSON on stdout")


def config_from_args(args: argparse.Namespace):
    from sandbox.evolution.evolve import evolve_config
    from sandbox.evolution.methods import METHODS
    from sandbox.evolution.methods.settings import given_settings

    given = given_settings(args, METHODS.values())
    return evolve_config(args.method, given, generations=args.generations, seed=args.seed, steps=args.steps,
                         threads=args.threads, sim=sim_config_from_args(args), where=f"--method {args.method}",
                         objective=args.objective, motion=args.motion, worlds=args.worlds, aggregate=args.aggregate,
                         test_worlds=args.test_worlds)


def run(args: argparse.Namespace) -> int:
    from sandbox import files
    from sandbox.commands.progress import ProgressBar
    from sandbox.evolution.evolve import check_fits_memory, evolve, still_moving_count, summary, walking_count

    config = config_from_args(args)
    files.check_output_dir(args.out)  # the cheap checks first, then the memory, before anything is written
    check_fits_memory(config, f"a population of {config.settings.population}")
    with ProgressBar(config.generations, "evolve gen", unit="gen") as bar:  # "evolve gen 3/20  sims ..."
        def progress(info):
            survivors = f"  survivors {info['survivors']}" if "survivors" in info else ""
            bar.update(info["generation"] + 1, f"sims {info['evaluations']}  best {info['best_distance']:.3f} m  "
                       f"front {info['front_size']}{survivors}")

        def resuming(done):
            bar.note(f"sandbox: resuming {args.out} from generation {done + 1} of {config.generations} "
                      f"({done} done before it stopped)")

        result = evolve(config, progress=progress, out_dir=args.out, resuming=resuming)
    run = result.run
    if args.json:
        print(files.to_json({**summary(run), "out": str(result.out_dir)}))
    else:
        print("hidden_units  distance [m]  5000 steps [m]  steps 4000-5000 [m]  genome")
        for member in run["front"]:
            long = (f"{member['distance_5000']:14.4f}  {member['last_fifth']:19.4f}" if "last_fifth" in member
                    else f"{'-':>14}  {'-':>19}")
            print(f"{member['hidden_units']:12d}  {member['distance']:12.4f}  {long}  {result.out_dir / member['genome']}")
    best = max(range(len(run["front"])), key=lambda k: run["front"][k]["distance"])
    moving = still_moving_count(run)
    if moving is not None:
        from sandbox.sim.motion import STILL_MOVING_M

        print(f"{moving[0]} of {moving[1]} front members measured still move over steps 4000-5000 of a 5000-step "
              f"re-simulation (more than {STILL_MOVING_M} m)", file=sys.stderr)
    walking = walking_count(run)
    if walking is not None:
        print(f"{walking[0]} of {walking[1]} walk by the gait criterion over steps 1000-5000 (the farthest's gait "
              f"card: sandbox gait {result.out_dir})", file=sys.stderr)
    held_out = held_out_line(run)
    if held_out:
        print(held_out, file=sys.stderr)
    each = f" in each of {len(config.worlds)} worlds" if config.worlds is not None else ""
    # a walker only where the gait criterion says so; otherwise the farthest is just the farthest
    who = "walker" if walking is not None and walking[0] > 0 and run["front"][best].get("walks") else "member"
    print(f"wrote {result.out_dir} ({run['evaluations']} simulations{each} in {run['wall_seconds']:.1f} s; front.png "
          f"shows the front); watch the farthest {who}: sandbox view {result.out_dir} --member {best}",
          file=sys.stderr)
    return 0


def held_out_line(run: dict) -> str | None:
    """How the farthest front member fares in the held-out test worlds, if the run measured them."""
    best = max(run["front"], key=lambda m: m["distance"])
    if "test_distance" not in best:
        return None
    test = run["config"]["test_worlds"]
    kept = sum(d >= 0.5 * best["base_distance"] for d in best["test_distance"].values())
    return (f"held-out worlds ({test['set']}, {test['steps']} steps): the farthest member keeps at least half its "
            f"distance in the run's world ({best['base_distance']:.3f} m) in {kept} of {len(best['test_distance'])}; "
            "run.json has every member's")
