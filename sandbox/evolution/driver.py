"""The one evolution loop: ask, evaluate, tell, until a termination says stop.

    result = run(PDE(PDEConfig()), Evaluator(steps=500), MaxGenerations(20), seed=0)

Used by `sandbox evolve`, `sandbox compare`, the benchmarks and the notebooks; the methods
(`sandbox.evolution.methods`) hold the algorithms, the terminations (`sandbox.evolution.termination`) say when to stop,
and the evaluator says what a genome scores. After every generation the driver appends one
history entry (generation, evaluations, creature-steps spent forward and differentiated, front
size, best distance, hypervolume, wall seconds) and calls `progress(run_state)` and
`checkpoint(run_state)`: a run can be pickled after any generation and resumed from it to the
same result bit for bit (`resume=`), since the random generator's state is part of it.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from sandbox.genome import Genomes, Scores
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods.base import Method
from sandbox.evolution.pareto import HV_REF, hypervolume_2d, non_dominated
from sandbox.evolution.termination import Progress, Termination
from sandbox.sim import rollout
from sandbox.sim.config import SimConfig
from sandbox.sim.transfer_min import transfer_min_scores
from sandbox.sim.worlds import Aggregate, check_objective


@dataclasses.dataclass
class Evaluator:
    """What a genome scores: `evaluate(X) -> Scores` (distance (n,) [m], valid (n,)), with the
    episode length and world it simulates, which hybrids need for their own simulations."""

    steps: int = 500  # control steps per rollout
    sim: object = None  # sandbox.sim.config.SimConfig; None: the simulator's defaults
    threads: int = 1  # simulator CPU threads; changes the speed, never the result
    evaluate: Callable | None = None  # a fake for tests; None: the batched simulator
    # sandbox.sim.objectives.Objective, what the simulator scores; None: the paper's distance. Its
    # episode (long_episode's S steps) is built into `steps` by `evaluator_for`, so every cost
    # count (creature-steps) and every hybrid's own simulation use the episode actually simulated.
    objective: object = None
    # A set of worlds (`sandbox.sim.worlds`): one SimConfig per world, `sim` changed by each of the
    # set's conditions; every genome is simulated in each, in one batch, and scores their
    # `aggregate` (an Aggregate; None: the mean). None: `sim` alone.
    worlds: tuple | None = None
    aggregate: object = None

    @property
    def world_count(self) -> int:
        return 1 if self.worlds is None else len(self.worlds)

    @property
    def genome_steps(self) -> int:
        """Creature-steps one genome's evaluation simulates, and costs: its episode in every world."""
        return self.steps * self.world_count

    def __call__(self, X: Genomes):
        if len(X) == 0:  # nothing bred: nothing to simulate
            return Scores(np.zeros(0), np.zeros(0, bool))
        if self.evaluate is not None:
            scores = self.evaluate(X)
        elif self.worlds is not None:
            per_world = rollout.evaluate_in_worlds(X, list(self.worlds), steps=self.steps, threads=self.threads,
                                                   objective=self.objective)
            scores = Scores((self.aggregate or Aggregate()).apply(per_world.distance), per_world.valid.all(axis=1))
        elif self.objective is not None and self.objective.uses_mujoco:  # a second engine: transfer_min
            scores = transfer_min_scores(X, self.steps, self.sim or SimConfig(), self.threads)
        else:
            scores = rollout.evaluate_genomes(X, steps=self.steps, sim=self.sim or SimConfig(), threads=self.threads,
                                              objective=self.objective)
        if np.shape(scores.distance) != (len(X),) or np.shape(scores.valid) != (len(X),):
            raise ValueError(f"the evaluator must return distance and valid of shape ({len(X)},)")
        return scores

    def cost(self, count: int) -> Cost:
        """What evaluating `count` genomes spends: `genome_steps` sandbox creature-steps each (every
        world's episode), and an objective's MuJoCo ones (transfer_min, one world) apart."""
        mujoco = 0 if self.objective is None else self.objective.mujoco_steps(self.steps)
        return Cost(forward_steps=count * self.genome_steps, mujoco_steps=count * mujoco)


def evaluator_for(steps: int, sim=None, threads: int = 1, objective=None, worlds=None, aggregate=None) -> Evaluator:
    """The simulator's evaluator of `objective` (None or distance: the paper's) on `steps`-step
    episodes, in `sim` or, given `worlds` (SimConfigs), in every one of them, scored by `aggregate`."""
    where = {"sim": sim, "threads": threads, "worlds": None if worlds is None else tuple(worlds), "aggregate": aggregate}
    if objective is None or objective.name == "distance":
        return Evaluator(steps=steps, **where)
    if objective.is_distance:  # long_episode: the distance of a longer episode, costed as such
        return Evaluator(steps=objective.episode_steps(steps), **where)
    check_objective(worlds, objective.spec)
    return Evaluator(steps=steps, objective=objective.check(steps, sim), **where)


@dataclasses.dataclass
class RunState:
    """Everything a run needs to continue: pickled by checkpoints."""

    method_state: object
    rng: np.random.Generator
    history: list = dataclasses.field(default_factory=list)
    spent: Cost = Cost()
    evaluations: int = 0
    wall_seconds: float = 0.0  # in earlier invocations of a resumed run

    @property
    def generation(self) -> int:
        return len(self.history)


def run(method: Method, evaluator: Evaluator, termination: Termination, seed: int,
        progress: Callable[[RunState], None] | None = None, checkpoint: Callable[[RunState], None] | None = None,
        resume: RunState | None = None) -> RunState:
    """Generations until `termination` is done; the final RunState."""
    if resume is None:
        rng = method.make_rng(seed)
        state = RunState(method.init(rng), rng)
    else:
        state = resume
    start = time.perf_counter() - state.wall_seconds
    while not termination.done(_progress(method, evaluator, state)):
        X = method.ask(state.rng, state.method_state)
        scores = evaluator(X)
        state.method_state, spent = method.tell(state.rng, state.method_state, X, scores, evaluator)
        state.spent = state.spent + evaluator.cost(len(X)) + spent
        state.evaluations += len(X)
        state.wall_seconds = time.perf_counter() - start
        state.history.append(history_entry(method, state))
        if progress is not None:
            progress(state)
        if checkpoint is not None:
            checkpoint(state)
    return state


def _progress(method: Method, evaluator: Evaluator, state: RunState) -> Progress:
    next_cost = method.next_cost(state.method_state, evaluator)
    return Progress(generation=state.generation, evaluations=state.evaluations, forward_steps=state.spent.forward_steps,
                    differentiated_steps=state.spent.differentiated_steps, next_cost=next_cost)


def history_entry(method: Method, state: RunState) -> dict:
    F = method.objectives(state.method_state)
    return {
        "generation": state.generation,  # counted from 0, as the generations evaluated
        "evaluations": state.evaluations,
        "forward_steps": state.spent.forward_steps,
        "differentiated_steps": state.spent.differentiated_steps,
        "front_size": int(non_dominated(F).sum()),
        "best_distance": float(-F[:, 0].min()),
        "hypervolume": hypervolume_2d(F, HV_REF),
        "wall_seconds": state.wall_seconds,
    }
