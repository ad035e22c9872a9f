"""The reference set: motions that every cell simulates, the same ones in every engine and step.

Fixed motions: standing (zero targets), the drop (zero targets from 1 m up), motors off (the
joints passive from a 0.01 rad fold), the built-in sine trot and the shipped champion (copied to
DIR/reference/champion.npz when the study starts). Evolved
ones: the farthest final-front member of each of `runs` PDE runs at the paper's settings in the
study's world at the default step, seeds first_seed.. (stored as DIR/reference/seed_SSS.npz, so a
resumed study simulates the very same genomes); and `fine_runs` of those seeds evolved again at a
4x finer step (DIR/reference_fine/), whose bests answer whether evolution gains from the coarse step.
"""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np

from sandbox import files
from sandbox.genome import Genomes, load_genome, save_genome
from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import ASSETS_DIR
from sandbox.studies.convergence.config import DEFAULT_SUBSTEPS, ConvergenceConfig

CHAMPION = ASSETS_DIR / "champion.npz"
DROP_HEIGHT = 1.0  # [m]
# name -> (built-in gait, world changes); "off" folds the legs by 0.01 rad itself (sim.rollout)
FIXED_MOTIONS = {
    "standing": ("zero", {}),
    "drop": ("zero", {"drop_height": DROP_HEIGHT}),
    "motors_off": ("off", {}),
    "sine": ("sine", {}),
}


@dataclasses.dataclass
class ReferenceSet:
    names: list[str]  # "champion", then "seed_SSS" of each reference run
    genomes: Genomes  # one per name
    runs: list[dict]  # each reference run: seed, best distance, hidden units, wall seconds
    fine_runs: list[dict]  # the same seeds evolved at 4x finer steps


def evolve_best(config: ConvergenceConfig, world: SimConfig, seed: int, threads: int) -> tuple[Genomes, dict]:
    """The farthest final-front member of one PDE run at the paper's settings in `world`."""
    from sandbox.evolution.methods import pde
    from sandbox.evolution.evolve import EvolveConfig, evolve

    settings = pde.PDEConfig(population=config.population, crossover=config.crossover, mutation=config.mutation)
    result = evolve(EvolveConfig(settings=settings, generations=config.generations, seed=seed, steps=config.episode,
                                 threads=threads, sim=world))
    state = result.state
    front = np.flatnonzero(pde.front_mask(state))
    best = front[np.argmax(state.distance[front])]
    genome = state.X[[int(best)]]
    return genome, {"seed": seed, "distance": float(state.distance[best]), "hidden_units": int(genome.hidden_units[0]),
                    "wall_seconds": float(result.run.get("wall_seconds", 0.0))}


def _stored_runs(directory: pathlib.Path, config: ConvergenceConfig, world: SimConfig, seeds, threads: int,
                 log) -> tuple[list[Genomes], list[dict]]:
    genomes, runs = [], []
    for seed in seeds:
        path, record = directory / f"seed_{seed:03d}.npz", directory / f"seed_{seed:03d}.json"
        if not record.exists():
            genome, run = evolve_best(config, world, seed, threads)
            save_genome(path, genome, sim=world)
            files.write_json(record, run)  # last: a record means its genome is complete
            log(f"reference run seed {seed} at {world.substeps} substeps: best {run['distance']:.2f} m, "
                f"{run['hidden_units']} hidden units ({run['wall_seconds']:.1f} s)")
        genomes.append(load_genome(path))
        runs.append(files.read_json(record, "reference run"))
    return genomes, runs


def reference_set(out: pathlib.Path, config: ConvergenceConfig, base: SimConfig, threads: int,
                  log=lambda line: None) -> ReferenceSet:
    """Evolve what is not stored yet, then load the whole set."""
    world = base.replace(substeps=DEFAULT_SUBSTEPS)
    genomes, runs = _stored_runs(out / "reference", config, world, config.seeds, threads, log)
    fine = base.replace(substeps=4 * DEFAULT_SUBSTEPS)
    _, fine_runs = _stored_runs(out / "reference_fine", config, fine, list(config.seeds)[:config.fine_runs], threads,
                                log)
    champion = out / "reference" / "champion.npz"
    if not champion.exists():  # the shipped champion of the study's start, kept: a resume simulates the same one
        champion.parent.mkdir(parents=True, exist_ok=True)
        files.write_bytes(champion, CHAMPION.read_bytes())
    everyone = [load_genome(champion)] + genomes
    batch = Genomes.concatenate(everyone)
    names = ["champion"] + [f"seed_{run['seed']:03d}" for run in runs]
    return ReferenceSet(names, batch, runs, fine_runs)
