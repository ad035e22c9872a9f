"""The operational-dynamics analysis: limb correlations and touch-downs."""

import numpy as np

from sandbox.studies.analysis import LIMB_NAMES, coordination, limb_correlations, strong_pairs, touchdowns
from sandbox.sim.rollout import rollout
from sandbox.sim.trajectory import Trajectory


def synthetic(joint_angle: np.ndarray, touch: np.ndarray) -> Trajectory:
    T = len(joint_angle)
    return Trajectory(t=np.arange(T) / 60.0, torso_pos=np.zeros((T, 3)), body_pos=np.zeros((T, 9, 3)),
                      body_quat=np.tile([0.0, 0.0, 0.0, 1.0], (T, 9, 1)), joint_angle=joint_angle, touch=touch)


def test_correlations_of_known_signals_and_a_still_limb():
    t = np.linspace(0.0, 10.0, 601)
    s, c = np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)
    angles = np.stack([s, -s, 2 * s + 0.1, c, s, np.zeros_like(t), 0.5 * c, -c], axis=1)
    C = limb_correlations(synthetic(angles, np.zeros((601, 4))))
    assert np.isclose(C[0, 1], -1.0) and np.isclose(C[0, 2], 1.0) and abs(C[0, 3]) < 0.02
    assert np.all(np.isnan(C[5])) and np.all(np.isnan(C[:, 5]))  # LBL never moves
    pairs = strong_pairs(C)
    names = {p["limbs"] for p in pairs}
    assert ("UFL", "LFL") in names and ("UFL", "UFR") in names and ("UFL", "LFR") not in names
    assert all(p["r"] > 0.7 or p["r"] < -0.8 for p in pairs)
    assert len(LIMB_NAMES) == 8


def test_touchdowns_count_landings_not_samples():
    touch = np.zeros((10, 4))
    touch[2:5, 0] = 1  # one landing of three samples
    touch[1, 1] = touch[3, 1] = touch[5:, 1] = 1  # three landings
    assert touchdowns(synthetic(np.zeros((10, 8)), touch)) == {"FL": 1, "FR": 3, "BL": 0, "BR": 0}


def test_the_sine_trot_pairs_its_diagonal_legs():
    report = coordination(rollout("sine", steps=600).trajectory, start=120)
    C = report["correlations"]
    # The hips spend time at their limits; the knees show the trot's diagonal pairing.
    assert C[1, 7] > 0.7 and C[3, 5] > 0.7  # LFL with LBR, LFR with LBL
    assert C[1, 3] < -0.7  # LFL and LFR in antiphase
    assert report["strong_positive"] >= 1 and sum(report["touchdowns"].values()) > 0
