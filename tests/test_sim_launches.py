"""Rollouts as sequences of bounded launches: bitwise one launch, and stoppable between launches."""

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
import warp as wp

from sandbox.sim.config import SimConfig
from sandbox.genome import Genomes
from sandbox.sim.simulator import Controller, RolloutCancelled, Simulator, _run_in_threads

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fitness_run(genomes: Genomes, steps: int, steps_per_launch=None, threads: int = 1):
    sim = Simulator(SimConfig(), world_count=len(genomes), steps=steps, record=True, steps_per_launch=steps_per_launch)
    batch = sim.run(Controller.network(genomes), threads=threads)
    return batch, sim.get_state()


def test_a_rollout_split_into_launches_is_bitwise_one_launch_in_every_thread():
    genomes = Genomes.random(np.random.default_rng(3), 5)
    steps = 47
    whole, whole_state = fitness_run(genomes, steps)  # 20000 creature-steps per launch: one launch
    for steps_per_launch, threads in ((1, 1), (7, 1), (10, 2)):
        split, split_state = fitness_run(genomes, steps, steps_per_launch, threads)
        assert np.array_equal(split.distance, whole.distance)
        assert np.array_equal(split.valid, whole.valid)
        for key in ("body_pos", "body_quat", "joint_angle", "touch", "motor_u"):
            assert np.array_equal(split.record[key], whole.record[key]), key
        for name, value in whole_state.items():
            assert np.array_equal(split_state[name], value), name
    assert np.all(whole.distance > 0)


def taped_gradient(genomes: Genomes, steps: int, steps_per_launch=None):
    sim = Simulator(SimConfig(), world_count=len(genomes), steps=steps, differentiable=True,
                    steps_per_launch=steps_per_launch)
    device = sim.upload(Controller.network(genomes), requires_grad=True)
    tape = wp.Tape()
    with tape:
        sim.simulate(device)
    tape.backward(grads={sim.distance: wp.ones(len(genomes), dtype=float)})
    return sim.distance.numpy(), device.w_ih.grad.numpy(), device.w_ho.grad.numpy()


def test_a_taped_rollout_split_into_launches_has_bitwise_the_same_distance_and_gradient():
    genomes = Genomes.random(np.random.default_rng(4), 2)
    whole = taped_gradient(genomes, 30)
    split = taped_gradient(genomes, 30, steps_per_launch=4)
    for a, b in zip(whole, split):
        assert np.array_equal(a, b)
    assert np.any(whole[1] != 0) and np.all(np.isfinite(whole[1]))


class CancelAfter:
    """An event that reads as set from its (checks + 1)-th check on: a cancel at a known launch."""

    def __init__(self, checks: int):
        self.checks, self.calls = checks, 0

    def is_set(self) -> bool:
        self.calls += 1
        return self.calls > self.checks


def test_cancel_stops_between_launches_leaving_the_state_of_the_steps_done():
    genomes = Genomes.random(np.random.default_rng(5), 3)
    sim = Simulator(SimConfig(), world_count=3, steps=50, steps_per_launch=5)
    sim.reset()
    with pytest.raises(RolloutCancelled):
        sim.simulate(sim.upload(Controller.network(genomes)), cancel=CancelAfter(3))
    done = Simulator(SimConfig(), world_count=3, steps=15)  # three launches of five steps
    done.run(Controller.network(genomes))
    for name, value in done.get_state().items():
        assert np.array_equal(sim.get_state(done.final_slot)[name], value), name


def test_cancel_stops_every_thread_of_a_batch():
    genomes = Genomes.random(np.random.default_rng(6), 4)
    sim = Simulator(SimConfig(), world_count=4, steps=40, steps_per_launch=2)
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(RolloutCancelled):
        sim.run(Controller.network(genomes), threads=2, cancel=cancel)
    assert not np.any(sim.motor_u.numpy())  # not one control step was run


def test_a_failing_thread_stops_the_others_and_its_error_reaches_the_caller():
    stop = threading.Event()
    finished = []

    def fail():
        raise ValueError("boom")

    def wait_for_stop():
        finished.append(stop.wait(timeout=30))
        raise RolloutCancelled()

    with pytest.raises(ValueError, match="boom"):
        _run_in_threads([wait_for_stop, fail], stop)
    assert finished == [True]


# Kernels load before "ready", so SIGINT arrives during the batch; uninterrupted, either batch
# (6.4 million creature-steps, twice: warm-up and one timed run) takes minutes.
INTERRUPTIBLE = """
import sys
from sandbox.cli import main
from sandbox.sim.rollout import rollout
rollout("sine", steps=2, record=False)
print("ready", flush=True)
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow
@pytest.mark.parametrize("threads", [1, 2])
def test_ctrl_c_stops_a_long_batch_within_seconds_with_status_130_and_no_traceback(threads):
    command = [sys.executable, "-c", INTERRUPTIBLE, "bench", "--population", "64", "--steps", "100000",
               "--threads", str(threads), "--repeats", "1"]
    process = subprocess.Popen(command, cwd=ROOT, env={**os.environ, "PYTHONPATH": ROOT},
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert process.stdout.readline().strip() == "ready"
        time.sleep(2.0)  # well inside the first launches of the batch
        assert process.poll() is None
        process.send_signal(signal.SIGINT)
        sent = time.monotonic()
        _, stderr = process.communicate(timeout=30)
        waited = time.monotonic() - sent
    finally:
        process.kill()
        process.wait()
    assert process.returncode == 130
    assert "Traceback" not in stderr
    assert stderr.strip().splitlines()[-1] == "sandbox: interrupted"
    assert waited < 10.0, f"took {waited:.1f} s to stop"
