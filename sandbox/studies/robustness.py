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


def robustness_markdown(result: RobustnessResult) -> str:
    lines = [f"{result.steps} control steps of {result.configs[0].control_dt:.4g} s per condition.", "",
             "| condition | distance [m] | displacement x, y [m] | path length [m] | heading [deg] | valid |",
             "|---|---|---|---|---|---|"]
    for row in result.rows:
        dx, dy = row["displacement"]
        lines.append(f"| {row['condition']} | {row['distance']:.2f} | {dx:.2f}, {dy:.2f} | {row['path_length']:.2f} "
                     f"| {row['heading_deg']:.0f} | {'yes' if row['valid'] else 'no'} |")
    return "\n".join(lines) + "\n"


def plot_robustness(result: RobustnessResult):
    """The paper's path figures: one panel per group, each with the unchanged world for reference."""
    import matplotlib.pyplot as plt

    groups = [g for g in ("friction", "gravity", "mass", "failure") if any(c.group == g for c in result.conditions)]
    fig, axes = plt.subplots(1, max(len(groups), 1), figsize=(4.5 * max(len(groups), 1), 4.2), squeeze=False)
    reference = [k for k, c in enumerate(result.conditions) if c.group == "world"]
    for ax, group in zip(axes[0], groups):
        members = reference + [k for k, c in enumerate(result.conditions) if c.group == group]
        for k in members:
            xy = result.torso_path[k, :, :2]
            (line,) = ax.plot(xy[:, 0], xy[:, 1], label=result.conditions[k].name,
                              linestyle="--" if k in reference else "-")
            ax.plot(*xy[-1], "x", color=line.get_color())
        ax.plot(*result.torso_path[0, 0, :2], "ko", markersize=4)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(group)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def write_results(out_dir, result: RobustnessResult, record: dict) -> None:
    """Write DIR atomically (a temporary sibling, then one rename): robustness.json (the rows and
    `record`: settings, worlds, versions), robustness.md, paths.npz (torso paths) and paths.png."""
    import matplotlib.pyplot as plt  # no backend forced: a notebook that calls this keeps its own

    from sandbox.files import atomic_dir, save_figure, write_json, write_text

    with atomic_dir(out_dir) as tmp:  # Ctrl-C included: no half-written DIR, no temporary left behind
        write_json(tmp / "robustness.json", {**record, "rows": result.rows})
        write_text(tmp / "robustness.md", robustness_markdown(result))
        np.savez(tmp / "paths.npz", torso_path=result.torso_path, conditions=np.array([c.name for c in result.conditions]))
        fig = plot_robustness(result)
        try:
            save_figure(fig, tmp / "paths.png")
        finally:
            plt.close(fig)
