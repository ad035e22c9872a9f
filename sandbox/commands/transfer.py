"""`sandbox transfer`: re-simulate controllers in MuJoCo and compare with the sandbox's distances.

    sandbox transfer RUN_DIR   every front member of an evolve run (run.json's front, genomes/), in the run's world
    sandbox transfer G.npz     one genome, in the world saved with it (the default world without one)

DIR/transfer.json   steps, the world, per member the distance in both engines and their ratio
                    (MuJoCo over sandbox), the Spearman rank correlation over the members (null for
                    fewer than 3, or when one engine's distances are all equal), versions
DIR/transfer.md     the same as a table
DIR/paths.png       the torso's path in both engines, top view
"""

from __future__ import annotations

import json
import pathlib

import numpy as np

from sandbox.errors import UsageError
from sandbox.options import add_threads_argument, genome_file


def add_arguments(parser) -> None:
    parser.add_argument("source", metavar="RUN_DIR|GENOME", type=genome_file,
                        help="an evolve run directory or a genome file (.npz; champion: the shipped controller)")
    parser.add_argument("--steps", type=int, default=None,
                        help="control steps of 1/60 s (default: the run's, or 500 for a genome file)")
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="output directory, new or empty (default: transfer-NAME in the current directory)")
    add_threads_argument(parser, 1)


def _members(source: pathlib.Path) -> tuple[list[dict], object, int | None]:
    """([{"name", "genome" path}], world SimConfig, the run's steps or None) of a run or a genome file."""
    from sandbox.sim.genome_files import load_genome_world
    from sandbox.sim.config import SimConfig, recorded_world

    if source.is_file():
        return [{"name": source.name, "path": source}], load_genome_world(source) or SimConfig(), None
    if not (source / "run.json").is_file():
        raise UsageError(f"{source} is neither a genome file nor a run directory with a run.json")
    try:
        run = json.loads((source / "run.json").read_text())
        front = sorted(run["front"], key=lambda entry: entry["hidden_units"])
        members = [{"name": entry["genome"], "path": source / entry["genome"]} for entry in front]
        config = run.get("config", {})
        sim = recorded_world(config["sim"]) if isinstance(config.get("sim"), dict) else SimConfig()
        steps = config.get("steps")
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        if isinstance(exc, UsageError):
            raise
        raise UsageError(f"{source} is not a run directory with a readable run.json front: {exc!r}") from None
    if not members:
        raise UsageError(f"the front of {source} is empty")
    return members, sim, steps if isinstance(steps, int) else None


def _sandbox_paths(genomes, steps: int, sim, threads: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(distance (n,), valid (n,), torso path (n, T+1, 3)) of every genome in one batched sandbox run."""
    from sandbox.sim.simulator import Controller, Simulator

    simulator = Simulator(sim, world_count=len(genomes), steps=steps, record=True)
    batch = simulator.run(Controller.network(genomes), threads=threads)
    return batch.distance.astype(np.float64), batch.valid, batch.record["body_pos"][:, :, 0]


def _spearman(a: np.ndarray, b: np.ndarray) -> float | None:
    from scipy.stats import spearmanr

    if len(a) < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return None
    return float(spearmanr(a, b).statistic)


def transfer_table(genomes, names: list[str], steps: int, sim, threads: int = 1) -> dict:
    """Both engines' distances of every genome, the ratio and the rank correlation, and both paths."""
    from sandbox.sim import mujoco_engine

    sandbox_distance, sandbox_valid, sandbox_path = _sandbox_paths(genomes, steps, sim, threads)
    runs = mujoco_engine.rollouts(genomes, steps, sim, threads)  # mj_step releases the GIL: threads overlap it
    rows, hidden_units = [], genomes.hidden_units
    for i, name in enumerate(names):
        d_sb, d_mj = float(sandbox_distance[i]), runs[i].distance
        rows.append({"member": name, "hidden_units": int(hidden_units[i]),
                     "sandbox_distance": d_sb, "mujoco_distance": d_mj,
                     "ratio": d_mj / d_sb if d_sb > 0 else None,
                     "sandbox_valid": bool(sandbox_valid[i]), "mujoco_valid": runs[i].valid})
    mj = np.array([r.distance for r in runs])
    return {"steps": steps, "sim": sim.to_dict(), "members": rows,
            "rank_correlation": _spearman(sandbox_distance, mj),
            "paths": {"sandbox": sandbox_path, "mujoco": np.stack([r.torso_path for r in runs])}}


def _markdown(table: dict, source: str) -> str:
    lines = [f"# Transfer to MuJoCo: {source}", "",
             f"{table['steps']} control steps of 1/60 s; distance = the torso's horizontal distance from its start.", "",
             "| member | hidden units | sandbox [m] | MuJoCo [m] | MuJoCo / sandbox |", "|---|---:|---:|---:|---:|"]
    for row in table["members"]:
        ratio = "-" if row["ratio"] is None else f"{row['ratio']:.3f}"
        lines.append(f"| {row['member']} | {row['hidden_units']} | {row['sandbox_distance']:.4f} | "
                     f"{row['mujoco_distance']:.4f} | {ratio} |")
    rho = table["rank_correlation"]
    lines += ["", "Spearman rank correlation of the two engines' distances: "
              + ("undefined (fewer than 3 members or tied distances)" if rho is None else f"{rho:.3f}"), ""]
    return "\n".join(lines)


def _figure(table: dict):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 5))
    ax = fig.add_subplot(1, 1, 1)
    for i, row in enumerate(table["members"]):
        for engine, style in (("sandbox", "-"), ("mujoco", "--")):
            path = table["paths"][engine][i]
            ax.plot(path[:, 0], path[:, 1], style, color=f"C{i % 10}",
                    label=f"{row['member']} {engine}" if len(table["members"]) <= 5 else None)
    ax.plot([0], [0], "k+")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("torso path, top view: sandbox solid, MuJoCo dashed")
    if len(table["members"]) <= 5:
        ax.legend(fontsize="small")
    return fig


def run(args) -> int:
    from sandbox import files
    from sandbox.genome import Genomes, load_genome
    from sandbox.sim.mujoco_engine import check_world
    from sandbox.sim.rollout import check_steps

    source = pathlib.Path(args.source)
    if not source.exists():
        raise UsageError(f"no such run directory or genome file: {source}")
    members, sim, run_steps = _members(source)
    steps = check_steps(args.steps if args.steps is not None else (run_steps or 500))
    check_world(sim)
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise UsageError("transfer needs MuJoCo: pip install 'sandbox[mujoco]'") from None
    genomes = Genomes.concatenate([load_genome(m["path"]) for m in members])
    out = pathlib.Path(args.out if args.out is not None else f"transfer-{source.stem}")
    files.check_output_dir(out)
    table = transfer_table(genomes, [m["name"] for m in members], steps, sim, args.threads)
    with files.atomic_dir(out) as tmp:
        files.save_figure(_figure(table), tmp / "paths.png")
        files.write_json(tmp / "transfer.json", {**{k: v for k, v in table.items() if k != "paths"},
                                                 "source": str(source), "versions": files.versions()})
        files.write_text(tmp / "transfer.md", _markdown(table, source.name))
    for row in table["members"]:
        ratio = "-" if row["ratio"] is None else f"{row['ratio']:.3f}"
        print(f"{row['member']}: sandbox {row['sandbox_distance']:.4f} m, MuJoCo {row['mujoco_distance']:.4f} m, "
              f"ratio {ratio}")
    rho = table["rank_correlation"]
    print(f"rank correlation {'undefined' if rho is None else f'{rho:.3f}'}; wrote {out}")
    return 0
