"""Sustained motion: does a controller still walk long after the episode it was scored on?

    motion = measure_motion(genomes, sim=SimConfig(), threads=2)
    motion.distance_500     # [m] the paper's fitness, bit for bit evaluate_genomes(steps=500)
    motion.distance_5000    # [m] the distance after a 5000-step episode
    motion.last_fifth       # [m] horizontal torso displacement between steps 4000 and 5000
    motion.still_moving     # last_fifth > STILL_MOVING_M

The paper scores 500 control steps, but its Figure 4 paths cover 5000 and its creatures walk all
the way; a controller that pushes once and stops scores as well at step 500. `still moving` is the
one definition used wherever a front is reported: one batched 5000-step re-simulation of every
genome, keeping only the torso's position at steps 500, 4000 and 5000 (`Simulator` checkpoints),
so the cost is one 5000-step rollout and the memory that of a 500-step one.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.genome import Genomes
from sandbox.sim.config import SimConfig

PAPER_STEPS = 500  # the paper's episode, whose distance is the fitness
LONG_STEPS = 5000  # the paper's Figure 4 paths
LAST_FIFTH = (4000, 5000)  # control steps between which a walker must still move
# [m] Over steps 4000-5000 a creature that has stopped still drifts: 300 random genomes of the
# initial distribution, none of them moving, had a median last-fifth displacement of 3e-7 m and a
# maximum of 0.022 m (settling, numerical creep). 0.1 m is four and a half times that maximum and
# under 1 % of what the shipped champion covers in the same window (12.3 m).
STILL_MOVING_M = 0.1


@dataclasses.dataclass
class Motion:
    """Per genome, over one 5000-step re-simulation (invalid or non-finite genomes score 0)."""

    distance_500: np.ndarray  # [m] (n,) the paper's fitness
    distance_5000: np.ndarray  # [m] (n,)
    last_fifth: np.ndarray  # [m] (n,) |xy(5000) - xy(4000)| of the torso
    valid: np.ndarray  # (n,) bool, valid through step 5000

    @property
    def still_moving(self) -> np.ndarray:
        return self.last_fifth > STILL_MOVING_M

    def __len__(self) -> int:
        return len(self.distance_500)

    def member(self, i: int) -> dict:
        """One genome's figures, as run.json and the tables write them."""
        return {"distance_500": float(self.distance_500[i]), "distance_5000": float(self.distance_5000[i]),
                "last_fifth": float(self.last_fifth[i]), "still_moving": bool(self.still_moving[i])}


def measure_motion(genomes: Genomes, sim: SimConfig | None = None, threads: int = 1) -> Motion:
    """Re-simulate every genome for LONG_STEPS steps in one batch and measure its sustained motion."""
    from sandbox.sim.simulator import Controller, Simulator

    n = len(genomes)
    motion = Motion(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool))
    finite = np.flatnonzero(genomes.finite)  # a non-finite genome is invalid and never simulated
    if len(finite) == 0:
        return motion
    checkpoints = (PAPER_STEPS, *LAST_FIFTH)
    simulator = Simulator(sim or SimConfig(), world_count=len(finite), steps=LONG_STEPS, checkpoints=checkpoints)
    batch = simulator.run(Controller.network(genomes[finite]), threads=threads)
    torso = simulator.checkpoint_torso
    early, late = checkpoints.index(LAST_FIFTH[0]), checkpoints.index(LAST_FIFTH[1])
    shift = torso[:, late, :2] - torso[:, early, :2]
    motion.distance_500[finite] = simulator.checkpoint_distance[:, checkpoints.index(PAPER_STEPS)]
    motion.distance_5000[finite] = batch.distance
    motion.last_fifth[finite] = np.where(batch.valid, np.hypot(shift[:, 0], shift[:, 1]), 0.0)
    motion.valid[finite] = batch.valid
    return motion
