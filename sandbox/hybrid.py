"""Gradient hybrids of PDE, in the same ask/tell loop as pure PDE, under a budget of creature-steps.

Each generation: `pde.ask` the children, evaluate them with the ordinary 500-step simulation, then
(hybrids only, every `every` generations) fine-tune the weights of the `tune_count` farthest valid
children (`sandbox.finetune`) and `pde.tell` the population:
- "pde": nothing is tuned (Teo & Abbass 2002, as `sandbox.evolve` runs it);
- "lamarckian": the tuned weights replace the child's (acquired traits are inherited);
- "baldwinian": selection sees the tuned distance, the genome keeps its untuned weights (learning
  guides selection only; Hinton & Nowlan 1987). The creature that walked that distance is the
  phenotype, genome plus its deterministic fine-tune, so the run keeps the tuned weights by id and
  `controllers` returns phenotypes: what the final front is scored with.
The hidden-unit switches stay evolutionary: tuning moves only weights of active units.

Cost: a forward creature-step counts 1, a differentiated one (tape forward plus backward)
`grad_cost`, the measured ratio. A generation runs only if its worst-case cost still fits the
budget, so the counted cost never exceeds it (`run` asserts so). A run also ends when the whole
population is non-dominated: PDE then deletes no one and breeds no children, now or later.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from sandbox import pde
from sandbox.config import SimConfig
from sandbox.errors import UsageError
from sandbox.finetune import FinetuneConfig, finetune
from sandbox.genome import Genomes
from sandbox.gradients import window_starts
from sandbox.pareto import hypervolume_2d

STRATEGIES = ("pde", "lamarckian", "baldwinian")
HV_REF = (0.0, 16.0)  # distance 0 m, 16 hidden units, in the minimised form


@dataclasses.dataclass(frozen=True)
class HybridConfig:
    strategy: str = "lamarckian"  # "pde" | "lamarckian" | "baldwinian"
    tune_count: int = 2  # children fine-tuned per tuning generation (the farthest valid ones), >= 1
    every: int = 1  # tune in every `every`-th generation (the initial population is generation 0), >= 1
    finetune: FinetuneConfig = FinetuneConfig(iterations=3, horizon=50, lr=0.01)

    def __post_init__(self):
        if self.strategy not in STRATEGIES:
            raise UsageError(f"strategy must be one of {STRATEGIES}, not {self.strategy!r}")
        if self.tune_count < 1 or self.every < 1:
            raise UsageError(f"tune_count and every must be >= 1, not {self.tune_count}, {self.every}")


@dataclasses.dataclass
class HybridState:
    pde: pde.PDEState
    phenotypes: dict  # id -> Genomes of one: the tuned weights of Baldwinian individuals
    forward_steps: int = 0
    differentiated_steps: int = 0
    tuned: int = 0  # individuals fine-tuned so far
    improved: int = 0  # of those, the ones whose tuning raised their 500-step distance
    non_finite: int = 0  # of those, the ones whose tuning stopped at a non-finite gradient

    def spent(self, grad_cost: float) -> float:
        return self.forward_steps + grad_cost * self.differentiated_steps


def tune_cost(config: HybridConfig, steps: int, grad_cost: float, count: int | None = None) -> float:
    """Creature-step cost of fine-tuning `count` (default tune_count) individuals whose before is known."""
    ft = config.finetune
    starts = window_starts(steps, ft.horizon)
    horizon = steps if len(starts) == 1 else ft.horizon
    per_iteration = starts[-1] + grad_cost * len(starts) * horizon
    count = config.tune_count if count is None else count
    return count * (ft.iterations * per_iteration + (steps if ft.iterations else 0))


def generation(rng: np.random.Generator, state: HybridState, config: HybridConfig, evaluator, steps: int,
               sim: SimConfig) -> HybridState:
    """One ask / evaluate / (tune) / tell round."""
    X = pde.ask(rng, state.pde)
    scores = evaluator(X) if len(X) else pde.Scores(np.zeros(0), np.zeros(0, bool))
    distance = np.where(scores.valid, np.asarray(scores.distance, np.float64), 0.0)
    valid = np.asarray(scores.valid, bool)
    forward, differentiated, tuned = state.forward_steps + len(X) * steps, state.differentiated_steps, state.tuned
    improved, non_finite = state.improved, state.non_finite
    phenotypes = dict(state.phenotypes)
    if config.strategy != "pde" and state.pde.generation % config.every == 0 and valid.any():
        candidates = np.flatnonzero(valid)
        pick = candidates[np.argsort(-distance[candidates], kind="stable")[: config.tune_count]]
        result = finetune(X[pick], dataclasses.replace(config.finetune, steps=steps), sim, before=distance[pick])
        forward += result.forward_steps
        differentiated += result.differentiated_steps
        tuned += len(pick)
        improved += int(np.count_nonzero(result.after > result.before))
        non_finite += int(np.count_nonzero(result.stopped_at >= 0))
        distance[pick] = np.where(result.kept, result.after, result.before)
        if config.strategy == "lamarckian":
            X.w_ih[pick], X.w_ho[pick] = result.genomes.w_ih, result.genomes.w_ho
        else:
            for k, index in enumerate(pick):
                phenotypes[state.pde.next_id + int(index)] = result.genomes[k]
    told = pde.tell(state.pde, X, pde.Scores(distance, valid))
    alive = set(int(i) for i in told.ids)
    phenotypes = {i: g for i, g in phenotypes.items() if i in alive}
    return HybridState(told, phenotypes, forward, differentiated, tuned, improved, non_finite)


def controllers(state: HybridState) -> Genomes:
    """The final population's controllers: genomes, with Baldwinian phenotypes where tuned."""
    X = state.pde.X
    parts = [state.phenotypes.get(int(i), X[k]) for k, i in enumerate(state.pde.ids)]
    return Genomes.concatenate(parts)


def run(config: HybridConfig, pde_config: pde.PDEConfig, budget: float, grad_cost: float,
        sim: SimConfig | None = None, steps: int = 500, evaluator: Callable | None = None, threads: int = 1,
        progress: Callable[[dict], None] | None = None) -> tuple[HybridState, list[dict]]:
    """Generations while the next one's worst-case cost fits `budget`; the state and a history of
    (spent, hypervolume, best distance) after every generation."""
    from sandbox.rollout import evaluate_genomes

    sim = sim or SimConfig()
    evaluator = evaluator or (lambda X: evaluate_genomes(X, steps=steps, sim=sim, threads=threads))
    rng = np.random.default_rng(pde_config.seed)
    state = HybridState(pde.init(pde_config, rng), {})
    history, start = [], time.perf_counter()
    while True:
        survivors = 0 if state.pde.X is None else int(state.pde.survived.sum())
        children = pde_config.population - survivors
        if state.pde.X is not None and children == 0:
            break  # every member is non-dominated: PDE breeds nothing, and never will again
        worst = children * steps
        if config.strategy != "pde" and state.pde.generation % config.every == 0:
            worst += tune_cost(config, steps, grad_cost, min(config.tune_count, children))
        if state.spent(grad_cost) + worst > budget:
            if state.pde.X is None:
                raise UsageError(f"a budget of {budget:g} creature-steps cannot pay for the first generation "
                                 f"({worst:g} at a differentiated-step cost of {grad_cost:.3g})")
            break
        state = generation(rng, state, config, evaluator, steps, sim)
        F = pde.state_objectives(state.pde)
        history.append({"generation": state.pde.generation - 1, "spent": state.spent(grad_cost),
                        "hypervolume": hypervolume_2d(F, HV_REF), "best_distance": float(-F[:, 0].min()),
                        "wall_seconds": time.perf_counter() - start})
        if progress is not None:
            progress(history[-1])
    assert state.spent(grad_cost) <= budget + 1e-6, "counted cost exceeded the budget"
    return state, history
