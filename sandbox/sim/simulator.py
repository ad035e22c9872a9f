"""`Simulator`: allocate a batch of creatures, run the rollout kernel, read the results.

    sim = Simulator(SimConfig(), world_count=30, steps=500)
    result = sim.run(Controller.network(genomes), threads=2)
    result.distance  # (30,) float, 0 for invalid creatures

A differentiable simulator (`differentiable=True`) keeps every physics state, so `wp.Tape`
gradients of anything computed from the rollout are exact; otherwise two slots ping-pong.
"""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
import warp as wp

from sandbox.config import SimConfig
from sandbox.genome import acting_weights
from sandbox.morphology import BODY_COUNT, CORNER_COUNT, load_morphology
from sandbox.sim import control
from sandbox.sim.kernel import horizontal_distance_kernel, rollout_kernel, set_start_state_kernel
from sandbox.sim.model import build_model, vec8




@dataclasses.dataclass
class Controller:
    """What drives the motors: a built-in gait, a batch of genomes, or open-loop targets."""

    gait: int
    w_ih: np.ndarray | None = None  # (n, 13, 15)
    w_ho: np.ndarray | None = None  # (n, 16, 8)
    rho: np.ndarray | None = None  # (n, 15)
    targets: np.ndarray | None = None  # [rad/s] (n, T, 8)

    @staticmethod
    def zero() -> "Controller":
        return Controller(control.GAIT_ZERO)

    @staticmethod
    def sine() -> "Controller":
        return Controller(control.GAIT_SINE)

    @staticmethod
    def network(genomes) -> "Controller":
        """From a `sandbox.genome.Genomes` batch; fewer than 15 hidden units are padded off."""
        n, _, hidden = genomes.w_ih.shape
        pad = control.HIDDEN_MAX - hidden
        if pad < 0:
            raise ValueError(f"at most {control.HIDDEN_MAX} hidden units are supported, got {hidden}")
        acting_ih, acting_ho = acting_weights(genomes)  # switched-off units' weights zeroed; non-finite refused
        w_ih = np.pad(acting_ih, ((0, 0), (0, 0), (0, pad)))
        w_ho = np.concatenate([acting_ho[:, :hidden], np.zeros((n, pad, 8), np.float32), acting_ho[:, hidden:]], axis=1)
        rho = np.pad(genomes.rho.astype(np.float32), ((0, 0), (0, pad)))
        return Controller(control.GAIT_NETWORK, w_ih, w_ho, rho)

    @staticmethod
    def open_loop(targets: np.ndarray) -> "Controller":
        return Controller(control.GAIT_TARGETS, targets=np.asarray(targets, dtype=np.float32))


@dataclasses.dataclass
class RolloutBatch:
    distance: np.ndarray  # [m] (W,) final horizontal distance of the torso from its start
    valid: np.ndarray  # (W,) bool
    final_torso: np.ndarray  # [m] (W, 3)
    record: dict | None  # per-step arrays when recording, see `Simulator.records`


class Simulator:
    def __init__(self, sim: SimConfig | list[SimConfig], world_count: int, steps: int,
                 differentiable: bool = False, record: bool = False, gravity_vectors=None):
        configs = [sim] * world_count if isinstance(sim, SimConfig) else list(sim)
        if len(configs) != world_count:
            raise ValueError("need one SimConfig per world")
        self.config = configs[0]
        self.configs = configs
        self.world_count = world_count
        self.steps = steps
        self.differentiable = differentiable
        self.recording = record
        self.morphology = load_morphology(self.config.mjcf)
        self.model = build_model(configs, self.morphology, gravity_vectors)
        substeps = self.config.substeps
        self.slot_count = steps * substeps + 1 if differentiable else 2
        shape = (world_count, self.slot_count)
        grad = differentiable
        self.base_pos = wp.zeros(shape, dtype=wp.vec3, requires_grad=grad)
        self.base_rot = wp.zeros(shape, dtype=wp.quat, requires_grad=grad)
        self.joint_q = wp.zeros(shape, dtype=vec8, requires_grad=grad)
        self.joint_qd = wp.zeros(shape, dtype=vec8, requires_grad=grad)
        self.momentum = wp.zeros(shape, dtype=wp.spatial_vector, requires_grad=grad)
        self.anchors = wp.zeros(shape + (CORNER_COUNT,), dtype=wp.vec3, requires_grad=grad)
        self.alive = wp.zeros(shape, dtype=int)
        self.base_vel = wp.zeros(shape, dtype=wp.spatial_vector)  # diagnostics, see step.substep
        self.motor_u = wp.zeros((world_count, max(steps, 1)), dtype=vec8, requires_grad=grad)
        self.start = wp.zeros(world_count, dtype=wp.vec3)
        self.distance = wp.zeros(world_count, dtype=float, requires_grad=grad)
        rec = (world_count, steps + 1) if record else (1, 1)
        self.rec_body_pos = wp.zeros(rec + (BODY_COUNT,), dtype=wp.vec3)
        self.rec_body_quat = wp.zeros(rec + (BODY_COUNT,), dtype=wp.quat)
        self.rec_joint = wp.zeros(rec, dtype=vec8)
        self.rec_touch = wp.zeros(rec, dtype=wp.vec4)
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
        self._write_start({"base_pos": p, "base_rot": r, "joint_q": q, "joint_qd": qd, "momentum": h,
                           "anchors": np.zeros((W, CORNER_COUNT, 3)), "alive": np.ones(W, dtype=np.int32)})
        self.start.assign(p.astype(np.float32))

    STATE_FIELDS = ("base_pos", "base_rot", "joint_q", "joint_qd", "momentum", "anchors", "alive")

    def get_state(self, slot: int | None = None) -> dict:
        """Host copy of every world's physics state at `slot` (default: after the last step)."""
        slot = self.final_slot if slot is None else slot
        return {name: getattr(self, name).numpy()[:, slot].copy() for name in self.STATE_FIELDS}

    def set_state(self, state: dict, start: np.ndarray | None = None) -> None:
        """Make `state` (from `get_state`, any simulator with the same worlds) the start state.

        The distance is then measured from `start` (W, 3), by default the torso position given.
        """
        self._write_start(state)
        self.start.assign(np.asarray(state["base_pos"] if start is None else start, dtype=np.float32))

    def _write_start(self, state: dict) -> None:
        """Write every world's state into slot 0 (only slot 0: the rollout writes the rest)."""
        def device(name, dtype):
            return wp.array(np.asarray(state[name], dtype=np.int32 if dtype is int else np.float32), dtype=dtype)

        wp.launch(set_start_state_kernel, dim=self.world_count, inputs=[
            device("base_pos", wp.vec3), device("base_rot", wp.quat), device("joint_q", vec8),
            device("joint_qd", vec8), device("momentum", wp.spatial_vector), device("anchors", wp.vec3),
            device("alive", int), self.base_pos, self.base_rot, self.joint_q, self.joint_qd, self.momentum,
            self.anchors, self.alive])

    # -- running -------------------------------------------------------------------------
    def _launch(self, controller: "_DeviceController", begin: int, end: int, lo: int, hi: int) -> None:
        wp.launch(
            rollout_kernel,
            dim=hi - lo,
            inputs=[
                self.model, lo, begin, end, self.slot_count, controller.gait,
                controller.w_ih[lo:hi] if controller.per_world else controller.w_ih,
                controller.w_ho[lo:hi] if controller.per_world else controller.w_ho,
                controller.rho[lo:hi] if controller.per_world else controller.rho,
                controller.targets[lo:hi] if controller.per_world_targets else controller.targets,
                self.base_pos[lo:hi], self.base_rot[lo:hi], self.joint_q[lo:hi], self.joint_qd[lo:hi],
                self.momentum[lo:hi], self.anchors[lo:hi], self.alive[lo:hi], self.base_vel[lo:hi], self.motor_u[lo:hi],
                int(self.recording),
                self.rec_body_pos[lo:hi] if self.recording else self.rec_body_pos,
                self.rec_body_quat[lo:hi] if self.recording else self.rec_body_quat,
                self.rec_joint[lo:hi] if self.recording else self.rec_joint,
                self.rec_touch[lo:hi] if self.recording else self.rec_touch,
            ],
        )

    def simulate(self, controller: "_DeviceController", threads: int = 1) -> None:
        """Run all control steps for every world, split into `threads` chunks of worlds."""
        threads = max(1, min(int(threads), self.world_count))
        bounds = np.linspace(0, self.world_count, threads + 1).round().astype(int)
        chunks = [(lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:]) if hi > lo]
        if len(chunks) == 1 or self.differentiable:
            self._launch(controller, 0, self.steps, 0, self.world_count)
        else:
            # Warp's CPU launches release the GIL, so chunks run on separate cores.
            workers = [threading.Thread(target=self._launch, args=(controller, 0, self.steps, lo, hi)) for lo, hi in chunks]
            for worker in workers:
                worker.start()
            for worker in workers:
                worker.join()
        wp.launch(horizontal_distance_kernel, dim=self.world_count,
                  inputs=[self.base_pos, self.alive, self.start, self.final_slot, self.distance])

    @property
    def final_slot(self) -> int:
        return (self.steps * self.config.substeps) % self.slot_count

    def run(self, controller: Controller, threads: int = 1) -> RolloutBatch:
        self.reset()
        self.simulate(self.upload(controller), threads)
        return self.result()

    def upload(self, controller: Controller, requires_grad: bool = False) -> "_DeviceController":
        return _DeviceController(controller, self.world_count, self.steps, requires_grad)

    def result(self) -> RolloutBatch:
        final = self.base_pos.numpy()[:, self.final_slot].astype(np.float64)
        valid = self.alive.numpy()[:, self.final_slot].astype(bool)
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


class _DeviceController:
    """A Controller's arrays on the Warp device (dummies where the gait needs none)."""

    def __init__(self, controller: Controller, world_count: int, steps: int, requires_grad: bool):
        self.gait = controller.gait
        self.per_world = controller.w_ih is not None
        if self.per_world:
            if len(controller.w_ih) != world_count:
                raise ValueError(f"controller has {len(controller.w_ih)} genomes for {world_count} worlds")
            self.w_ih = wp.array(controller.w_ih, dtype=float, requires_grad=requires_grad)
            self.w_ho = wp.array(controller.w_ho, dtype=float, requires_grad=requires_grad)
            self.rho = wp.array(controller.rho, dtype=float)
        else:
            self.w_ih = wp.zeros((1, 13, control.HIDDEN_MAX), dtype=float)
            self.w_ho = wp.zeros((1, control.HIDDEN_MAX + 1, 8), dtype=float)
            self.rho = wp.zeros((1, control.HIDDEN_MAX), dtype=float)
        self.per_world_targets = controller.targets is not None
        if self.per_world_targets:
            targets = np.asarray(controller.targets, dtype=np.float32)
            if targets.shape != (world_count, steps, 8):
                raise ValueError(f"targets must have shape {(world_count, steps, 8)}, got {targets.shape}")
            self.targets = wp.array(targets, dtype=vec8, requires_grad=requires_grad)
        else:
            self.targets = wp.zeros((1, 1), dtype=vec8)
