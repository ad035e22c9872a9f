"""`sandbox robustness`: the paper's conditions, batched worlds equal to single rollouts, the files."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.sim.config import SimConfig
from sandbox.genome import load_genome
from sandbox.studies.robustness import PAPER_CONDITIONS, Condition, path_measures, robustness
from sandbox.sim.rollout import rollout
from sandbox.sim.model import mass_scale_factors
from sandbox.sim.morphology import load_morphology

CHAMPION = "assets/champion.npz"


def test_the_conditions_are_the_papers():
    worlds = {c.name: c.apply(SimConfig()) for c in PAPER_CONDITIONS}
    assert [worlds[f"friction {mu}"].friction for mu in (0, 5, 10, 15)] == [0.0, 5.0, 10.0, 15.0]
    assert [worlds[b].gravity for b in ("moon", "mars", "jupiter")] == [1.62, 3.71, 24.79]
    doubled = {name: np.flatnonzero(mass_scale_factors(worlds[name]) == 2.0).tolist()
               for name in worlds if "mass x2" in name}
    # bodies: 0 torso, then upper and lower limb of FL, FR, BL, BR
    assert doubled == {"front legs mass x2": [1, 2, 3, 4], "back legs mass x2": [5, 6, 7, 8],
                       "torso mass x2": [0], "FL+BR legs mass x2": [1, 2, 7, 8], "FR+BL legs mass x2": [3, 4, 5, 6]}
    assert worlds["FR leg disabled"].disabled_legs == ("FR",) and worlds["BL leg disabled"].disabled_legs == ("BL",)
    assert worlds["unchanged"] == SimConfig()


def test_a_condition_changes_the_base_world_it_is_given():
    base = SimConfig(friction=5.0, mass_scale=(("torso", 3.0),), disabled_legs=("BR",))
    world = Condition("x", "mass", mass_scale=(("torso", 2.0),), disabled_legs=("FR",)).apply(base)
    assert world.friction == 5.0 and world.disabled_legs == ("BR", "FR")
    assert mass_scale_factors(world)[0] == 6.0


def test_every_batched_world_is_bitwise_its_own_rollout():
    genome = load_genome(CHAMPION)
    result = robustness(genome, steps=150, threads=2)
    for condition, config, row in zip(result.conditions, result.configs, result.rows):
        alone = rollout(genome, steps=150, sim=config)
        assert row["distance"] == alone.distance, condition.name
        assert np.array_equal(result.torso_path[PAPER_CONDITIONS.index(condition)], alone.trajectory.torso_pos)


def test_the_champion_walks_unchanged_and_without_friction_its_centre_of_mass_stays_put():
    """Without friction no horizontal force acts, so the centre of mass keeps its start (the torso
    may still shift against the legs: the paper's "no horizontal movement" is the centre's)."""
    rows = {r["condition"]: r for r in robustness(load_genome(CHAMPION), steps=1500, threads=2).rows}
    assert rows["unchanged"]["distance"] > 10.0
    assert all(r["valid"] for r in rows.values())
    frictionless = next(c for c in PAPER_CONDITIONS if c.name == "friction 0")
    trajectory = rollout(load_genome(CHAMPION), steps=1500, sim=frictionless.apply(SimConfig())).trajectory
    mass = load_morphology().body_mass
    centre = (trajectory.body_pos * mass[None, :, None]).sum(axis=1) / mass.sum()
    assert np.abs(centre[:, :2] - centre[0, :2]).max() < 0.02  # [m] measured 0.0099 (the soft contact's slip)
    assert rows["friction 0"]["distance"] < 0.1 * rows["unchanged"]["distance"]


def test_path_measures_of_a_square():
    path = np.array([[1.0, 1.0, 2.0], [2.0, 1.0, 2.0], [2.0, 2.0, 2.0], [1.0, 2.0, 2.0]])
    measures = path_measures(path)
    assert measures == {"displacement": [0.0, 1.0], "path_length": 3.0, "heading_deg": 90.0}


def test_the_command_writes_its_directory(tmp_path, capsys):
    out = tmp_path / "robust"
    assert cli.main(["robustness", CHAMPION, "--steps", "60", "--out", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in out.iterdir()) == ["paths.npz", "paths.png", "robustness.json", "robustness.md"]
    saved = json.loads((out / "robustness.json").read_text())
    assert saved == printed and len(saved["rows"]) == len(PAPER_CONDITIONS) and saved["steps"] == 60
    assert saved["worlds"]["moon"]["gravity"] == 1.62 and {"warp", "numpy"} <= set(saved["versions"])
    paths = np.load(out / "paths.npz")
    assert paths["torso_path"].shape == (len(PAPER_CONDITIONS), 61, 3)
    assert "| friction 0 |" in (out / "robustness.md").read_text()


@pytest.mark.parametrize("argv, message", [
    (["robustness", "missing.npz"], "missing.npz"),
    (["robustness", CHAMPION, "--steps", "0"], "steps"),
    (["robustness", CHAMPION, "--threads", "0"], "--threads"),
    (["robustness", CHAMPION, "--friction", "-1"], "friction"),
])
def test_bad_input_exits_non_zero_with_one_line(argv, message, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err


def test_an_existing_directory_is_left_alone(tmp_path, capsys):
    out = tmp_path / "taken"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert cli.main(["robustness", CHAMPION, "--steps", "10", "--out", str(out)]) == 2
    assert [p.name for p in out.iterdir()] == ["keep.txt"] and "exists" in capsys.readouterr().err
