"""World sets at their edges: the spec a set records, random:N's count and names, a TOML file's
every refusal in its own words (the file and the world named), what makes two worlds the same
simulation, transfer_min against a set of worlds, and the aggregates' names."""

import pytest

from sandbox.errors import UsageError
from sandbox.sim import worlds
from sandbox.sim.config import SimConfig


def test_a_set_records_its_spec_and_every_worlds_changes(tmp_path):
    random = worlds.load_world_set("random:2")
    assert random.spec == "random:2" and random == worlds.load_world_set("random:2", seed=0)  # seed 0 unless told
    assert [c.name for c in random.conditions] == ["random 1", "random 2"]
    assert {c.group for c in random.conditions} == {"random"}
    record = random.record()
    assert list(record) == ["set", "worlds"] and record["set"] == "random:2"
    assert record["worlds"] == [c.to_dict() for c in random.conditions]
    path = tmp_path / "w.toml"
    path.write_text('[[world]]\nname = "lame"\ndisabled_legs = ["fr", "BL"]\nmass_scale = {torso = 2}\n')
    file_set = worlds.load_world_set(str(path))
    assert file_set.spec == str(path) and file_set.conditions[0].group == "file"
    assert file_set.conditions[0].to_dict() == {"name": "lame", "mass_scale": [["torso", 2.0]],
                                                "disabled_legs": ["FR", "BL"]}


@pytest.mark.parametrize("spec", ["random:1", f"random:{worlds.RANDOM_MAX}"])
def test_random_counts_from_one_to_the_most_are_allowed(spec):
    assert len(worlds.load_world_set(spec)) == int(spec.split(":")[1])


@pytest.mark.parametrize("spec", ["random", "random:", "random:0", f"random:{worlds.RANDOM_MAX + 1}", "random:x",
                                  "random:2:3", "random:-1"])
def test_a_random_set_without_a_count_in_range_is_refused(spec):
    with pytest.raises(UsageError, match=rf"^world set '{spec}': random:N needs a count N in \[1, 10000\]$"):
        worlds.load_world_set(spec)


@pytest.mark.parametrize("body, message", [
    ("world = [1, 2]\n", " needs at least one [[world]] table"),
    ("[[world]]\nname = 5\n", ": world 1's name must be text, not 5"),
    ("[[world]]\nfriction = 1.0\n[[world]]\nname = \"\"\n", ": world 2's name must be text, not ''"),
    ("[[world]]\nname = \"a\"\nsubsteps = 4\n", ": world 'a': substeps is shared by every world of a batch (set it "
                                               "for the run); a world may set gravity, friction, mass_scale, "
                                               "disabled_legs, motor_torque_scale"),
    ("[[world]]\nname = \"a\"\nwind = 4\n", ": world 'a': unknown key 'wind'; a world may set name, gravity, friction, "
                                           "mass_scale, disabled_legs, motor_torque_scale"),
    ("[[world]]\nname = \"a\"\ngravity = true\n", ": world 'a': gravity must be a finite number, not 'True'"),
    ("[[world]]\nname = \"a\"\nmass_scale = {torso = \"x\"}\n",
     ": world 'a': mass_scale.torso must be a finite number, not 'x'"),
    ("[[world]]\nname = \"a\"\nmass_scale = 2\n", ": world 'a': mass_scale must be a table such as {front_legs = 2}"),
    ("[[world]]\nname = \"a\"\ndisabled_legs = [1]\n",
     ": world 'a': disabled_legs must be a list of legs such as [\"FR\"], not [1]"),
    ("[[world]]\nname = \"a\"\n[[world]]\nname = \"a\"\n", ": two worlds are named 'a'"),
    ("[[world]]\nname = \"a\"\nfriction = -1.0\n", ": world 'a': friction must be"),
])
def test_each_refusal_of_a_world_file_names_the_file_and_the_world(tmp_path, body, message):
    path = tmp_path / "w.toml"
    path.write_text(body)
    with pytest.raises(UsageError) as refused:
        worlds.load_world_set(str(path))
    assert str(refused.value).startswith(f"world set {path}{message}"), str(refused.value)


def test_a_world_that_does_not_fit_a_base_is_named_with_its_set():
    moon_set = worlds.WorldSet("paper", (worlds.Condition("heavy", "file", mass_scale=(("torso", 500.0),)),))
    with pytest.raises(UsageError, match=r"^world set paper: world 'heavy': mass_scale gives torso a mass factor"):
        moon_set.configs(SimConfig(mass_scale=(("torso", 4.0),)))


def test_two_worlds_are_the_same_simulation_when_every_body_has_the_same_mass_factor():
    key = lambda **changes: worlds.world_key(SimConfig(**changes))  # noqa: E731
    assert key(mass_scale=(("front_legs", 2.0),)) == key(mass_scale=(("FL", 2.0), ("FR", 2.0)))
    assert key(mass_scale=(("FL", 2.0), ("FL", 2.0))) == key(mass_scale=(("FL", 4.0),))  # factors multiply
    assert key(mass_scale=(("FL", 2.0), ("FL", 2.0))) != key(mass_scale=(("FL", 2.0),))
    assert key(mass_scale=(("FL", 2.0),)) != key(mass_scale=(("FL", 0.5),))
    assert key(mass_scale=(("torso", 1.0),)) == key()
    assert key(disabled_legs=("FR", "BL")) == key(disabled_legs=("BL", "FR"))  # a set of legs
    assert key(disabled_legs=("FR",)) != key() and key(friction=5.0) != key()


def test_transfer_min_is_refused_over_a_set_of_worlds_and_only_there():
    with pytest.raises(UsageError, match="^--objective transfer_min re-simulates one world in MuJoCo; it cannot be "
                                         "combined with --worlds$"):
        worlds.check_objective(worlds.load_world_set("paper"), "transfer_min")
    worlds.check_objective(None, "transfer_min")
    worlds.check_objective(worlds.load_world_set("paper"), "distance")


def test_held_out_worlds_that_are_training_worlds_are_refused_in_words():
    paper = worlds.load_world_set("paper")
    with pytest.raises(UsageError, match=r"^the test worlds \(paper\) are the training worlds: robustness measured on "
                                         r"the worlds that selected a controller is not held out; choose another "
                                         r"--test-worlds$"):
        worlds.check_held_out(paper, paper, SimConfig())
    unchanged = worlds.WorldSet("file.toml", (worlds.Condition("same", "file"),))
    with pytest.raises(UsageError, match=r"^test world 'same' of file.toml is the training world \"the run's own world\"; "
                                         r"held-out test worlds must differ from every world evolution scored$"):
        worlds.check_held_out(None, unchanged, SimConfig())


def test_a_parsed_aggregate_is_its_named_kind():
    assert worlds.Aggregate.parse("quantile:0.25") == worlds.Aggregate("quantile", 0.25)
    assert worlds.Aggregate.parse("min") == worlds.Aggregate("min")
    assert worlds.Aggregate.parse("quantile:0.25").spec == "quantile:0.25"
