"""The evolution methods in the one driver: who keeps the tuned weights, what each spends, budgets."""

import dataclasses

import numpy as np
import pytest

from sandbox.evolution.methods import pde
from sandbox.evolution.driver import Evaluator, run
from sandbox.errors import UsageError
from sandbox.grad.finetune import FinetuneConfig, planned_cost
from sandbox.evolution.methods import METHODS, Baldwinian, Lamarckian, RandomSearch
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.settings import make_config, options
from sandbox.evolution.methods.tuning import TuningConfig
from sandbox.evolution.termination import AnyOf, CreatureStepBudget, MaxGenerations

STEPS = 30
TUNE = FinetuneConfig(iterations=2, horizon=15, lr=0.05, keep_best=False)
EVALUATOR = Evaluator(steps=STEPS)


def settings_of(cls, **values):
    """cls.Config with those of `values` it has (one keyword set for every method, as `sandbox compare` takes)."""
    return make_config(cls, {k: v for k, v in values.items() if k in options(cls.Config)})


def one_generation(method_class, evaluator=EVALUATOR):
    method = method_class(pde.PDEConfig(population=5), TuningConfig(tune_count=2, finetune=TUNE))
    X = pde.ask(np.random.default_rng(3), pde.init(method.config))  # what the first ask draws
    final = run(method, evaluator, MaxGenerations(1), seed=3)
    return X, final, method


def test_lamarckian_writes_the_tuned_weights_into_the_genome():
    """Both weight matrices of each tuned child equal finetune's result for it, bit for bit."""
    from sandbox.grad.finetune import finetune

    X, final, _ = one_generation(Lamarckian)
    state = final.method_state
    changed = np.any(state.pde.X.w_ih != X.w_ih, axis=(1, 2)) | np.any(state.pde.X.w_ho != X.w_ho, axis=(1, 2))
    assert changed.sum() == 2 and state.tuned == 2 and state.phenotypes == {}
    assert np.array_equal(state.pde.X.rho, X.rho)
    untuned = EVALUATOR(X).distance
    pick = np.argsort(-untuned, kind="stable")[:2]
    tuned = finetune(X[pick], dataclasses.replace(TUNE, steps=STEPS), EVALUATOR.sim, before=untuned[pick]).genomes
    assert np.array_equal(state.pde.X.w_ih[pick], tuned.w_ih) and np.array_equal(state.pde.X.w_ho[pick], tuned.w_ho)
    assert not np.array_equal(tuned.w_ho, X.w_ho[pick])  # w_ho is tuned too, so dropping it would show


def test_the_hybrids_tune_the_farthest_valid_children():
    untuned = EVALUATOR(pde.ask(np.random.default_rng(3), pde.init(pde.PDEConfig(population=5)))).distance
    X, final, _ = one_generation(Lamarckian)
    changed = np.any(final.method_state.pde.X.w_ih != X.w_ih, axis=(1, 2))
    assert set(np.flatnonzero(changed)) == set(np.argsort(-untuned)[:2])


def test_baldwinian_keeps_the_genome_and_selection_sees_the_tuned_score():
    X, final, method = one_generation(Baldwinian)
    state = final.method_state
    assert np.array_equal(state.pde.X.w_ih, X.w_ih) and np.array_equal(state.pde.X.w_ho, X.w_ho)
    assert len(state.phenotypes) == 2
    untuned = EVALUATOR(X).distance
    for genome_id, phenotype in state.phenotypes.items():
        k = int(np.flatnonzero(state.pde.ids == genome_id)[0])
        assert not np.array_equal(phenotype.w_ih, X.w_ih[k:k + 1])
        assert state.pde.distance[k] == EVALUATOR(phenotype).distance[0] != untuned[k]
    controllers = method.controllers(state)
    assert sum(not np.array_equal(controllers.w_ih[k], X.w_ih[k]) for k in range(5)) == 2
    tuned = [int(np.flatnonzero(state.pde.ids == i)[0]) for i in state.phenotypes]
    assert state.tuned == 2 and state.improved == sum(state.pde.distance[k] > untuned[k] for k in tuned)


def test_a_hybrid_spends_what_finetune_plans_and_counts():
    _, final, method = one_generation(Lamarckian)
    forward, differentiated = planned_cost(dataclasses.replace(TUNE, steps=STEPS), 2)
    assert differentiated > 0
    assert final.spent.forward_steps == 5 * STEPS + forward
    assert final.spent.differentiated_steps == differentiated


def test_pure_pde_in_the_driver_is_pde_ask_tell():
    config = pde.PDEConfig(population=6)
    final = run(PDE(config), EVALUATOR, MaxGenerations(3), seed=4)
    rng, state = np.random.default_rng(4), pde.init(config)
    for _ in range(3):
        X = pde.ask(rng, state)
        state = pde.tell(state, X, EVALUATOR(X))
    assert np.array_equal(final.method_state.distance, state.distance)
    assert final.method_state.records == state.records and final.spent.differentiated_steps == 0


def test_every_method_stays_within_its_budget_counted_independently():
    budget, grad_cost = 2500.0, 4.0
    for name, cls in METHODS.items():
        counted = {"forward": 0, "differentiated": 0}

        def evaluate(X):
            counted["forward"] += len(X) * STEPS
            return Evaluator(steps=STEPS)(X)

        settings = settings_of(cls, population=4, tune_count=1, every=1, iterations=1, horizon=15, lr=0.05, samples=2)
        method = cls.build(settings, 0)
        final = run(method, Evaluator(steps=STEPS, evaluate=evaluate), CreatureStepBudget(budget, grad_cost), 0)
        spent = [h["forward_steps"] + grad_cost * h["differentiated_steps"] for h in final.history]
        assert spent == sorted(spent) and 0 < spent[-1] <= budget, name
        assert final.spent.forward_steps >= counted["forward"]  # evaluations, plus a hybrid's own rollouts
        # a budget too small for one more generation: the run stopped because the next would not fit,
        # counted as the budget counts it (a differentiated step costs grad_cost forward ones)
        following = method.next_cost(final.method_state, EVALUATOR)
        following_cost = following.forward_steps + grad_cost * following.differentiated_steps
        assert spent[-1] + following_cost > budget or following_cost == 0, name
        tapes = method.uses_gradients and getattr(method, "estimator_kind", None) != "zeroth"  # zeroth: rollouts only
        assert (final.spent.differentiated_steps > 0) == tapes, name


def test_a_budget_that_cannot_pay_for_the_first_generation_is_a_usage_error():
    with pytest.raises(UsageError, match="first generation"):
        run(PDE(pde.PDEConfig(population=5)), EVALUATOR, CreatureStepBudget(4 * STEPS), 0)


def test_any_of_stops_at_the_first_termination():
    final = run(PDE(pde.PDEConfig(population=5)), EVALUATOR,
                AnyOf((MaxGenerations(3), CreatureStepBudget(10_000))), 0)
    assert len(final.history) == 3


def test_random_search_draws_its_own_stream_and_keeps_the_non_dominated():
    final = run(RandomSearch(6, seed=2), EVALUATOR, MaxGenerations(3), seed=2)
    state = final.method_state
    assert len(state.distances) == 18 and final.evaluations == 18
    assert max(state.distances) == state.distance.max()
    pde_first = pde.ask(np.random.default_rng(2), pde.init(pde.PDEConfig(population=6)))
    assert not np.array_equal(RandomSearch(6, seed=2).ask(RandomSearch(6).make_rng(2), None).w_ih, pde_first.w_ih)


def test_a_run_resumed_from_any_checkpoint_ends_bitwise_the_same():
    import pickle

    config = pde.PDEConfig(population=6)
    saved = []
    whole = run(PDE(config), EVALUATOR, MaxGenerations(5), 7, checkpoint=lambda s: saved.append(pickle.dumps(s)))
    for blob in saved[:-1]:
        resumed = run(PDE(config), EVALUATOR, MaxGenerations(5), 7, resume=pickle.loads(blob))
        assert resumed.method_state.records == whole.method_state.records
        assert [h["hypervolume"] for h in resumed.history] == [h["hypervolume"] for h in whole.history]


def test_estimator_variants_tune_with_their_estimator_and_pay_its_cost():
    from sandbox.evolution.methods import METHODS

    settings = settings_of(METHODS["lamarckian"], population=4, tune_count=1, every=1, iterations=1, horizon=15, lr=0.05)
    zeroth = METHODS["lamarckian_zeroth"].build(settings, 0)
    assert zeroth.tuning.finetune.estimator.kind == "zeroth" and METHODS["lamarckian"].build(settings, 0) \
        .tuning.finetune.estimator.kind == "pathwise"
    final = run(zeroth, EVALUATOR, MaxGenerations(1), 0)
    assert final.spent.differentiated_steps == 0 < final.spent.forward_steps - 4 * STEPS  # no tape, only rollouts
    for kind in ("smoothed", "alpha"):
        assert METHODS[f"baldwinian_{kind}"].build(settings, 0).tuning.finetune.estimator.kind == kind
