"""`sandbox bench`: simulator throughput, and with --grad the cost of a gradient.

Throughput is reported as creature-seconds per wall second (simulated seconds of one creature per
second of wall time) and creature control steps per second, for a population of random genomes
(seed 0); `sandbox.grad.timing` measures, this command prints.
"""

from __future__ import annotations

import resource

from sandbox.sim.config import add_sim_arguments, sim_config_from_args
from sandbox.errors import UsageError
from sandbox.grad.timing import bench_forward, bench_gradient
from sandbox.options import add_threads_argument


def add_arguments(parser) -> None:
    parser.add_argument("--population", type=int, default=30, help="creatures simulated together (default 30)")
    parser.add_argument("--steps", type=int, default=500, help="control steps per rollout (default 500)")
    add_threads_argument(parser, 1)  # each thread simulates a chunk of the population
    parser.add_argument("--repeats", type=int, default=3, help="timed runs; the best is reported (default 3)")
    parser.add_argument("--grad", action="store_true", help="also time forward + backward of one genome's rollout")
    add_sim_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args) -> int:
    for name in ("population", "steps", "repeats"):
        if getattr(args, name) < 1:
            raise UsageError(f"--{name} must be at least 1, got {getattr(args, name)}")
    sim_cfg = sim_config_from_args(args)
    from sandbox.genome import HIDDEN_MAX
    from sandbox.sim.memory import check_evolution_fits, check_fits, simulator_bytes

    check_evolution_fits(sim_cfg, args.population, args.steps, HIDDEN_MAX, f"a population of {args.population}")
    if args.grad:
        check_fits(simulator_bytes(sim_cfg, 1, args.steps, differentiable=True), f"the tape of {args.steps} steps")
    report = {"settings": {"population": args.population, "steps": args.steps, "threads": args.threads,
                           "repeats": args.repeats, "sim": sim_cfg.to_dict()}}
    report.update(bench_forward(sim_cfg, args.population, args.steps, args.threads, args.repeats))
    if args.grad:
        report["grad"] = bench_gradient(sim_cfg, args.steps, args.repeats)
    report["peak_rss_megabytes"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    from sandbox import files

    report["versions"] = files.versions()
    if args.json:
        print(files.to_json(report))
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
