"""Throughput of the forward simulation: `sandbox bench`'s creature-seconds per second, a
generation in many worlds against one, and the simulator against MuJoCo on the same MJCF. (The
cost of a gradient is `sandbox.grad.timing`'s.)"""

from __future__ import annotations

import time

import numpy as np

from sandbox.grad.timing import best_time


def bench_forward(sim_cfg, population: int, steps: int, threads: int, repeats: int) -> dict:
    """Creature-seconds and creature-steps per wall second of `population` random genomes (seed 0)."""
    from sandbox.genome import Genomes
    from sandbox.sim.simulator import Controller, Simulator

    genomes = Genomes.random(np.random.default_rng(0), population)
    simulator = Simulator(sim_cfg, world_count=population, steps=steps)
    controller = Controller.network(genomes)
    first, wall = best_time(lambda: simulator.run(controller, threads=threads), repeats)
    simulated = population * steps * sim_cfg.control_dt
    return {
        "creature_seconds_per_second": simulated / wall,
        "creature_steps_per_second": population * steps / wall,
        "wall_seconds_per_rollout": wall,
        "first_run_seconds": first,
    }


def bench_worlds(sim_cfg, population: int, steps: int, world_count: int, threads: int, repeats: int) -> dict:
    """Seconds per generation (the evaluation of `population` random genomes, seed 0, as evolution
    calls it) in `sim_cfg` alone and in `world_count` worlds (random:N drawn from seed 0, one batch),
    the two timed in turn `repeats` times after one warm-up each, so both meet the same load; the best
    of each is reported. The target: N worlds cost at most N times one world."""
    from sandbox.evolution.driver import Evaluator
    from sandbox.genome import Genomes
    from sandbox.sim.worlds import load_world_set

    genomes = Genomes.random(np.random.default_rng(0), population)
    worlds = tuple(load_world_set(f"random:{world_count}", 0).configs(sim_cfg))
    evaluators = {"one": Evaluator(steps=steps, sim=sim_cfg, threads=threads),
                  "worlds": Evaluator(steps=steps, sim=sim_cfg, threads=threads, worlds=worlds)}
    def timed(evaluator) -> float:
        start = time.perf_counter()
        evaluator(genomes)
        return time.perf_counter() - start

    first = {key: timed(e) for key, e in evaluators.items()}  # the warm-up, which loads the kernels
    times = {key: [] for key in evaluators}
    for _ in range(repeats):
        for key, evaluator in evaluators.items():
            times[key].append(timed(evaluator))
    best = {key: min(t) for key, t in times.items()}
    return {
        "world_count": world_count,
        "seconds_per_generation_one_world": best["one"],
        "seconds_per_generation_worlds": best["worlds"],
        "creature_steps_per_second_one_world": population * steps / best["one"],
        "creature_steps_per_second_worlds": population * steps * world_count / best["worlds"],
        "worlds_over_one": best["worlds"] / best["one"],
        # each repeat's pair was timed back to back, under about the same load
        "worlds_over_one_median_of_pairs": float(np.median(np.divide(times["worlds"], times["one"]))),
        "target_met": best["worlds"] <= world_count * best["one"],
        "times": times,
        "first_run_seconds": first,
    }


def bench_against_mujoco(sim_cfg, population: int, steps: int, repeats: int) -> dict:
    """The sandbox's forward simulation against MuJoCo's, both on one thread, timed in turn
    `repeats` times after a warm-up each so that both meet the same load; the best of each.

    The sandbox runs `population` random genomes (seed 0) in one launch at `sim_cfg`'s step, its
    network inside the kernel. MuJoCo steps the same MJCF at its own timestep (the file's 1/480 s,
    implicitfast) under held random targets, changed every control step: its physics alone, with
    no sensors or network in Python, which is the engine at its fastest here. Both figures are
    creature-seconds per wall second."""
    import mujoco

    from sandbox.sim import mujoco_engine
    from sandbox.sim.config import SimConfig

    world = mujoco_engine.build_world(SimConfig())  # the MJCF as written: its own step
    model = world.model
    substeps = round(sim_cfg.control_dt / model.opt.timestep)
    targets = np.random.default_rng(0).uniform(-1.0, 1.0, (steps, 8)) * world.v_max

    def mujoco_run() -> float:
        start = time.perf_counter()
        for _ in range(population):
            data = mujoco.MjData(model)
            for t in range(steps):
                data.ctrl[world.actuators] = targets[t]
                mujoco.mj_step(model, data, nstep=substeps)
        return time.perf_counter() - start

    def sandbox_run() -> float:
        start = time.perf_counter()
        simulator.run(controller, threads=1)
        return time.perf_counter() - start

    from sandbox.genome import Genomes
    from sandbox.sim.simulator import Controller, Simulator

    simulator = Simulator(sim_cfg, world_count=population, steps=steps)
    controller = Controller.network(Genomes.random(np.random.default_rng(0), population))
    runs = {"sandbox": sandbox_run, "mujoco": mujoco_run}
    for run in runs.values():
        run()  # warm-up: the kernels' load, MuJoCo's first allocation
    times = {key: [] for key in runs}
    for _ in range(repeats):
        for key, run in runs.items():
            times[key].append(run())
    simulated = population * steps * sim_cfg.control_dt
    best = {key: min(values) for key, values in times.items()}
    return {"sandbox_creature_seconds_per_second": simulated / best["sandbox"],
            "mujoco_creature_seconds_per_second": simulated / best["mujoco"],
            "sandbox_over_mujoco": best["mujoco"] / best["sandbox"],
            "sandbox_substeps": sim_cfg.substeps, "mujoco_timestep": float(model.opt.timestep),
            "mujoco_version": mujoco.__version__, "seconds": times}
