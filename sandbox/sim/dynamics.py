"""One physics step of one creature, as Warp functions.

Coordinates: torso position p and quaternion r, hinge angles q (8). Velocities: the torso's spatial
velocity v_b (world frame at the origin) and hinge rates qd. The state stores the total spatial
momentum h about the world origin instead of v_b: each step recovers v_b from h (h = A v_b +
sum_j F_j qd_j) and advances h by the external wrench only (gravity, contacts), so the discrete
scheme conserves linear and angular momentum exactly when no external force acts, whatever the
motors do. Then, per step (semi-implicit Euler, sim_dt):

  1. kinematics: poses, motion subspaces S_j, composite inertias, F_j = I^c_j S_j
  2. contacts: spring-damper normal force at every box corner below z = 0; Coulomb friction by a
     tangential stick spring whose anchor slides when the force reaches mu * f_n (true static
     friction: no creep under a sub-critical load), or Vortex's box: x and y capped separately
  3. bias forces C(q, qd) by the recursive Newton-Euler algorithm, external forces included
  4. joint torques: velocity servo clamp(kv (u - qd), +-tau_max), implicit while unsaturated with
     the "implicit" integrator (its rate kv on the diagonal), explicit with "semi_implicit"; limit
     springs implicit in joint space (their stiffness goes on the diagonal of the mass matrix)
  5. M qdd = tau - C, solved by a Schur complement on the 2 x 2 leg blocks and the 6 x 6 base block
  6. qd += dt qdd, h += dt f_ext, then positions with the new velocities

Legs are handled in unrolled loops over l = 0..3; per-leg values live in small local matrices.
"""

import warp as wp

from sandbox.sim.model import Contact, Leg
from sandbox.sim.spatial import (
    bottom,
    force_at,
    hinge_motion,
    point_velocity,
    skew,
    spatial,
    top,
)

mat46 = wp.types.matrix(shape=(4, 6), dtype=wp.float32)  # one spatial vector per leg


@wp.func
def world_inertia(r: wp.quat, principal: wp.vec3) -> wp.mat33:
    """R diag(I) R^T; a cube's inertia is isotropic, the same in every frame (8 of 9 bodies)."""
    if principal[0] == principal[1] and principal[1] == principal[2]:
        return wp.diag(principal)
    rot = wp.quat_to_matrix(r)
    return rot * wp.diag(principal) * wp.transpose(rot)


@wp.func
def leg_pose(leg: Leg, p0: wp.vec3, r0: wp.quat, q_hip: float, q_knee: float):
    """Centres and orientations of a leg's upper and lower limbs, and its two hinge subspaces."""
    hip = p0 + wp.quat_rotate(r0, leg.hip_offset)
    r_up = r0 * wp.quat_from_axis_angle(leg.hip_axis, q_hip)
    c_up = hip + wp.quat_rotate(r_up, leg.upper_com)
    knee = hip + wp.quat_rotate(r_up, leg.knee_offset)
    r_lo = r_up * wp.quat_from_axis_angle(leg.knee_axis, q_knee)
    c_lo = knee + wp.quat_rotate(r_lo, leg.lower_com)
    s_hip = hinge_motion(wp.quat_rotate(r0, leg.hip_axis), hip)
    s_knee = hinge_motion(wp.quat_rotate(r_up, leg.knee_axis), knee)
    return c_up, r_up, c_lo, r_lo, s_hip, s_knee


@wp.func
def box_corner(half: wp.vec3, i: int) -> wp.vec3:
    sx = float((i & 1) * 2 - 1)
    sy = float(((i >> 1) & 1) * 2 - 1)
    sz = float(((i >> 2) & 1) * 2 - 1)
    return wp.vec3(sx * half[0], sy * half[1], sz * half[2])


@wp.func
def box_touches(c: wp.vec3, r: wp.quat, half: wp.vec3) -> float:
    """1.0 if any corner of the box is below the ground plane z = 0, else 0.0."""
    touch = float(0.0)
    for i in range(8):
        x = c + wp.quat_rotate(r, box_corner(half, i))
        if x[2] < 0.0:
            touch = 1.0
    return touch


@wp.func
def softplus(x: float, width: float) -> float:
    z = x / width
    if z > 20.0:
        return x
    return width * wp.log(1.0 + wp.exp(z))


@wp.func
def box_contact(contact: Contact, mu: float, c: wp.vec3, r: wp.quat, v: wp.spatial_vector, half: wp.vec3,
                anchors_in: wp.array3d(dtype=wp.vec3), anchors_out: wp.array3d(dtype=wp.vec3),
                w: int, slot_in: int, slot_out: int, first: int) -> wp.spatial_vector:
    """Total ground wrench (about the origin) on one box from its 8 corners; updates anchors.

    Per corner below z = 0: normal force k_n pen - c_n v_z (>= 0; softplus of pen when
    contact_smoothing > 0) and a tangential stick spring to the corner's anchor (x, y, active),
    capped at mu f_n in magnitude (the cone) or along each world axis (the box, whose cap may
    instead be a constant force); when capped the anchor slides along with the corner. The corner code is
    written inline, not as a function: each level of function nesting costs Warp's reverse
    pass one more forward evaluation.
    """
    wrench = wp.spatial_vector()
    width = contact.contact_smoothing
    if contact.ground == 0 or c[2] - wp.length(half) > 8.0 * width:
        # No corner can reach the ground: skip the corners (most bodies, most of the time).
        for i in range(8):
            anchors_out[w, slot_out, first + i] = wp.vec3(0.0, 0.0, 0.0)
        return wrench
    rot = wp.quat_to_matrix(r)
    ex = wp.vec3(rot[0, 0], rot[1, 0], rot[2, 0]) * half[0]
    ey = wp.vec3(rot[0, 1], rot[1, 1], rot[2, 1]) * half[1]
    ez = wp.vec3(rot[0, 2], rot[1, 2], rot[2, 2]) * half[2]
    kn = contact.contact_stiffness
    kt = contact.friction_stiffness
    for i in range(8):
        x = c + float((i & 1) * 2 - 1) * ex + float(((i >> 1) & 1) * 2 - 1) * ey + float(((i >> 2) & 1) * 2 - 1) * ez
        pen = -x[2]
        touching = pen > 0.0
        if width > 0.0:
            touching = pen > -8.0 * width
        if touching:
            xv = point_velocity(v, x)
            fn = kn * pen - contact.contact_damping * xv[2]
            if width > 0.0:
                gate = 1.0 / (1.0 + wp.exp(-pen / width))
                fn = kn * softplus(pen, width) - contact.contact_damping * xv[2] * gate
            fn = wp.max(fn, 0.0)
            anchor = anchors_in[w, slot_in, first + i]
            ax = x[0]
            ay = x[1]
            if anchor[2] > 0.5:
                ax = anchor[0]
                ay = anchor[1]
            fx = -kt * (x[0] - ax) - contact.friction_damping * xv[0]
            fy = -kt * (x[1] - ay) - contact.friction_damping * xv[1]
            cap = mu * fn
            if contact.friction_model == 0:
                ft2 = fx * fx + fy * fy
                if ft2 > cap * cap:
                    # Sliding: the force sits on the friction cone and the anchor follows the corner.
                    # (sqrt only here, where ft2 > 0: its adjoint is infinite at 0.)
                    scale = cap / wp.sqrt(ft2)
                    fx = fx * scale
                    fy = fy * scale
                    ax = x[0] + fx / kt
                    ay = x[1] + fy / kt
            else:
                # Box: each world axis is limited on its own, so a corner may slide along x while it
                # sticks along y; no sqrt, so no adjoint pitfall. A constant limit acts only while
                # the corner presses on the ground.
                if contact.friction_reference_load > 0.0:
                    cap = float(0.0)
                    if fn > 0.0:
                        cap = mu * contact.friction_reference_load
                if wp.abs(fx) > cap:
                    fx = wp.sign(fx) * cap
                    ax = x[0] + fx / kt
                if wp.abs(fy) > cap:
                    fy = wp.sign(fy) * cap
                    ay = x[1] + fy / kt
            anchors_out[w, slot_out, first + i] = wp.vec3(ax, ay, 1.0)
            wrench = wrench + force_at(wp.vec3(fx, fy, fn), x)
        else:
            anchors_out[w, slot_out, first + i] = wp.vec3(0.0, 0.0, 0.0)
    return wrench


@wp.func
def joint_drive(q: float, qd: float, u: float, motor_on: float, kv: float, tau_max: float, lower: float,
                upper: float, limit_stiffness: float, limit_damping: float, damping: float, dt: float,
                implicit_servo: int):
    """The torque at the current state and the implicit diagonal term of one joint's servo, limit
    and damping.

    A torque tau(qd_new, q_new) linear in the new state is split into its value at the current
    state (returned first) and the coefficient of -qdd (returned second, added to M_jj).

    The servo is a damper of rate kv towards the target u, capped at tau_max. Explicit
    (`implicit_servo` 0, the semi-implicit integrator) it is unstable beyond kv dt lambda_max(M^-1)
    = 2, and that product is 1.9 to 2.5 at 8 substeps for this creature (light 1 m limbs, kv 50;
    docs/reference/physics.md): the joints chatter against the torque cap. Implicit (1), an unsaturated
    servo's torque is kv (u - qd_new), stable at any step, as MuJoCo's implicitfast integrates
    velocity actuators; a saturated one gives its cap whatever the velocity, as before.
    """
    tau = -damping * qd
    diag = dt * damping
    if motor_on > 0.5:
        servo = kv * (u - qd)
        tau = tau + wp.clamp(servo, -tau_max, tau_max)
        if implicit_servo != 0 and wp.abs(servo) < tau_max:
            diag = diag + dt * kv
    k = limit_stiffness
    c = limit_damping
    if q < lower:
        tau = tau + k * (lower - q - dt * qd) - c * qd
        diag = diag + dt * c + dt * dt * k
    elif q > upper:
        tau = tau + k * (upper - q - dt * qd) - c * qd
        diag = diag + dt * c + dt * dt * k
    return tau, diag


@wp.func
def solve_spd6(p: wp.mat33, q: wp.mat33, r: wp.mat33, b: wp.spatial_vector) -> wp.spatial_vector:
    """Solve [[P, Q], [Q^T, R]] x = b for a symmetric positive definite 6 x 6 matrix.

    A Cholesky factorisation written out in scalars (generated from the lower triangle), whose
    adjoint is plain scalar arithmetic: about a quarter of the reverse-pass cost of a block
    elimination with two 3 x 3 inverses. The linear block R (about M 1 wherever the creature is)
    is eliminated first, the angular block P (inertia about the origin, growing with the distance
    from it) last.
    """
    l00 = wp.sqrt(r[0, 0])
    l10 = (r[1, 0]) / l00
    l20 = (r[2, 0]) / l00
    l30 = (q[0, 0]) / l00
    l40 = (q[1, 0]) / l00
    l50 = (q[2, 0]) / l00
    l11 = wp.sqrt(r[1, 1] - l10 * l10)
    l21 = (r[2, 1] - l20 * l10) / l11
    l31 = (q[0, 1] - l30 * l10) / l11
    l41 = (q[1, 1] - l40 * l10) / l11
    l51 = (q[2, 1] - l50 * l10) / l11
    l22 = wp.sqrt(r[2, 2] - l20 * l20 - l21 * l21)
    l32 = (q[0, 2] - l30 * l20 - l31 * l21) / l22
    l42 = (q[1, 2] - l40 * l20 - l41 * l21) / l22
    l52 = (q[2, 2] - l50 * l20 - l51 * l21) / l22
    l33 = wp.sqrt(p[0, 0] - l30 * l30 - l31 * l31 - l32 * l32)
    l43 = (p[1, 0] - l40 * l30 - l41 * l31 - l42 * l32) / l33
    l53 = (p[2, 0] - l50 * l30 - l51 * l31 - l52 * l32) / l33
    l44 = wp.sqrt(p[1, 1] - l40 * l40 - l41 * l41 - l42 * l42 - l43 * l43)
    l54 = (p[2, 1] - l50 * l40 - l51 * l41 - l52 * l42 - l53 * l43) / l44
    l55 = wp.sqrt(p[2, 2] - l50 * l50 - l51 * l51 - l52 * l52 - l53 * l53 - l54 * l54)
    y0 = (b[3]) / l00
    y1 = (b[4] - l10 * y0) / l11
    y2 = (b[5] - l20 * y0 - l21 * y1) / l22
    y3 = (b[0] - l30 * y0 - l31 * y1 - l32 * y2) / l33
    y4 = (b[1] - l40 * y0 - l41 * y1 - l42 * y2 - l43 * y3) / l44
    y5 = (b[2] - l50 * y0 - l51 * y1 - l52 * y2 - l53 * y3 - l54 * y4) / l55
    x5 = (y5) / l55
    x4 = (y4 - l54 * x5) / l44
    x3 = (y3 - l43 * x4 - l53 * x5) / l33
    x2 = (y2 - l32 * x3 - l42 * x4 - l52 * x5) / l22
    x1 = (y1 - l21 * x2 - l31 * x3 - l41 * x4 - l51 * x5) / l11
    x0 = (y0 - l10 * x1 - l20 * x2 - l30 * x3 - l40 * x4 - l50 * x5) / l00
    return wp.spatial_vector(x3, x4, x5, x0, x1, x2)


@wp.func
def velocity_from_momentum(inertia_origin: wp.mat33, moment: wp.vec3, mass: float, h: wp.spatial_vector) -> wp.spatial_vector:
    """The motion v = (w, v_O) with composite inertia (M, s = M c, J_O) times v equal to h.

    From M v_O - s x w = p and J_O w + s x v_O = L: (J_O + [s]^2 / M) w = L - s x p / M, where
    J_O + [s]^2 / M is the inertia about the centre of mass (well conditioned anywhere); one 3 x 3
    inverse instead of the two of `solve_spd6`.
    """
    p = bottom(h)
    s_cross = skew(moment)
    inertia_com = inertia_origin + (s_cross * s_cross) / mass
    omega = wp.inverse(inertia_com) * (top(h) - wp.cross(moment, p) / mass)
    return spatial(omega, (p + wp.cross(moment, omega)) / mass)
