"""The clock's path through the network, in both engines: each clock input has the frequency set
(sin and cos of 2 pi f t at the control step's start), reaches the hidden units through its own row
of w_ch and the outputs through its own row of w_co, and the two engines give the same targets.

Genomes that listen to the clock alone (every sensor weight and bias zero) make the motor targets
a function of time only, so each output's pre-activation can be read back from the targets,
x = logit((u / v_max + 1) / 2), and compared with the clock it should carry. Nothing here depends
on the physics: the targets are the network's, whatever the creature does.
"""

import numpy as np
import pytest

from sandbox.genome import INPUT_COUNT, OUTPUT_COUNT, SENSOR_COUNT, Genomes
from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig

FREQUENCY = 0.7  # [Hz] not 1, so a phase of 2 pi t or pi f t is told apart from 2 pi f t
STEPS = 90  # 1.5 s: more than a period
HIDDEN = 2
SIN, COS = 0, 1  # the clock's rows in w_ch and w_co


def clock_genomes() -> Genomes:
    """Genome 0: no hidden unit; sin -> output 0 and cos -> output 1 through w_co.
    Genome 1: hidden unit 0 hears sin, unit 1 cos (w_ch), and drive outputs 2 and 3 (w_ho)."""
    w_ih = np.zeros((2, INPUT_COUNT, HIDDEN))
    w_ho = np.zeros((2, HIDDEN + 1, OUTPUT_COUNT))
    rho = np.array([[0, 0], [1, 1]])
    w_io = np.zeros((2, SENSOR_COUNT, OUTPUT_COUNT))
    w_ch = np.zeros((2, 2, HIDDEN))
    w_co = np.zeros((2, 2, OUTPUT_COUNT))
    w_co[0, SIN, 0] = 1.0
    w_co[0, COS, 1] = 1.0
    w_ch[1, SIN, 0] = 1.0
    w_ch[1, COS, 1] = 1.0
    w_ho[1, 0, 2] = 1.0
    w_ho[1, 1, 3] = 1.0
    return Genomes(w_ih, w_ho, rho, w_io=w_io, w_ch=w_ch, w_co=w_co)


def expected_pre_activations(times: np.ndarray, activation) -> np.ndarray:
    """(2, T, 8): each genome's output pre-activations at `times` [s]."""
    phase = 2.0 * np.pi * FREQUENCY * times
    x = np.zeros((2, len(times), OUTPUT_COUNT))
    x[0, :, 0], x[0, :, 1] = np.sin(phase), np.cos(phase)
    x[1, :, 2], x[1, :, 3] = activation(np.sin(phase)), activation(np.cos(phase))
    return x


def pre_activations(u: np.ndarray, v_max: np.ndarray) -> np.ndarray:
    p = (np.asarray(u, np.float64) / v_max + 1.0) / 2.0
    return np.log(p / (1.0 - p))


@pytest.fixture(scope="module")
def sandbox_targets():
    """The simulator's targets (2, T, 8) of both genomes under the clock, and its v_max."""
    from sandbox.sim.simulator import Controller, Simulator

    sim = SimConfig(clock_frequency=FREQUENCY)
    simulator = Simulator(sim, world_count=2, steps=STEPS, record=True)
    batch = simulator.run(Controller.network(clock_genomes()))
    return batch.record["motor_u"], np.array(simulator.model.motor_v_max, dtype=np.float64), sim


def test_the_sandboxs_clock_has_the_set_frequency_and_each_input_its_own_row(sandbox_targets):
    """sin reaches output 0 and hidden unit 0 only, cos output 1 and hidden unit 1 only, both at f."""
    motor_u, v_max, sim = sandbox_targets
    times = np.arange(STEPS) * sim.control_dt
    x = pre_activations(motor_u, v_max)
    np.testing.assert_allclose(x, expected_pre_activations(times, np.tanh), rtol=0, atol=2e-4)


def test_the_sandboxs_clock_is_off_at_frequency_zero():
    """At frequency 0 a clock genome's outputs are its biases (zero here): u = 0 at every step."""
    from sandbox.sim.simulator import Controller, Simulator

    simulator = Simulator(SimConfig(), world_count=2, steps=5, record=True)
    batch = simulator.run(Controller.network(clock_genomes()))
    np.testing.assert_array_equal(batch.record["motor_u"], 0.0)


@pytest.mark.parametrize("activation", ["tanh", "logistic"])
def test_mujocos_network_has_the_same_clock_rows_and_frequency(activation):
    sim = SimConfig(clock_frequency=FREQUENCY, hidden_activation=activation)
    v_max = mujoco_engine.build_world(sim).v_max
    genomes = clock_genomes()
    times = np.arange(STEPS) * sim.control_dt
    squash = np.tanh if activation == "tanh" else mujoco_engine.logistic
    for k in range(2):
        u = np.array([mujoco_engine.network(genomes[k], sim, v_max, np.zeros(SENSOR_COUNT), t) for t in times])
        np.testing.assert_allclose(pre_activations(u, v_max), expected_pre_activations(times, squash)[k],
                                   rtol=0, atol=1e-9)


def test_both_engines_give_the_same_targets_from_the_clock(sandbox_targets):
    motor_u, v_max, sim = sandbox_targets
    world = mujoco_engine.build_world(sim)
    np.testing.assert_allclose(world.v_max, v_max, rtol=1e-6)
    genomes = clock_genomes()
    for k in range(2):
        u = [mujoco_engine.network(genomes[k], sim, world.v_max, np.zeros(SENSOR_COUNT), t * sim.control_dt)
             for t in range(STEPS)]
        np.testing.assert_allclose(u, motor_u[k], rtol=0, atol=1e-4)


def test_both_engines_give_the_same_targets_from_the_same_random_readings():
    """Random sensors, random weights of every kind (w_ih, w_ho, w_io, w_ch, w_co): the simulator's
    float32 network and MuJoCo's float64 one agree, which fixes which weight row each input uses
    in one engine once the other is right (the tests above fix the clock's)."""
    from sandbox.sim.simulator import Controller, Simulator

    rng = np.random.default_rng(26)
    genomes = Genomes.random(rng, 3, connectivity="direct", clock=True)
    sim = SimConfig(clock_frequency=FREQUENCY, touch="contact", hidden_activation="tanh")
    simulator = Simulator(sim, world_count=3, steps=4, record=True)
    batch = simulator.run(Controller.network(genomes))
    rec = batch.record
    world = mujoco_engine.build_world(sim)
    for k in range(3):
        for t in range(4):  # the recorded readings are the sensors the network read (binary touch)
            s = np.concatenate([rec["joint_angle"][k, t], rec["touch"][k, t]])
            u = mujoco_engine.network(genomes[k], sim, world.v_max, s, t * sim.control_dt)
            np.testing.assert_allclose(u, rec["motor_u"][k, t], rtol=0, atol=2e-4)
