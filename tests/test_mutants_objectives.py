"""The objectives' specs at their bounds and in their messages, and the distance objective's
formula on a path that starts away from the origin."""

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.sim.objectives import MAX_STEPS, OBJECTIVES, Objective


@pytest.mark.parametrize("spec", ["last_window:1", f"last_window:{MAX_STEPS}", "weighted_windows:2", "min_windows:2",
                                  f"min_windows:{MAX_STEPS}", "long_episode:1"])
def test_each_parameter_bound_is_allowed(spec):
    assert Objective.parse(spec).spec == spec


@pytest.mark.parametrize("spec, lowest", [("last_window:0", 1), (f"last_window:{MAX_STEPS + 1}", 1),
                                          ("long_episode:0", 1), ("weighted_windows:1", 2), ("min_windows:1", 2),
                                          (f"weighted_windows:{MAX_STEPS + 1}", 2)])
def test_a_parameter_beyond_its_bounds_is_refused_naming_them(spec, lowest):
    name, _, given = spec.partition(":")
    meaning = {"last_window": "window length L [steps]", "long_episode": "episode length S [steps]"}.get(
        name, "window count K")
    with pytest.raises(UsageError) as refused:
        Objective.parse(spec)
    assert str(refused.value) == f"objective {name}'s {meaning} must be in [{lowest}, {MAX_STEPS}], not {given}"


def test_an_unknown_objective_lists_the_known_ones_and_a_bad_parameter_is_named():
    with pytest.raises(UsageError, match=f"^unknown objective 'fastest'; choose from {', '.join(OBJECTIVES)}$"):
        Objective.parse("fastest")
    with pytest.raises(UsageError, match=r"^objective min_windows's window count K must be an integer, not 'many'$"):
        Objective.parse("min_windows:many")


@pytest.mark.parametrize("spec", ["weighted_windows:5", "min_windows:5"])
def test_window_objectives_need_an_episode_of_at_least_one_step_per_window(spec):
    Objective.parse(spec).check(5)
    with pytest.raises(UsageError, match=rf"^objective {spec} needs episodes of at least 5 steps, not 4$"):
        Objective.parse(spec).check(4)


def test_last_window_needs_an_episode_of_at_least_its_window():
    Objective.parse("last_window:50").check(51)
    with pytest.raises(UsageError, match=r"^objective last_window:50 needs episodes of at least 50 steps, not 49$"):
        Objective.parse("last_window:50").check(49)


def test_the_last_window_is_sampled_from_the_start_its_window_and_the_end():
    assert Objective.parse("last_window:30").path_steps(100) == (0, 70, 100)


def test_the_distance_is_from_the_first_sample_to_the_last():
    xy = np.array([[[1.0, 1.0], [9.0, 9.0], [4.0, 5.0]]])  # start, a sample on the way, end
    assert Objective.parse("distance").score(xy)[0] == 5.0
