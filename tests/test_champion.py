"""The shipped champion (assets/champion.npz) re-simulates to the distance assets/champion.json
records, exactly, and walks. If the simulator changes on purpose, make it again with
`.venv/bin/python scripts/make_champion.py` (the settings are in champion.json's "made_with")."""

import json
import pathlib

import numpy as np
import pytest

from sandbox.config import SimConfig
from sandbox.genome import load_genome
from sandbox.morphology import DEFAULT_MJCF
from sandbox.rollout import rollout

ASSETS = pathlib.Path(__file__).resolve().parent.parent / "assets"


@pytest.fixture(scope="module")
def record():
    return json.loads((ASSETS / "champion.json").read_text())


def recorded_sim(record) -> SimConfig:
    """The recorded world; run.json names the morphology by absolute path, so use this checkout's."""
    return SimConfig.from_dict({**record["sim"], "mjcf": str(DEFAULT_MJCF)})


def test_record_says_how_the_champion_was_made(record):
    """The exact `sandbox evolve` command, its seed and settings, and the versions are recorded."""
    assert record["command"].startswith("sandbox evolve ") and f"--seed {record['seed']} " in record["command"]
    pde = record["evolve_config"]["pde"]
    assert f"--population {pde['population']} " in record["command"]
    assert f"--generations {pde['generations']} " in record["command"]
    assert f"--steps {record['steps']} " in record["command"] and record["evolve_config"]["steps"] == record["steps"]
    assert record["evolve_config"]["sim"] == record["sim"]  # evolved in the world it is scored in
    assert {"warp", "numpy", "python"} <= set(record["versions"])


def test_champion_resimulates_to_its_recorded_distance_exactly(record):
    genome = load_genome(ASSETS / "champion.npz")
    assert int(genome.hidden_units[0]) == record["hidden_units"]
    result = rollout(genome, steps=record["steps"], sim=recorded_sim(record), record=False)
    assert result.valid
    assert result.distance == record["distance"], (
        "the simulator's result changed; if on purpose, run scripts/make_champion.py again")
    # the run scored it in a batch of 30 worlds; alone it scores the same, bit for bit
    assert record["distance_in_run"] == record["distance"]


def test_champion_walks(record):
    """Several metres in 500 steps (8.3 s), moving forward most of the way, never falling through."""
    assert record["distance"] > 4.0
    traj = rollout(load_genome(ASSETS / "champion.npz"), steps=record["steps"], sim=recorded_sim(record)).trajectory
    torso = traj.torso_pos
    step_lengths = np.linalg.norm(np.diff(torso[:, :2], axis=0), axis=1)
    assert step_lengths.sum() < 3 * record["distance"], "it wanders rather than walks"
    assert torso[:, 2].min() > 0.0
