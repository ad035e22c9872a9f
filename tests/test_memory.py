"""Memory estimates: the simulator's footprint extrapolated from two tiny simulators, and the refusal."""

import pytest

from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError
from sandbox.sim.memory import GIB, check_fits
from sandbox.sim.simulator import _array_bytes, simulator_bytes


@pytest.mark.parametrize("differentiable, record", [(True, False), (False, True), (False, False)])
def test_estimate_equals_the_arrays_of_a_real_simulator(differentiable, record):
    from sandbox.sim.simulator import Simulator

    sim = SimConfig(substeps=3)
    real = Simulator(sim, world_count=5, steps=37, differentiable=differentiable, record=record)
    assert simulator_bytes(sim, 5, 37, differentiable, record) == _array_bytes(real)


def test_the_tape_costs_about_16_mb_per_1000_steps_of_one_creature():
    """As measured (docs/reference/performance.md: 7.9 MB of tape for 500 steps), and 8 x as much at 8 x
    the substeps."""
    per_1000 = simulator_bytes(SimConfig(), 1, 2000, differentiable=True) - simulator_bytes(SimConfig(), 1, 1000, True)
    assert 14e6 < per_1000 < 18e6
    ratio = simulator_bytes(SimConfig(substeps=64), 1, 1000, True) / simulator_bytes(SimConfig(), 1, 1000, True)
    assert 7 < ratio < 8.5


def test_check_fits_refuses_in_one_line_naming_estimate_and_limit():
    check_fits(GIB, "a small thing", available=2 * GIB)
    with pytest.raises(UsageError, match=r"^the tape would need about 3 GiB of memory; 2 GiB are available$"):
        check_fits(3 * GIB, "the tape", available=2 * GIB)
