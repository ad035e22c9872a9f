"""The engines' agreement check of docs/studies/engine-agreement.md: the creature standing,
dropped, with motors off and with the sine trot, the shipped champion, and the rank correlation of
the two engines' distances over random genomes (the paper's N(0, 1) initial population, seed 0).

    .venv/bin/python scripts/engine_agreement.py                         # about 2 minutes
    .venv/bin/python scripts/engine_agreement.py --genomes 3 --steps 20  # seconds
    .venv/bin/python scripts/engine_agreement.py --runs 10               # and 10 default evolve runs' final
                                                                         # populations (about 5 minutes more)

Prints a Markdown table; writes nothing.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def _worlds() -> dict:
    from sandbox.sim.config import SimConfig

    return {"friction 5": SimConfig(friction=5.0), "friction 0": SimConfig(friction=0.0),
            "Moon gravity": SimConfig(gravity=1.62), "Jupiter gravity": SimConfig(gravity=24.79),
            "front legs' masses x2": SimConfig(mass_scale=(("front_legs", 2.0),)),
            "back-left leg disabled": SimConfig(disabled_legs=("BL",)),
            "touch = force": SimConfig(touch="force"), "sensor delay 2 steps": SimConfig(sensor_delay=2)}


def _row(what: str, sandbox, mujoco_path) -> str:
    """A table row: a sandbox RolloutResult and a MuJoCo torso path (T+1, 3)."""
    moved = lambda p: float(np.hypot(*(p[-1, :2] - p[0, :2])))  # noqa: E731
    return (f"| {what} | {moved(sandbox.trajectory.torso_pos):.4f} m, z {sandbox.final_torso[2]:.4f} m "
            f"| {moved(mujoco_path):.4f} m, z {mujoco_path[-1, 2]:.4f} m |")


def main(argv: list[str] | None = None) -> int:
    from sandbox.commands.transfer import transfer_table
    from sandbox.genome import Genomes, load_genome
    from sandbox.sim import mujoco_engine
    from sandbox.sim.config import SimConfig
    from sandbox.sim.morphology import ASSETS_DIR
    from sandbox.sim.rollout import OFF_GAIT_FOLD, rollout

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--genomes", type=int, default=100, help="random genomes (default 100)")
    parser.add_argument("--steps", type=int, default=500, help="control steps (default 500)")
    parser.add_argument("--runs", type=int, default=0,
                        help="default evolve runs (the paper's settings, seeds 0..N-1) whose final populations "
                             "are re-simulated (default 0)")
    args = parser.parse_args(argv)
    steps, champion = args.steps, load_genome(ASSETS_DIR / "champion.npz")
    cases = [("standing, zero targets", "zero", SimConfig(), SimConfig()),
             ("dropped from 1 m, zero targets", "zero", SimConfig(drop_height=1.0), SimConfig(drop_height=1.0)),
             ("motors off", "off", SimConfig(), SimConfig(motors=False, start_fold=OFF_GAIT_FOLD)),
             ("sine trot", "sine", SimConfig(), SimConfig()),
             ("shipped champion", champion, SimConfig(), SimConfig())]
    print(f"{steps} control steps; horizontal torso distance from the start, final torso height\n")
    print("| what | sandbox | MuJoCo |\n|---|---|---|")
    for what, controller, sandbox_sim, mujoco_sim in cases:
        mujoco_controller = "zero" if isinstance(controller, str) and controller == "off" else controller
        print(_row(what, rollout(controller, steps, sandbox_sim),
                   mujoco_engine.rollout(mujoco_controller, steps, mujoco_sim).torso_path))
    print(f"\nthe shipped champion, {steps} steps, in changed worlds (distance)\n")
    print("| world | sandbox | MuJoCo |\n|---|---:|---:|")
    for what, sim in _worlds().items():
        print(f"| {what} | {rollout(champion, steps, sim, record=False).distance:.3f} m "
              f"| {mujoco_engine.rollout(champion, steps, sim).distance:.3f} m |")
    n = args.genomes
    table = transfer_table(Genomes.random(np.random.default_rng(0), n), [str(i) for i in range(n)], steps, SimConfig())
    sandbox = np.array([r["sandbox_distance"] for r in table["members"]])
    mujoco = np.array([r["mujoco_distance"] for r in table["members"]])
    moving = sandbox > 0.5
    print(f"\n{n} random genomes: Spearman rank correlation "
          f"{'undefined' if table['rank_correlation'] is None else format(table['rank_correlation'], '.3f')}, median MuJoCo / sandbox "
          f"{np.median(mujoco[moving] / sandbox[moving]) if moving.any() else float('nan'):.3f} over the "
          f"{int(moving.sum())} moving more than 0.5 m; invalid: sandbox "
          f"{sum(not r['sandbox_valid'] for r in table['members'])}, MuJoCo "
          f"{sum(not r['mujoco_valid'] for r in table['members'])}")
    if args.runs > 0:
        _runs(args.runs, steps)
    return 0


def _runs(count: int, steps: int) -> None:
    """The rank correlation of the engines' distances over each run's final population, and pooled."""
    from sandbox.commands.transfer import transfer_table
    from sandbox.evolution.evolve import evolve, evolve_config
    from sandbox.sim.config import SimConfig

    print("\n| seed | final population | Spearman | median MuJoCo / sandbox |\n|---:|---:|---:|---:|")
    pooled = []
    for seed in range(count):
        population = evolve(evolve_config(seed=seed, steps=steps)).population.X
        table = transfer_table(population, [str(i) for i in range(len(population))], steps, SimConfig())
        d = np.array([[r["sandbox_distance"], r["mujoco_distance"]] for r in table["members"]])
        pooled.append(d)
        ratio = np.median(d[d[:, 0] > 0, 1] / d[d[:, 0] > 0, 0])
        rho = table["rank_correlation"]
        print(f"| {seed} | {len(population)} | {'-' if rho is None else f'{rho:.3f}'} | {ratio:.3f} |")
    from scipy.stats import spearmanr

    d = np.concatenate(pooled)
    print(f"\npooled over {len(d)} creatures: Spearman {spearmanr(d[:, 0], d[:, 1]).statistic:.3f}, "
          f"median MuJoCo / sandbox {np.median(d[d[:, 0] > 0, 1] / d[d[:, 0] > 0, 0]):.3f}")


if __name__ == "__main__":
    sys.exit(main())
