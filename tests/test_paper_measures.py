"""The measured definitions of the paper's words, on synthetic torso paths whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sandbox.studies.paper import measures


def path_from_xy(xy, z=None) -> np.ndarray:
    xy = np.asarray(xy, np.float64)
    height = np.full(len(xy), 2.3) if z is None else np.asarray(z, np.float64)
    return np.column_stack([xy, height])


def line(n=2000, speed=0.01, heading=0.0):
    s = np.arange(n) * speed
    return path_from_xy(np.column_stack([s * math.cos(heading), s * math.sin(heading)]))


def circle(radius, turns, n=5000, clockwise=False):
    angle = np.linspace(0.0, 2 * math.pi * turns, n) * (-1 if clockwise else 1)
    # starts at the origin heading +x; counter-clockwise curves to +y (the creature's left)
    sign = -1 if clockwise else 1
    return path_from_xy(np.column_stack([radius * np.sin(abs(angle)), sign * radius * (1 - np.cos(angle))]))


def test_a_straight_line_has_straightness_1_no_curvature_and_no_turn():
    described = measures.describe(line(heading=0.7))
    assert described["straightness"] == pytest.approx(1.0, abs=1e-9)
    assert described["curvature"] == pytest.approx(0.0, abs=1e-9)
    assert described["turn"] == "straight"
    assert described["distance"] == pytest.approx(1999 * 0.01)


@pytest.mark.parametrize("clockwise, sign, direction", [(False, 1, "left"), (True, -1, "right")])
def test_a_circle_has_the_signed_curvature_of_its_radius_and_its_turn_direction(clockwise, sign, direction):
    radius = 10.0
    described = measures.describe(circle(radius, 0.75, clockwise=clockwise))
    assert described["curvature"] == pytest.approx(sign / radius, rel=0.03)
    assert described["turn_deg"] == pytest.approx(sign * 270.0, rel=0.03)
    assert described["turn"] == direction


def test_without_smoothing_a_small_circle_keeps_its_exact_curvature():
    xy = measures.smoothed_xy(circle(2.0, 1.0, n=20000), sigma=0)
    turn = measures.total_turn(xy, spacing=0.01)
    assert turn / measures.path_length(xy) == pytest.approx(0.5, rel=0.01)


def test_a_stride_sway_is_not_counted_as_path_or_turn():
    """A straight walk with a 0.3 m sideways sway every 87 steps (a stride): the raw path is much longer,
    the smoothed one is not, and the sway is no turn."""
    n = 5000
    x = np.arange(n) * 0.01
    y = 0.3 * np.sin(2 * math.pi * np.arange(n) / 87)
    swaying = path_from_xy(np.column_stack([x, y]))
    raw_length = np.sum(np.linalg.norm(np.diff(swaying[:, :2], axis=0), axis=1))
    described = measures.describe(swaying)
    assert raw_length > 1.5 * x[-1]
    assert described["straightness"] > 0.98
    assert abs(described["turn_deg"]) < measures.TURN_MIN_DEG
    assert described["turn"] == "straight"


def test_a_creature_standing_still_has_no_turn_and_no_pattern():
    jitter = np.random.default_rng(0).normal(0.0, 1e-4, (3000, 2))
    still = path_from_xy(jitter)
    described = measures.describe(still)
    assert described["distance"] < 1e-3
    assert described["turn"] == "straight" and described["curvature"] == 0.0
    assert math.isnan(described["straightness"])  # jitter has no straightness
    assert math.isnan(measures.pattern_similarity(measures.smoothed_xy(path_from_xy(np.zeros((100, 2)))),
                                                  measures.smoothed_xy(line())))


def test_pattern_similarity_ignores_scale_and_speed_but_not_shape_or_orientation():
    big = measures.smoothed_xy(circle(10.0, 0.5))
    small_and_slow = measures.smoothed_xy(circle(3.0, 0.5, n=9000))
    mirrored = measures.smoothed_xy(circle(10.0, 0.5, clockwise=True))
    reversed_line = measures.smoothed_xy(line(heading=math.pi))
    assert measures.pattern_similarity(big, small_and_slow) == pytest.approx(1.0, abs=1e-3)
    assert measures.pattern_similarity(measures.smoothed_xy(line()), reversed_line) == pytest.approx(-1.0, abs=1e-9)
    assert measures.pattern_similarity(big, mirrored) < 0.8


def test_more_vertical_movement_is_a_larger_torso_height_spread():
    t = np.arange(3000)
    calm = path_from_xy(np.zeros((3000, 2)), 2.3 + 0.05 * np.sin(t / 10))
    bouncy = path_from_xy(np.zeros((3000, 2)), 2.3 + 0.5 * np.sin(t / 10))
    assert measures.describe(bouncy)["height_std"] == pytest.approx(10 * measures.describe(calm)["height_std"])


def test_heading_more_directly_after_a_turn_shows_in_the_second_half():
    turn_then_straight = np.concatenate([circle(5.0, 0.25, n=2500)[:, :2],
                                         circle(5.0, 0.25, n=2500)[-1, :2] + np.column_stack(
                                             [np.zeros(2500), np.arange(1, 2501) * 0.01])])
    described = measures.describe(path_from_xy(turn_then_straight))
    assert described["second_half_straightness"] > 0.99
    assert described["straightness"] < described["second_half_straightness"]
    assert described["turn"] == "left"


def test_still_moving_is_the_displacement_over_the_last_fifth():
    lunge_then_stop = np.concatenate([line(n=1000),
                                      np.repeat(line(n=1000)[-1:], 4000, axis=0)])
    walking = line(n=5001)  # 5000 steps
    assert measures.describe(lunge_then_stop)["late_distance"] == 0.0
    assert measures.describe(walking)["late_distance"] == pytest.approx(1000 * 0.01, rel=1e-9)


def _runs(best: dict) -> dict:
    return {seed: {"history": [{"best_distance": d}]} for seed, d in best.items()}


@pytest.mark.parametrize("best,typical", [
    ({0: 3.0, 1: 1.0, 2: 4.0, 3: 2.0}, 3),  # an even count: the lower middle (2.0 m), not the upper (3.0 m)
    ({0: 2.0, 1: 1.0, 2: 2.0}, 0),  # a tie at the median: the smaller seed
    ({5: 2.0, 1: 2.0, 7: 1.0, 3: 9.0}, 1),  # both: lower middle of 4, tied with seed 5
    ({4: 7.0}, 4),
])
def test_the_typical_run_is_the_lower_median_and_the_smaller_seed_on_a_tie(best, typical):
    from sandbox.studies.paper.stages import typical_seed

    assert typical_seed(_runs(best)) == typical


@pytest.mark.parametrize("best,moving,typical", [
    ({0: 3.0, 1: 1.0, 2: 4.0, 3: 2.0, 4: 5.0}, {0: True, 1: False, 2: True, 3: False, 4: True}, 2),  # walkers 3, 4, 5 m
    ({0: 3.0, 1: 1.0, 2: 4.0, 3: 2.0}, {0: False, 1: True, 2: True, 3: False}, 1),  # lower middle of 1 and 4 m
    ({0: 3.0, 1: 1.0, 2: 4.0}, {0: False, 1: False, 2: False}, 0),  # no walker: the median of all
])
def test_the_typical_walker_is_the_median_among_the_runs_whose_best_member_still_moves(best, moving, typical):
    from sandbox.studies.paper.stages import typical_seed

    assert typical_seed(_runs(best), "moving", moving) == typical
