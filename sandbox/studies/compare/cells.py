"""One cell of a comparison: a method and a seed run under the budget of creature-steps, its final
controllers re-scored in the ordinary `steps`-step simulation (not charged: every method gets it
alike), the farthest re-simulated for 5000 steps; the cell file's record and its shape."""

from __future__ import annotations

import pathlib
import time

import numpy as np

from sandbox import files
from sandbox.errors import UsageError
from sandbox.evolution.driver import evaluator_for, run as drive
from sandbox.evolution.methods import method_class
from sandbox.evolution.pareto import HV_REF, hypervolume_2d, non_dominated, objectives
from sandbox.evolution.termination import CreatureStepBudget
from sandbox.sim import motion
from sandbox.sim.config import SimConfig
from sandbox.sim.gait import judge, measure_gaits
from sandbox.sim.objectives import Objective
from sandbox.sim.rollout import evaluate_genomes
from sandbox.sim.worlds import Aggregate
from sandbox.studies.compare.config import CompareConfig

HISTORY_FIELDS = ("generation", "spent", "hypervolume", "best_distance", "wall_seconds")


def run_compare_cell(config: CompareConfig, method_name: str, seed: int, grad_cost: float, threads: int = 1) -> dict:
    """One method and seed: run under the budget, re-score the final controllers, summarize."""
    start = time.perf_counter()
    method = method_class(method_name).build(config.method_settings[method_name], seed)
    budget = CreatureStepBudget(config.budget, grad_cost)
    world_set, aggregate = config.world_set(seed), Aggregate.parse(config.aggregate)
    evaluator = evaluator_for(config.steps, config.sim, threads, Objective.parse(config.objective),
                              None if world_set is None else world_set.configs(config.sim), aggregate)
    final = drive(method, evaluator, budget, seed)
    wall = time.perf_counter() - start
    X = method.controllers(final.method_state)
    ordinary = config.sim.replace(contact_smoothing=0.0)
    if world_set is None:
        distance = evaluate_genomes(X, steps=config.steps, sim=ordinary, threads=threads).distance
    else:  # re-scored as evolution scored them: the aggregate over the same worlds
        distance = evaluator_for(config.steps, ordinary, threads, None, world_set.configs(ordinary), aggregate)(X).distance
    F = objectives(distance, X.hidden_units)
    front = non_dominated(F)
    order = np.flatnonzero(front)[np.argsort(F[front, 1], kind="stable")]
    spent = budget.cost(final.spent.forward_steps, final.spent.differentiated_steps)
    counters = {"tuned": 0, "improved": 0, "non_finite": 0, **method.counters(final.method_state)}
    history = [{**{k: h[k] for k in HISTORY_FIELDS if k in h},
                "spent": budget.cost(h["forward_steps"], h["differentiated_steps"])} for h in final.history]
    return {
        "method": method_name, "seed": seed,
        "front": [{"hidden_units": int(X.hidden_units[k]), "distance": float(distance[k])} for k in order],
        "hypervolume": hypervolume_2d(F, HV_REF),
        "best_distance": float(distance.max()),
        "front_spread": int(len(set(X.hidden_units[front].tolist()))),
        "simulations": spent / config.steps,  # budget spent, in `steps`-step-simulation equivalents
        "evaluations": counters["evaluations"],  # genomes evaluated by the ordinary simulation
        "tuned": counters["tuned"],
        "improved": counters["improved"],
        "non_finite": counters["non_finite"],  # tunings stopped at a non-finite gradient
        "generations": counters["generations"],
        "spent": spent, "budget": config.budget, "grad_cost": grad_cost,
        "forward_steps": final.spent.forward_steps, "differentiated_steps": final.spent.differentiated_steps,
        **final.spent.engine_record(),  # transfer_min's MuJoCo creature-steps, outside the budget
        "wall_seconds": wall,
        "history": [{k: h[k] for k in HISTORY_FIELDS} for h in history],
        **(_best_motion(X, distance, ordinary, threads) if config.motion else {}),
        **({} if world_set is None else {"worlds": world_set.record()}),
    }


def _best_motion(X, distance: np.ndarray, sim: SimConfig, threads: int) -> dict:
    """The farthest controller's 5000-step re-simulations: best_distance_5000, best_last_fifth,
    best_still_moving (`sandbox.sim.motion`) and best_walks (the gait criterion, `sandbox.sim.gait`)."""
    best = X[np.array([int(np.argmax(distance))])]
    figures = motion.measure_motion(best, sim, threads).member(0)
    return {**{f"best_{k}": figures[k] for k in ("distance_5000", "last_fifth", "still_moving")},
            "best_walks": judge(measure_gaits(best, sim, threads)[0]).walks}


# What the summary reads from a cell file (run_compare_cell writes it): checked when a resumed
# comparison re-reads it, so a damaged cell is one line naming it, as a sweep's are.
CELL_SHAPE = {"method": str, "seed": int, "hypervolume": files.NUMBER, "best_distance": files.NUMBER,
              "front_spread": int, "simulations": files.NUMBER, "wall_seconds": files.NUMBER, "generations": int,
              "tuned": int, "improved": (int, type(None)), "non_finite": int,
              "front": files.Items({"hidden_units": int, "distance": files.NUMBER}),
              "history": files.Items({"spent": files.NUMBER, "hypervolume": files.NUMBER}, least=1)}
MOTION_SHAPE = {"best_distance_5000": files.MAYBE_NUMBER, "best_last_fifth": files.MAYBE_NUMBER,
                "best_still_moving": (bool, type(None))}


def load_cell(path: pathlib.Path, method: str, seed: int) -> dict:
    """A cell file of DIR, checked to be the (method, seed) it is named after and of CELL_SHAPE."""
    cell = files.read_json(path, "comparison cell")
    if not isinstance(cell, dict) or cell.get("method") != method or cell.get("seed") != seed:
        raise UsageError(f"comparison cell {path} does not hold method {method} seed {seed}; remove it to rerun it")
    motion = {key: shape for key, shape in MOTION_SHAPE.items() if key in cell}
    problem = files.shape_problem(cell, {**CELL_SHAPE, **motion})
    if problem is not None:
        raise UsageError(f"comparison cell {path} is not one the sandbox wrote: {problem}; remove it to rerun it")
    return cell
