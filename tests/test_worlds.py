"""Evolution over a set of worlds: the aggregates, the sets (paper, random:N, TOML), the batch that
puts each world's settings in the right creatures, the cost of every world, the held-out split."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.evolution.methods import pde
from sandbox.evolution.driver import Evaluator, run as drive
from sandbox.evolution.evolve import evolve, evolve_config
from sandbox.evolution.methods.pde import PDE
from sandbox.evolution.termination import MaxGenerations
from sandbox.genome import Genomes
from sandbox.sim.config import SimConfig
from sandbox.sim.rollout import evaluate_genomes, evaluate_in_worlds
from sandbox.sim.worlds import (PAPER_CONDITIONS, RANDOM_RANGES, TEST_STREAM, Aggregate, Condition, WorldSet,
                                check_held_out, load_world_set, world_key)

# an explicit world, so that these tests do not depend on which readings are the default
BASE = SimConfig(touch="force", hidden_activation="tanh")


def fake_scores(X):
    """A deterministic score per genome, for runs whose physics does not matter."""
    return pde.Scores(np.tanh(X.w_ho[:, -1, :].astype(np.float64)).sum(axis=1) + 0.2 * X.hidden_units,
                      np.ones(len(X), bool))


def write(path, text):
    path.write_text(text)
    return str(path)


# -- aggregates ---------------------------------------------------------------------------------

def test_the_aggregates_of_synthetic_scores():
    D = np.array([[4.0, 1.0, 3.0, 2.0], [5.0, 5.0, 5.0, 5.0], [0.0, 10.0, 0.0, 0.0]])
    assert Aggregate.parse("mean").apply(D).tolist() == [2.5, 5.0, 2.5]
    assert Aggregate.parse("min").apply(D).tolist() == [1.0, 5.0, 0.0]
    # sorted 1 2 3 4: h = 0.25 * 3 = 0.75, so 1 + 0.75 * (2 - 1)
    assert Aggregate.parse("quantile:0.25").apply(D)[0] == 1.75
    assert Aggregate.parse("quantile:0.5").apply(D).tolist() == [2.5, 5.0, 0.0]  # the median
    assert Aggregate.parse("quantile:0").apply(D).tolist() == Aggregate.parse("min").apply(D).tolist()
    assert Aggregate.parse("quantile:1").apply(D).tolist() == [4.0, 5.0, 10.0]
    assert Aggregate.parse("quantile:0.25").spec == "quantile:0.25"


@pytest.mark.parametrize("spec", ["median", "min:2", "quantile", "quantile:1.5", "quantile:-0.1", "quantile:x"])
def test_a_bad_aggregate_is_refused(spec):
    with pytest.raises(UsageError, match="aggregate"):
        Aggregate.parse(spec)


# -- the sets -------------------------------------------------------------------------------------

def test_the_paper_set_is_the_robustness_studys_perturbed_worlds():
    paper = load_world_set("paper")
    assert paper.conditions == PAPER_CONDITIONS[1:] and len(paper) == 14
    assert [c.apply(BASE) for c in paper.conditions] == paper.configs(BASE)


def test_random_worlds_are_reproducible_from_the_seed_and_inside_their_ranges():
    first, again, other = (load_world_set("random:6", seed) for seed in (3, 3, 4))
    assert first == again and first.conditions != other.conditions
    assert load_world_set("random:6", 3, TEST_STREAM).conditions != first.conditions  # the test set's own stream
    for c in first.conditions:
        assert RANDOM_RANGES["friction"][0] <= c.friction <= RANDOM_RANGES["friction"][1]
        assert RANDOM_RANGES["gravity"][0] <= c.gravity <= RANDOM_RANGES["gravity"][1]
        assert RANDOM_RANGES["motor_torque_scale"][0] <= c.motor_torque_scale <= RANDOM_RANGES["motor_torque_scale"][1]
        assert [p for p, _ in c.mass_scale] == ["torso", "FL", "FR", "BL", "BR"]
        assert all(RANDOM_RANGES["mass_scale"][0] <= k <= RANDOM_RANGES["mass_scale"][1] for _, k in c.mass_scale)
        assert float(f"{c.friction:.3g}") == c.friction  # rounded, so the record is the world
    assert len({c.friction for c in first.conditions}) == 6


def test_random_worlds_are_recorded_in_run_json_and_leave_evolutions_draws_alone(tmp_path):
    config = evolve_config(PDE.name, {"population": 6}, generations=3, seed=5, steps=10, worlds="random:3",
                           aggregate="quantile:0.5")
    evolve(config, fake_scores, out_dir=tmp_path / "run")
    saved = json.loads((tmp_path / "run" / "run.json").read_text())["config"]["worlds"]
    assert saved == {**load_world_set("random:3", 5).record(), "aggregate": "quantile:0.5"}
    rebuilt = [Condition(w["name"], "random", friction=w["friction"], gravity=w["gravity"],
                         mass_scale=tuple(tuple(p) for p in w["mass_scale"]), motor_torque_scale=w["motor_torque_scale"])
               for w in saved["worlds"]]
    assert [c.apply(SimConfig()) for c in rebuilt] == config.world_configs()
    plain = evolve(evolve_config(PDE.name, {"population": 6}, generations=3, seed=5, steps=10), fake_scores)
    assert plain.run["front"] == json.loads((tmp_path / "run" / "run.json").read_text())["front"]
    assert "worlds" not in plain.run["config"] and "test_worlds" not in plain.run["config"]


def test_a_toml_set_names_its_worlds_and_changes_the_base(tmp_path):
    path = write(tmp_path / "w.toml", '[[world]]\nname = "icy"\nfriction = 2\n\n[[world]]\ngravity = "mars"\n'
                                      'mass_scale = {torso = 2}\ndisabled_legs = ["fr"]\nmotor_torque_scale = 0.5\n')
    worlds = load_world_set(path)
    assert worlds.names == ["icy", "world 2"]
    icy, second = worlds.configs(SimConfig(friction=9.0, mass_scale=(("torso", 3.0),), disabled_legs=("BL",)))
    assert icy.friction == 2.0 and icy.mass_scale == (("torso", 3.0),)
    assert second.friction == 9.0 and second.gravity == 3.71 and second.motor_torque_scale == 0.5
    assert second.mass_scale == (("torso", 3.0), ("torso", 2.0)) and second.disabled_legs == ("BL", "FR")


@pytest.mark.parametrize("text, message", [
    ('[[world]]\nfrction = 2\n', "unknown key 'frction'"),
    ('[[world]]\nsubsteps = 4\n', "substeps is shared by every world"),
    ('[[world]]\nfriction = -1\n', "friction must be"),
    ('[[world]]\nfriction = "grippy"\n', "friction must be a finite number"),
    ('[[world]]\ngravity = "pluto"\n', "gravity must be a number or one of"),
    ('[[world]]\nmass_scale = {wing = 2}\n', "unknown part 'wing'"),
    ('[[world]]\ndisabled_legs = ["XX"]\n', "unknown leg 'XX'"),
    ('[[world]]\nname = "a"\n[[world]]\nname = "a"\n', "two worlds are named 'a'"),
    ('worlds = 3\n', "unknown key 'worlds'"),
    ('', "needs at least one [[world]] table"),
    ('[[world]\n', "is not valid TOML"),
])
def test_a_bad_toml_set_is_one_line_and_exit_2_before_anything_is_written(tmp_path, capsys, text, message):
    path = write(tmp_path / "bad.toml", text)
    assert cli.main(["evolve", "--worlds", path, "--generations", "2", "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("sandbox: error: ") and message in err, err
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("argv, message", [
    (["--worlds", "missing.toml"], "cannot read world set missing.toml"),
    (["--worlds", "random:0"], "random:N needs a count"),
    (["--worlds", "everywhere"], "world set must be paper, random:N or a .toml file"),
    (["--aggregate", "min"], "needs a set of worlds"),
    (["--aggregate", "best"], "aggregate must be mean, min or quantile:Q"),
    (["--worlds", "paper", "--method", "lamarckian"], "needs a method without them"),
    (["--worlds", "paper", "--test-worlds", "paper"], "are the training worlds"),
])
def test_bad_world_options_are_one_line_and_exit_2(tmp_path, capsys, argv, message):
    assert cli.main(["evolve", *argv, "--generations", "2", "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err
    assert not (tmp_path / "run").exists()


# -- the batch ------------------------------------------------------------------------------------

def test_each_worlds_settings_reach_its_creatures_bit_for_bit(tmp_path):
    """Every genome in every world of a set, one batch: each creature scores exactly what its genome
    scores in its world simulated alone (a world without gravity among them)."""
    path = write(tmp_path / "w.toml", "[[world]]\ngravity = 0\n[[world]]\nfriction = 0.5\nmass_scale = {FL = 2}\n"
                                      "[[world]]\nmotor_torque_scale = 0.5\ndisabled_legs = [\"BR\"]\n")
    worlds = load_world_set(path).configs(BASE)
    genomes = Genomes.random(np.random.default_rng(7), 3)
    batch = evaluate_in_worlds(genomes, worlds, steps=60, threads=2)
    assert batch.distance.shape == (3, 3)
    for w, world in enumerate(worlds):
        alone = evaluate_genomes(genomes, steps=60, sim=world)
        assert np.array_equal(batch.distance[:, w], alone.distance), w
        assert np.array_equal(batch.valid[:, w], alone.valid)
    assert len(np.unique(batch.distance)) == batch.distance.size  # the worlds differ, so do the scores


def test_the_evaluator_scores_the_aggregate_of_the_worlds():
    worlds = [BASE, BASE.replace(gravity=3.71), BASE.replace(friction=1.0)]
    genomes = Genomes.random(np.random.default_rng(1), 4)
    per_world = evaluate_in_worlds(genomes, worlds, steps=40)
    for spec in ("mean", "min", "quantile:0.25"):
        scores = Evaluator(steps=40, sim=BASE, worlds=tuple(worlds), aggregate=Aggregate.parse(spec))(genomes)
        assert np.array_equal(scores.distance, Aggregate.parse(spec).apply(per_world.distance))


# -- the cost -------------------------------------------------------------------------------------

def test_the_cost_counts_every_worlds_creature_steps():
    worlds = tuple(load_world_set("random:3", 0).configs(SimConfig()))
    method = PDE(pde.PDEConfig(population=6))
    one = drive(method, Evaluator(steps=20, evaluate=fake_scores), MaxGenerations(4), seed=2)
    three = drive(PDE(pde.PDEConfig(population=6)),
                  Evaluator(steps=20, evaluate=fake_scores, worlds=worlds), MaxGenerations(4), seed=2)
    assert three.evaluations == one.evaluations  # genomes evaluated
    assert three.spent.forward_steps == 3 * one.spent.forward_steps == 3 * 20 * one.evaluations
    assert [h["forward_steps"] for h in three.history] == [3 * h["forward_steps"] for h in one.history]
    state = method.init(method.make_rng(0))
    assert (method.next_cost(state, Evaluator(steps=20, worlds=worlds)).forward_steps
            == 3 * method.next_cost(state, Evaluator(steps=20)).forward_steps)


# -- the held-out split ---------------------------------------------------------------------------

def test_random_training_worlds_and_the_paper_test_worlds_share_none():
    testing = load_world_set("paper")
    for seed in range(5):
        training = load_world_set("random:16", seed)
        check_held_out(training, testing, BASE)
        assert not ({world_key(c) for c in training.configs(BASE)} & {world_key(c) for c in testing.configs(BASE)})


def test_a_test_world_that_is_a_training_world_is_refused(tmp_path):
    testing = load_world_set("paper")
    # front_legs=2 spelled leg by leg is the same world as the paper's front legs mass x2
    path = write(tmp_path / "t.toml", '[[world]]\nfriction = 7\n[[world]]\nmass_scale = {FL = 2, FR = 2}\n')
    with pytest.raises(UsageError, match="'front legs mass x2' of paper is the training world 'world 2'"):
        check_held_out(load_world_set(path), testing, BASE)
    with pytest.raises(UsageError, match="are the training worlds"):
        check_held_out(testing, load_world_set("paper"), BASE)
    base_again = WorldSet("base.toml", (Condition("same", "file"),))
    with pytest.raises(UsageError, match="the run's own world"):
        check_held_out(None, base_again, BASE)  # a plain run trains on its base world
    check_held_out(load_world_set("random:4", 0), load_world_set("random:4", 0, TEST_STREAM), BASE)


def test_the_front_is_scored_in_the_held_out_worlds_over_the_runs_episode():
    config = evolve_config(PDE.name, {"population": 4}, generations=2, seed=0, steps=30, sim=BASE,
                           worlds="random:2", test_worlds="paper")
    run = evolve(config).run
    assert run["config"]["test_worlds"]["steps"] == 30 and len(run["config"]["test_worlds"]["worlds"]) == 14
    member = run["front"][0]
    assert list(member["test_distance"]) == load_world_set("paper").names
    result = evolve(config)  # the same seed: the same front and test distances
    assert result.run["front"] == run["front"]
    X = result.population.X[np.flatnonzero(result.population.ids == member["id"])]
    alone = evaluate_genomes(X, steps=30, sim=load_world_set("paper").configs(BASE)[4])
    assert member["test_distance"]["moon"] == alone.distance[0]
    assert member["base_distance"] == evaluate_genomes(X, steps=30, sim=BASE).distance[0]
    assert member["distance"] == np.mean(evaluate_in_worlds(X, config.world_configs(), steps=30).distance)
