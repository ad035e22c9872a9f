"""`sandbox view`: replay a genome in meshcat, as one offline HTML file or on a live server.

    sandbox view (GENOME.npz | RUN_DIR [--member K] | TRAJ.npz) [--steps N] [--friction ...]
                 [--gravity ...] [--mass-scale PART=K ...] [--disable-leg LEG ...]
                 [--compare-engine mujoco] (--html OUT.html | --serve [--host H])

A genome is re-simulated deterministically under the given options (the frames are those of
`sandbox rollout --genome GENOME.npz --out` with the same options). RUN_DIR is a `sandbox evolve`
output: `--member K` picks the K-th member (from 0) of its final front sorted by hidden units, and
the run's own simulator settings are the base that the options change. A trajectory file
(`sandbox rollout --out`) is shown as recorded, so it takes no simulator option.
`--compare-engine mujoco` replays a genome in MuJoCo as well (`sandbox.viewer.engines`): both
creatures in one scene, side by side, the MuJoCo one tinted.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib

import numpy as np

from sandbox.errors import UsageError
from sandbox.options import genome_file
from sandbox.sim.trajectory import FIELDS, Trajectory

DEFAULT_STEPS = 500
# Peak memory of building a one-creature page, measured with tracemalloc at 500 and 2000 steps:
# 17.1 and 19.4 MB (meshcat's script and keyframe objects, their msgpack and base64 copies, the
# page text), so about 16 MB plus 1.5 KB per sample; the page itself is 1.3 KB per sample.
PAGE_BUILD_BYTES = 16e6
PAGE_BUILD_BYTES_PER_SAMPLE = 2_000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sandbox.sim.config import add_sim_arguments

    parser.add_argument("source", metavar="GENOME.npz|RUN_DIR|TRAJ.npz", type=genome_file,
                        help="what to replay (champion: the shipped controller)")
    parser.add_argument("--member", type=int, default=None, metavar="K",
                        help="with RUN_DIR: the K-th member of the final front, sorted by hidden units (default 0)")
    parser.add_argument("--steps", type=int, default=None, help=f"control steps to simulate (default {DEFAULT_STEPS}, or the run's)")
    add_sim_arguments(parser)
    out = parser.add_mutually_exclusive_group(required=True)
    out.add_argument("--html", metavar="OUT.html", help="write one self-contained page that plays offline")
    out.add_argument("--serve", action="store_true", help="serve the replay on a meshcat server until Ctrl-C")
    parser.add_argument("--host", default=None,
                        help="with --serve: the address to listen on (default 127.0.0.1, this machine only; "
                             "0.0.0.0 for every interface)")
    parser.add_argument("--compare-engine", choices=("mujoco",), default=None,
                        help="also re-simulate the genome in MuJoCo and show that creature beside the sandbox's, "
                             "tinted, in the same scene and in step (needs sandbox[mujoco])")
    parser.add_argument("--duration", type=float, default=None, help=argparse.SUPPRESS)  # --serve for N s (tests)


def _is_trajectory_file(path: pathlib.Path) -> bool:
    """An .npz with trajectory arrays and no genome: read as a trajectory (and checked as one)."""
    try:
        with np.load(path) as data:
            return bool(set(FIELDS) & set(data.files)) and "w_ih" not in data.files
    except Exception:  # not an .npz at all: load_genome will say so
        return False


def _sim_options_given(args) -> list[str]:
    """The world options given (whichever `add_sim_arguments` defines) and --steps, by name."""
    from sandbox.sim.config import add_sim_arguments

    probe = argparse.ArgumentParser(add_help=False)
    add_sim_arguments(probe)
    defaults = vars(probe.parse_args([]))
    given = [f"--{dest.replace('_', '-')}" for dest, default in defaults.items() if getattr(args, dest) != default]
    return given + ["--steps"] * (args.steps is not None)


def front_member(run_dir: pathlib.Path, member: int) -> tuple[pathlib.Path, dict]:
    """(genome path, run config) of the member-th front entry of `run.json`, sorted by hidden units."""
    try:
        run = json.loads((run_dir / "run.json").read_text())
        front = sorted(run["front"], key=lambda entry: entry["hidden_units"])  # stable: ties keep run order
        if not 0 <= member < len(front):
            raise UsageError(f"--member {member}: the front of {run_dir} has {len(front)} members (0..{len(front) - 1})")
        genome, config = run_dir / front[member]["genome"], run.get("config", {})
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        if isinstance(exc, UsageError):
            raise
        raise UsageError(f"{run_dir} is not a run directory with a readable run.json front: {exc!r}") from None
    return genome, config if isinstance(config, dict) else {}


def _run_sim_base(config: dict):
    """The run's own simulator settings, if `run.json` records them under config["sim"]."""
    from sandbox.sim.config import recorded_world

    sim = config.get("sim") if isinstance(config, dict) else None
    return recorded_world(sim) if isinstance(sim, dict) else None


@dataclasses.dataclass
class Replay:
    """A genome to re-simulate, every input checked."""

    genome: object  # sandbox.genome.Genomes, a batch of one
    steps: int
    sim: object  # sandbox.sim.config.SimConfig


def load_source(args) -> Trajectory | Replay:
    """What to show, checked: a trajectory file read as recorded, or a genome to re-simulate."""
    from sandbox.commands.output import genome_world

    source = pathlib.Path(args.source)
    if args.member is not None and not source.is_dir():
        raise UsageError("--member needs a run directory")
    if source.is_file() and _is_trajectory_file(source):
        given = _sim_options_given(args)
        if given:
            raise UsageError(f"{source} is a recorded trajectory, shown as recorded; {', '.join(given)} "
                             f"apply to genomes only")
        return Trajectory.load(source)
    steps, base = args.steps, None
    if source.is_dir():
        source, config = front_member(source, args.member or 0)
        base = _run_sim_base(config)
        steps = steps if steps is not None else config.get("steps")
    from sandbox.genome import load_genome
    from sandbox.sim.rollout import check_steps

    steps = check_steps(DEFAULT_STEPS if steps is None else steps)
    genome = load_genome(source)
    return Replay(genome, steps, genome_world(args, source, base))


def check_page_size(samples: int) -> None:
    """Refuse a replay whose page (or served scene) the machine could not build."""
    from sandbox.sim.memory import check_fits

    check_fits(PAGE_BUILD_BYTES + samples * PAGE_BUILD_BYTES_PER_SAMPLE, f"a viewer page of {samples} samples")


def _check_compare_engine(source) -> None:
    """A genome to re-simulate, in a world MuJoCo can rebuild, on a machine with MuJoCo; else one line."""
    if isinstance(source, Trajectory):
        raise UsageError("--compare-engine re-simulates a genome in both engines; a trajectory file is shown as recorded")
    from sandbox.sim.mujoco_engine import check_world

    check_world(source.sim)
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise UsageError("--compare-engine mujoco needs MuJoCo: pip install 'sandbox[mujoco]'") from None


def check_host(host: str) -> None:
    """Refuse, before any simulation, a --host this machine cannot listen on (not an address, or
    not one of its own): the server would try port after port before giving up."""
    import socket

    numeric = all(part.isdigit() for part in host.split(".")) or ":" in host  # looked up as a name, 999.1.1.1
    try:  # would wait on a name server: an address is read as one, a name resolved
        infos = socket.getaddrinfo(host, 0, type=socket.SOCK_STREAM, flags=socket.AI_NUMERICHOST if numeric else 0)
    except (socket.gaierror, UnicodeError):
        raise UsageError(f"--host {host} is not an address or a name of this machine (such as 127.0.0.1, "
                         "localhost, or 0.0.0.0 for every interface)") from None
    family, kind, _, _, address = infos[0]
    try:
        with socket.socket(family, kind) as probe:
            probe.bind(address)
    except OSError as exc:
        raise UsageError(f"cannot listen on --host {host}: {exc.strerror}; it is not an address of this "
                         "machine") from None


def run(args) -> int:
    from sandbox.commands.output import make_place, output_file, wrote
    from sandbox.viewer.scene import creature_views

    html = output_file(args.html, "--html", ".html") if args.html is not None else None
    if args.host is not None and not args.serve:
        raise UsageError("--host is an option of --serve (an HTML page is a file, served by nothing)")
    if args.host is not None:
        check_host(args.host)
    source = load_source(args)
    if args.compare_engine is not None:
        _check_compare_engine(source)
    creatures = 1 if args.compare_engine is None else 2
    check_page_size(creatures * (len(source.t) if isinstance(source, Trajectory) else source.steps + 1))
    if html is not None:
        make_place(html)
    if args.compare_engine is not None:
        from sandbox.viewer.engines import engine_trajectories, engine_views

        source, mujoco = engine_trajectories(source.genome, source.steps, source.sim)
        views = engine_views(source, mujoco)
    else:
        if isinstance(source, Replay):
            from sandbox.viewer.notebook import replay

            source = replay(source.genome, steps=source.steps, sim=source.sim)
        views = creature_views([source])
    if args.serve:
        from sandbox.viewer.serve import serve

        serve(views, duration=args.duration, host=args.host or "127.0.0.1")
        return 0
    from sandbox.viewer.html import views_html, write_html

    write_html(html, views_html(views))
    wrote(f"wrote {html} ({source.steps} steps); open it in a browser (it plays offline)")
    return 0
