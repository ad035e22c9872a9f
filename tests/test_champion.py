"""The shipped champion (assets/champion.npz) re-simulates to the distance assets/champion.json
records, exactly, and keeps walking for 5000 steps. If the simulator changes on purpose, make it again with
`.venv/bin/python scripts/make_champion.py` (the settings are in champion.json's "made_with")."""

import json
import pathlib

import numpy as np
import pytest

from sandbox.sim.config import SimConfig
from sandbox.genome import load_genome
from sandbox.sim.morphology import DEFAULT_MJCF
from sandbox.sim.rollout import rollout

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


def test_champion_keeps_walking(record):
    """Over the paper's 5000-step watch it re-simulates to the recorded distance exactly, ends far beyond
    its 500-step distance, is still moving over the last 1000 steps, stays upright, and its path is a
    walk (curved, as the paper's U-shaped ones are), not a jitter in place."""
    steps = record["watch_steps"]
    assert steps == 5000 and record["still_moving"]
    result = rollout(load_genome(ASSETS / "champion.npz"), steps=steps, sim=recorded_sim(record))
    assert result.distance == record["distance_5000_steps"]
    assert record["distance_5000_steps"] > 10.0 and record["distance_5000_steps"] > 3 * record["distance_500_steps"]
    torso = result.trajectory.torso_pos
    moved = float(np.linalg.norm(torso[-1, :2] - torso[-1 - record["moving_window"], :2]))
    assert moved == pytest.approx(record["moved_last_window"]) and moved > 1.0, "it has stopped"
    path = np.linalg.norm(np.diff(torso[::60, :2], axis=0), axis=1).sum()  # sampled once a second
    assert path < 4 * result.distance, "it wanders rather than walks"
    assert torso[:, 2].min() > 1.0, "the torso sank to the ground"
