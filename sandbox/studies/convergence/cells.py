"""One cell of the convergence study: every motion of the reference set at one physics step in one
engine, each measured by `measure.measure` from its recorded trajectory."""

from __future__ import annotations

import time

import numpy as np

from sandbox.sim.config import SimConfig
from sandbox.sim.trajectory import Trajectory
from sandbox.studies.convergence import measure
from sandbox.studies.convergence.reference import FIXED_MOTIONS, ReferenceSet

SANDBOX = "sandbox"
# The control cell: the sandbox at the default step in a world whose friction is 1e-4 larger (20.002
# for 20), a change no physical measurement would notice. How far a motion's distance moves there is
# its sensitivity to any small change (chaos), against which a change of step is judged.
PERTURBED = "sandbox-friction+1e-4"
PERTURBATION = 1e-4


def cell_name(engine: str, substeps: int) -> str:
    return f"{engine.replace(':', '-').replace('/', '_')}_s{substeps:03d}"


def _morphology(world: SimConfig):
    from sandbox.sim.morphology import load_morphology

    return load_morphology(world.mjcf)


def sandbox_cell(reference: ReferenceSet, base: SimConfig, substeps: int, steps: int, episode: int,
                 threads: int) -> dict:
    from sandbox.sim.rollout import rollout
    from sandbox.sim.simulator import Controller, Simulator

    world = base.replace(substeps=substeps)
    morph = _morphology(world)
    half, weight = morph.body_half_extents, morph.total_mass * world.gravity
    motions = {}
    for name, (gait, changes) in FIXED_MOTIONS.items():
        result = rollout(gait, steps=steps, sim=world.replace(**changes))
        traj = result.trajectory
        loads = measure.spring_loads(traj, half, world.contact_stiffness)
        motions[name] = measure.measure(traj, loads, weight, half, episode, result.valid)
    simulator = Simulator(world, world_count=len(reference.genomes), steps=steps, record=True)
    batch = simulator.run(Controller.network(reference.genomes), threads=threads)
    for k, name in enumerate(reference.names):
        traj = Trajectory.from_record(batch.record, k)
        loads = measure.spring_loads(traj, half, world.contact_stiffness)
        motions[name] = measure.measure(traj, loads, weight, half, episode, bool(batch.valid[k]))
    return motions


def mujoco_cell(reference: ReferenceSet, base: SimConfig, substeps: int, steps: int, episode: int, threads: int,
                options) -> dict:
    from sandbox.sim import mujoco_engine

    world = base.replace(substeps=substeps)
    morph = _morphology(world)
    half, weight = morph.body_half_extents, morph.total_mass * world.gravity
    motions = {}
    for name, (gait, changes) in FIXED_MOTIONS.items():
        changed = world.replace(**changes)
        if gait == "off":
            from sandbox.sim.rollout import OFF_GAIT_FOLD

            changed = changed.replace(motors=False, start_fold=changed.start_fold or OFF_GAIT_FOLD)
        engine_world = mujoco_engine.build_world(changed, options)
        result = mujoco_engine.rollout("sine" if gait == "sine" else None, steps, world=engine_world, record=True)
        motions[name] = _measured(result, weight, half, episode, steps)
    results = mujoco_engine.rollouts(reference.genomes, steps, world, threads=threads, record=True, options=options)
    for name, result in zip(reference.names, results):
        motions[name] = _measured(result, weight, half, episode, steps)
    return motions


def _measured(result, weight: float, half: np.ndarray, episode: int, steps: int) -> dict:
    """An invalid MuJoCo rollout stops recording early: it scores 0 and its figures are of what ran."""
    traj = result.trajectory
    if traj.steps < steps:
        return {"valid": False, "distance_episode": 0.0, "distance": 0.0, "windows": [], "torso_height": None,
                "last_fifth": 0.0,
                "still_moving": False, "foot_slide": None, "torso_travel": None, "slide_ratio": None,
                "feet_load": None, "other_load": None}
    return measure.measure(traj, result.ground_force, weight, half, episode, result.valid)


def run_cell(engine: str, reference: ReferenceSet, base: SimConfig, substeps: int, steps: int, episode: int,
             threads: int) -> dict:
    """`engine` is SANDBOX, PERTURBED or "mujoco:SOLVER/TOUCH"; the cell's file content."""
    start = time.perf_counter()
    if engine == SANDBOX:
        motions = sandbox_cell(reference, base, substeps, steps, episode, threads)
    elif engine == PERTURBED:
        perturbed = base.replace(friction=base.friction * (1.0 + PERTURBATION))
        motions = sandbox_cell(reference, perturbed, substeps, steps, episode, threads)
    else:
        from sandbox.sim.mujoco_engine import MujocoOptions

        solver, touch = engine.removeprefix("mujoco:").split("/")
        motions = mujoco_cell(reference, base, substeps, steps, episode, threads, MujocoOptions(solver, touch))
    return {"engine": engine, "substeps": substeps, "motions": motions, "wall_seconds": time.perf_counter() - start}


def engines(mujoco: bool) -> list[str]:
    """The sandbox, then MuJoCo's four option pairs (its defaults first)."""
    if not mujoco:
        return [SANDBOX]
    return [SANDBOX] + [f"mujoco:{s}/{t}" for s in ("default", "tight") for t in ("contacts", "site")]


def distances(cell: dict, names: list[str], key: str = "distance_episode") -> np.ndarray:
    return np.array([cell["motions"][n][key] for n in names], dtype=float)
