"""The paper's robustness study: one controller under changed friction, gravity, masses and legs.

Teo & Abbass (2002) take their best controller (4 hidden units) and let it walk 5000 timesteps
with the ground's friction lowered from 20 to 0, 5, 10 and 15; under the gravity of the Moon, Mars
and Jupiter; with the mass doubled in the front legs, the back legs, the torso, the front-left and
back-right legs, and the front-right and back-left legs; and with the front-right or the back-left
leg disabled (its angle and touch sensors read 0, its motors give no torque). They report paths
and distances. `PAPER_CONDITIONS` is that list, plus the unchanged world for reference; it lives
in `sandbox.sim.worlds`, where evolution's `--worlds paper` takes it from too.

All conditions run as the worlds of one batched simulation (friction, gravity, masses and disabled
legs are per-world parameters of the simulator), which gives bitwise the result of simulating each
alone. Each condition changes a base world: friction and gravity replace the base's, a mass
doubling is applied after the base's own mass scales, a disabled leg is added to the base's.

    result = robustness(load_genome("assets/champion.npz"), steps=5000)
    result.rows[1]  # {"condition": "friction 0", "distance": 0.19, ...}
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError
from sandbox.genome import Genomes
from sandbox.sim.rollout import check_steps
from sandbox.sim.worlds import PAPER_CONDITIONS, Condition


@dataclasses.dataclass
class RobustnessResult:
    conditions: tuple[Condition, ...]
    configs: list[SimConfig]  # the world of each condition
    steps: int
    rows: list[dict]  # per condition: distance, displacement, path length, heading, validity
    torso_path: np.ndarray  # [m] (conditions, steps + 1, 3) torso centre at every control step


def path_measures(torso_path: np.ndarray) -> dict:
    """Distance (the fitness: final horizontal distance from the start), displacement, the length of
    the horizontal path, and the heading of the displacement [deg, +x = 0, +y = 90]."""
    xy = torso_path[:, :2] - torso_path[0, :2]
    dx, dy = xy[-1]
    return {"displacement": [float(dx), float(dy)],
            "path_length": float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1))),
            "heading_deg": float(math.degrees(math.atan2(dy, dx))) if dx or dy else 0.0}


def robustness(genome: Genomes, steps: int = 5000, base: SimConfig | None = None,
               conditions=PAPER_CONDITIONS, threads: int = 1) -> RobustnessResult:
    """Simulate one genome in every condition, as the worlds of one batch."""
    from sandbox.sim.simulator import Controller, Simulator

    steps = check_steps(steps)
    if len(genome) != 1:
        raise UsageError(f"the robustness study runs one genome, got {len(genome)}")
    conditions = tuple(conditions)
    if not conditions:
        raise UsageError("no conditions to simulate")
    configs = [c.apply(base or SimConfig()) for c in conditions]
    simulator = Simulator(configs, world_count=len(configs), steps=steps, record=True)
    batch = simulator.run(Controller.network(Genomes.concatenate([genome] * len(configs))), threads=threads)
    torso_path = batch.record["body_pos"][:, :, 0]
    rows = []
    for k, condition in enumerate(conditions):
        rows.append({"condition": condition.name, "group": condition.group, "distance": float(batch.distance[k]),
                     "valid": bool(batch.valid[k]), "final_torso": batch.final_torso[k].tolist(),
                     **path_measures(torso_path[k])})
    return RobustnessResult(conditions, configs, steps, rows, torso_path)
