"""A method from an installed package: the `sandbox.methods` entry-point group puts it in the
registry, with its own settings as options, for `sandbox evolve` and `sandbox compare` alike."""

import json
import os
import pathlib
import subprocess
import sys

import pytest

NETWORK = {"connectivity": "layered", "init_scale": 1.0, "clock_inputs": "off"}  # every method's network settings

TOY = '''\
import dataclasses

from sandbox.evolution.methods import pde
from sandbox.evolution.methods.base import MethodConfig
from sandbox.evolution.methods.pde import PDE


@dataclasses.dataclass(frozen=True)
class ToySettings(MethodConfig):
    option_prefix = "toy"
    rate: float = 0.5  # mutation rate of the toy, [0, 1]


class Toy(PDE):
    """PDE by mutation alone."""

    name = "toy"
    Config = ToySettings

    @classmethod
    def build(cls, config, seed):
        return cls(pde.PDEConfig(population=config.population, crossover=0.0, mutation=config.rate))
'''


def install_toy(directory: pathlib.Path) -> dict:
    """A module and its dist-info (what pip would write) in `directory`; the environment to find them."""
    (directory / "toy_methods.py").write_text(TOY)
    info = directory / "toy_methods-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: toy-methods\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[sandbox.methods]\ntoy = toy_methods:Toy\n")
    root = pathlib.Path(__file__).resolve().parents[1]
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(directory), str(root), os.environ.get("PYTHONPATH", "")])}


def sandbox(env, *args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sandbox.cli", *args], env=env, capture_output=True, text=True,
                          timeout=600)


@pytest.mark.slow
def test_an_installed_method_runs_in_evolve_and_compare_with_its_own_option(tmp_path):
    (tmp_path / "site").mkdir()
    env = install_toy(tmp_path / "site")
    done = sandbox(env, "evolve", "--method", "toy", "--toy-rate", "0.3", "--population", "4", "--generations", "2",
                   "--steps", "20", "--out", str(tmp_path / "run"))
    assert done.returncode == 0, done.stderr
    config = json.loads((tmp_path / "run" / "run.json").read_text())["config"]
    assert config["method"] == "toy" and config["toy"] == {"population": 4, "hidden_max": 15, "toy_rate": 0.3,
                                                          "generations": 2, "seed": 0, **NETWORK}
    done = sandbox(env, "compare", "--methods", "pde,toy", "--seeds", "1", "--budget", "400", "--population", "4",
                   "--steps", "20", "--toy-rate", "0.3", "--out", str(tmp_path / "cmp"), "--json")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["methods"] == ["pde", "toy"] and summary["settings"]["method_settings"]["toy"]["toy_rate"] == 0.3


def test_without_the_package_the_method_is_unknown(tmp_path):
    done = sandbox(os.environ, "evolve", "--method", "toy", "--out", str(tmp_path / "run"))
    assert done.returncode == 2 and "invalid choice: 'toy'" in done.stderr and not (tmp_path / "run").exists()
