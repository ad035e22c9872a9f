"""The methods guided, gradients_early and nsga2 through `compare` at a tiny size: within
the budget, by the cells' own accounts and by an independent count of every simulated step."""

import json

import pytest

from sandbox.studies.compare import compare, compare_config
from sandbox.evolution.driver import Evaluator, run
from sandbox.evolution.methods import method_class
from sandbox.sim.simulator import Simulator
from sandbox.evolution.termination import CreatureStepBudget

NEW = ("guided", "gradients_early", "nsga2")
GRAD_COST = 4.0
TINY = compare_config(("pde", *NEW), seeds=2, budget=3000, population=6, steps=20, tune_count=1, every=1,
                      iterations=1, horizon=10, lr=0.02, grad_cost=GRAD_COST, guided_horizon=10, tune_until=2)


@pytest.fixture
def counted(monkeypatch):
    """Creature-steps of every simulation, split by whether its weights are on a tape."""
    counts = {"forward": 0, "differentiated": 0}
    simulate = Simulator.simulate

    def counting(self, controller, threads=1, cancel=None):
        counts["differentiated" if controller.w_ih.requires_grad else "forward"] += self.world_count * self.steps
        return simulate(self, controller, threads, cancel)

    monkeypatch.setattr(Simulator, "simulate", counting)
    return counts


@pytest.mark.slow
def test_the_new_methods_run_through_compare_within_the_budget(tmp_path):
    summary = compare(TINY, tmp_path / "cmp")
    assert summary["methods"] == ["pde", *NEW] and set(summary["paired_vs_pde"]) == set(NEW)
    for path in (tmp_path / "cmp" / "cells").glob("*.json"):
        cell = json.loads(path.read_text())
        assert cell["forward_steps"] + GRAD_COST * cell["differentiated_steps"] == cell["spent"] <= TINY.budget
        assert (cell["differentiated_steps"] > 0) == (cell["method"] != "nsga2" and cell["method"] != "pde")
        assert cell["generations"] >= 2 and len(cell["front"]) >= 1


@pytest.mark.parametrize("name", NEW)
def test_a_new_method_spends_what_it_counts_and_no_more_than_its_budget(name, counted):
    method = method_class(name).build(TINY.method_settings[name], 1)
    final = run(method, Evaluator(steps=TINY.steps), CreatureStepBudget(TINY.budget, GRAD_COST), 1)
    assert counted == {"forward": final.spent.forward_steps, "differentiated": final.spent.differentiated_steps}
    assert 0 < counted["forward"] + GRAD_COST * counted["differentiated"] <= TINY.budget
    assert (counted["differentiated"] > 0) == method.uses_gradients
    # the run stopped because the next generation's worst case would not have fitted, or because
    # PDE breeds nothing once its whole population is non-dominated
    nxt = method.next_cost(final.method_state, Evaluator(steps=TINY.steps))
    worst = nxt.forward_steps + GRAD_COST * nxt.differentiated_steps
    assert worst == 0 or final.spent.forward_steps + GRAD_COST * final.spent.differentiated_steps + worst > TINY.budget


@pytest.mark.parametrize("name", NEW)
def test_a_new_method_gives_the_same_run_for_the_same_seed(name):
    runs = [run(method_class(name).build(TINY.method_settings[name], 2), Evaluator(steps=TINY.steps),
                CreatureStepBudget(1500, GRAD_COST), 2)
            for _ in range(2)]
    a, b = ([h["hypervolume"] for h in r.history] for r in runs)
    assert a == b and len(a) >= 2
    Xa, Xb = (method_class(name).build(TINY.method_settings[name], 2).controllers(r.method_state) for r in runs)
    assert (Xa.w_ih == Xb.w_ih).all() and (Xa.w_ho == Xb.w_ho).all() and (Xa.rho == Xb.rho).all()
