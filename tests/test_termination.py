"""Terminations: generation counts, creature-step budgets with a gradient cost, either."""

import pytest

from sandbox.errors import UsageError
from sandbox.evolution.cost import Cost
from sandbox.evolution.termination import AnyOf, CreatureStepBudget, MaxGenerations, Progress


def progress(generation, forward=0, differentiated=0, next_forward=100, next_differentiated=0):
    return Progress(generation, 0, forward, differentiated, Cost(next_forward, next_differentiated))


def test_max_generations_counts_evaluated_populations():
    t = MaxGenerations(3)
    assert [t.done(progress(g)) for g in range(5)] == [False, False, False, True, True]
    assert t.fraction(progress(1)) == pytest.approx(1 / 3)


def test_a_budget_prices_differentiated_steps_and_stops_before_overrunning():
    t = CreatureStepBudget(1000, grad_cost=5.0)
    assert t.spent(progress(1, forward=100, differentiated=20)) == 200
    assert not t.done(progress(1, forward=100, differentiated=20, next_forward=700, next_differentiated=20))  # 1000
    assert t.done(progress(1, forward=100, differentiated=20, next_forward=701, next_differentiated=20))
    assert t.done(progress(1, next_forward=0))  # nothing left to spend the budget on


def test_a_budget_refuses_a_first_generation_it_cannot_pay_for():
    with pytest.raises(UsageError):
        CreatureStepBudget(100).done(progress(0, next_forward=101))


@pytest.mark.parametrize("budget, grad_cost", [(0, 1), (-5, 1), (float("nan"), 1), (float("inf"), 1), (10, 0),
                                               (10, float("inf")), (10, float("nan"))])
def test_bad_budgets_are_usage_errors(budget, grad_cost):
    with pytest.raises(UsageError):
        CreatureStepBudget(budget, grad_cost)


def test_any_of_is_done_when_one_is():
    t = AnyOf((MaxGenerations(2), CreatureStepBudget(1000)))
    assert not t.done(progress(1, forward=500, next_forward=100))
    assert t.done(progress(2, forward=500, next_forward=100))
    assert t.done(progress(1, forward=950, next_forward=100))
