"""One cell of the sensitivity study: a reading's PDE run at the paper's settings for one seed, as a
directory of DIR/cells (cell.json: the run's SimConfig, front and distances; best.npz), written
atomically so that an interrupted study resumes where it stopped."""

from __future__ import annotations

import pathlib

import numpy as np

from sandbox import files
from sandbox.evolution.evolve import EvolveConfig, evolve
from sandbox.evolution.methods import pde
from sandbox.genome import save_genome
from sandbox.sim.config import SimConfig
from sandbox.studies.sensitivity.config import SensitivityConfig, sensitivity_reading

# what the study reads back from a cell.json (files.read_json's check)
CELL_SHAPE = {"seed": int, "best_distance": files.NUMBER, "zero_unit_distance": files.MAYBE_NUMBER,
              "wall_seconds": files.MAYBE_NUMBER}


def cell_dir(out: pathlib.Path, name: str, seed: int) -> pathlib.Path:
    return out / "cells" / name.replace("/", "_") / f"seed{seed:02d}"


def run_sensitivity_cell(study: SensitivityConfig, name: str, seed: int, threads: int) -> tuple[dict, object]:
    """One PDE run of a reading: its record and the population's genomes (sorted as the state)."""
    config = EvolveConfig(settings=pde.PDEConfig(population=study.population, crossover=study.crossover,
                                                 mutation=study.mutation), generations=study.generations, seed=seed,
                          steps=study.steps, threads=threads, sim=sensitivity_reading(name).sim())
    result = evolve(config)
    front = result.run["front"]
    zero = [m["distance"] for m in front if m["hidden_units"] == 0]
    best = int(np.argmax(result.state.distance))
    cell = {"reading": name, "seed": seed, "sim": result.run["config"]["sim"], "front": front,
            "best_distance": float(result.state.distance[best]), "best_hidden_units": int(result.state.X.hidden_units[best]),
            "zero_unit_distance": zero[0] if zero else None, "evaluations": result.run["evaluations"],
            "wall_seconds": result.run["wall_seconds"]}
    return cell, (result.state.X, best)


def write_cell(directory: pathlib.Path, cell: dict, genome) -> None:
    """DIR/cells/READING/seedK atomically: best.npz (the farthest member, with its world), then cell.json."""
    directory.parent.mkdir(parents=True, exist_ok=True)
    with files.atomic_dir(directory) as tmp:
        save_genome(tmp / "best.npz", genome[0], genome[1], sim=SimConfig.from_dict(cell["sim"]) if cell["sim"] else None)
        files.write_json(tmp / "cell.json", cell)
