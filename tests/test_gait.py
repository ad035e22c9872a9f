"""The gait criterion (sandbox.sim.gait): its measures on synthetic motions of known answer, each
part seen passing and failing, and on simulated motions whose answer physics cannot change."""

import numpy as np
import pytest

from sandbox.sim import gait as gaits
from sandbox.sim.gait import judge, measure_gait, reversals, stance_slip, torso_travel
from tests.gait_synthetic import trot


def test_planted_feet_do_not_slide_and_a_dragged_foot_slides_as_far_as_the_torso_travels():
    clean = trot(speed=0.5)
    slid, travel = stance_slip(clean, 1000, 5000)
    assert travel == pytest.approx(0.5 * 4000 / 60, rel=1e-9)  # the torso's straight path
    assert (slid < 1e-3 * travel).all()
    slid, travel = stance_slip(trot(speed=0.5, dragged=(1,)), 1000, 5000)
    assert slid[1] == pytest.approx(travel, rel=1e-6)
    assert (np.delete(slid, 1) < 1e-3 * travel).all()


def test_feet_resting_at_zero_depth_slide_as_feet_that_sink_do():
    """A contact model without penetration (feet touching exactly at z = 0) gives the same slip."""
    for dragged in ((), (1,)):
        sunk = trot(speed=0.5, dragged=dragged)
        level = trot(speed=0.5, dragged=dragged)
        level.body_pos[:, 2::2, 2] += 0.005  # the 5 mm of penetration taken away; touch as recorded
        assert np.allclose(stance_slip(level, 1000, 5000)[0], stance_slip(sunk, 1000, 5000)[0], atol=1e-6)


def test_a_foot_rolling_over_its_edge_does_not_slide_but_one_twisting_in_place_does():
    traj = trot(steps=200, speed=0.0, dragged=(0, 1, 2, 3))
    angle = np.linspace(0, 0.3, 201)  # FL's foot tips forward about its front-bottom edge (x = +0.5)
    edge = traj.body_pos[0, 2] + [0.5, 0.0, -0.5]
    traj.body_quat[:, 2] = np.c_[np.zeros(201), np.sin(angle / 2), np.zeros(201), np.cos(angle / 2)]
    traj.body_pos[:, 2] = edge + np.c_[-0.5 * np.cos(angle) + 0.5 * np.sin(angle), np.zeros(201),
                                       0.5 * np.sin(angle) + 0.5 * np.cos(angle)]
    # FR's foot turns about the vertical through its centre by 0.5 rad: its corners sweep arcs
    twist = np.linspace(0, 0.5, 201)
    traj.body_quat[:, 4] = np.c_[np.zeros((201, 2)), np.sin(twist / 2), np.cos(twist / 2)]
    slid, travel = stance_slip(traj, 0, 200)
    assert slid[0] < 1e-4 and travel == 0.0  # (the back corners, 5 mm deep at first, rise on an arc)
    assert slid[1] == pytest.approx(0.5 * np.sqrt(0.5), rel=1e-3)  # its corners' arcs, at radius 0.707 m
    assert slid[2] == slid[3] == 0.0


def test_a_foot_in_the_air_never_slides_and_the_window_must_lie_in_the_trajectory():
    traj = trot(steps=300, speed=0.5, locked=(0,))
    slid, _ = stance_slip(traj, 0, 300)
    assert slid[0] == 0.0 and traj.touch[:, 0].max() == 0.0
    with pytest.raises(ValueError):
        stance_slip(traj, 100, 301)


def test_the_torsos_travel_is_its_path_in_four_second_chords_so_that_sway_is_not_travel():
    traj = trot(steps=2400, speed=0.0)
    traj.torso_pos[:, 1] = 0.05 * np.sin(2 * np.pi * traj.t)  # 1 Hz sway of 5 cm, going nowhere
    assert torso_travel(traj, 0, 2400) < 1e-9
    traj.torso_pos[:, 0] = 0.1 * traj.t
    assert torso_travel(traj, 0, 2400) == pytest.approx(4.0, rel=1e-6)


def test_a_reversal_counts_only_swings_of_the_threshold_or_more():
    t = np.arange(0, 10, 1 / 60)
    x = 0.15 * np.sin(2 * np.pi * t) + 0.5 * t / 10  # 0.3 rad swings at 1 Hz on a 0.5 rad drift
    indices, kinds = reversals(x, 0.2)
    assert len(indices) // 2 in (9, 10)  # ten cycles, the first and last cut by the ends
    # the swings lose 0.025 rad of 0.22 to the drift each half: under the threshold, not counted
    assert len(reversals(0.11 * np.sin(2 * np.pi * t) + 0.5 * t / 10, 0.2)[0]) <= 1
    assert (np.diff(kinds) != 0).all()  # peaks and troughs alternate
    assert len(reversals(0.09 * np.sin(2 * np.pi * 5 * t), 0.2)[0]) == 0  # fast but small: chatter
    assert len(reversals(t / 10, 0.2)[0]) <= 1  # drift alone: a start, never a cycle


def parts(traj) -> dict:
    return {part.name: part for part in judge(measure_gait(traj)).parts}


def passed(traj) -> set:
    return {name for name, part in parts(traj).items() if part.passed}


ALL_PARTS = {"legs_cycle", "feet_step", "feet_grip", "pace", "upright", "torso_clear", "grounded"}


def test_a_clean_trot_built_from_kinematics_walks_and_its_legs_read_as_built():
    traj = trot(speed=0.5, stride_hz=1.0, duty=0.6)
    gait = measure_gait(traj)
    verdict = judge(gait)
    assert verdict.walks and {p.name for p in verdict.parts} == ALL_PARTS
    for leg in gait.legs:
        assert leg.duty_factor == pytest.approx(0.6, abs=0.02)  # (a sample at each end touches)
        assert leg.stride_frequency == pytest.approx(1.0, abs=0.02)
        assert leg.span == pytest.approx((0.5, 0.6), abs=0.01)
        assert len(leg.clearance) in (65, 66) and leg.step_share == 1.0 and leg.slid < 1e-3
    assert gait.pace == pytest.approx((0.5 * 1000 / 60,) * 4)
    assert gait.froude == pytest.approx(0.5 ** 2 / (9.81 * 2.0), rel=1e-6)


@pytest.mark.parametrize("changed, fails", [
    (dict(locked=(0,)), None),  # three legs cycle: enough
    (dict(locked=(0, 1)), "legs_cycle"),  # two legs locked (held up): the audit's struts
    (dict(stride_hz=0.3), None),
    (dict(stride_hz=0.2), "legs_cycle feet_step"),  # too slow to be a stride: no leg cycles, so none lifts
    (dict(hip_span=0.25, knee_span=0.25), None),
    (dict(hip_span=0.0), None),  # the hip held still, the knee alone swings: the leg cycles
    (dict(hip_span=0.15, knee_span=0.15), "legs_cycle feet_step"),  # a tremor, not a swing
    (dict(lift=0.03), None),  # the lowest corner 2.5 cm up
    (dict(lift=0.02), "feet_step"),  # 1.5 cm: a shuffle
    (dict(raised=(0,)), "feet_step"),  # FL cycles in the air and never lands: waving, not stepping
    (dict(skid=0.4), None),  # stance feet slide at 40 % of the speed for 60 % of the time: 24 %
    (dict(skid=0.45), "feet_grip"),  # 27 %
    (dict(dragged=(1,)), "feet_grip"),  # FR locked at its limits (0, 0), its foot dragged as far as the torso travels
    (dict(dragged=(1, 2)), "legs_cycle feet_grip"),  # the audit's champion: two legs locked as sliding struts
    (dict(speed=0.07), None),  # 1.17 m per 1000 steps
    (dict(speed=0.05), "pace"),  # 0.83 m
    (dict(tilt_deg=40), None),
    (dict(tilt_deg=50), "upright"),  # rolled
    (dict(tilt_deg=50, tilt_axis=1), "upright"),  # pitched
    (dict(tilt_deg=90, tilt_axis=2), None),  # turned to the left: a heading, not a tilt
    (dict(torso_z=0.53), None),  # the torso's underside 3 cm up
    (dict(torso_z=0.51), "torso_clear"),  # 1 cm: on the ground
    (dict(duty=0.48), None),  # both pairs up 4 % of the time
    (dict(duty=0.46), "grounded"),  # 8 %: a bounce
])
def test_each_part_passes_and_fails_at_its_threshold(changed, fails):
    """One thing changed from the clean trot, on either side of a threshold: exactly the part that
    guards it fails (or none)."""
    assert passed(trot(**changed)) == ALL_PARTS - set((fails or "").split())


def test_a_foot_that_steps_in_most_strides_passes_and_one_that_shuffles_in_most_fails():
    for shuffled, fails in ((2, set()), (3, {"feet_step"})):  # of every 5 strides
        traj = trot()
        stride = np.floor(traj.t).astype(int) % 5  # FL's strides begin at whole seconds
        low = (stride < shuffled) & (traj.body_pos[:, 2, 2] > 0.51)
        traj.body_pos[low, 2, 2] = 0.51  # the swing stays 1 cm up
        assert passed(traj) == ALL_PARTS - fails
        assert parts(traj)["feet_step"].value == pytest.approx(1 - shuffled / 5, abs=0.02)


def test_a_walk_that_stops_in_its_last_thousand_steps_fails_only_on_pace():
    traj = trot()
    for name in ("torso_pos", "body_pos", "body_quat", "joint_angle", "touch"):
        getattr(traj, name)[4000:] = getattr(traj, name)[4000]  # everything holds still from step 4000
    result = parts(traj)
    assert passed(traj) == ALL_PARTS - {"pace"}
    assert result["pace"].value == pytest.approx(0.0, abs=1e-9) and measure_gait(traj).pace[0] > 8


def test_a_hop_on_a_diagonal_pair_fails_on_its_legs_and_on_its_flight():
    traj = trot(duty=0.85, locked=(1, 2))  # FL and BR swing together; FR and BL held up
    result = parts(traj)
    assert not result["legs_cycle"].passed and result["legs_cycle"].value == 2
    assert not result["grounded"].passed and result["grounded"].value == pytest.approx(0.15, abs=0.02)
    assert result["feet_step"].passed and result["feet_grip"].passed


def test_an_invalid_creature_fails_every_part_without_a_value():
    verdict = judge(None)
    assert not verdict.walks and all(p.value is None and not p.passed for p in verdict.parts)
    assert {p["name"] for p in verdict.to_dict()["parts"]} == ALL_PARTS


def test_the_thresholds_are_the_documented_ones():
    """docs/reference/gait.md states them; a change here is a change of the criterion and of that page."""
    assert (gaits.SWING_RAD, gaits.CYCLE_RATE_HZ, gaits.CYCLING_LEGS) == (0.2, 0.25, 3)
    assert (gaits.CLEARANCE_M, gaits.STEP_SHARE, gaits.SLIP_SHARE) == (0.02, 0.5, 0.25)
    assert (gaits.PACE_STEPS, gaits.PACE_M, gaits.TILT_DEG, gaits.AIRBORNE_SHARE) == (1000, 1.0, 45.0, 0.05)
    assert gaits.WINDOW == (1000, 5000) and gaits.LONG_STEPS == 5000


@pytest.fixture(scope="module")
def simulated():
    from sandbox.sim.rollout import rollout

    return {gait: measure_gait(rollout(gait, steps=5000).trajectory) for gait in ("sine", "zero", "off")}


def test_the_sine_trots_legs_all_cycle_at_its_frequency(simulated):
    """The built-in trot drives every joint at SINE_FREQUENCY through most of its range: whatever
    the contact model, each leg cycles at that frequency."""
    from sandbox.sim.control import SINE_FREQUENCY

    gait = simulated["sine"]
    assert all(leg.cycling for leg in gait.legs)
    for leg in gait.legs:
        assert leg.stride_frequency == pytest.approx(SINE_FREQUENCY, rel=0.03)
        assert max(leg.span) > 2 * gaits.SWING_RAD
    assert parts_of(gait)["legs_cycle"].passed


def test_standing_and_motors_off_have_no_cycling_leg_and_do_not_walk(simulated):
    for name in ("zero", "off"):
        gait = simulated[name]
        assert not any(leg.cycling for leg in gait.legs), name
        result = parts_of(gait)
        assert not result["legs_cycle"].passed and not result["feet_step"].passed and not result["pace"].passed
        assert not judge(gait).walks
    standing = parts_of(simulated["zero"])  # held up by its motors: feet down, torso level and clear
    assert all(leg.duty_factor == 1.0 for leg in simulated["zero"].legs)
    assert standing["upright"].passed and standing["torso_clear"].passed and standing["grounded"].passed


def parts_of(gait) -> dict:
    return {part.name: part for part in judge(gait).parts}


def test_the_batched_re_simulation_measures_each_genome_as_its_own_rollout_does(monkeypatch):
    from sandbox.files import to_json
    from sandbox.genome import Genomes, load_genome
    from sandbox.sim.rollout import rollout

    champion = load_genome("assets/champion.npz")
    genomes = Genomes.concatenate([champion, Genomes.random(np.random.default_rng(5), 3)])
    w_ih = genomes.w_ih.copy()
    w_ih[2, 0, 0] = np.nan
    genomes = genomes.replace(w_ih=w_ih)
    monkeypatch.setattr(gaits, "GAIT_BATCH", 2)  # the three finite genomes in batches of two and one
    batch = gaits.measure_gaits(genomes, threads=2)
    assert batch[2] is None and not judge(batch[2]).walks and batch[1] is not None and batch[3] is not None
    alone = measure_gait(rollout(champion, steps=5000).trajectory)
    assert to_json(batch[0].to_dict()) == to_json(alone.to_dict())  # bit for bit (repr of every float)
