"""Genome files as the simulator reads them: the world saved with one, and the controllers shipped
among the package's assets.

    world = load_genome_world("runs/x/genomes/member_00.npz")  # its SimConfig, or None
    path = shipped_genome("champion")                          # assets/champion.npz from any directory

`sandbox.genome` reads and checks the file's arrays and its entry `sim` (the JSON of a SimConfig);
here that JSON becomes a world, checked as every recorded world is (`config.recorded_world`).
"""

from __future__ import annotations

import os

from sandbox.errors import UsageError
from sandbox.genome import load_genome_sim
from sandbox.sim.config import SimConfig, recorded_world
from sandbox.sim.morphology import ASSETS_DIR

SHIPPED = ("champion",)  # controllers in the package's assets, named on the command line as `--genome champion`


def shipped_genome(text: str) -> str:
    """`text`, or the path of the shipped controller it names when no file of that name is here, so
    that `--genome champion` works from any directory."""
    if text in SHIPPED and not os.path.exists(text):
        return str(ASSETS_DIR / f"{text}.npz")
    return text


def load_genome_world(path: str | os.PathLike) -> SimConfig | None:
    """The world (SimConfig) saved with a genome file, or None for a file without one (written
    before genomes carried their world, or by hand), which replays in the default world."""
    settings = load_genome_sim(path)
    if settings is None:
        return None
    try:
        return recorded_world(settings)
    except (UsageError, TypeError) as exc:
        raise UsageError(f"genome file {path}: entry sim: {exc}") from None
