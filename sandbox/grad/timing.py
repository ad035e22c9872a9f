"""The cost of a gradient: a tape's forward + backward against the forward simulation alone, and
the constant that equal-budget comparisons charge for a differentiated step (GRAD_COST).

`sandbox bench --grad` prints it; `sandbox compare --grad-cost measure` measures it; the forward
throughput figures are `sandbox.studies.benchmarks.throughput`'s. Each
figure is the best of `repeats` timed runs after one warm-up run (which also loads or compiles the
kernels and is reported as `first_run_seconds`): on a shared machine other work only ever adds
time, so the minimum is the stable estimate.
"""

from __future__ import annotations

import time

import numpy as np

# What a differentiated creature-step (tape forward + backward) costs in forward ones: the ratio
# `sandbox bench --grad` measured for one genome's 500-step rollout on a quiet 2-core machine
# (docs/studies/verdict.md). Every budget and estimate that prices a gradient defaults to it, so the same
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
