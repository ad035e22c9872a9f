"""Gradients early: Lamarckian fine-tuning in generations g < until, pure PDE afterwards."""

import numpy as np
import pytest

from sandbox.evolution.methods import pde
from sandbox.evolution.driver import Evaluator, run
from sandbox.errors import UsageError
from sandbox.grad.finetune import FinetuneConfig
from sandbox.evolution.methods import GradientsEarly, Lamarckian
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.methods.tuning import TuningConfig
from sandbox.evolution.termination import MaxGenerations

TUNING = TuningConfig(tune_count=1, every=1, finetune=FinetuneConfig(iterations=1, horizon=10, lr=0.05))
EVALUATOR = Evaluator(steps=20)
CONFIG = pde.PDEConfig(population=8)


def test_no_differentiated_steps_after_generation_until():
    method = GradientsEarly(CONFIG, TUNING, until=2)
    final = run(method, EVALUATOR, MaxGenerations(5), seed=1)
    spent = [h["differentiated_steps"] for h in final.history]
    assert len(spent) == 5 and 0 < spent[0] < spent[1]  # generations 0 and 1 tune
    assert spent[1:] == [spent[1]] * 4  # generations 2, 3, 4 do not
    assert final.method_state.tuned == 2
    nxt = method.next_cost(final.method_state, EVALUATOR)
    assert nxt.differentiated_steps == 0
    assert nxt == PDE(CONFIG).next_cost(final.method_state.pde, EVALUATOR)


def test_before_until_it_is_the_lamarckian_hybrid_bit_for_bit():
    early = run(GradientsEarly(CONFIG, TUNING, until=10), EVALUATOR, MaxGenerations(3), seed=1)
    lamarckian = run(Lamarckian(CONFIG, TUNING), EVALUATOR, MaxGenerations(3), seed=1)
    assert early.method_state.pde.records == lamarckian.method_state.pde.records
    assert np.array_equal(early.method_state.pde.X.w_ih, lamarckian.method_state.pde.X.w_ih)
    assert early.spent == lamarckian.spent


def test_until_below_one_is_a_usage_error():
    with pytest.raises(UsageError):
        GradientsEarly(CONFIG, TUNING, until=0)
    with pytest.raises(UsageError, match="tune_until"):
        GradientsEarly.Config(tune_until=0)
