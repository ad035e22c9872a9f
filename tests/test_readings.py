"""The readings the paper leaves open (SimConfig touch, hidden_activation, angle_encoding,
joint_orientation, sensor_delay, clock_frequency; a genome's direct input-to-output weights): each
changes only what it names, and each reads what it says.

Sensor values are read back through the motors: a probe genome has no hidden unit and one direct
weight g from sensor i to output o, so u_o = v_max (2 logistic(g s_i) - 1) and s_i = logit((u_o /
v_max + 1) / 2) / g, recorded at every control step.
"""

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.evolution.methods import pde
from sandbox.genome import OUTPUT_COUNT, SENSOR_COUNT, Genomes, Scores, load_genome, save_genome
from sandbox.grad import tape
from sandbox.sim.config import ORIGINAL_READINGS, SimConfig
from sandbox.sim.rollout import evaluate_genomes
from sandbox.sim.simulator import Controller, Simulator

STEPS = 120
READINGS = [dict(touch="force"), dict(hidden_activation="tanh"), dict(angle_encoding="unit"),
            dict(joint_orientation="front_back"), dict(joint_orientation="left_right"), dict(joint_orientation="both"),
            dict(sensor_delay=5)]


def probe(links: dict[int, int], gain: float, bias: np.ndarray | None = None) -> Genomes:
    """One genome, no hidden unit on: output o = v_max (2 logistic(gain s_i + bias_o) - 1) for i -> o in `links`."""
    w_io = np.zeros((1, SENSOR_COUNT, OUTPUT_COUNT))
    for i, o in links.items():
        w_io[0, i, o] = gain
    w_ho = np.zeros((1, 2, OUTPUT_COUNT))
    if bias is not None:
        w_ho[0, 1] = bias
    return Genomes(np.zeros((1, 13, 1)), w_ho, np.zeros((1, 1)), w_io=w_io)


def read_back(motor_u: np.ndarray, v_max: np.ndarray, gain: float, bias=0.0) -> np.ndarray:
    y = (motor_u / v_max + 1.0) / 2.0
    return (np.log(y / (1.0 - y)) - bias) / gain


def run(sim: SimConfig, genomes: Genomes, steps: int, joint_q=None):
    simulator = Simulator(sim, len(genomes), steps, record=True)
    simulator.reset(joint_q=joint_q)
    simulator.simulate(simulator.upload(Controller.network(genomes)))
    return simulator.records(), np.array(simulator.model.motor_v_max, dtype=np.float64)


def test_defaults_are_the_chosen_readings_and_the_original_ones_one_setting_away():
    sim = SimConfig()
    assert (sim.touch, sim.hidden_activation, sim.angle_encoding, sim.joint_orientation, sim.sensor_delay,
            sim.clock_frequency) == ("force", "tanh", "raw", "paper", 0, 0.0)
    original = sim.replace(**dict(ORIGINAL_READINGS))
    assert (original.touch, original.hidden_activation) == ("contact", "logistic")
    assert Genomes.random(np.random.default_rng(0), 3).extras() == {}


@pytest.mark.parametrize("reading", READINGS, ids=lambda r: "-".join(f"{k}={v}" for k, v in r.items()))
def test_each_reading_changes_the_distance_of_random_genomes(reading):
    genomes = Genomes.random(np.random.default_rng(3), 4)
    original = SimConfig().replace(**dict(ORIGINAL_READINGS))  # each reading is a change from the original
    base = evaluate_genomes(genomes, steps=STEPS, sim=original).distance
    switched = evaluate_genomes(genomes, steps=STEPS, sim=original.replace(**reading)).distance
    assert not np.array_equal(base, switched)


def test_zero_direct_weights_give_the_layered_network_bit_for_bit():
    """The extended kernel path with nothing switched on computes the original sums in the original order."""
    genomes = Genomes.random(np.random.default_rng(4), 4)
    zero = Genomes(genomes.w_ih, genomes.w_ho, genomes.rho, w_io=np.zeros((4, SENSOR_COUNT, OUTPUT_COUNT)))
    assert np.array_equal(evaluate_genomes(zero, steps=STEPS).distance, evaluate_genomes(genomes, steps=STEPS).distance)


def test_direct_weights_change_the_distance_and_are_drawn_after_the_papers_arrays():
    layered = Genomes.random(np.random.default_rng(5), 4)
    direct = Genomes.random(np.random.default_rng(5), 4, connectivity="direct")
    assert np.array_equal(direct.w_ih, layered.w_ih) and np.array_equal(direct.rho, layered.rho)
    assert direct.w_io.shape == (4, SENSOR_COUNT, OUTPUT_COUNT)
    assert not np.array_equal(evaluate_genomes(direct, steps=STEPS).distance,
                              evaluate_genomes(layered, steps=STEPS).distance)


def test_force_touch_reads_a_quarter_of_the_weight_per_foot_standing_still():
    """Touch l drives hip l, which then presses (0.75 N m at gain 0.01) into its upper limit 0, where it stands."""
    gain = 0.01
    record, v_max = run(SimConfig(touch="force"), probe({8 + l: 2 * l for l in range(4)}, gain), 300)
    touch = read_back(record["motor_u"][0, -50:, 0::2], v_max[0::2], gain)
    assert np.allclose(touch, 1.0, atol=0.03), touch.mean(axis=0)
    assert np.all(record["touch"][0, -50:] == 1.0)  # the recorded touch stays the binary contact


def test_touch_of_a_disabled_leg_reads_zero():
    gain = 0.01
    record, v_max = run(SimConfig(touch="force", disabled_legs=("FR",)), probe({8 + l: 2 * l for l in range(4)}, gain), 30)
    touch = read_back(record["motor_u"][0, 10:, 0::2], v_max[0::2], gain)  # the start pose rests on z = 0: no load yet
    assert np.all(touch[:, 1] == 0.0) and np.all(touch[:, [0, 2, 3]] > 0.5)


@pytest.mark.parametrize("orientation", ["paper", "front_back"])
def test_unit_angle_encoding_maps_the_range_ends_to_minus_one_and_one(orientation):
    sim = SimConfig(angle_encoding="unit", joint_orientation=orientation)
    simulator = Simulator(sim, 2, 1)
    lower, upper = np.array(simulator.model.joint_lower), np.array(simulator.model.joint_upper)
    record, v_max = run(sim, probe({j: j for j in range(8)}, 1.0)[[0, 0]], 1, joint_q=np.stack([lower, upper]))
    angles = read_back(record["motor_u"][:, 0], v_max, 1.0)
    assert np.allclose(angles, [[-1.0] * 8, [1.0] * 8], atol=1e-4)


def test_sensor_delay_feeds_the_network_the_reading_of_k_steps_before():
    k, gain = 4, -2.0
    bias = np.array([0.8, -0.9, 1.1, -0.7, 0.9, -1.2, 0.6, -1.0])  # joints move to q = bias / 2, with a lag
    record, v_max = run(SimConfig(sensor_delay=k), probe({j: j for j in range(8)}, gain, bias), 60)
    read = read_back(record["motor_u"][0], v_max, gain, bias)  # (60, 8)
    angles = record["joint_angle"][0]  # (61, 8): what the sensors read at each step
    earlier = angles[np.maximum(np.arange(60) - k, 0)]
    assert np.allclose(read, earlier, atol=1e-4)
    assert not np.allclose(read, angles[np.maximum(np.arange(60) - k + 1, 0)], atol=1e-3)  # exactly k, not k - 1


MIRRORS = {  # orientation -> (leg permutation, angle sign, axis that flips)
    "paper": ([1, 0, 3, 2], 1.0, 1),  # left-right mirror: the paper's creature is its own mirror image
    "front_back": ([2, 3, 0, 1], -1.0, 0),  # front-back mirror of a creature whose back legs mirror its front
    "both": ([2, 3, 0, 1], -1.0, 0),
}


@pytest.mark.parametrize("orientation", list(MIRRORS))
def test_mirrored_targets_give_the_mirrored_path(orientation):
    legs, sign, axis = MIRRORS[orientation]
    steps = 25  # later, a friction corner's stick-or-slip decision can go either way on a rounding difference
    t = np.arange(steps)[:, None] / 60.0
    targets = 2.5 * np.sin(2 * np.pi * np.array([0.7, 1.1, 0.9, 1.3, 0.5, 0.8, 1.2, 0.6]) * t + np.arange(8))
    mirrored = sign * targets.reshape(steps, 4, 2)[:, legs].reshape(steps, 8)
    simulator = Simulator(SimConfig(joint_orientation=orientation), 2, steps, record=True)
    torso = simulator.run(Controller.open_loop(np.stack([targets, mirrored]))).record["body_pos"][:, :, 0]
    start = torso[:, :1]
    path, mirror = torso[0] - start[0], torso[1] - start[1]
    mirror[:, axis] *= -1.0
    assert np.abs(path[:, axis]).max() > 0.01  # it moved along the mirrored axis
    assert np.allclose(path, mirror, atol=1e-4)


def test_a_genome_with_direct_weights_saves_loads_and_resimulates_bit_for_bit(tmp_path):
    genomes = Genomes.random(np.random.default_rng(6), 2, connectivity="direct")
    save_genome(tmp_path / "g.npz", genomes, 1)
    loaded = load_genome(tmp_path / "g.npz")
    assert np.array_equal(loaded.w_io, genomes.w_io[[1]])
    assert evaluate_genomes(loaded, steps=STEPS).distance[0] == evaluate_genomes(genomes, steps=STEPS).distance[1]
    np.savez(tmp_path / "old.npz", w_ih=genomes.w_ih[0], w_ho=genomes.w_ho[0], rho=genomes.rho[0])
    assert load_genome(tmp_path / "old.npz").extras() == {}  # a file of the paper's three arrays


def test_pde_with_direct_connections_keeps_w_io_through_tell_and_crosses_it_with_its_output_unit():
    config = pde.PDEConfig(population=8, crossover=0.5, mutation=0.0, connectivity="direct")
    rng = np.random.default_rng(1)
    state = pde.init(config)
    for _ in range(3):
        X = pde.ask(rng, state)
        assert X.w_io is not None
        if state.X is not None:
            alpha_1 = state.X[np.searchsorted(state.ids, X.parent_ids[:, 0])]
            kept_ho = (X.w_ho == alpha_1.w_ho).all(axis=1)  # (n, 8): output unit o not crossed
            kept_io = (X.w_io == alpha_1.w_io).all(axis=1)
            assert np.array_equal(kept_ho, kept_io) and not kept_io.all()
        state = pde.tell(state, X, Scores(rng.random(len(X)), np.ones(len(X), bool)))
        assert state.X.w_io is not None and len(state.X.w_io) == config.population


def test_tape_gradient_covers_the_direct_weights():
    """Every hidden unit off: the entries checked are the output biases and w_io."""
    genome = tape.small_weights(Genomes.random(np.random.default_rng(7), 1, 3, connectivity="direct"), 0.3)
    genome = genome.replace(rho=np.zeros_like(genome.rho))
    check = tape.check_grad(genome, steps=30, sim=SimConfig(ground=False), entries=10)
    picked = [e for e in check["entries"] if e["name"] == "w_io"]
    assert len(picked) >= 5 and any(abs(e["fd"]) > 1e-4 for e in picked)
    assert check["relative_error"] < 0.05 and check["cosine"] > 0.99


def test_force_touch_gradients_agree_with_central_differences_on_smoothed_contact():
    genome = tape.small_weights(Genomes.random(np.random.default_rng(1), 1, 15), 0.1)
    # 10 steps: the load's feedback makes longer rollouts rough on the differences' scale (30 steps: 0.84)
    check = tape.check_grad(genome, steps=10, sim=SimConfig(touch="force", contact_smoothing=0.01), entries=8)
    assert check["finite"] and check["relative_error"] < 0.1 and check["cosine"] > 0.99


def test_gradients_stay_finite_under_every_reading():
    genome = tape.small_weights(Genomes.random(np.random.default_rng(2), 1, 15, connectivity="direct"), 0.5)
    for reading in READINGS:
        result = tape.distance_grad(genome, steps=20, sim=SimConfig().replace(**reading))
        assert result.finite.all() and "w_io" in result.d_extras, reading


def test_bad_readings_are_usage_errors():
    for changes, message in [(dict(touch="pressure"), "touch must be one of"),
                             (dict(joint_orientation="up"), "joint_orientation must be one of"),
                             (dict(sensor_delay=-1), "sensor_delay must be an integer"),
                             (dict(sensor_delay=1.5), "sensor_delay must be an integer"),
                             (dict(clock_frequency=float("nan")), "clock_frequency must be")]:
        with pytest.raises(UsageError, match=message):
            SimConfig().replace(**changes)
    with pytest.raises(UsageError, match="connectivity must be one of"):
        pde.PDEConfig(connectivity="dense")
    with pytest.raises(UsageError, match="init_scale must be a positive"):
        pde.PDEConfig(init_scale=0.0)


def test_the_clock_drives_the_network_through_its_weights_and_only_when_on():
    clocked = Genomes.random(np.random.default_rng(8), 3, connectivity="direct", clock=True)
    assert clocked.w_ch.shape == (3, 2, 15) and clocked.w_co.shape == (3, 2, OUTPUT_COUNT)
    plain = Genomes(clocked.w_ih, clocked.w_ho, clocked.rho, w_io=clocked.w_io)
    off = evaluate_genomes(clocked, steps=STEPS).distance
    assert np.array_equal(off, evaluate_genomes(plain, steps=STEPS).distance)  # frequency 0: no clock
    on = evaluate_genomes(clocked, steps=STEPS, sim=SimConfig(clock_frequency=1.0)).distance
    assert not np.array_equal(on, off)
    with pytest.raises(UsageError, match="clock weights"):
        evaluate_genomes(plain, steps=STEPS, sim=SimConfig(clock_frequency=1.0))
