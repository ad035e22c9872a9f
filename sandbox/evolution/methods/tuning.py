"""PDE with gradient fine-tuning of its best children: what Lamarckian and Baldwinian share.

Each generation: PDE asks for children, the driver evaluates them, then (every `every`
generations, the initial population being generation 0) the `tune_count` farthest valid children
are fine-tuned (`sandbox.grad.finetune`) before PDE's tell. The subclasses differ only in what they do
with the tuned weights (`adopt`). The hidden-unit switches stay evolutionary: tuning moves only
weights of active units.

Cost: the fine-tuning's forward and differentiated creature-steps, as `finetune` counts them;
the worst case of a generation (`next_cost`) is `finetune.planned_cost` of tuning
min(tune_count, children) of them, so a budget is never overrun.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.errors import UsageError
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods import pde
from sandbox.evolution.methods.pde import PDE, children
from sandbox.evolution.methods.settings import choice
from sandbox.genome import Scores
from sandbox.grad.estimators import KINDS, EstimatorConfig
from sandbox.grad.finetune import FinetuneConfig, finetune, planned_cost


@dataclasses.dataclass(frozen=True)
class TuningConfig:
    tune_count: int = 2  # children fine-tuned per tuning generation (the farthest valid ones), >= 1
    every: int = 1  # tune in every `every`-th generation (the initial population is generation 0), >= 1
    finetune: FinetuneConfig = FinetuneConfig(iterations=3, horizon=50, lr=0.01)

    def __post_init__(self):
        if self.tune_count < 1 or self.every < 1:
            raise UsageError(f"tune_count and every must be >= 1, not {self.tune_count}, {self.every}")


@dataclasses.dataclass(frozen=True)
class TunedState:
    pde: pde.PDEState
    phenotypes: dict  # id -> Genomes of one: tuned weights a Baldwinian genome does not inherit
    tuned: int = 0  # individuals fine-tuned so far
    improved: int = 0  # of those, the ones whose tuning raised their distance
    non_finite: int = 0  # of those, the ones whose tuning stopped at a non-finite gradient


class GradientTuned(PDE):
    uses_gradients = True

    @dataclasses.dataclass(frozen=True)
    class Config(PDE.Config):
        """PDE's settings and the fine-tuning's, flat (`tuning()` builds the TuningConfig)."""

        tune_count: int = 2  # children fine-tuned per tuning generation (the farthest valid ones), >= 1
        # Tune every N generations (the initial population is generation 0), >= 1. 5: on the implicit
        # physics both hybrids come closest to PDE at 5 of the one-setting variants tried
        # (docs/studies/hybrid-retune.md); the pages measured before it ran used 2.
        every: int = 5
        iterations: int = 3  # fine-tuning iterations (Adam steps) per child, >= 0
        horizon: int = 50  # fine-tuning window [control steps], >= 1; 0: the whole episode
        lr: float = 0.02  # Adam learning rate, > 0
        clip: float = 1.0  # gradient norm clip per genome, > 0; 0: none
        smoothing: float = 0.0  # contact smoothing [m] of the gradient simulations, >= 0 (0: exact)
        estimator: str = choice("pathwise", KINDS)  # gradient estimator (*_smoothed, *_zeroth, *_alpha fix theirs)
        samples: int = 16  # perturbations or antithetic pairs per estimate, >= 1 (alpha: >= 2)
        sigma: float = 0.05  # perturbation scale of the weights of the stochastic estimators, > 0

        def __post_init__(self):
            super().__post_init__()
            if self.horizon < 0 or self.clip < 0:
                raise UsageError(f"horizon and clip must be >= 0, not {self.horizon}, {self.clip}")
            self.tuning()

        def tuning(self, estimator_kind: str | None = None) -> TuningConfig:
            """The TuningConfig these settings describe; `estimator_kind` overrides the estimator."""
            estimator = EstimatorConfig(kind=estimator_kind or self.estimator, samples=self.samples, sigma=self.sigma)
            finetune = FinetuneConfig(iterations=self.iterations, horizon=self.horizon or None, lr=self.lr,
                                      clip=self.clip or None, smoothing=self.smoothing, estimator=estimator)
            return TuningConfig(tune_count=self.tune_count, every=self.every, finetune=finetune)

    def __init__(self, config: GradientTuned.Config | pde.PDEConfig, tuning: TuningConfig = TuningConfig()):
        super().__init__(config)
        self.tuning = tuning

    estimator_kind: str | None = None  # a variant's gradient estimator; None: the settings' (pathwise)

    @classmethod
    def build(cls, config: GradientTuned.Config, seed: int):
        return cls(config, config.tuning(cls.estimator_kind))  # PDE reads its own fields of config

    def init(self, rng):
        return TunedState(pde.init(self.config, rng), {})

    def ask(self, rng, state):
        return pde.ask(rng, state.pde)

    def _tunes(self, state: TunedState) -> bool:
        return state.pde.generation % self.tuning.every == 0

    def next_cost(self, state, evaluator) -> Cost:
        count = children(state.pde)
        cost = Cost(forward_steps=count * evaluator.genome_steps)
        if self._tunes(state):
            forward, differentiated = planned_cost(self._finetune_config(evaluator), min(self.tuning.tune_count, count))
            cost = cost + Cost(forward, differentiated)
        return cost

    def _finetune_config(self, evaluator) -> FinetuneConfig:
        return dataclasses.replace(self.tuning.finetune, steps=evaluator.steps)

    def tell(self, rng, state, X, scores, evaluator):
        distance = np.where(scores.valid, np.asarray(scores.distance, np.float64), 0.0)
        valid = np.asarray(scores.valid, bool)
        phenotypes, tuned, improved, spent = dict(state.phenotypes), state.tuned, state.improved, Cost()
        non_finite = state.non_finite
        if self._tunes(state) and valid.any():
            candidates = np.flatnonzero(valid)
            pick = candidates[np.argsort(-distance[candidates], kind="stable")[: self.tuning.tune_count]]
            result = finetune(X[pick], self._finetune_config(evaluator), evaluator.sim, before=distance[pick])
            spent = Cost(result.forward_steps, result.differentiated_steps)
            tuned += len(pick)
            improved += int(np.count_nonzero(result.after > result.before))
            non_finite += int(np.count_nonzero(result.stopped_at >= 0))
            distance[pick] = np.where(result.kept, result.after, result.before)
            X = self.adopt(X, pick, result.genomes, phenotypes, state.pde.next_id)
        told = pde.tell(state.pde, X, Scores(distance, valid))
        alive = set(int(i) for i in told.ids)
        phenotypes = {i: g for i, g in phenotypes.items() if i in alive}
        return TunedState(told, phenotypes, tuned, improved, non_finite), spent

    def adopt(self, X, pick, tuned, phenotypes: dict, first_id: int):
        """Take the tuned weights of children X[pick]: into the genome (returning the new X), or as
        phenotypes by id (returning X)."""
        raise NotImplementedError

    def objectives(self, state):
        return pde.state_objectives(state.pde)

    def controllers(self, state):
        """The final population's creatures: genomes, with tuned phenotypes where a genome has one."""
        from sandbox.genome import Genomes

        X = state.pde.X
        return Genomes.concatenate([state.phenotypes.get(int(i), X[k]) for k, i in enumerate(state.pde.ids)])

    def counters(self, state) -> dict:
        return {**super().counters(state.pde), "tuned": state.tuned, "improved": state.improved,
                "non_finite": state.non_finite}
