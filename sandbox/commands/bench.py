"""`sandbox bench`: simulator throughput, and with --grad the cost of a gradient.

Throughput is reported as creature-seconds per wall second (simulated seconds of one creature per
second of wall time) and creature control steps per second, for a population of random genomes
(seed 0); `sandbox.grad.timing` measures, this command prints.
"""

from __future__ import annotations

import resource

from sandbox.sim.config import add_sim_arguments, sim_config_from_args
from sandbox.errors import UsageError
from sandbox.grad.timing import bench_gradient
from sandbox.studies.benchmarks.throughput import bench_against_mujoco, bench_forward, bench_worlds
from sandbox.options import add_threads_argument


def add_arguments(parser) -> None:
    parser.add_argument("--population", type=int, default=30, help="creatures simulated together (default 30)")
    parser.add_argument("--steps", type=int, default=500, help="control steps per rollout (default 500)")
    add_threads_argument(parser, 1)  # each thread simulates a chunk of the population
    parser.add_argument("--repeats", type=int, default=3, help="timed runs; the best is reported (default 3)")
    parser.add_argument("--grad", action="store_true", help="also time forward + backward of one genome's rollout")
    parser.add_argument("--worlds", type=int, default=None, metavar="N",
                        help="also time a generation (the population's evaluation) in 1 world against N worlds "
                             "(random:N, one batch), in turn, --repeats times each")
    parser.add_argument("--against", choices=("mujoco",), default=None,
                        help="also time MuJoCo stepping the same MJCF at its own step, one thread each, in turn")
    add_sim_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args) -> int:
    import os

    load_before = os.getloadavg()  # the machine's load before this command's own work
    for name in ("population", "steps", "repeats") + (("worlds",) if args.worlds is not None else ()):
        if getattr(args, name) < 1:
            raise UsageError(f"--{name} must be at least 1, got {getattr(args, name)}")
    sim_cfg = sim_config_from_args(args)
    from sandbox.genome import HIDDEN_MAX
    from sandbox.sim.footprint import check_evolution_fits
    from sandbox.sim.memory import check_fits
    from sandbox.sim.simulator import simulator_bytes

    check_evolution_fits(sim_cfg, args.population, args.steps, HIDDEN_MAX, f"a population of {args.population}")
    if args.grad:
        check_fits(simulator_bytes(sim_cfg, 1, args.steps, differentiable=True), f"the tape of {args.steps} steps")
    if args.worlds is not None:  # every check before the first timing, not after it
        from sandbox.sim.worlds import load_world_set

        load_world_set(f"random:{args.worlds}")  # the count within random:N's
        check_evolution_fits(sim_cfg, args.population * args.worlds, args.steps, HIDDEN_MAX,
                             f"a population of {args.population} in {args.worlds} worlds")
    report = {"settings": {"population": args.population, "steps": args.steps, "threads": args.threads,
                           "repeats": args.repeats, "sim": sim_cfg.to_dict()}}
    report.update(bench_forward(sim_cfg, args.population, args.steps, args.threads, args.repeats))
    if args.grad:
        report["grad"] = bench_gradient(sim_cfg, args.steps, args.repeats)
    if args.worlds is not None:
        report["worlds"] = bench_worlds(sim_cfg, args.population, args.steps, args.worlds, args.threads, args.repeats)
        report["machine"] = machine(load_before)
    if args.against == "mujoco":
        report["against_mujoco"] = bench_against_mujoco(sim_cfg, args.population, args.steps, args.repeats)
        report["machine"] = machine(load_before)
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
        if args.worlds is not None:
            w = report["worlds"]
            print(f"a generation of {args.population} in 1 world: {w['seconds_per_generation_one_world']:.3f} s "
                  f"({w['creature_steps_per_second_one_world']:.0f} creature-steps/s); in {args.worlds} worlds: "
                  f"{w['seconds_per_generation_worlds']:.3f} s ({w['creature_steps_per_second_worlds']:.0f} "
                  f"creature-steps/s), x{w['worlds_over_one']:.2f} one world's (x{w['worlds_over_one_median_of_pairs']:.2f} "
                  f"the median of the repeats' pairs; target at most x{args.worlds}: "
                  f"{'met' if w['target_met'] else 'not met'}); {report['machine']['cpu']}, load "
                  f"{report['machine']['load_before']} before, {report['machine']['load_after']} after")
        if args.against is not None:
            a = report["against_mujoco"]
            print(f"one thread, in turn: sandbox {a['sandbox_creature_seconds_per_second']:.0f} creature-s/s at "
                  f"{a['sandbox_substeps']} substeps, MuJoCo {a['mujoco_version']} "
                  f"{a['mujoco_creature_seconds_per_second']:.0f} at its {a['mujoco_timestep'] * 1e3:.2f} ms step: "
                  f"x{a['sandbox_over_mujoco']:.2f}; {report['machine']['cpu']}, load {report['machine']['load_after']}")
    return 0


def machine(load_before) -> dict:
    """The CPU's name and the load averages before and after, for a timing's record (Linux; the CPU
    None where unknown)."""
    import os

    cpu = None
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as handle:
            cpu = next((line.split(":", 1)[1].strip() for line in handle if line.startswith("model name")), None)
    except OSError:
        pass
    load = [round(x, 2) for x in os.getloadavg()]
    return {"cpu": cpu, "cores": os.cpu_count(), "load_before": [round(x, 2) for x in load_before], "load_after": load}
