"""Evolve the shipped champion: `sandbox evolve` for a few seeds, watch every member of the final
fronts for the paper's 5000 timesteps, keep the farthest one that is still moving at the end, copy
it to assets/champion.npz and record how it was made in assets/champion.json.

    .venv/bin/python scripts/make_champion.py                      # the settings assets/champion.json records
    .venv/bin/python scripts/make_champion.py --seeds 0 1 --steps 2500 --crossover 0.5 --mutation 0.2 --work runs/champion

Selection: each distinct front genome is re-simulated alone for --watch-steps (5000) steps; a
member is "still moving" when its torso travels more than --moving-min (1 m) horizontally over
the last --moving-window (1000) steps. A gait must not be an artefact of the integration step, so
each still-moving member is watched again with the physics step halved (twice the substeps) and
is "step-converged" when it still moves there too. A step-converged member "qualifies" when it
also transfers (MuJoCo's 500-step distance within --mujoco-within, 20 %, of the sandbox's) and
keeps going (its --watch-steps distance at least --keep-going, 5, times its 500-step one). The
farthest qualifying member at --watch-steps wins (the smaller network on a tie); if there is none,
the farthest step-converged one, then the farthest still-moving one, then the farthest.

Run it again whenever the simulator changes (tests/test_champion.py then fails: the recorded
distance no longer re-simulates). A run directory already in --work made with the same settings is
reused, so an interrupted search resumes.
"""

from __future__ import annotations

import argparse
import datetime
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from sandbox.files import write_json
from sandbox.options import add_threads_argument
from sandbox.sim.config import SimConfig

ROOT = pathlib.Path(__file__).resolve().parent.parent


def evolve_command(seed: int, args, out: pathlib.Path) -> list[str]:
    return ["sandbox", "evolve", "--population", str(args.population), "--generations", str(args.generations),
            "--crossover", str(args.crossover), "--mutation", str(args.mutation),
            "--steps", str(args.steps), "--seed", str(seed), "--threads", str(args.threads), "--out", str(out)]


def _world(sim: dict) -> dict:
    return {k: v for k, v in sim.items() if k != "mjcf"}  # the morphology's path differs between checkouts


def run_seed(seed: int, args, work: pathlib.Path) -> tuple[list[str], dict, pathlib.Path]:
    """(command, run.json, run directory) of one seed's run, reusing a finished one."""
    out = work / f"seed{seed}"
    command = evolve_command(seed, args, out)
    run_json = out / "run.json"
    if run_json.is_file():
        run = json.loads(run_json.read_text())
        pde = run["config"]["pde"]
        same = (pde["population"], pde["generations"], pde["seed"], pde["crossover"], pde["mutation"],
                run["config"]["steps"], _world(run["config"]["sim"])) == (
                    args.population, args.generations, seed, args.crossover, args.mutation, args.steps,
                    _world(SimConfig().to_dict()))  # the defaults' world: a run from older defaults is not reused
        if same:
            return command, run, out
        raise SystemExit(f"{out} holds a run with other settings; choose another --work")
    from sandbox.evolution.evolve import EvolveConfig, evolve
    from sandbox.evolution.methods.pde import PDEConfig

    config = EvolveConfig(settings=PDEConfig(population=args.population, crossover=args.crossover,
                                             mutation=args.mutation), generations=args.generations, seed=seed,
                          steps=args.steps, threads=args.threads)
    return command, evolve(config, out_dir=out).run, out


def watch(genome_path: pathlib.Path, args, sim: SimConfig | None = None) -> dict:
    """Re-simulate one genome alone for --watch-steps: distances at 500 and at the end, and how far
    the torso moved over the last --moving-window steps."""
    from sandbox.genome import load_genome
    from sandbox.sim.rollout import rollout

    torso = rollout(load_genome(genome_path), steps=args.watch_steps, sim=sim).trajectory.torso_pos[:, :2]
    return {"distance_500": float(np.linalg.norm(torso[500] - torso[0])),
            "distance_watch": float(np.linalg.norm(torso[-1] - torso[0])),
            "moved_last_window": float(np.linalg.norm(torso[-1] - torso[-1 - args.moving_window]))}


def watch_half_step(genome_path: pathlib.Path, args) -> float:
    """[m] torso travel over the last --moving-window steps with the physics step halved."""
    half = SimConfig().replace(substeps=2 * SimConfig().substeps)
    return watch(genome_path, args, half)["moved_last_window"]


def mujoco_ratio(genome_path: pathlib.Path, sandbox_500: float) -> float | None:
    """MuJoCo's 500-step distance over the sandbox's, in the genome's world (None if MuJoCo cannot
    rebuild it or the sandbox's creature does not move)."""
    from sandbox.genome import load_genome
    from sandbox.sim.genome_files import load_genome_world
    from sandbox.sim import mujoco_engine

    result = mujoco_engine.rollout(load_genome(genome_path), 500, sim=load_genome_world(genome_path))
    return result.distance / sandbox_500 if sandbox_500 > 0 and result.valid else None


def slide_ratio(genome_path: pathlib.Path, args) -> float | None:
    """The worst foot's slide while loaded over the watch's last four fifths, per metre of torso travel."""
    from sandbox.genome import load_genome
    from sandbox.sim.gait import stance_slip
    from sandbox.sim.rollout import rollout

    traj = rollout(load_genome(genome_path), steps=args.watch_steps).trajectory
    slides, travel = stance_slip(traj, args.watch_steps // 5, args.watch_steps)
    return float(slides.max() / travel) if travel > 0 else None


def qualifies(member: dict, args) -> bool:
    ratio = member["mujoco_ratio_500"]
    return (member["step_converged"] and ratio is not None and abs(ratio - 1.0) <= args.mujoco_within
            and member["distance_watch"] >= args.keep_going * member["distance_500"])


def watch_front(run: dict, out: pathlib.Path, args) -> list[dict]:
    """Every front member with its watch figures; identical genomes are simulated once."""
    seen: dict[bytes, dict] = {}
    members = []
    for entry in run["front"]:
        key = (out / entry["genome"]).read_bytes()
        if key not in seen:
            seen[key] = watch(out / entry["genome"], args)
            moving = seen[key]["moved_last_window"] > args.moving_min
            seen[key]["still_moving"] = moving
            seen[key]["moved_last_window_half_step"] = watch_half_step(out / entry["genome"], args) if moving else None
            seen[key]["step_converged"] = moving and seen[key]["moved_last_window_half_step"] > args.moving_min
            converged = seen[key]["step_converged"]
            seen[key]["mujoco_ratio_500"] = mujoco_ratio(out / entry["genome"], seen[key]["distance_500"]) \
                if converged else None
            seen[key]["qualifies"] = qualifies(seen[key], args)
            seen[key]["slide_ratio"] = slide_ratio(out / entry["genome"], args) if converged else None
        members.append({**entry, **seen[key]})
    return members


def selection_key(member: dict) -> tuple:
    """Qualifying first, then step-converged, then still moving, then the farthest at --watch-steps,
    then the smaller network."""
    return (member["qualifies"], member["step_converged"], member["still_moving"], member["distance_watch"],
            -member["hidden_units"])


def recheck(genome: pathlib.Path, steps: int) -> dict:
    """What `sandbox rollout --genome G --json` prints: the champion re-simulated alone."""
    from sandbox.genome import load_genome
    from sandbox.sim.rollout import rollout

    return rollout(load_genome(genome), steps=steps, record=False).summary()


def git_commit() -> str | None:
    done = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return done.stdout.strip() or None


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    parser.add_argument("--population", type=int, default=30)
    parser.add_argument("--generations", type=int, default=100)
    parser.add_argument("--crossover", type=float, default=0.2)
    parser.add_argument("--mutation", type=float, default=0.1)
    parser.add_argument("--steps", type=int, default=500, help="control steps per rollout during evolution")
    add_threads_argument(parser, 2)
    parser.add_argument("--watch-steps", type=int, default=5000, help="steps each front member is watched for")
    parser.add_argument("--moving-window", type=int, default=1000, help="last steps of the watch that must move")
    parser.add_argument("--moving-min", type=float, default=1.0, help="[m] travel over that window to count as moving")
    parser.add_argument("--mujoco-within", type=float, default=0.2,
                        help="MuJoCo's 500-step distance within this fraction of the sandbox's to qualify")
    parser.add_argument("--keep-going", type=float, default=5.0,
                        help="the --watch-steps distance at least this many times the 500-step one to qualify")
    parser.add_argument("--work", type=pathlib.Path, default=None, help="run directories (default: a temporary one)")
    parser.add_argument("--assets", type=pathlib.Path, default=ROOT / "assets")
    return parser.parse_args()


def main() -> int:
    args = parse_args()
    work = args.work or pathlib.Path(tempfile.mkdtemp(prefix="champion-"))
    tried = []
    for seed in args.seeds:
        command, run, out = run_seed(seed, args, work)
        member = max(watch_front(run, out, args), key=selection_key)
        tried.append({"seed": seed, "command": " ".join(command), "run": run, "out": out, "member": member})
        print(f"seed {seed}: pick {member['distance_watch']:.3f} m at {args.watch_steps} steps "
              f"({member['moved_last_window']:.3f} m in the last {args.moving_window}, "
              f"step-converged: {member['step_converged']}), "
              f"{member['hidden_units']} hidden units")
    best = max(tried, key=lambda t: selection_key(t["member"]))
    member = best["member"]
    genome = args.assets / "champion.npz"
    shutil.copyfile(best["out"] / member["genome"], genome)
    check = recheck(genome, args.steps)
    short = recheck(genome, 500)  # the paper's evaluation window
    long = recheck(genome, args.watch_steps)  # the paper watches its controllers for 5000 timesteps
    record = {
        "command": best["command"].replace(str(best["out"]), "RUN_DIR"),
        "member": f"RUN_DIR/{member['genome']} (run.json front id {member['id']})",
        "selection": (f"every final-front member of every seed watched alone for {args.watch_steps} steps; the "
                      f"farthest at {args.watch_steps} among those moving > {args.moving_min} m over the last "
                      f"{args.moving_window} steps both at the default physics step and at half of it, with "
                      f"MuJoCo's 500-step distance within {args.mujoco_within:g} of the sandbox's and a "
                      f"{args.watch_steps}-step distance at least {args.keep_going:g} times the 500-step one (else "
                      f"among the step-converged, else among those moving at the default step, else all), the "
                      f"smaller network on a tie"),
        "seed": best["seed"],
        "evolve_config": best["run"]["config"],
        "hidden_units": member["hidden_units"],
        "distance": check["distance"],  # [m] after `steps`, re-simulated alone: the recheck_command
        "distance_in_run": member["distance"],
        "steps": check["steps"],
        "sim": check["sim"],
        "distance_500_steps": short["distance"],  # [m] the paper's 500-step window
        "distance_5000_steps": long["distance"],  # [m] after watch_steps: does it keep walking?
        "watch_steps": args.watch_steps,
        "moved_last_window": member["moved_last_window"],  # [m] torso travel over the watch's last steps
        "moving_window": args.moving_window,
        "still_moving": member["still_moving"],
        "moved_last_window_half_step": member["moved_last_window_half_step"],  # [m] with twice the substeps
        "step_converged": member["step_converged"],
        "mujoco_ratio_500": member["mujoco_ratio_500"],  # MuJoCo's 500-step distance / the sandbox's
        "qualifies": member["qualifies"],
        "slide_ratio": member["slide_ratio"],  # the worst loaded foot's slide per metre of torso travel
        "recheck_command": f"sandbox rollout --genome assets/champion.npz --steps {args.steps} --json",
        "front": [{"hidden_units": e["hidden_units"], "distance": e["distance"]} for e in best["run"]["front"]],
        "seeds_tried": {str(t["seed"]): {k: t["member"][k] for k in (
            "hidden_units", "distance", "distance_500", "distance_watch", "moved_last_window", "still_moving",
            "moved_last_window_half_step", "step_converged", "mujoco_ratio_500", "qualifies", "slide_ratio")}
            for t in tried},
        # The work directory does not change the result; named WORK_DIR (as the run is RUN_DIR) so that
        # the record holds no directory of the machine it was made on.
        "made_with": "scripts/make_champion.py " + " ".join(
            "WORK_DIR" if args.work is not None and word == str(args.work) else word for word in sys.argv[1:]),
        "made_at_commit": git_commit(),
        "made_on": datetime.date.today().isoformat(),
        "versions": {**best["run"]["versions"], **check["versions"]},
        "wall_seconds": best["run"]["wall_seconds"],
    }
    write_json(args.assets / "champion.json", record)  # strict: a non-finite number is null
    print(f"champion: seed {best['seed']}, {record['hidden_units']} hidden units, {record['distance']:.4f} m in "
          f"{args.steps} steps, {record['distance_500_steps']:.3f} m in 500, {record['distance_5000_steps']:.3f} m "
          f"in {args.watch_steps} -> {genome}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
