"""Batching, determinism, robustness and gradients of the simulator."""

import numpy as np
import pytest
import warp as wp

from sandbox.sim.config import SimConfig
from sandbox.genome import Genomes
from sandbox.sim.simulator import Controller, Simulator


def run_records(genomes: Genomes, steps: int, threads: int = 1) -> dict:
    sim = Simulator(SimConfig(), world_count=len(genomes), steps=steps, record=True)
    batch = sim.run(Controller.network(genomes), threads=threads)
    return {"distance": batch.distance, "valid": batch.valid, **batch.record}


def test_same_creature_is_bitwise_identical_alone_in_a_batch_and_across_threads():
    genomes = Genomes.random(np.random.default_rng(7), 64)
    steps = 120
    batch = run_records(genomes, steps)
    batch_two_threads = run_records(genomes, steps, threads=2)
    for key in ("distance", "body_pos", "body_quat", "joint_angle", "touch"):
        assert np.array_equal(batch[key], batch_two_threads[key])
    for index in (0, 37, 63):
        alone = run_records(genomes[index], steps)
        for key in ("body_pos", "body_quat", "joint_angle", "touch", "motor_u"):
            assert np.array_equal(alone[key][0], batch[key][index]), key
        assert alone["distance"][0] == batch["distance"][index]
    assert np.array_equal(run_records(genomes[:5], steps)["body_pos"], batch["body_pos"][:5])


@pytest.mark.slow
def test_random_motor_sequences_stay_finite_and_absurd_states_are_flagged():
    rng = np.random.default_rng(0)
    count, steps = 1000, 500
    targets = rng.uniform(-3.0, 3.0, size=(count, steps, 8)).astype(np.float32)
    targets[3, 100:, 0] = np.nan  # non-finite targets are clamped into range
    targets[4, 50:, :] = np.inf
    sim = Simulator(SimConfig(), world_count=count, steps=steps)
    velocity = np.zeros((count, 6))
    velocity[1, 3] = 1.0e5  # an absurd start: 100 km/s
    joint_q = np.zeros((count, 8))
    joint_q[2, 0] = np.nan  # a non-finite start
    sim.reset(base_velocity=velocity, joint_q=joint_q)
    sim.simulate(sim.upload(Controller.open_loop(targets)), threads=2)
    batch = sim.result()
    assert not batch.valid[1] and batch.distance[1] == 0.0
    assert not batch.valid[2] and batch.distance[2] == 0.0
    assert batch.valid[3] and batch.valid[4]
    ok = batch.valid
    state = sim.get_state()
    for name in ("base_pos", "base_rot", "joint_q", "joint_qd", "momentum"):
        assert np.all(np.isfinite(state[name][ok]))
    assert np.all(np.isfinite(batch.distance))
    assert ok.sum() >= 0.99 * count  # random flailing is not absurd
    # The flagged worlds did not disturb the others.
    again = Simulator(SimConfig(), world_count=3, steps=steps).run(Controller.open_loop(targets[[0, 3, 4]]))
    assert np.array_equal(again.distance, batch.distance[[0, 3, 4]])


def tape_and_fd(sim: Simulator, make_controller, params: np.ndarray, entries, eps: float, observe=("base_pos", 0)):
    """Tape gradient of one final state component (array name, component) w.r.t. params, and
    central differences of it, for each params index in `entries`."""
    name, component = observe

    def final_value(values, grad=False):
        sim.reset()
        device = sim.upload(make_controller(values), requires_grad=grad)
        tape = wp.Tape()
        with tape:
            sim.simulate(device)
        return float(getattr(sim.state, name).numpy()[0, sim.final_slot, component]), tape, device

    _, tape, device = final_value(params, grad=True)
    array = getattr(sim.state, name)
    seed = np.zeros(array.shape + (array.dtype._length_,), dtype=np.float32)
    seed[0, sim.final_slot, component] = 1.0
    tape.backward(grads={array: wp.array(seed, dtype=array.dtype)})
    pairs = []
    for index in entries:
        plus, minus = params.copy(), params.copy()
        plus[index] += eps
        minus[index] -= eps
        pairs.append(((final_value(plus)[0] - final_value(minus)[0]) / (2 * eps), device, index))
    return pairs


def test_tape_gradient_wrt_motor_targets_matches_finite_differences():
    # Smooth set-up: free flight, mid-range joints, targets that neither saturate nor hit limits.
    steps = 20
    sim = Simulator(SimConfig(ground=False), world_count=1, steps=steps, differentiable=True)
    targets = np.random.default_rng(2).uniform(-0.3, 0.3, size=(1, steps, 8)).astype(np.float32)
    reset = sim.reset
    sim.reset = lambda: reset(joint_q=np.tile([-0.7, 0.7], 4)[None])
    entries = [(0, 0, 0), (0, 3, 1), (0, 9, 4), (0, 15, 6), (0, 18, 7)]
    for fd, device, index in tape_and_fd(sim, Controller.open_loop, targets, entries, eps=1e-2):
        tape = device.targets.grad.numpy()[index[:2]][index[2]]
        assert abs(tape - fd) <= 1e-2 * max(abs(fd), 1e-4), (index, tape, fd)


def test_tape_gradient_wrt_network_weights_matches_finite_differences():
    # A pinned torso with network-driven hanging legs: smooth in the weights.
    steps = 20
    sim = Simulator(SimConfig(fixed_base=True, ground=False), world_count=1, steps=steps, differentiable=True)
    reset = sim.reset
    sim.reset = lambda: reset(joint_q=np.tile([-0.7, 0.7], 4)[None])
    genome = Genomes.random(np.random.default_rng(5), 1)
    genome = genome.replace(w_ho=genome.w_ho * 0.2, rho=np.ones_like(genome.rho))

    def make(w_ho):
        return Controller.network(Genomes(genome.w_ih, w_ho, genome.rho))

    entries = [(0, 15, 0), (0, 15, 4), (0, 2, 0), (0, 7, 4)]
    for component in (0, 4):  # FL_hip and BL_hip angles
        pairs = tape_and_fd(sim, make, genome.w_ho, entries, eps=1e-2, observe=("joint_q", component))
        # 1 % of each difference, or of 1 % of the largest one: an entry that barely couples to
        # this joint (another leg's weight through the pinned torso) is at float32's noise floor
        floor = 1e-2 * max(abs(fd) for fd, _, _ in pairs)
        for fd, device, index in pairs:
            tape = device.w_ho.grad.numpy()[index]
            assert abs(tape - fd) <= 1e-2 * max(abs(fd), floor, 1e-4), (component, index, tape, fd)
        assert max(abs(fd) for fd, _, _ in pairs) > 1e-3  # not a vacuous zero gradient


def test_differentiable_rollout_computes_bitwise_the_fitness_simulation():
    """The tape path keeps every state but runs the same kernel: same distances, bit for bit."""
    genomes = Genomes.random(np.random.default_rng(9), 3)
    steps = 60
    forward = Simulator(SimConfig(), world_count=3, steps=steps).run(Controller.network(genomes))
    tape_sim = Simulator(SimConfig(), world_count=3, steps=steps, differentiable=True)
    tape_sim.reset()
    tape = wp.Tape()
    with tape:
        tape_sim.simulate(tape_sim.upload(Controller.network(genomes), requires_grad=True))
    assert np.array_equal(tape_sim.distance.numpy(), forward.distance.astype(np.float32))
    assert np.all(forward.distance > 0)
