"""The rollout kernel: one thread per creature runs control steps [step_begin, step_end).

One launch covers a whole episode (or a window of it), which keeps Warp's per-launch cost out of
the inner loop. The loop body reads state slot k and writes slot k + 1 (mod slot_count) and holds
no value across iterations in local variables, so Warp's reverse pass, which replays each
iteration before differentiating it, is exact when every slot is kept.
"""

import os

import warp as wp

from sandbox.sim.control import GAIT_NETWORK, GAIT_SINE, GAIT_TARGETS, clamp_targets, network, sense, sine_gait
from sandbox.sim.dynamics import leg_pose
from sandbox.sim.model import Model, vec8
from sandbox.sim.startup import announce_compile_if_cold
from sandbox.sim.step import substep

# Warp's default CPU flags raise LLVM's inlining threshold to 9000. On this kernel that inlines
# the step into one very large function, and the forward pass takes 1.5 times as long as with a
# threshold of 500, at which the backward pass is also a little faster (measured with `sandbox
# bench --grad`; docs/performance.md). The flags change no result: both give bitwise the same
# trajectories. SANDBOX_CPU_FLAGS replaces them, e.g. to try other values on another CPU.
CPU_COMPILER_FLAGS = os.environ.get("SANDBOX_CPU_FLAGS", "-march=native -mllvm=-inline-threshold=500")
wp.set_module_options({"cpu_compiler_flags": CPU_COMPILER_FLAGS})


@wp.func
def write_record(model: Model, wg: int, w: int, slot: int, t: int,
                 base_pos: wp.array2d(dtype=wp.vec3), base_rot: wp.array2d(dtype=wp.quat),
                 joint_q: wp.array2d(dtype=vec8), rec_body_pos: wp.array3d(dtype=wp.vec3),
                 rec_body_quat: wp.array3d(dtype=wp.quat), rec_joint: wp.array2d(dtype=vec8),
                 rec_touch: wp.array2d(dtype=wp.vec4)):
    p0 = base_pos[w, slot]
    r0 = base_rot[w, slot]
    q = joint_q[w, slot]
    rec_body_pos[w, t, 0] = p0
    rec_body_quat[w, t, 0] = r0
    for l in range(4):
        c_up, r_up, c_lo, r_lo, sh, sk = leg_pose(model.legs[l], p0, r0, q[2 * l], q[2 * l + 1])
        rec_body_pos[w, t, 1 + 2 * l] = c_up
        rec_body_quat[w, t, 1 + 2 * l] = r_up
        rec_body_pos[w, t, 2 + 2 * l] = c_lo
        rec_body_quat[w, t, 2 + 2 * l] = r_lo
    rec_joint[w, t] = q
    angles, touch, contact = sense(model, wg, w, slot, base_pos, base_rot, joint_q)
    rec_touch[w, t] = contact


@wp.kernel
def rollout_kernel(
    model: Model,
    world_offset: int,  # global index of this launch's first world (for per-world parameters)
    step_begin: int,  # first control step
    step_end: int,  # one past the last control step
    slot_count: int,  # state slots kept: 2 (ping-pong) or steps * substeps + 1 (differentiable)
    gait: int,  # GAIT_* of sandbox.sim.control
    w_ih: wp.array3d(dtype=float),  # (W, 13, 15) network weights, row 12 bias
    w_ho: wp.array3d(dtype=float),  # (W, 16, 8), row 15 bias
    rho: wp.array2d(dtype=float),  # (W, 15) hidden-unit switches as 0.0 / 1.0
    targets: wp.array2d(dtype=vec8),  # [rad/s] (W, T) open-loop targets for GAIT_TARGETS
    base_pos: wp.array2d(dtype=wp.vec3),  # [m] (W, slots) torso centre
    base_rot: wp.array2d(dtype=wp.quat),  # (W, slots) torso orientation
    joint_q: wp.array2d(dtype=vec8),  # [rad] (W, slots)
    joint_qd: wp.array2d(dtype=vec8),  # [rad/s] (W, slots)
    momentum: wp.array2d(dtype=wp.spatial_vector),  # (W, slots) total momentum about the origin
    anchors: wp.array3d(dtype=wp.vec3),  # (W, slots, 72) friction anchors (x, y, active)
    alive: wp.array2d(dtype=int),  # (W, slots) 1 while the state is valid
    base_vel: wp.array2d(dtype=wp.spatial_vector),  # (W, slots) out: torso velocity (w, v_O) per state
    motor_u: wp.array2d(dtype=vec8),  # [rad/s] (W, T) out: targets applied at each control step
    record: int,  # 1: fill the rec_* arrays at every control step
    rec_body_pos: wp.array3d(dtype=wp.vec3),  # (W, T+1, 9)
    rec_body_quat: wp.array3d(dtype=wp.quat),  # (W, T+1, 9)
    rec_joint: wp.array2d(dtype=vec8),  # (W, T+1)
    rec_touch: wp.array2d(dtype=wp.vec4),  # (W, T+1) true foot contacts
):
    w = wp.tid()
    wg = world_offset + w
    substeps = model.substeps
    control_dt = model.sim_dt * float(substeps)
    for k in range(step_begin * substeps, step_end * substeps):
        t = k // substeps
        slot_in = k % slot_count
        if k % substeps == 0:
            u = vec8()
            if gait == GAIT_NETWORK:
                angles, touch, contact = sense(model, wg, w, slot_in, base_pos, base_rot, joint_q)
                u = network(model, w, angles, touch, w_ih, w_ho, rho)
            elif gait == GAIT_SINE:
                u = sine_gait(model, float(t) * control_dt)
            elif gait == GAIT_TARGETS:
                u = clamp_targets(model, targets[w, t])
            motor_u[w, t] = u
            if record != 0:
                write_record(model, wg, w, slot_in, t, base_pos, base_rot, joint_q,
                             rec_body_pos, rec_body_quat, rec_joint, rec_touch)
        substep(model, wg, w, slot_in, (k + 1) % slot_count, motor_u[w, t],
                base_pos, base_rot, joint_q, joint_qd, momentum, anchors, alive, base_vel)
    if record != 0:
        write_record(model, wg, w, (step_end * substeps) % slot_count, step_end, base_pos, base_rot, joint_q,
                     rec_body_pos, rec_body_quat, rec_joint, rec_touch)


@wp.kernel
def horizontal_distance_kernel(base_pos: wp.array2d(dtype=wp.vec3), alive: wp.array2d(dtype=int),
                               start: wp.array(dtype=wp.vec3), slot: int, distance: wp.array(dtype=float)):
    """Fitness: horizontal distance of the torso from its start; invalid creatures score 0."""
    w = wp.tid()
    d = base_pos[w, slot] - start[w]
    if alive[w, slot] == 0:
        distance[w] = 0.0
    else:
        distance[w] = wp.sqrt(d[0] * d[0] + d[1] * d[1] + 1.0e-12)


@wp.kernel
def set_start_state_kernel(pos: wp.array(dtype=wp.vec3), rot: wp.array(dtype=wp.quat), q: wp.array(dtype=vec8),
                           qd: wp.array(dtype=vec8), h: wp.array(dtype=wp.spatial_vector),
                           anchors0: wp.array2d(dtype=wp.vec3), alive0: wp.array(dtype=int),
                           base_pos: wp.array2d(dtype=wp.vec3), base_rot: wp.array2d(dtype=wp.quat),
                           joint_q: wp.array2d(dtype=vec8), joint_qd: wp.array2d(dtype=vec8),
                           momentum: wp.array2d(dtype=wp.spatial_vector), anchors: wp.array3d(dtype=wp.vec3),
                           alive: wp.array2d(dtype=int)):
    """Write slot 0 of every world; the rollout writes every later slot before reading it."""
    w = wp.tid()
    base_pos[w, 0] = pos[w]
    base_rot[w, 0] = rot[w]
    joint_q[w, 0] = q[w]
    joint_qd[w, 0] = qd[w]
    momentum[w, 0] = h[w]
    for i in range(anchors.shape[2]):
        anchors[w, 0, i] = anchors0[w, i]
    alive[w, 0] = alive0[w]


# The first launch compiles this module for about 20 s; say so before the silence, not after.
announce_compile_if_cold(wp.get_module(__name__))
