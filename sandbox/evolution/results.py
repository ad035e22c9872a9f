"""What a finished run yields: its final front (with the members' sustained motion), its run
directory's files, the figure and the summary that `sandbox evolve` prints. `sandbox.evolution.evolve`
runs the method; this module turns its final state into these.

DIR/run.json        config (every setting: `method`, the method's settings under its name with the
                    run's generations and seed (for pde: its `PDEConfig`), steps, threads, the
                    simulator's), front, history, evaluations, wall_seconds, versions; keys sorted,
                    so one seed gives one file apart from `wall_seconds`
DIR/genomes/        the final population (the creatures the method would field: a Baldwinian
                    run's tuned phenotypes), one `<id>.npz` genome file each
DIR/evaluations.csv one row per simulated individual: generation, id, parent_ids (space-separated
                    alpha_1 alpha_2 alpha_3), hidden_units, distance, valid, survived (into the
                    next generation; for the last one: would survive); written by the methods
                    built on PDE, which keep these records (not random_search or nsga2, whose
                    genomes are numbered in the final population's order)
DIR/front.png       the final front (still-moving members filled, the gait criterion's walkers
                    ringed) and the best distance over generations

Sustained motion (`motion`, `sandbox.sim.motion`): "front" re-simulates every final front member
for 5000 steps and adds to its run.json entry `distance_500`, `distance_5000`, `last_fifth` (the
torso's displacement between steps 4000 and 5000) and `still_moving`; then, from a second, recorded
5000-step re-simulation, the gait criterion's verdict (`sandbox.sim.gait`): `walks` and
`gait_fails`, the names of the parts that fail. "best" does so for the farthest member only (a
sweep's cells), "none" (the library default) skips it.

Held-out worlds (`test_worlds`, `sandbox.sim.worlds`): every front member is re-simulated in each
test world and in the run's base world, over the run's episode (its `steps`, a long_episode's S),
not 5000 steps, which would cost about ten times the run's last generation per member; its run.json
entry gets `test_distance` (world name -> distance) and `base_distance`. `sandbox robustness` runs
the 5000-step study of a chosen member.
"""

from __future__ import annotations

import csv
import dataclasses
import io as text_io
import os
import pathlib

import numpy as np

from sandbox import files
from sandbox.errors import UsageError
from sandbox.evolution.methods import pde
from sandbox.evolution.methods.base import Method
from sandbox.evolution.pareto import non_dominated
from sandbox.genome import Genomes, save_genome

CSV_FIELDS = ("generation", "id", "parent_ids", "hidden_units", "distance", "valid", "survived")
# what a reader of run.json relies on (a sweep's table, the paper's stages): `files.read_json`'s check
RUN_SHAPE = {"config": {"steps": int, "threads": int, "method": str},
             "front": files.Items({"hidden_units": int, "distance": files.NUMBER, "genome": str}, least=1),
             "history": files.Items({"best_distance": files.MAYBE_NUMBER, "hypervolume": files.MAYBE_NUMBER}, least=1),
             "evaluations": int, "wall_seconds": files.MAYBE_NUMBER}


@dataclasses.dataclass
class Population:
    """What a run directory is written from: the final creatures, their ids and the PDE records."""

    X: Genomes  # the method's controllers (for a Baldwinian run: the tuned phenotypes)
    ids: np.ndarray  # int64 (n,): PDE's ids; the population's order for methods without them
    records: tuple | None  # PDE's one dict per evaluated individual (evaluations.csv); None: not kept


def pde_state(state) -> pde.PDEState | None:
    """The PDEState of a method built on PDE (pde itself, the hybrids, guided), else None."""
    inner = getattr(state, "pde", state)
    return inner if isinstance(inner, pde.PDEState) else None


def population_of(method: Method, state) -> Population:
    X = method.controllers(state)
    inner = pde_state(state)
    if inner is None:
        return Population(X, np.arange(len(X), dtype=np.int64), None)
    return Population(X, inner.ids, inner.records)


def genome_path(genome_id: int) -> str:
    return f"genomes/{genome_id:06d}.npz"



def front(method: Method, state, population: Population) -> list[dict]:
    """The final non-dominated set, by hidden units, then farthest first, then id."""
    inner = pde_state(state)
    if inner is not None:
        mask, distance = pde.front_mask(inner), inner.distance
    else:
        F = method.objectives(state)
        mask, distance = non_dominated(F), -F[:, 0]
    hidden, ids = population.X.hidden_units, population.ids
    rows = np.flatnonzero(mask)
    rows = rows[np.lexsort((ids[rows], -distance[rows], hidden[rows]))]
    return [
        {"id": int(ids[k]), "hidden_units": int(hidden[k]), "distance": float(distance[k]),
         "genome": genome_path(int(ids[k]))}
        for k in rows
    ]


def with_motion(front: list[dict], population: Population, which: str, config) -> list[dict]:
    """The front, its members (`which`: "front" all, "best" the farthest) with their sustained motion
    and the gait criterion's verdict."""
    if which == "none" or not front:
        return front
    from sandbox.sim.config import SimConfig
    from sandbox.sim.gait import judge, measure_gaits
    from sandbox.sim.motion import measure_motion

    members = front if which == "front" else [max(front, key=lambda m: m["distance"])]
    row = {int(genome_id): k for k, genome_id in enumerate(population.ids)}
    X = population.X[np.array([row[m["id"]] for m in members])]
    sim = config.sim if config.sim is not None else SimConfig()
    motion = measure_motion(X, sim, config.threads)
    for k, (member, gait) in enumerate(zip(members, measure_gaits(X, sim, config.threads))):
        member.update(motion.member(k))
        verdict = judge(gait)
        member.update(walks=verdict.walks, gait_fails=[part.name for part in verdict.parts if not part.passed])
    return front


def with_test_worlds(front: list[dict], population: Population, config) -> list[dict]:
    """The front, each member with its distance in every held-out test world of `config` (an
    EvolveConfig; None: none measured) and in the run's base world, over the run's episode, all in
    one batch: `test_distance` (world name -> [m]) and `base_distance` [m]."""
    if config is None or config.test_worlds is None or not front:
        return front
    from sandbox.sim.objectives import Objective
    from sandbox.sim.rollout import evaluate_in_worlds

    row = {int(genome_id): k for k, genome_id in enumerate(population.ids)}
    X = population.X[np.array([row[m["id"]] for m in front])]
    base = config.base_world
    steps = Objective.parse(config.objective).episode_steps(config.steps)
    scores = evaluate_in_worlds(X, [base, *config.test_worlds.configs(base)], steps=steps, threads=config.threads)
    for k, member in enumerate(front):
        member["base_distance"] = float(scores.distance[k, 0])
        member["test_distance"] = {name: float(d) for name, d in zip(config.test_worlds.names, scores.distance[k, 1:])}
    return front


def still_moving_count(run: dict) -> tuple[int, int] | None:
    """(still moving, measured) over the front members whose motion was measured; None if none was."""
    measured = [m for m in run["front"] if "still_moving" in m]
    return (sum(m["still_moving"] for m in measured), len(measured)) if measured else None


def walking_count(run: dict) -> tuple[int, int] | None:
    """(walking by the gait criterion, judged) over the front members judged; None if none was
    (a run directory written before the criterion existed has still_moving alone)."""
    judged = [m for m in run["front"] if "walks" in m]
    return (sum(m["walks"] for m in judged), len(judged)) if judged else None


def summary(run: dict) -> dict:
    """What `sandbox evolve --json` prints: the front and the last generation's figures."""
    last = run["history"][-1]
    return {
        "front": run["front"], "evaluations": run["evaluations"], "wall_seconds": run["wall_seconds"],
        "generations": len(run["history"]), "best_distance": last["best_distance"],
        "hypervolume": last["hypervolume"], "front_size": last["front_size"],
    }


def write_run(out_dir: str | os.PathLike, run: dict, population: Population, figure: bool = False) -> None:
    """Write DIR atomically: everything into a temporary sibling, then one rename. `figure` adds
    front.png (about 0.2 s of matplotlib, which a sweep of hundreds of runs may not want)."""
    with files.atomic_dir(out_dir) as tmp:
        write_files(tmp, run, population, figure)


def write_files(directory: pathlib.Path, run: dict, population: Population, figure: bool) -> None:
    world = _world(run)
    for k, genome_id in enumerate(population.ids):
        save_genome(directory / genome_path(int(genome_id)), population.X, k, sim=world)
    if population.records is not None:
        files.write_text(directory / "evaluations.csv", _csv_text(population.records))
    if figure:
        files.save_figure(evolution_figure(run), directory / "front.png")
    files.write_json(directory / "run.json", run)


def _world(run: dict):
    """The run's world, saved with every genome so that a replay uses it: its SimConfig (the
    default one for sim None); None, recording nothing, for an evaluator's settings that are not a
    simulator's (a test's fake)."""
    from sandbox.sim.config import SimConfig

    sim = run["config"].get("sim")
    if sim is None:
        return SimConfig()
    try:
        return SimConfig.from_dict(sim)
    except (UsageError, TypeError):
        return None


def _csv_text(records) -> str:
    handle = text_io.StringIO(newline="")
    writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
    writer.writeheader()
    for record in records:
        writer.writerow({**record, "parent_ids": " ".join(str(p) for p in record["parent_ids"]),
                         "valid": int(record["valid"]), "survived": int(record["survived"])})
    return handle.getvalue()


def evolution_figure(run: dict):
    """The final front (distance against hidden units) and the best distance over generations."""
    import matplotlib.figure
    from matplotlib.ticker import MaxNLocator

    fig = matplotlib.figure.Figure(figsize=(9, 3.5))  # no pyplot: leaves a notebook's backend alone
    front, history = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    members = sorted(run["front"], key=lambda m: m["hidden_units"])
    front.step([m["hidden_units"] for m in members], [m["distance"] for m in members], "-", where="post")
    measured = any("still_moving" in m for m in members)
    for moving, face, label in ((True, "C0", "still moving at steps 4000-5000"), (False, "white", "stopped"),
                                (None, "C0" if not measured else "lightgray", "not measured" if measured else None)):
        shown = [m for m in members if m.get("still_moving") is moving]
        if shown:
            front.plot([m["hidden_units"] for m in shown], [m["distance"] for m in shown], "o", color="C0",
                       markerfacecolor=face, label=label)
    walking = [m for m in members if m.get("walks")]
    if walking:  # ringed: the gait criterion's walkers (sandbox.sim.gait)
        front.plot([m["hidden_units"] for m in walking], [m["distance"] for m in walking], "o", markersize=13,
                   markerfacecolor="none", color="C1", label="walks (gait criterion)")
    if measured:
        front.legend(fontsize="small")
    scored = run["config"].get("objective", "distance")
    front.set(xlabel="active hidden units", ylabel=f"{scored} in {run['config']['steps']} steps [m]",
              title=f"final front ({len(members)} members" + (
                  f", {sum(bool(m.get('still_moving')) for m in members)} still moving" if measured else "") + (
                  f", {sum(bool(m['walks']) for m in members if 'walks' in m)} walk" if walking_count(run) else "") + ")")
    front.xaxis.set_major_locator(MaxNLocator(integer=True))  # hidden units are counts
    # counted from 1, as the command's progress counts them (run.json and evaluations.csv number from 0)
    history.plot([h["generation"] + 1 for h in run["history"]], [h["best_distance"] for h in run["history"]], "o-")
    history.set(xlabel="generations evaluated (1: the initial population)", ylabel="best distance [m]",
                title="best distance")
    history.xaxis.set_major_locator(MaxNLocator(integer=True))
    fig.tight_layout()
    return fig
