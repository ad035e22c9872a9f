"""`sandbox bench`: simulator throughput, and with --grad the cost of a gradient.

Throughput is reported as creature-seconds per wall second (simulated seconds of one creature per
second of wall time) and creature control steps per second, for a population of random genomes
(seed 0). Each figure is the best of --repeats timed runs after one warm-up run (which also loads
or compiles the kernels and is reported as `first_run_seconds`): on a shared machine other work
only ever adds time, so the minimum is the stable estimate.
"""

from __future__ import annotations

import json
import resource
import time

import numpy as np

from sandbox.config import add_sim_arguments, sim_config_from_args
from sandbox.errors import UsageError


def add_arguments(parser) -> None:
    parser.add_argument("--population", type=int, default=30, help="creatures simulated together (default 30)")
    parser.add_argument("--steps", type=int, default=500, help="control steps per rollout (default 500)")
    parser.add_argument("--threads", type=int, default=1, help="worker threads, each with a chunk of the population")
    parser.add_argument("--repeats", type=int, default=3, help="timed runs; the best is reported (default 3)")
    parser.add_argument("--grad", action="store_true", help="also time forward + backward of one genome's rollout")
    add_sim_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print JSON")


def _timed(fn, repeats: int) -> tuple[float, float]:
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
    from sandbox.genome import Genomes
    from sandbox.sim.simulator import Controller, Simulator

    genomes = Genomes.random(np.random.default_rng(0), population)
    simulator = Simulator(sim_cfg, world_count=population, steps=steps)
    controller = Controller.network(genomes)
    first, wall = _timed(lambda: simulator.run(controller, threads=threads), repeats)
    simulated = population * steps * sim_cfg.control_dt
    return {
        "creature_seconds_per_second": simulated / wall,
        "creature_steps_per_second": population * steps / wall,
        "wall_seconds_per_rollout": wall,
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
    _, forward_wall = _timed(lambda: forward.run(controller), repeats)
    tape_sim = Simulator(sim_cfg, world_count=1, steps=steps, differentiable=True)

    def forward_backward():
        tape_sim.reset()
        device = tape_sim.upload(controller, requires_grad=True)
        tape = wp.Tape()
        with tape:
            tape_sim.simulate(device)
        tape.backward(grads={tape_sim.distance: wp.ones(1, dtype=float)})
        return device

    first, both_wall = _timed(forward_backward, repeats)
    state_bytes = tape_sim.state.nbytes()
    return {
        "forward_seconds": forward_wall,
        "forward_backward_seconds": both_wall,
        "forward_backward_over_forward": both_wall / forward_wall,
        "tape_state_megabytes": 2 * state_bytes / 1e6,  # values and their adjoints
        "grad_first_run_seconds": first,
    }


def run(args) -> int:
    for name in ("population", "steps", "threads", "repeats"):
        if getattr(args, name) < 1:
            raise UsageError(f"--{name} must be at least 1, got {getattr(args, name)}")
    sim_cfg = sim_config_from_args(args)
    report = {"settings": {"population": args.population, "steps": args.steps, "threads": args.threads,
                           "repeats": args.repeats, "sim": sim_cfg.to_dict()}}
    report.update(bench_forward(sim_cfg, args.population, args.steps, args.threads, args.repeats))
    if args.grad:
        report["grad"] = bench_gradient(sim_cfg, args.steps, args.repeats)
    report["peak_rss_megabytes"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    from sandbox.rollout import versions

    report["versions"] = versions()
    if args.json:
        print(json.dumps(report, indent=2, sort_keys=True))
    else:
        print(f"population {args.population}, {args.steps} steps, {args.threads} thread(s): "
              f"{report['creature_seconds_per_second']:.0f} creature-s/s, "
              f"{report['creature_steps_per_second']:.0f} creature-steps/s")
        if args.grad:
            g = report["grad"]
            print(f"gradient of one {args.steps}-step rollout: forward {g['forward_seconds'] * 1e3:.1f} ms, "
                  f"forward+backward {g['forward_backward_seconds'] * 1e3:.1f} ms "
                  f"(x{g['forward_backward_over_forward']:.2f}), tape {g['tape_state_megabytes']:.0f} MB")
    return 0
