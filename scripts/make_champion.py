"""Evolve the shipped champion: `sandbox evolve` for a few seeds, keep the farthest walker of all
the final fronts, copy it to assets/champion.npz and record how it was made in assets/champion.json.

    .venv/bin/python scripts/make_champion.py                      # the settings assets/champion.json records
    .venv/bin/python scripts/make_champion.py --seeds 0 1 2 3 --generations 100 --work /tmp/champ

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

ROOT = pathlib.Path(__file__).resolve().parent.parent
SANDBOX = [sys.executable, "-m", "sandbox.cli"]


def evolve_command(seed: int, args, out: pathlib.Path) -> list[str]:
    return ["sandbox", "evolve", "--population", str(args.population), "--generations", str(args.generations),
            "--steps", str(args.steps), "--seed", str(seed), "--threads", str(args.threads), "--out", str(out)]


def run_seed(seed: int, args, work: pathlib.Path) -> tuple[list[str], dict, pathlib.Path]:
    """(command, run.json, run directory) of one seed's run, reusing a finished one."""
    out = work / f"seed{seed}"
    command = evolve_command(seed, args, out)
    run_json = out / "run.json"
    if run_json.is_file():
        run = json.loads(run_json.read_text())
        pde = run["config"]["pde"]
        same = (pde["population"], pde["generations"], pde["seed"], run["config"]["steps"]) == (
            args.population, args.generations, seed, args.steps)
        if same:
            return command, run, out
        raise SystemExit(f"{out} holds a run with other settings; choose another --work")
    subprocess.run(SANDBOX + command[1:], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    return command, json.loads(run_json.read_text()), out


def best_member(run: dict) -> dict:
    """The farthest front member; the smaller network wins a tie."""
    return max(run["front"], key=lambda entry: (entry["distance"], -entry["hidden_units"]))


def recheck(genome: pathlib.Path, steps: int) -> dict:
    """`sandbox rollout --genome G --json`: what the champion does when re-simulated alone."""
    out = subprocess.run(SANDBOX + ["rollout", "--genome", str(genome), "--steps", str(steps), "--json"],
                         check=True, cwd=ROOT, capture_output=True, text=True).stdout
    return json.loads(out)


def git_commit() -> str | None:
    done = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return done.stdout.strip() or None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    parser.add_argument("--population", type=int, default=30)
    parser.add_argument("--generations", type=int, default=100)
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--work", type=pathlib.Path, default=None, help="run directories (default: a temporary one)")
    parser.add_argument("--assets", type=pathlib.Path, default=ROOT / "assets")
    args = parser.parse_args()
    work = args.work or pathlib.Path(tempfile.mkdtemp(prefix="champion-"))
    tried = []
    for seed in args.seeds:
        command, run, out = run_seed(seed, args, work)
        member = best_member(run)
        tried.append({"seed": seed, "command": " ".join(command), "run": run, "out": out, "member": member})
        print(f"seed {seed}: best {member['distance']:.4f} m with {member['hidden_units']} hidden units")
    best = max(tried, key=lambda t: (t["member"]["distance"], -t["member"]["hidden_units"]))
    genome = args.assets / "champion.npz"
    shutil.copyfile(best["out"] / best["member"]["genome"], genome)
    check = recheck(genome, args.steps)
    long = recheck(genome, 10 * args.steps)  # the paper watches its controllers for 5000 timesteps
    record = {
        "command": best["command"].replace(str(best["out"]), "RUN_DIR"),
        "member": f"RUN_DIR/{best['member']['genome']} (run.json front id {best['member']['id']}, the farthest)",
        "seed": best["seed"],
        "evolve_config": best["run"]["config"],
        "hidden_units": best["member"]["hidden_units"],
        "distance": check["distance"],  # [m] re-simulated alone: sandbox rollout --genome assets/champion.npz --json
        "distance_in_run": best["member"]["distance"],
        "steps": check["steps"],
        "sim": check["sim"],
        "distance_10x_steps": long["distance"],  # [m] after 10 x steps: does it keep walking?
        "recheck_command": f"sandbox rollout --genome assets/champion.npz --steps {args.steps} --json",
        "front": [{"hidden_units": e["hidden_units"], "distance": e["distance"]} for e in best["run"]["front"]],
        "seeds_tried": {str(t["seed"]): {"best_distance": t["member"]["distance"],
                                         "hidden_units": t["member"]["hidden_units"]} for t in tried},
        "made_with": "scripts/make_champion.py " + " ".join(sys.argv[1:]),
        "made_at_commit": git_commit(),
        "made_on": datetime.date.today().isoformat(),
        "versions": {**best["run"]["versions"], **check["versions"]},
        "wall_seconds": best["run"]["wall_seconds"],
    }
    (args.assets / "champion.json").write_text(json.dumps(record, indent=2, sort_keys=True) + "\n")
    print(f"champion: seed {best['seed']}, {record['hidden_units']} hidden units, {record['distance']:.4f} m "
          f"(in the run {record['distance_in_run']:.4f} m) -> {genome}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
