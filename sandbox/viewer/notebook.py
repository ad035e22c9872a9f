"""Notebook API: replay a controller and show it inline, alone or side by side with another.

    from sandbox.viewer.notebook import replay, show, show_side_by_side
    show(genome)                                   # re-simulated, 500 steps, default world
    show_side_by_side(genome, genome, sims=(SimConfig(), SimConfig(gravity=1.62)),
                      labels=("Earth", "Moon"))
    show_engines(rollout(genome, steps=500, record=True).trajectory,    # sandbox view --compare-engine
                 mujoco_engine.rollout(genome, 500, record=True).trajectory)

A source is a `Trajectory` (shown as is) or a controller that `replay` re-simulates: a
`sandbox.genome.Genomes` batch of one, a genome file path, or a built-in gait name. Each output
embeds meshcat's viewer (about 850 KB plus the frames) in an iframe, and needs no server or
network, so it also survives in a saved notebook; keep stored outputs few and short.
"""

from __future__ import annotations

import os
import pathlib

from sandbox.sim.trajectory import Trajectory

DEFAULT_STEPS = 500  # the paper's episode length


def replay(controller, steps: int = DEFAULT_STEPS, sim=None) -> Trajectory:
    """Re-simulate `controller` deterministically and return its recorded trajectory."""
    from sandbox.genome import load_genome
    from sandbox.sim.rollout import rollout  # the simulator, imported only when needed

    if isinstance(controller, (str, os.PathLike)) and pathlib.Path(controller).suffix == ".npz":
        controller = load_genome(controller)
    return rollout(controller, steps=steps, sim=sim, record=True).trajectory


def as_trajectory(source, steps: int = DEFAULT_STEPS, sim=None) -> Trajectory:
    """A `Trajectory` as is; anything else is replayed."""
    return source if isinstance(source, Trajectory) else replay(source, steps=steps, sim=sim)


def iframe(page: str, height: int = 480):
    """An IPython HTML object that shows the self-contained `page` in a sandboxed frame."""
    from IPython.display import HTML

    # Inside a double-quoted attribute only & and " need escaping (as meshcat's render_static does);
    # escaping < and > too would swell the 850 KB viewer script.
    srcdoc = page.replace("&", "&amp;").replace('"', "&quot;")
    # Wrapped in a div: IPython warns about HTML that starts with "<iframe".
    return HTML(f'<div><iframe srcdoc="{srcdoc}" style="width: 100%; height: {height}px; border: none" '
                f'sandbox="allow-scripts"></iframe></div>')


def show(source, steps: int = DEFAULT_STEPS, sim=None, label: str | None = None, height: int = 480):
    """Show one replay inline, looping at real time."""
    from sandbox.viewer.html import trajectory_html

    traj = as_trajectory(source, steps, sim)
    return iframe(trajectory_html([traj], labels=[label] if label else None), height)


def show_side_by_side(first, second, steps: int = DEFAULT_STEPS, sims=(None, None),
                      labels: tuple[str, str] = ("first", "second"), height: int = 480):
    """Show two replays in one scene, side by side, each with its own path, colour and label."""
    from sandbox.viewer.html import trajectory_html

    trajs = [as_trajectory(source, steps, sim) for source, sim in zip((first, second), sims)]
    return iframe(trajectory_html(trajs, labels=list(labels)), height)


def show_engines(sandbox: Trajectory, mujoco: Trajectory, labels: tuple[str, str] = ("sandbox", "MuJoCo"),
                 height: int = 480):
    """Show one genome's replays in the two engines in one scene, as `sandbox view --compare-engine
    mujoco` does (`sandbox.viewer.engines`): the recorded trajectories of the sandbox's rollout and
    of `mujoco_engine.rollout` (record=True), passed in so that a notebook that measured both
    distances does not simulate again. A MuJoCo replay that stopped early holds its last pose."""
    from sandbox.viewer.engines import engine_views, held_to
    from sandbox.viewer.html import views_html

    return iframe(views_html(engine_views(sandbox, held_to(mujoco, sandbox.t), labels)), height)
