"""`Simulator`: allocate a batch of creatures, run the rollout kernel, read the results.

    sim = Simulator(SimConfig(), world_count=30, steps=500)
    result = sim.run(Controller.network(genomes), threads=2)
    result.distance  # (30,) float, 0 for invalid creatures

A differentiable simulator (`differentiable=True`) keeps every physics state, so `wp.Tape`
gradients of anything computed from the rollout are exact; otherwise two slots ping-pong.

A rollout runs as a sequence of launches of a bounded amount of work, each resuming where the last
one stopped (bitwise the same result as one launch). Between two launches Ctrl-C is honoured, and
so is a `cancel` event: a long batch stops within a fraction of a second, in every thread.
"""

from __future__ import annotations

import dataclasses
import functools
import threading

import numpy as np
import warp as wp

from sandbox.errors import UsageError, check_positive_int
from sandbox.sim.memory import check_fits
from sandbox.sim.config import SimConfig
from sandbox.genome import HIDDEN_MAX, SENSOR_COUNT, acting_weights
from sandbox.sim.morphology import BODY_COUNT, load_morphology
from sandbox.sim.control import CLOCK_INPUTS, ControllerKind, vec12
from sandbox.sim.kernel import horizontal_distance_kernel, rollout_kernel
from sandbox.sim.model import build_model, joint_signs, vec8
from sandbox.sim.state import State

# Creature control steps per launch. A launch cannot be interrupted (Ctrl-C waits until it
# returns), and one creature step (8 substeps) costs about 10 us on this machine's cores, so a
# launch lasts about 0.2 s at most, while the cost of a launch itself (about 0.15 ms: 2000
# one-step launches of 30 worlds against one launch) stays under 0.1 % of it. A launch over
# fewer worlds runs more steps: a 500-step rollout of 30 creatures is still one launch.
LAUNCH_CREATURE_STEPS = 20_000


class RolloutCancelled(Exception):
    """`Simulator.simulate` stopped because its `cancel` event was set."""


@dataclasses.dataclass
class Controller:
    """What drives the motors: a built-in gait, a batch of genomes, or open-loop targets."""

    kind: ControllerKind
    w_ih: np.ndarray | None = None  # (n, 13, 15)
    w_ho: np.ndarray | None = None  # (n, 16, 8)
    rho: np.ndarray | None = None  # (n, 15)
    targets: np.ndarray | None = None  # [rad/s] (n, T, 8)
    w_io: np.ndarray | None = None  # (n, 14, 8) direct sensor (rows 0..11) and clock (12, 13) to output; None: none
    w_ch: np.ndarray | None = None  # (n, 2, 15) clock to hidden, zero for switched-off units; None: none

    @staticmethod
    def zero() -> "Controller":
        return Controller(ControllerKind.ZERO)

    @staticmethod
    def sine() -> "Controller":
        return Controller(ControllerKind.SINE)

    @staticmethod
    def network(genomes) -> "Controller":
        """From a `sandbox.genome.Genomes` batch; fewer than 15 hidden units are padded off."""
        n, _, hidden = genomes.w_ih.shape
        pad = HIDDEN_MAX - hidden
        if pad < 0:
            raise ValueError(f"at most {HIDDEN_MAX} hidden units are supported, got {hidden}")
        acting_ih, acting_ho = acting_weights(genomes)  # switched-off units' weights zeroed; non-finite refused
        w_ih = np.pad(acting_ih, ((0, 0), (0, 0), (0, pad)))
        w_ho = np.concatenate([acting_ho[:, :hidden], np.zeros((n, pad, 8), np.float32), acting_ho[:, hidden:]], axis=1)
        rho = np.pad(genomes.rho.astype(np.float32), ((0, 0), (0, pad)))
        w_io = w_ch = None
        if genomes.w_io is not None or genomes.w_co is not None:
            w_io = np.zeros((n, SENSOR_COUNT + CLOCK_INPUTS, 8), np.float32)
            w_io[:, :SENSOR_COUNT] = 0.0 if genomes.w_io is None else genomes.w_io
            w_io[:, SENSOR_COUNT:] = 0.0 if genomes.w_co is None else genomes.w_co
        if genomes.w_ch is not None:
            w_ch = np.pad(np.where(genomes.rho[:, None, :] != 0, genomes.w_ch, np.float32(0)), ((0, 0), (0, 0), (0, pad)))
        return Controller(ControllerKind.NETWORK, w_ih, w_ho, rho, w_io=w_io, w_ch=w_ch)

    @staticmethod
    def open_loop(targets: np.ndarray) -> "Controller":
        return Controller(ControllerKind.TARGETS, targets=np.asarray(targets, dtype=np.float32))


@dataclasses.dataclass
class RolloutBatch:
    distance: np.ndarray  # [m] (W,) final horizontal distance of the torso from its start
    valid: np.ndarray  # (W,) bool
    final_torso: np.ndarray  # [m] (W, 3)
    record: dict | None  # per-step arrays when recording, see `Simulator.records`


class Simulator:
    def __init__(self, sim: SimConfig | list[SimConfig], world_count: int, steps: int,
                 differentiable: bool = False, record: bool = False, gravity_vectors=None,
                 steps_per_launch: int | None = None, checkpoints=()):
        """`steps_per_launch` (None: LAUNCH_CREATURE_STEPS shared among a launch's worlds) bounds
        the control steps of one kernel launch; it changes no result, only how soon Ctrl-C acts.

        `checkpoints` (control steps in [1, steps]) end a launch there and keep only the torso's
        position and distance at that step (`checkpoint_torso`, `checkpoint_distance`): a long
        episode measured at a few steps without recording every step."""
        world_count, steps = check_positive_int("world_count", world_count), check_positive_int("steps", steps)
        # One SimConfig for every world is replicated only after the memory check: a list of 10^9
        # references alone is 8 GB.
        given = None if isinstance(sim, SimConfig) else _configs(sim, world_count)
        if world_count > 2 or steps > 2:  # not the tiny simulators that the estimate itself measures
            check_fits(simulator_bytes(sim if given is None else given[0], world_count, steps, differentiable, record),
                       f"a simulator of {world_count} worlds and {steps} steps")
        configs = _configs(sim, world_count) if given is None else given
        if steps_per_launch is not None and steps_per_launch < 1:
            raise ValueError(f"steps_per_launch must be at least 1, got {steps_per_launch}")
        self.config = configs[0]
        self.configs = configs
        self.world_count = world_count
        self.steps = steps
        self.differentiable = differentiable
        self.recording = record
        self.steps_per_launch = steps_per_launch
        self.morphology = load_morphology(self.config.mjcf)
        self.model = build_model(configs, self.morphology, gravity_vectors)
        self.slot_count = steps * self.config.substeps + 1 if differentiable else 2
        self.state = State.zeros(world_count, self.slot_count, requires_grad=differentiable)
        self.motor_u = wp.zeros((world_count, max(steps, 1)), dtype=vec8, requires_grad=differentiable)
        self.start = wp.zeros(world_count, dtype=wp.vec3)
        self.distance = wp.zeros(world_count, dtype=float, requires_grad=differentiable)
        rec = (world_count, steps + 1) if record else (1, 1)
        self.rec_body_pos = wp.zeros(rec + (BODY_COUNT,), dtype=wp.vec3)
        self.rec_body_quat = wp.zeros(rec + (BODY_COUNT,), dtype=wp.quat)
        self.rec_joint = wp.zeros(rec, dtype=vec8)
        self.rec_touch = wp.zeros(rec, dtype=wp.vec4)
        self.checkpoints = tuple(sorted({int(c) for c in checkpoints}))
        if any(not 1 <= c <= steps for c in self.checkpoints):
            raise ValueError(f"checkpoints must lie in [1, {steps}], got {checkpoints}")
        self.checkpoint_torso = np.zeros((world_count, len(self.checkpoints), 3))  # [m] (W, K, 3)
        # The same kernel as the final distance, so a checkpoint's distance is bitwise the distance
        # of an episode that ends there.
        self._checkpoint_distance = [wp.zeros(world_count, dtype=float) for _ in self.checkpoints]
        # The sensor delay line: delay + 1 slots reused, or one per step when differentiable (a
        # slot written twice would lose its adjoint). Not part of the physics state: a simulation
        # resumed from `set_state` starts a fresh line (and a fresh clock, counted from step 0).
        # The touch filter keeps its last output there too (at least 2 slots: the previous and this).
        delay, line = self.config.sensor_delay, self.config.sensor_delay > 0 or self.config.touch_filter > 0
        history = (world_count, steps + 1 if differentiable else max(delay + 1, 2)) if line else (1, 1)
        self.sensor_history = wp.zeros(history, dtype=vec12, requires_grad=differentiable and line)
        self.reset()  # run() resets again; this makes a fresh simulator usable by simulate()

    # -- state ---------------------------------------------------------------------------
    def reset(self, base_pos=None, base_rot=None, joint_q=None, base_velocity=None, joint_qd=None) -> None:
        """Put every creature in its start state (the standing pose raised by drop_height).

        Optional arrays override the start per world: base_pos (W, 3), base_rot (W, 4) xyzw,
        joint_q (W, 8), base_velocity (W, 6) as (angular, linear at the torso centre), joint_qd.
        The momentum is computed from the velocities on the host, in float64.
        """
        from sandbox.sim.reference import spatial_momentum  # numpy kinematics, for the start state

        W = self.world_count
        drop = np.array([c.drop_height for c in self.configs])
        p = self.morphology.body_com[0][None].repeat(W, 0) + np.outer(drop, [0.0, 0.0, 1.0])
        p = p if base_pos is None else np.asarray(base_pos, dtype=np.float64)
        r = np.tile([0.0, 0.0, 0.0, 1.0], (W, 1)) if base_rot is None else np.asarray(base_rot, dtype=np.float64)
        fold = np.array([c.start_fold for c in self.configs])[:, None] * np.tile([-1.0, 1.0], 4)[None]
        fold = fold * np.array([joint_signs(c.joint_orientation) for c in self.configs])  # mirrored legs fold mirrored
        q = fold if joint_q is None else np.asarray(joint_q, dtype=np.float64)
        qd = np.zeros((W, 8)) if joint_qd is None else np.asarray(joint_qd, dtype=np.float64)
        vb = np.zeros((W, 6)) if base_velocity is None else np.asarray(base_velocity, dtype=np.float64)
        masses = self.model.body_mass.numpy()
        inertias = self.model.body_inertia.numpy()
        h = np.zeros((W, 6))
        for w in np.flatnonzero(np.any(vb != 0, axis=1) | np.any(qd != 0, axis=1) | ~np.isfinite(q).all(axis=1)):
            h[w] = spatial_momentum(self.morphology, p[w], r[w], q[w], vb[w], qd[w],
                                    masses[w % len(masses)], inertias[w % len(inertias)])
        if self.config.fixed_base:
            h[:] = 0.0
        anchors = np.zeros((W,) + State.FIELDS["anchors"][1] + (3,))
        self.state.assign({"base_pos": p, "base_rot": r, "joint_q": q, "joint_qd": qd, "momentum": h,
                           "anchors": anchors, "alive": np.ones(W, dtype=np.int32)})
        self.start.assign(p.astype(np.float32))

    def get_state(self, slot: int | None = None) -> dict:
        """Host copy of every world's physics state at `slot` (default: after the last step)."""
        return self.state.numpy(self.final_slot if slot is None else slot)

    def set_state(self, state: dict, start: np.ndarray | None = None) -> None:
        """Make `state` (from `get_state`, any simulator with the same worlds) the start state.

        The distance is then measured from `start` (W, 3), by default the torso position given.
        """
        self.state.assign(state)
        self.start.assign(np.asarray(state["base_pos"] if start is None else start, dtype=np.float32))

    # -- running -------------------------------------------------------------------------
    def simulate(self, controller: "_DeviceController", threads: int = 1,
                 cancel: threading.Event | None = None) -> None:
        """Run all control steps for every world, split into `threads` groups of worlds.

        Ctrl-C (KeyboardInterrupt) or setting `cancel` (RolloutCancelled) stops every group after
        its current launch, and the state is left part-way through the episode.
        """
        threads = min(check_positive_int("threads", threads), self.world_count)
        bounds = np.linspace(0, self.world_count, threads + 1).round().astype(int)
        groups = [(lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:]) if hi > lo]
        stop = threading.Event()  # set when one group fails or the main thread is interrupted

        def stopped() -> bool:
            return stop.is_set() or (cancel is not None and cancel.is_set())

        if len(groups) == 1 or self.differentiable:
            self._run_worlds(controller, 0, self.world_count, stopped)
        else:
            # Warp's CPU launches release the GIL, so the groups run on separate cores.
            _run_in_threads([lambda lo=lo, hi=hi: self._run_worlds(controller, lo, hi, stopped)
                             for lo, hi in groups], stop)
        wp.launch(horizontal_distance_kernel, dim=self.world_count,
                  inputs=[self.state.base_pos, self.state.alive, self.start, self.final_slot],
                  outputs=[self.distance])

    def _run_worlds(self, controller: "_DeviceController", lo: int, hi: int, stopped) -> None:
        """All control steps of worlds [lo, hi), as launches of at most `launch_steps` steps."""
        launch_steps = self.steps_per_launch or max(1, LAUNCH_CREATURE_STEPS // (hi - lo))
        state = self.state.worlds(lo, hi)
        control_in = controller.worlds(lo, hi)
        history = self.sensor_history[lo:hi] if self.sensor_history.shape[0] > 1 else self.sensor_history
        records = [self.rec_body_pos, self.rec_body_quat, self.rec_joint, self.rec_touch]
        outputs = [*state.arrays(), state.base_vel, self.motor_u[lo:hi],
                   *(r[lo:hi] if self.recording else r for r in records)]
        bounds = sorted({*range(0, self.steps, launch_steps), *self.checkpoints, self.steps})
        for begin, end in zip(bounds[:-1], bounds[1:]):
            if stopped():
                raise RolloutCancelled("the rollout was cancelled")
            wp.launch(rollout_kernel, dim=hi - lo, outputs=outputs, inputs=[
                self.model, lo, begin, end, self.slot_count, int(controller.kind), int(self.recording), *control_in,
                history])
            if end in self.checkpoints:
                self._keep_checkpoint(state, lo, hi, self.checkpoints.index(end), end)

    def _keep_checkpoint(self, state: State, lo: int, hi: int, k: int, step: int) -> None:
        slot = (step * self.config.substeps) % self.slot_count
        wp.launch(horizontal_distance_kernel, dim=hi - lo, inputs=[state.base_pos, state.alive, self.start[lo:hi], slot],
                  outputs=[self._checkpoint_distance[k][lo:hi]])
        self.checkpoint_torso[lo:hi, k] = self.state.base_pos.numpy()[lo:hi, slot]

    @property
    def checkpoint_distance(self) -> np.ndarray:
        """[m] (W, K) the fitness an episode ending at each checkpoint would have scored."""
        if not self.checkpoints:
            return np.zeros((self.world_count, 0))
        return np.stack([d.numpy().astype(np.float64) for d in self._checkpoint_distance], axis=1)

    @property
    def final_slot(self) -> int:
        return (self.steps * self.config.substeps) % self.slot_count

    def run(self, controller: Controller, threads: int = 1, cancel: threading.Event | None = None) -> RolloutBatch:
        self.reset()
        self.simulate(self.upload(controller), threads, cancel)
        return self.result()

    def upload(self, controller: Controller, requires_grad: bool = False) -> "_DeviceController":
        if controller.kind == ControllerKind.NETWORK and self.config.clock_frequency > 0 and controller.w_ch is None:
            raise UsageError("clock_frequency > 0 needs genomes with clock weights (a method's --clock-inputs on)")
        return _DeviceController(controller, self.world_count, self.steps, requires_grad)

    def result(self) -> RolloutBatch:
        final = self.state.base_pos.numpy()[:, self.final_slot].astype(np.float64)
        valid = self.state.alive.numpy()[:, self.final_slot].astype(bool)
        return RolloutBatch(self.distance.numpy().astype(np.float64), valid, final,
                            self.records() if self.recording else None)

    def records(self) -> dict:
        """Per-control-step arrays, world first: body_pos (W, T+1, 9, 3), body_quat (W, T+1, 9, 4),
        joint_angle (W, T+1, 8), touch (W, T+1, 4), motor_u (W, T, 8), t (T+1,)."""
        return {
            "t": np.arange(self.steps + 1) * self.config.control_dt,
            "body_pos": self.rec_body_pos.numpy().astype(np.float64),
            "body_quat": self.rec_body_quat.numpy().astype(np.float64),
            "joint_angle": self.rec_joint.numpy().astype(np.float64),
            "touch": self.rec_touch.numpy().astype(np.float64),
            "motor_u": self.motor_u.numpy().astype(np.float64),
        }


def _configs(sim, world_count: int) -> list[SimConfig]:
    """One SimConfig per world from `sim` (one for all, or a list of one per world)."""
    if isinstance(sim, SimConfig):
        return [sim] * world_count
    if not isinstance(sim, (list, tuple)) or not all(isinstance(c, SimConfig) for c in sim):
        raise TypeError(f"sim must be a SimConfig or a list of one SimConfig per world, not {type(sim).__name__} "
                        "(a dict of settings: SimConfig(**settings) or SimConfig.from_dict(settings))")
    if len(sim) != world_count:
        raise ValueError(f"sim lists {len(sim)} SimConfigs for {world_count} worlds; give one per world")
    return list(sim)


def _run_in_threads(tasks: list, stop: threading.Event) -> None:
    """Run each task in its own thread and re-raise the first failure.

    Only the main thread receives KeyboardInterrupt, while it waits in join(): it then sets `stop`,
    which every task checks between launches, waits for them (at most one launch each) and
    re-raises. A task that fails sets `stop` too, so the others end early.
    """
    failures = []

    def work(task):
        try:
            task()
        except BaseException as exc:  # handed to the main thread
            failures.append(exc)
            stop.set()

    workers = [threading.Thread(target=work, args=(task,), daemon=True) for task in tasks]
    for worker in workers:
        worker.start()
    try:
        for worker in workers:
            worker.join()
    except KeyboardInterrupt:
        stop.set()
        for worker in workers:
            worker.join()
        raise
    if failures:
        raise next((f for f in failures if not isinstance(f, RolloutCancelled)), failures[0])


class _DeviceController:
    """A Controller's arrays on the Warp device (dummies where the controller needs none)."""

    def __init__(self, controller: Controller, world_count: int, steps: int, requires_grad: bool):
        self.kind = controller.kind
        self.per_world = controller.w_ih is not None
        if self.per_world:
            if len(controller.w_ih) != world_count:
                raise ValueError(f"controller has {len(controller.w_ih)} genomes for {world_count} worlds")
            self.w_ih = wp.array(controller.w_ih, dtype=float, requires_grad=requires_grad)
            self.w_ho = wp.array(controller.w_ho, dtype=float, requires_grad=requires_grad)
            self.rho = wp.array(controller.rho, dtype=float)
        else:
            self.w_ih = wp.zeros((1, 13, HIDDEN_MAX), dtype=float)
            self.w_ho = wp.zeros((1, HIDDEN_MAX + 1, 8), dtype=float)
            self.rho = wp.zeros((1, HIDDEN_MAX), dtype=float)
        self.per_world_targets = controller.targets is not None
        if self.per_world_targets:
            targets = np.asarray(controller.targets, dtype=np.float32)
            if targets.shape != (world_count, steps, 8):
                raise ValueError(f"targets must have shape {(world_count, steps, 8)}, got {targets.shape}")
            self.targets = wp.array(targets, dtype=vec8, requires_grad=requires_grad)
        else:
            self.targets = wp.zeros((1, 1), dtype=vec8)
        # Optional weights; a one-row placeholder tells the kernel the genomes have none.
        self.w_io = _optional(controller.w_io, (1, 1, 8), requires_grad)
        self.w_ch = _optional(controller.w_ch, (1, 1, HIDDEN_MAX), requires_grad)

    def worlds(self, lo: int, hi: int) -> list:
        """The kernel's control inputs for worlds [lo, hi): w_ih, w_ho, rho, targets, w_io, w_ch."""
        network = [self.w_ih, self.w_ho, self.rho]
        return ([a[lo:hi] for a in network] if self.per_world else network) + [
            self.targets[lo:hi] if self.per_world_targets else self.targets] + [
            a[lo:hi] if a.shape[1] > 1 else a for a in (self.w_io, self.w_ch)]


def _optional(values: np.ndarray | None, placeholder: tuple, requires_grad: bool) -> wp.array:
    if values is None:
        return wp.zeros(placeholder, dtype=float)
    return wp.array(np.asarray(values, np.float32), dtype=float, requires_grad=requires_grad)


# -- the simulator's footprint, measured from the simulator itself: the arrays of three tiny
# simulators give the bytes shared, per world and per world and step (the differentiable simulator
# keeps every substep's state and its adjoint, about 15 MB per 1000 steps of one creature), so the
# estimate follows any change to the state it keeps

def _array_bytes(simulator) -> int:
    total = 0
    values = list(vars(simulator).values())
    state = getattr(simulator, "state", None)
    if state is not None:  # the physics state's arrays live in sandbox.sim.state.State
        values += list(vars(state).values())
    for value in values:
        if isinstance(value, wp.array):
            total += value.capacity + (value.grad.capacity if value.grad is not None else 0)
    return total


@functools.lru_cache(maxsize=None)
def _footprint(sim, differentiable: bool, record: bool) -> tuple[int, int, int]:
    """(bytes shared by all worlds, per world, per world and control step) of a simulator's arrays,
    from three tiny simulators: one world of one step, one of two steps, two worlds of one step."""
    def size(worlds, steps):
        return _array_bytes(Simulator(sim, worlds, steps, differentiable=differentiable, record=record))

    one, longer, wider = size(1, 1), size(1, 2), size(2, 1)
    per_step, per_world = longer - one, wider - one
    return one - per_world, per_world - per_step, per_step


def simulator_bytes(sim, world_count: int, steps: int, differentiable: bool = False, record: bool = False) -> int:
    """Bytes of the arrays of `Simulator(sim, world_count, steps, differentiable, record)`."""
    shared, per_world, per_step = _footprint(sim, differentiable, record)
    return shared + world_count * (per_world + steps * per_step)
