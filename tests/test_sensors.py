"""The network's inputs at the sensor level: foot k's ground contact reaches input 9 + k (w_ih row
8 + k; rows 0..7 are the joint angles, row 12 the bias), for each of the four legs.

The creature is tilted so that one foot is lower than the others and lowered until that foot alone
touches. Which foot is lowest is read from the recorded body positions, independently of the touch
sensors. A one-unit network listens to a single touch row and drives every motor to +v_max when it
reads contact and to -v_max otherwise.
"""

import numpy as np
import pytest

from sandbox.sim.config import SimConfig
from sandbox.genome import INPUT_COUNT, OUTPUT_COUNT, Genomes
from sandbox.sim.morphology import BODY_NAMES, LEG_NAMES

HEIGHTS = np.linspace(-1.0, 1.5, 26)  # [m] added to the standing torso height
TILT = 0.35  # [rad] about a horizontal diagonal, lowering one foot


def listening_to(rows: list[int]) -> Genomes:
    """One genome per entry: one hidden unit that is on only while input `row` reads 1."""
    n = len(rows)
    w_ih = np.zeros((n, INPUT_COUNT, 1))
    w_ih[np.arange(n), rows, 0] = 30.0
    w_ih[:, INPUT_COUNT - 1, 0] = -15.0  # the bias input
    w_ho = np.zeros((n, 2, OUTPUT_COUNT))
    w_ho[:, 0] = 30.0
    w_ho[:, 1] = -15.0  # the output bias
    return Genomes(w_ih, w_ho, np.ones((n, 1)))


def tilted_first_step(axis_xy: tuple[float, float]):
    """Touch record, lower-limb heights and motor targets of the first control step, for every
    (height, listened touch row) pair; rows 8..11 listened to in turn."""
    from sandbox.sim.simulator import Controller, Simulator

    pairs = [(h, m) for h in HEIGHTS for m in range(4)]
    simulator = Simulator(SimConfig(), world_count=len(pairs), steps=1, record=True)
    axis = np.array([*axis_xy, 0.0]) / np.hypot(*axis_xy)
    quat = np.r_[axis * np.sin(TILT / 2), np.cos(TILT / 2)]  # (x, y, z, w)
    standing = simulator.morphology.body_com[0]
    simulator.reset(base_pos=[standing + [0.0, 0.0, h] for h, _ in pairs], base_rot=np.tile(quat, (len(pairs), 1)))
    simulator.simulate(simulator.upload(Controller.network(listening_to([8 + m for _, m in pairs]))))
    record = simulator.records()
    lower = [BODY_NAMES.index(f"{leg}_lower") for leg in LEG_NAMES]
    return (pairs, record["touch"][:, 0], record["body_pos"][:, 0][:, lower, 2], record["motor_u"][:, 0],
            np.array(simulator.model.motor_v_max, dtype=np.float64))


# a tilt about the diagonal (x, y) lowers the foot on its right-hand side: each foot once
TILTS = [((-1.0, 1.0), "FL"), ((1.0, 1.0), "FR"), ((-1.0, -1.0), "BL"), ((1.0, -1.0), "BR")]


@pytest.mark.parametrize("axis_xy, foot", TILTS, ids=[foot for _, foot in TILTS])
def test_foot_k_contact_reaches_input_9_plus_k_and_no_other(axis_xy, foot):
    pairs, touch, lower_z, motor_u, v_max = tilted_first_step(axis_xy)
    alone = np.flatnonzero(touch.sum(axis=1) == 1)
    assert len(alone) >= 4, "no height at which one foot alone touches"
    feet = set()
    for w in alone:
        k = int(np.argmax(touch[w]))
        assert k == int(np.argmin(lower_z[w])), "the touching foot is the lowest one"
        feet.add(k)
        listened = pairs[w][1]
        # the unit hears contact only through row 8 + k: every motor at +v_max then, else -v_max
        expected = v_max if listened == k else -v_max
        np.testing.assert_allclose(motor_u[w], expected, rtol=1e-4, err_msg=f"foot {k}, row {8 + listened}")
    assert feet == {LEG_NAMES.index(foot)}
    lifted = np.flatnonzero(touch.sum(axis=1) == 0)
    assert len(lifted) and np.allclose(motor_u[lifted], -v_max, rtol=1e-4)  # no contact, no input
