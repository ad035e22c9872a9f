"""Sensors and controllers evaluated inside the rollout kernel, once per control step.

The network is the paper's: 12 sensors plus a bias input, up to 15 logistic hidden units each
gated by its bit rho_h, 8 logistic outputs (with a bias) mapped to motor target velocities
u = v_max (2 y - 1). With every hidden unit off the outputs are constants set by the output
biases. Loops have constant bounds so Warp unrolls them, which keeps the adjoint exact.

The readings the paper leaves open (`SimConfig.touch`, `hidden_activation`, `angle_encoding`,
`sensor_delay`, `clock_frequency`) and the genome's optional direct input-to-output and clock
weights are read by `sense_readings` and `network_readings`, which the kernel calls only when one
of them is on: the original path (`sense`, `network`) stays as it was, bit for bit and at its speed.
With every reading at its original value the extended path computes the same sums in the same
order, so it too gives the original result (a test checks it).
"""

import enum

import warp as wp

from sandbox.genome import HIDDEN_MAX
from sandbox.sim.dynamics import box_corner, box_touches, leg_pose, softplus
from sandbox.sim.model import Contact, Model, vec8

vec12 = wp.types.vector(length=12, dtype=wp.float32)  # the sensors: 8 angles then 4 touches
CLOCK_INPUTS = 2  # sin and cos of the clock phase


class ControllerKind(enum.IntEnum):
    """What sets the motor targets; the rollout kernel branches on it (Warp reads IntEnums)."""

    ZERO = 0  # hold zero target velocity (the servos act as dampers)
    SINE = 1  # the built-in open-loop trot
    NETWORK = 2  # the genome's neural network
    TARGETS = 3  # open-loop targets given per control step (for gradients w.r.t. targets)


SINE_FREQUENCY = 1.0  # [Hz]
SINE_KNEE_LEAD = 1.5707963  # [rad] the knee leads the hip by a quarter period


@wp.func
def sense(model: Model, wg: int, w: int, slot: int, base_pos: wp.array2d(dtype=wp.vec3),
          base_rot: wp.array2d(dtype=wp.quat), joint_q: wp.array2d(dtype=vec8)):
    """The 12 sensors (angles, touch; zero for disabled legs) and the true foot contacts."""
    p0 = base_pos[w, slot]
    r0 = base_rot[w, slot]
    q = joint_q[w, slot]
    row_l = wg % model.leg_enabled.shape[0]
    angles = vec8()
    touch = wp.vec4()
    contact = wp.vec4()
    for l in range(4):
        c_up, r_up, c_lo, r_lo, sh, sk = leg_pose(model.legs[l], p0, r0, q[2 * l], q[2 * l + 1])
        on = model.leg_enabled[row_l, l]
        contact[l] = box_touches(c_lo, r_lo, model.body_half[2 + 2 * l])
        touch[l] = on * contact[l]
        angles[2 * l] = on * q[2 * l]
        angles[2 * l + 1] = on * q[2 * l + 1]
    return angles, touch, contact


@wp.func
def foot_load(contact: Contact, c: wp.vec3, r: wp.quat, half: wp.vec3) -> float:
    """[N] the spring part of a box's normal ground force, k_n * sum over its corners of max(0, -z)
    (softplus of the depth with smoothed contact, as the contact law): a force sensor's reading."""
    load = float(0.0)
    if contact.ground == 0:
        return load
    width = contact.contact_smoothing
    for i in range(8):
        x = c + wp.quat_rotate(r, box_corner(half, i))
        pen = -x[2]
        if width > 0.0:
            if pen > -8.0 * width:
                load = load + softplus(pen, width)
        elif pen > 0.0:
            load = load + pen
    return contact.contact_stiffness * load


@wp.func
def sense_readings(model: Model, wg: int, w: int, slot: int, base_pos: wp.array2d(dtype=wp.vec3),
                   base_rot: wp.array2d(dtype=wp.quat), joint_q: wp.array2d(dtype=vec8)) -> vec12:
    """The 12 sensors under the model's readings (zero for disabled legs): 8 angles, 4 touches."""
    p0 = base_pos[w, slot]
    r0 = base_rot[w, slot]
    q = joint_q[w, slot]
    row_l = wg % model.leg_enabled.shape[0]
    s = vec12()
    for l in range(4):
        c_up, r_up, c_lo, r_lo, sh, sk = leg_pose(model.legs[l], p0, r0, q[2 * l], q[2 * l + 1])
        on = model.leg_enabled[row_l, l]
        half = model.body_half[2 + 2 * l]
        t = float(0.0)
        if model.touch_force != 0:
            t = model.touch_scale * foot_load(model.contact, c_lo, r_lo, half)
        else:
            t = box_touches(c_lo, r_lo, half)
        s[8 + l] = on * t
        for k in range(2):
            j = 2 * l + k
            a = q[j]
            if model.angle_unit != 0:
                a = 2.0 * (q[j] - model.joint_lower[j]) / (model.joint_upper[j] - model.joint_lower[j]) - 1.0
            s[j] = on * a
    return s


@wp.func
def low_pass_touch(model: Model, previous: vec12, s: vec12) -> vec12:
    """One step of the touch readings' first-order low-pass, previous + a (s - previous) with
    a = model.touch_filter; the angles pass unfiltered."""
    a = model.touch_filter
    weight = vec12(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, a, a, a, a)
    touch = previous + wp.cw_mul(weight, s - previous)
    angles_now = vec12(s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], 0.0, 0.0, 0.0, 0.0)
    touch_only = vec12(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, touch[8], touch[9], touch[10], touch[11])
    return angles_now + touch_only


@wp.func
def clock_inputs(model: Model, time: float) -> wp.vec2:
    """sin and cos of the clock's phase 2 pi f t (zero when the clock is off)."""
    c = wp.vec2()
    if model.clock_frequency > 0.0:
        phase = 2.0 * wp.pi * model.clock_frequency * time
        c = wp.vec2(wp.sin(phase), wp.cos(phase))
    return c


@wp.func
def logistic(x: float) -> float:
    return 1.0 / (1.0 + wp.exp(-x))


@wp.func_grad(logistic)
def adj_logistic(x: float, adj_ret: float):
    # Warp's own adjoint is e * (-adj_ret y / (1 + e)) with e = exp(-x); below x = -88.7 e is inf in
    # float32 and y = 0, so it gives inf * 0 = NaN where the true derivative y (1 - y) is 0 (the
    # shipped champion's FL hip output reaches x = -108 at step 53). The same operations in the same
    # order, skipped only where e is inf: the gradient is bitwise unchanged wherever it was finite
    # (and a NaN input still gives a NaN adjoint).
    e = wp.exp(-x)
    b = 1.0 + e
    if not wp.isinf(e):
        wp.adjoint[x] += e * (adj_ret * (1.0 / b) / b)


@wp.func
def weight_row(w_ho: wp.array3d(dtype=float), w: int, j: int) -> vec8:
    return vec8(w_ho[w, j, 0], w_ho[w, j, 1], w_ho[w, j, 2], w_ho[w, j, 3],
                w_ho[w, j, 4], w_ho[w, j, 5], w_ho[w, j, 6], w_ho[w, j, 7])


@wp.func
def network(model: Model, w: int, angles: vec8, touch: wp.vec4, w_ih: wp.array3d(dtype=float),
            w_ho: wp.array3d(dtype=float), rho: wp.array2d(dtype=float)) -> vec8:
    """Motor targets from the genome of world w: w_ih (13, 15), w_ho (16, 8), rho (15,)."""
    # Accumulate whole vectors: Warp 1.19 double-counts the adjoint of in-place component
    # updates such as out[o] = out[o] + x, so every component is assigned at most once.
    out = weight_row(w_ho, w, HIDDEN_MAX)
    for j in range(HIDDEN_MAX):
        a = w_ih[w, 12, j]
        for i in range(8):
            a = a + w_ih[w, i, j] * angles[i]
        for i in range(4):
            a = a + w_ih[w, 8 + i, j] * touch[i]
        out = out + (rho[w, j] * logistic(a)) * weight_row(w_ho, w, j)
    u = vec8()
    for o in range(8):
        u[o] = model.motor_v_max[o] * (2.0 * logistic(out[o]) - 1.0)
    return u


@wp.func
def network_readings(model: Model, w: int, s: vec12, clock: wp.vec2, q: vec8, w_ih: wp.array3d(dtype=float),
                     w_ho: wp.array3d(dtype=float), rho: wp.array2d(dtype=float), w_io: wp.array3d(dtype=float),
                     w_ch: wp.array3d(dtype=float)) -> vec8:
    """`network` under the readings: tanh or logistic hidden units, the clock's two inputs into the
    hidden units (w_ch (2, 15), gated by rho) and direct input-to-output weights w_io (14, 8), rows
    0..11 the sensors, 12, 13 the clock, not gated by rho. A w_io or w_ch of one row is a
    placeholder: that genome has no such weights. With position targets (`model.position_targets`)
    output y places the target angle lo + (hi - lo) y in joint o's range, and the servo velocity is
    the gain times the error from the joint's angle q, capped at v_max."""
    # Whole-vector accumulation only (Warp 1.19's in-place component adjoint, see `network`).
    direct = w_io.shape[1] > 1
    clocked = w_ch.shape[1] > 1 and model.clock_frequency > 0.0
    out = weight_row(w_ho, w, HIDDEN_MAX)
    for j in range(HIDDEN_MAX):
        a = w_ih[w, 12, j]
        for i in range(12):
            a = a + w_ih[w, i, j] * s[i]
        if clocked:
            a = a + w_ch[w, 0, j] * clock[0] + w_ch[w, 1, j] * clock[1]
        h = float(0.0)
        if model.hidden_tanh != 0:
            h = wp.tanh(a)
        else:
            h = logistic(a)
        out = out + (rho[w, j] * h) * weight_row(w_ho, w, j)
    if direct:
        for i in range(12):
            out = out + s[i] * weight_row(w_io, w, i)
        if clocked:
            out = out + clock[0] * weight_row(w_io, w, 12) + clock[1] * weight_row(w_io, w, 13)
    u = vec8()
    for o in range(8):
        y = logistic(out[o])
        if model.position_targets != 0:
            target = model.joint_lower[o] + (model.joint_upper[o] - model.joint_lower[o]) * y
            u[o] = wp.clamp(model.position_gain * (target - q[o]), -model.motor_v_max[o], model.motor_v_max[o])
        else:
            u[o] = model.motor_v_max[o] * (2.0 * y - 1.0)
    return u


@wp.func
def sine_gait(model: Model, time: float) -> vec8:
    """Open-loop trot: diagonal pairs (FL+BR, FR+BL) in antiphase.

    u_hip = -v_max sin(2 pi f t + phi_leg), u_knee = v_max sin(2 pi f t + phi_leg + pi/2),
    phi = 0 for FL and BR, pi for FR and BL; f = 1 Hz.
    """
    u = vec8()
    for l in range(4):
        phase = 2.0 * wp.pi * SINE_FREQUENCY * time
        if l == 1 or l == 2:
            phase = phase + wp.pi
        u[2 * l] = -model.motor_v_max[2 * l] * wp.sin(phase)
        u[2 * l + 1] = model.motor_v_max[2 * l + 1] * wp.sin(phase + SINE_KNEE_LEAD)
    return u


@wp.func
def clamp_targets(model: Model, u: vec8) -> vec8:
    out = vec8()
    for j in range(8):
        out[j] = wp.clamp(u[j], -model.motor_v_max[j], model.motor_v_max[j])
    return out
