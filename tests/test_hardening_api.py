"""The Python API validates at construction: a genome cannot be made writable again or have an
array replaced, counts are whole numbers (not bools, not 3.5), and the initial weights' scale
must keep every weight inside float32."""

import numpy as np
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.evolution.methods import pde
from sandbox.evolution.evolve import EvolveConfig
from sandbox.evolution.methods.random_search import RandomSearch
from sandbox.genome import Genomes


@pytest.fixture
def genome():
    return Genomes.random(np.random.default_rng(0), 2)


@pytest.mark.parametrize("name", ["w_ih", "w_ho", "rho"])
def test_a_genomes_arrays_cannot_be_made_writable_again(genome, name):
    with pytest.raises(ValueError):
        getattr(genome, name).setflags(write=True)
    with pytest.raises(ValueError):
        getattr(genome, name)[0, 0] = 7


def test_a_genomes_extra_arrays_cannot_be_made_writable_again():
    genome = Genomes.random(np.random.default_rng(0), 1, connectivity="direct", clock=True)
    for array in genome.extras().values():
        with pytest.raises(ValueError):
            array.setflags(write=True)


def test_a_genomes_array_cannot_be_replaced(genome):
    with pytest.raises(AttributeError):
        genome.rho = np.ones((2, 105), dtype=np.int8)
    assert genome.replace(rho=np.ones((2, 15), dtype=np.int8)).hidden_units.tolist() == [15, 15]  # the checked way


@pytest.mark.parametrize("changes", [{"population": 3.5}, {"hidden_max": "15"},
                                     {"crossover": True}, {"mutation": "0.1"}, {"init_scale": 1e39},
                                     {"init_scale": True}, {"init_scale": float("nan")}])
def test_pde_settings_are_checked_at_construction(changes):
    with pytest.raises(UsageError):
        pde.PDEConfig(**changes)


@pytest.mark.parametrize("changes", [{"steps": True}, {"threads": True}, {"steps": 2.0}, {"threads": 0},
                                     {"generations": True}, {"seed": 1.0}, {"settings": {"population": 8}},
                                     {"sim": {"friction": 5}}])
def test_evolve_settings_are_checked_at_construction(changes):
    with pytest.raises(UsageError):
        EvolveConfig(**changes)


@pytest.mark.parametrize("scale", [1e39, 3.4e38, float("inf")])
def test_other_methods_and_random_genomes_refuse_an_init_scale_beyond_float32(scale):
    with pytest.raises(UsageError, match="init_scale must be a positive number of at most 1e\\+35"):
        RandomSearch.Config(init_scale=scale)
    with pytest.raises(UsageError, match="init_scale"):
        Genomes.random(np.random.default_rng(0), 1, init_scale=scale)


def test_evolve_refuses_an_init_scale_beyond_float32_before_any_file(tmp_path, capsys):
    assert cli.main(["evolve", "--init-scale", "1e39", "--population", "4", "--generations", "1",
                     "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "init_scale must be a positive number of at most 1e+35" in err[0]
    assert list(tmp_path.iterdir()) == []


def test_the_largest_init_scale_still_gives_finite_genomes():
    assert Genomes.random(np.random.default_rng(0), 50, init_scale=1e35).finite.all()

