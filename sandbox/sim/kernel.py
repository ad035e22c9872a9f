"""The rollout kernel: one thread per creature runs control steps [step_begin, step_end).

One launch covers many control steps (a whole short episode, or a bounded piece of a long one:
`Simulator` chooses), which keeps Warp's per-launch cost out of the inner loop. The loop body
reads state slot k and writes slot k + 1 (mod slot_count) and holds no value across iterations in
local variables, so Warp's reverse pass, which replays each iteration before differentiating it,
is exact when every slot is kept, and a launch that resumes at step k continues bitwise as one
launch would have.
"""

import warp as wp

from sandbox.sim.control import (ControllerKind, clamp_targets, clock_inputs, low_pass_touch, network,
                                 network_readings, sense, sense_readings, sine_gait, vec12)
from sandbox.sim.dynamics import leg_pose
from sandbox.sim.flags import use_compiler_flags
from sandbox.sim.model import Model, vec8
from sandbox.sim.startup import announce_compile_if_cold
from sandbox.sim.step import substep

use_compiler_flags(__name__)  # the inlining threshold that makes this kernel fast: sandbox.sim.flags


@wp.func
def write_record(model: Model, wg: int, w: int, slot: int, t: int,
                 # State in:
                 base_pos_in: wp.array2d(dtype=wp.vec3), base_rot_in: wp.array2d(dtype=wp.quat),
                 joint_q_in: wp.array2d(dtype=vec8),
                 # Out:
                 rec_body_pos_out: wp.array3d(dtype=wp.vec3), rec_body_quat_out: wp.array3d(dtype=wp.quat),
                 rec_joint_out: wp.array2d(dtype=vec8), rec_touch_out: wp.array2d(dtype=wp.vec4)):
    p0 = base_pos_in[w, slot]
    r0 = base_rot_in[w, slot]
    q = joint_q_in[w, slot]
    rec_body_pos_out[w, t, 0] = p0
    rec_body_quat_out[w, t, 0] = r0
    for l in range(4):
        c_up, r_up, c_lo, r_lo, sh, sk = leg_pose(model.legs[l], p0, r0, q[2 * l], q[2 * l + 1])
        rec_body_pos_out[w, t, 1 + 2 * l] = c_up
        rec_body_quat_out[w, t, 1 + 2 * l] = r_up
        rec_body_pos_out[w, t, 2 + 2 * l] = c_lo
        rec_body_quat_out[w, t, 2 + 2 * l] = r_lo
    rec_joint_out[w, t] = q
    angles, touch, contact = sense(model, wg, w, slot, base_pos_in, base_rot_in, joint_q_in)
    rec_touch_out[w, t] = contact


@wp.kernel
def rollout_kernel(
    # Model:
    model: Model,
    # Scalars in:
    world_offset: int,  # global index of this launch's first world (for per-world parameters)
    step_begin: int,  # first control step
    step_end: int,  # one past the last control step
    slot_count: int,  # state slots kept: 2 (ping-pong) or steps * substeps + 1 (differentiable)
    controller: int,  # a ControllerKind
    record: int,  # 1: fill the rec_* arrays at every control step
    # Control in:
    w_ih: wp.array3d(dtype=float),  # (W, 13, 15) network weights, row 12 bias
    w_ho: wp.array3d(dtype=float),  # (W, 16, 8), row 15 bias
    rho: wp.array2d(dtype=float),  # (W, 15) hidden-unit switches as 0.0 / 1.0
    targets: wp.array2d(dtype=vec8),  # [rad/s] (W, T) open-loop targets for ControllerKind.TARGETS
    w_io: wp.array3d(dtype=float),  # (W, 14, 8) direct sensor (rows 0..11) and clock (12, 13) to output; (1, 1, 8): none
    w_ch: wp.array3d(dtype=float),  # (W, 2, 15) clock to hidden weights; (1, 1, 15): none
    # The sensor delay line (W, S) (S > sensor_delay): step t writes slot t % S, reads t - delay.
    sensor_history: wp.array2d(dtype=vec12),
    # State in and out (sandbox.sim.state.State): step k reads slot k % slot_count, writes the next.
    base_pos: wp.array2d(dtype=wp.vec3),
    base_rot: wp.array2d(dtype=wp.quat),
    joint_q: wp.array2d(dtype=vec8),
    joint_qd: wp.array2d(dtype=vec8),
    momentum: wp.array2d(dtype=wp.spatial_vector),
    anchors: wp.array3d(dtype=wp.vec3),
    alive: wp.array2d(dtype=int),
    # Out:
    base_vel_out: wp.array2d(dtype=wp.spatial_vector),  # (W, slots) torso velocity (w, v_O) per state
    motor_u_out: wp.array2d(dtype=vec8),  # [rad/s] (W, T) targets applied at each control step
    rec_body_pos_out: wp.array3d(dtype=wp.vec3),  # (W, T+1, 9)
    rec_body_quat_out: wp.array3d(dtype=wp.quat),  # (W, T+1, 9)
    rec_joint_out: wp.array2d(dtype=vec8),  # (W, T+1)
    rec_touch_out: wp.array2d(dtype=wp.vec4),  # (W, T+1) true foot contacts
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
            if controller == ControllerKind.NETWORK and (model.readings != 0 or w_io.shape[1] > 1):
                s = sense_readings(model, wg, w, slot_in, base_pos, base_rot, joint_q)
                if model.sensor_delay > 0 or model.touch_filter < 1.0:
                    # The line holds the (filtered) readings; the filter starts from the first reading,
                    # and before the first `delay` steps have passed the network reads the first one.
                    history_slots = sensor_history.shape[1]
                    if model.touch_filter < 1.0 and t > 0:
                        s = low_pass_touch(model, sensor_history[w, (t - 1) % history_slots], s)
                    sensor_history[w, t % history_slots] = s
                    s = sensor_history[w, wp.max(t - model.sensor_delay, 0) % history_slots]
                clock = clock_inputs(model, float(t) * control_dt)
                u = network_readings(model, w, s, clock, joint_q[w, slot_in], w_ih, w_ho, rho, w_io, w_ch)
            elif controller == ControllerKind.NETWORK:
                angles, touch, contact = sense(model, wg, w, slot_in, base_pos, base_rot, joint_q)
                u = network(model, w, angles, touch, w_ih, w_ho, rho)
            elif controller == ControllerKind.SINE:
                u = sine_gait(model, float(t) * control_dt)
            elif controller == ControllerKind.TARGETS:
                u = clamp_targets(model, targets[w, t])
            motor_u_out[w, t] = u
            if record != 0:
                write_record(model, wg, w, slot_in, t, base_pos, base_rot, joint_q,
                             rec_body_pos_out, rec_body_quat_out, rec_joint_out, rec_touch_out)
        substep(model, wg, w, slot_in, (k + 1) % slot_count, motor_u_out[w, t],
                base_pos, base_rot, joint_q, joint_qd, momentum, anchors, alive,
                base_pos, base_rot, joint_q, joint_qd, momentum, anchors, alive, base_vel_out)
    if record != 0:
        # The state after the last step; a following launch records the same state again first.
        write_record(model, wg, w, (step_end * substeps) % slot_count, step_end, base_pos, base_rot, joint_q,
                     rec_body_pos_out, rec_body_quat_out, rec_joint_out, rec_touch_out)


@wp.kernel
def horizontal_distance_kernel(
    # State in:
    base_pos_in: wp.array2d(dtype=wp.vec3),
    alive_in: wp.array2d(dtype=int),
    # In:
    start: wp.array(dtype=wp.vec3),  # [m] (W,) torso centre the distance is measured from
    slot: int,  # the state slot to measure
    # Out:
    distance_out: wp.array(dtype=float),  # [m] (W,)
):
    """Fitness: horizontal distance of the torso from its start; invalid creatures score 0."""
    w = wp.tid()
    d = base_pos_in[w, slot] - start[w]
    if alive_in[w, slot] == 0:
        distance_out[w] = 0.0
    else:
        distance_out[w] = wp.sqrt(d[0] * d[0] + d[1] * d[1] + 1.0e-12)


# The first launch compiles this module for 20 s to about a minute; say so before the silence, not after.
announce_compile_if_cold(wp.get_module(__name__))
