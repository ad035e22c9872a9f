"""The physics step of one creature: state slot `slot_in` -> state slot `slot_out`.

State arrays are world first, then slot: (W, slots, ...), as `sandbox.sim.state.State` documents
them. A differentiable rollout keeps every slot (nothing is overwritten, so the tape's adjoint is
exact); a forward-only rollout ping-pongs between two slots with the very same code, so both
compute bitwise the same trajectory. The step takes each state array twice, `_in` (read at
slot_in) and `_out` (written at slot_out); the rollout passes the same array for both.
"""

import warp as wp

from sandbox.sim.dynamics import box_contact, joint_drive, leg_pose, mat46, solve_spd6, velocity_from_momentum, world_inertia
from sandbox.sim.model import Model, vec8
from sandbox.sim.spatial import (
    body_apply,
    body_inertia_about_origin,
    bottom,
    cross_force,
    cross_motion,
    force_at,
    inertia_apply,
    skew,
    top,
)

mat43 = wp.types.matrix(shape=(4, 3), dtype=wp.float32)  # one vec3 per leg
mat44 = wp.types.matrix(shape=(4, 4), dtype=wp.float32)  # one quaternion per leg


@wp.func
def outer_blocks(a: wp.spatial_vector, b: wp.spatial_vector, p: wp.mat33, q: wp.mat33, r: wp.mat33):
    """Subtract a b^T from the 6 x 6 matrix held as its blocks [[P, Q], [., R]]."""
    return (p - wp.outer(top(a), top(b)), q - wp.outer(top(a), bottom(b)), r - wp.outer(bottom(a), bottom(b)))


@wp.func
def copy_state(w: int, slot_in: int, slot_out: int,
               # State in:
               base_pos_in: wp.array2d(dtype=wp.vec3), base_rot_in: wp.array2d(dtype=wp.quat),
               joint_q_in: wp.array2d(dtype=vec8), joint_qd_in: wp.array2d(dtype=vec8),
               momentum_in: wp.array2d(dtype=wp.spatial_vector), anchors_in: wp.array3d(dtype=wp.vec3),
               # State out:
               base_pos_out: wp.array2d(dtype=wp.vec3), base_rot_out: wp.array2d(dtype=wp.quat),
               joint_q_out: wp.array2d(dtype=vec8), joint_qd_out: wp.array2d(dtype=vec8),
               momentum_out: wp.array2d(dtype=wp.spatial_vector), anchors_out: wp.array3d(dtype=wp.vec3),
               alive_out: wp.array2d(dtype=int)):
    """Freeze an invalid creature: its state no longer changes."""
    base_pos_out[w, slot_out] = base_pos_in[w, slot_in]
    base_rot_out[w, slot_out] = base_rot_in[w, slot_in]
    joint_q_out[w, slot_out] = joint_q_in[w, slot_in]
    joint_qd_out[w, slot_out] = joint_qd_in[w, slot_in]
    momentum_out[w, slot_out] = momentum_in[w, slot_in]
    for i in range(anchors_out.shape[2]):
        anchors_out[w, slot_out, i] = anchors_in[w, slot_in, i]
    alive_out[w, slot_out] = 0


@wp.func
def state_is_sane(max_position: float, max_speed: float, p: wp.vec3, r: wp.quat, q: vec8, qd: vec8,
                  v: wp.spatial_vector) -> bool:
    finite = wp.isfinite(p) and wp.isfinite(r) and wp.isfinite(q) and wp.isfinite(qd) and wp.isfinite(v)
    if not finite:
        return False
    speed = wp.max(wp.length(top(v)), wp.length(bottom(v) + wp.cross(top(v), p)))
    for j in range(8):
        speed = wp.max(speed, wp.abs(qd[j]))
    return wp.length(p) < max_position and speed < max_speed


@wp.func
def substep(model: Model, wg: int, w: int, slot_in: int, slot_out: int, u: vec8,
            # State in:
            base_pos_in: wp.array2d(dtype=wp.vec3), base_rot_in: wp.array2d(dtype=wp.quat),
            joint_q_in: wp.array2d(dtype=vec8), joint_qd_in: wp.array2d(dtype=vec8),
            momentum_in: wp.array2d(dtype=wp.spatial_vector), anchors_in: wp.array3d(dtype=wp.vec3),
            alive_in: wp.array2d(dtype=int),
            # State out:
            base_pos_out: wp.array2d(dtype=wp.vec3), base_rot_out: wp.array2d(dtype=wp.quat),
            joint_q_out: wp.array2d(dtype=vec8), joint_qd_out: wp.array2d(dtype=vec8),
            momentum_out: wp.array2d(dtype=wp.spatial_vector), anchors_out: wp.array3d(dtype=wp.vec3),
            alive_out: wp.array2d(dtype=int), base_vel_out: wp.array2d(dtype=wp.spatial_vector)):
    """Advance world w by one physics substep of model.sim_dt under held motor targets u.

    One function on purpose, its phases marked 1-6: with phase 1 and phases 5-6 moved into
    `wp.func`s of their own (bitwise the same results), a forward step ran 1.4 % more instructions
    (callgrind) and a gradient took about 10 % longer, because Warp's adjoint of every function
    call re-runs that function's forward pass (docs/reference/simulator-state.md).
    """
    if alive_in[w, slot_in] == 0:
        copy_state(w, slot_in, slot_out, base_pos_in, base_rot_in, joint_q_in, joint_qd_in, momentum_in, anchors_in,
                   base_pos_out, base_rot_out, joint_q_out, joint_qd_out, momentum_out, anchors_out, alive_out)
        return
    dt = model.sim_dt
    p0 = base_pos_in[w, slot_in]
    r0 = base_rot_in[w, slot_in]
    q = joint_q_in[w, slot_in]
    qd = joint_qd_in[w, slot_in]
    h = momentum_in[w, slot_in]
    row_m = wg % model.body_mass.shape[0]
    row_i = wg % model.body_inertia.shape[0]
    row_l = wg % model.leg_enabled.shape[0]
    mu = model.friction[wg % model.friction.shape[0]]
    g = model.gravity[wg % model.gravity.shape[0]]
    tau_max = model.motor_tau_max[wg % model.motor_tau_max.shape[0]]
    identity = wp.identity(n=3, dtype=float)

    # 1. Kinematics and composite inertias; the torso's velocity from the momentum.
    m0 = model.body_mass[row_m, 0]
    j0 = body_inertia_about_origin(m0, p0, world_inertia(r0, model.body_inertia[row_i, 0]))
    mass_total = m0
    moment_total = m0 * p0
    inertia_total = j0
    joint_momentum = wp.spatial_vector()
    s_hip = mat46()
    s_knee = mat46()
    centre_up = mat43()
    centre_lo = mat43()
    turn_up = mat44()
    turn_lo = mat44()
    f_hip = mat46()
    f_knee = mat46()
    for l in range(4):
        c_up, r_up, c_lo, r_lo, sh, sk = leg_pose(model.legs[l], p0, r0, q[2 * l], q[2 * l + 1])
        m_up = model.body_mass[row_m, 1 + 2 * l]
        m_lo = model.body_mass[row_m, 2 + 2 * l]
        j_up = body_inertia_about_origin(m_up, c_up, world_inertia(r_up, model.body_inertia[row_i, 1 + 2 * l]))
        j_lo = body_inertia_about_origin(m_lo, c_lo, world_inertia(r_lo, model.body_inertia[row_i, 2 + 2 * l]))
        fh = inertia_apply(m_up + m_lo, m_up * c_up + m_lo * c_lo, j_up + j_lo, sh)
        fk = inertia_apply(m_lo, m_lo * c_lo, j_lo, sk)
        s_hip[l] = sh
        s_knee[l] = sk
        centre_up[l] = c_up
        centre_lo[l] = c_lo
        turn_up[l] = wp.vec4(r_up[0], r_up[1], r_up[2], r_up[3])
        turn_lo[l] = wp.vec4(r_lo[0], r_lo[1], r_lo[2], r_lo[3])
        f_hip[l] = fh
        f_knee[l] = fk
        mass_total = mass_total + m_up + m_lo
        moment_total = moment_total + m_up * c_up + m_lo * c_lo
        inertia_total = inertia_total + j_up + j_lo
        joint_momentum = joint_momentum + fh * qd[2 * l] + fk * qd[2 * l + 1]
    v0 = wp.spatial_vector()
    if model.fixed_base == 0:
        v0 = velocity_from_momentum(inertia_total, moment_total, mass_total, h - joint_momentum)
    base_vel_out[w, slot_in] = v0  # diagnostics only: the velocity this state's momentum implies

    # 2-4. Contacts, bias forces (RNEA, base acceleration 0) and joint torques, leg by leg,
    # folding each leg's 2 x 2 block into the base block (Schur complement).
    f_ext0 = box_contact(model.contact, mu, p0, r0, v0, model.body_half[0], anchors_in, anchors_out, w, slot_in, slot_out, 0)
    f_ext0 = f_ext0 + force_at(m0 * g, p0)
    f_ext_total = f_ext0
    f_base = cross_force(v0, body_apply(m0, p0, world_inertia(r0, model.body_inertia[row_i, 0]), v0)) - f_ext0
    block_p = inertia_total
    block_q = skew(moment_total)
    block_r = mass_total * identity
    rhs_base = wp.spatial_vector()
    inv_hh = wp.vec4()
    inv_hk = wp.vec4()
    inv_kk = wp.vec4()
    y = vec8()
    for l in range(4):
        # The poses of phase 1, carried over in single-assignment containers (the same values,
        # 15 % less work than recomputing them).
        c_up = centre_up[l]
        c_lo = centre_lo[l]
        r_up = wp.quat(turn_up[l, 0], turn_up[l, 1], turn_up[l, 2], turn_up[l, 3])
        r_lo = wp.quat(turn_lo[l, 0], turn_lo[l, 1], turn_lo[l, 2], turn_lo[l, 3])
        sh = s_hip[l]
        sk = s_knee[l]
        m_up = model.body_mass[row_m, 1 + 2 * l]
        m_lo = model.body_mass[row_m, 2 + 2 * l]
        jc_up = world_inertia(r_up, model.body_inertia[row_i, 1 + 2 * l])
        jc_lo = world_inertia(r_lo, model.body_inertia[row_i, 2 + 2 * l])
        motion_h = sh * qd[2 * l]
        motion_k = sk * qd[2 * l + 1]
        v_up = v0 + motion_h
        v_lo = v_up + motion_k
        fe_up = box_contact(model.contact, mu, c_up, r_up, v_up, model.body_half[1 + 2 * l], anchors_in, anchors_out, w, slot_in, slot_out, 8 * (1 + 2 * l))
        fe_up = fe_up + force_at(m_up * g, c_up)
        fe_lo = box_contact(model.contact, mu, c_lo, r_lo, v_lo, model.body_half[2 + 2 * l], anchors_in, anchors_out, w, slot_in, slot_out, 8 * (2 + 2 * l))
        fe_lo = fe_lo + force_at(m_lo * g, c_lo)
        f_ext_total = f_ext_total + fe_up + fe_lo
        a_up = cross_motion(v_up, motion_h)
        a_lo = a_up + cross_motion(v_lo, motion_k)
        f_lo = body_apply(m_lo, c_lo, jc_lo, a_lo) + cross_force(v_lo, body_apply(m_lo, c_lo, jc_lo, v_lo)) - fe_lo
        f_up = body_apply(m_up, c_up, jc_up, a_up) + cross_force(v_up, body_apply(m_up, c_up, jc_up, v_up)) - fe_up + f_lo
        f_base = f_base + f_up

        motor_on = float(model.motors) * model.leg_enabled[row_l, l]
        jh = 2 * l
        jk = 2 * l + 1
        tau_h, d_h = joint_drive(q[jh], qd[jh], u[jh], motor_on, model.motor_kv[jh], tau_max[jh],
                                 model.joint_lower[jh], model.joint_upper[jh], model.limit_stiffness,
                                 model.limit_damping, model.joint_damping, dt, model.implicit_servos)
        tau_k, d_k = joint_drive(q[jk], qd[jk], u[jk], motor_on, model.motor_kv[jk], tau_max[jk],
                                 model.joint_lower[jk], model.joint_upper[jk], model.limit_stiffness,
                                 model.limit_damping, model.joint_damping, dt, model.implicit_servos)
        r_h = tau_h - wp.dot(sh, f_up)
        r_k = tau_k - wp.dot(sk, f_lo)
        fh = f_hip[l]
        fk = f_knee[l]
        d_hh = wp.dot(sh, fh) + d_h
        d_hk = wp.dot(sh, fk)
        d_kk = wp.dot(sk, fk) + d_k
        det = d_hh * d_kk - d_hk * d_hk
        i_hh = d_kk / det
        i_hk = -d_hk / det
        i_kk = d_hh / det
        inv_hh[l] = i_hh
        inv_hk[l] = i_hk
        inv_kk[l] = i_kk
        y_h = i_hh * r_h + i_hk * r_k
        y_k = i_hk * r_h + i_kk * r_k
        y[2 * l] = y_h
        y[2 * l + 1] = y_k
        # B D^-1 B^T = g_h F_h^T + g_k F_k^T with g = F D^-1: half the outer products of the
        # four-term sum, which matters most in the reverse pass.
        g_h = i_hh * fh + i_hk * fk
        g_k = i_hk * fh + i_kk * fk
        block_p, block_q, block_r = outer_blocks(g_h, fh, block_p, block_q, block_r)
        block_p, block_q, block_r = outer_blocks(g_k, fk, block_p, block_q, block_r)
        rhs_base = rhs_base - fh * y_h - fk * y_k

    # 5. Base acceleration from the reduced 6 x 6 system, then each leg's joint accelerations.
    a0 = wp.spatial_vector()
    if model.fixed_base == 0:
        a0 = solve_spd6(block_p, block_q, block_r, rhs_base - f_base)
    qdd = vec8()
    for l in range(4):
        b_h = wp.dot(f_hip[l], a0)
        b_k = wp.dot(f_knee[l], a0)
        qdd[2 * l] = y[2 * l] - (inv_hh[l] * b_h + inv_hk[l] * b_k)
        qdd[2 * l + 1] = y[2 * l + 1] - (inv_hk[l] * b_h + inv_kk[l] * b_k)

    # 6. Semi-implicit Euler: velocities first, then positions with the new velocities.
    qd_new = qd + dt * qdd
    q_new = q + dt * qd_new
    p_new = p0
    r_new = r0
    h_new = h
    v_new = v0
    if model.fixed_base == 0:
        v_new = v0 + dt * a0
        omega = top(v_new)
        p_new = p0 + dt * (bottom(v_new) + wp.cross(omega, p0))
        spin = wp.quat(omega[0], omega[1], omega[2], 0.0) * r0
        r_new = wp.normalize(r0 + (0.5 * dt) * spin)
        h_new = h + dt * f_ext_total
    if not state_is_sane(model.max_position, model.max_speed, p_new, r_new, q_new, qd_new, v_new):
        copy_state(w, slot_in, slot_out, base_pos_in, base_rot_in, joint_q_in, joint_qd_in, momentum_in, anchors_in,
                   base_pos_out, base_rot_out, joint_q_out, joint_qd_out, momentum_out, anchors_out, alive_out)
        return
    base_pos_out[w, slot_out] = p_new
    base_rot_out[w, slot_out] = r_new
    joint_q_out[w, slot_out] = q_new
    joint_qd_out[w, slot_out] = qd_new
    momentum_out[w, slot_out] = h_new
    alive_out[w, slot_out] = 1


@wp.func_replay(substep)
def replay_substep(model: Model, wg: int, w: int, slot_in: int, slot_out: int, u: vec8,
                   # State in:
                   base_pos_in: wp.array2d(dtype=wp.vec3), base_rot_in: wp.array2d(dtype=wp.quat),
                   joint_q_in: wp.array2d(dtype=vec8), joint_qd_in: wp.array2d(dtype=vec8),
                   momentum_in: wp.array2d(dtype=wp.spatial_vector), anchors_in: wp.array3d(dtype=wp.vec3),
                   alive_in: wp.array2d(dtype=int),
                   # State out:
                   base_pos_out: wp.array2d(dtype=wp.vec3), base_rot_out: wp.array2d(dtype=wp.quat),
                   joint_q_out: wp.array2d(dtype=vec8), joint_qd_out: wp.array2d(dtype=vec8),
                   momentum_out: wp.array2d(dtype=wp.spatial_vector), anchors_out: wp.array3d(dtype=wp.vec3),
                   alive_out: wp.array2d(dtype=int), base_vel_out: wp.array2d(dtype=wp.spatial_vector)):
    # The reverse pass replays each loop iteration before differentiating it. A step's results
    # are already in its output slot and its adjoint recomputes its own forward pass, so the
    # replay has nothing to restore: skipping it saves one forward evaluation per step.
    return
