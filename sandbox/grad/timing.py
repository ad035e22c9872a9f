"""Timing the simulator: throughput of a population, of a population in a set of worlds, and the
cost of a gradient.

`sandbox bench` prints these; `sandbox compare` measures the gradient's cost with them. Each
figure is the best of `repeats` timed runs after one warm-up run (which also loads or compiles the
kernels and is reported as `first_run_seconds`): on a shared machine other work only ever adds
time, so the minimum is the stable estimate.
"""

from __future__ import annotations

import time

import numpy as np

# What a differentiated creature-step (tape forward + backward) costs in forward ones: the ratio
# `sandbox bench --grad` measured for one genome's 500-step rollout on a quiet 2-core machine
# (docs/verdict.md). Every budget and estimate that prices a gradient defaults to it, so the same
# command gives the same budgets; `sandbox compare --grad-cost measure` measures it afresh instead.
GRAD_COST = 5.49


def best_time(fn, repeats: int) -> tuple[float, float]:
    """(first run, best of `repeats` further runs) in wall seconds."""
    start = time.perf_counter()
    fn()
    first = time.perf_counter() - start
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return first, min(times)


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


def bench_gradient(sim_cfg, steps: int, repeats: int) -> dict:
    """Forward-only rollout of one genome vs the same rollout on a tape plus its backward pass."""
    import warp as wp

    from sandbox.genome import Genomes
    from sandbox.sim.simulator import Controller, Simulator

    genomes = Genomes.random(np.random.default_rng(0), 1)
    controller = Controller.network(genomes)
    forward = Simulator(sim_cfg, world_count=1, steps=steps)
    _, forward_wall = best_time(lambda: forward.run(controller), repeats)
    tape_sim = Simulator(sim_cfg, world_count=1, steps=steps, differentiable=True)

    def forward_backward():
        tape_sim.reset()
        device = tape_sim.upload(controller, requires_grad=True)
        tape = wp.Tape()
        with tape:
            tape_sim.simulate(device)
        tape.backward(grads={tape_sim.distance: wp.ones(1, dtype=float)})
        return device

    first, both_wall = best_time(forward_backward, repeats)
    state_bytes = tape_sim.state.nbytes()
    return {
        "forward_seconds": forward_wall,
        "forward_backward_seconds": both_wall,
        "forward_backward_over_forward": both_wall / forward_wall,
        "tape_state_megabytes": 2 * state_bytes / 1e6,  # values and their adjoints
        "grad_first_run_seconds": first,
    }
