"""The Python API as a notebook user misuses it: a genome cannot be edited after its checks, and a
wrong argument is a ValueError or TypeError that names it, before any simulation."""

import numpy as np
import pytest

from sandbox.genome import Genomes
from sandbox.sim.config import SimConfig
from sandbox.sim.rollout import evaluate_genomes
from sandbox.sim.simulator import Simulator


@pytest.fixture
def genomes():
    return Genomes.random(np.random.default_rng(0), 3)


def test_a_genomes_arrays_are_read_only_and_its_own(genomes):
    for name in ("w_ih", "w_ho", "rho"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(genomes, name)[0, 0] = 7
    w_ih, w_ho, rho = genomes.w_ih.copy(), genomes.w_ho.copy(), genomes.rho.copy()
    mine = Genomes(w_ih, w_ho, rho)
    w_ih[0, 0, 0], rho[0, 0] = 99.0, 7  # the caller's arrays stay writable and are not the genome's
    assert mine.w_ih[0, 0, 0] == genomes.w_ih[0, 0, 0] and mine.rho[0, 0] == genomes.rho[0, 0]


def test_replace_checks_the_new_arrays_and_keeps_the_rest(genomes):
    rho = np.ones_like(genomes.rho)
    changed = genomes.replace(rho=rho)
    np.testing.assert_array_equal(changed.rho, rho)
    np.testing.assert_array_equal(changed.w_ih, genomes.w_ih)
    with pytest.raises(ValueError, match="rho must hold only 0 and 1"):
        genomes.replace(rho=rho * 7)


def test_a_batch_slice_and_concatenation_are_read_only_too(genomes):
    for part in (genomes[1:], Genomes.concatenate([genomes, genomes])):
        with pytest.raises(ValueError, match="read-only"):
            part.w_ho[0, 0, 0] = 1


@pytest.mark.parametrize("kwargs, error, pattern", [
    ({"world_count": 0, "steps": 1}, ValueError, r"world_count must be a positive integer, got 0"),
    ({"world_count": 2.0, "steps": 1}, ValueError, r"world_count must be a positive integer, got 2.0"),
    ({"world_count": 1, "steps": 0}, ValueError, r"steps must be a positive integer, got 0"),
    ({"world_count": 10**9, "steps": 1}, ValueError, r"a simulator of 1000000000 worlds and 1 steps would need about"),
    ({"world_count": 2, "steps": 1, "sim": [SimConfig()]}, ValueError, r"sim lists 1 SimConfigs for 2 worlds"),
    ({"world_count": 1, "steps": 1, "sim": {"friction": 1}}, TypeError, r"sim must be a SimConfig .*not dict"),
])
def test_a_simulator_of_wrong_arguments_is_refused_naming_them(kwargs, error, pattern):
    kwargs = {"sim": SimConfig(), **kwargs}
    with pytest.raises(error, match=pattern):
        Simulator(kwargs.pop("sim"), **kwargs)


@pytest.mark.parametrize("call, error, pattern", [
    (lambda g: evaluate_genomes(g, threads=0), ValueError, r"threads must be a positive integer, got 0"),
    (lambda g: evaluate_genomes(g, threads=-2), ValueError, r"threads must be a positive integer, got -2"),
    (lambda g: evaluate_genomes(g, threads=1.5), ValueError, r"threads must be a positive integer, got 1.5"),
    (lambda g: evaluate_genomes(g, sim={"friction": 1}), TypeError, r"sim must be a SimConfig, not dict"),
    (lambda g: evaluate_genomes(g.w_ih), TypeError, r"genomes must be a sandbox.genome.Genomes batch, not ndarray"),
    (lambda g: evaluate_genomes(g, steps=0), ValueError, r"steps must be an integer"),
])
def test_evaluate_genomes_refuses_wrong_arguments_naming_them(genomes, call, error, pattern):
    with pytest.raises(error, match=pattern):
        call(genomes)


def test_simulate_refuses_a_thread_count_below_one():
    from sandbox.sim.simulator import Controller

    simulator = Simulator(SimConfig(), world_count=1, steps=2)
    with pytest.raises(ValueError, match=r"threads must be a positive integer, got 0"):
        simulator.run(Controller.zero(), threads=0)
