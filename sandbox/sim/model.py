"""The static `Model` handed to every kernel: morphology constants plus per-world parameters.

Per-world arrays follow one rule: an array of leading size 1 is shared by every world, one of
leading size W holds a value per world; kernels read `p[w % p.shape[0]]`. Perturbation
experiments (friction, gravity, masses, disabled legs, motor torque) therefore cost no extra code.
"""

from __future__ import annotations

import numpy as np
import warp as wp

from sandbox.sim.config import FRICTION_MODELS, INTEGRATORS, MASS_GROUPS, SimConfig
from sandbox.sim.config import HIDDEN_ACTIVATIONS, MOTOR_TARGETS, TOUCH_READINGS
from sandbox.sim import world_options
from sandbox.sim.morphology import BODY_NAMES, LEG_COUNT, LEG_NAMES, Morphology, load_morphology
from sandbox.sim.startup import init_warp

# Quiet (no banner on stdout), and no missing-CUDA-driver warning on CPU machines: startup.py. Here,
# where every kernel module and the simulator start, so that the plain settings load no Warp.
init_warp()

vec8 = wp.types.vector(length=8, dtype=wp.float32)


# Warp passes structs to functions by value, and the Model is about 900 bytes: every call of a
# function that is not inlined copies it, which cost about a sixth of the forward step. The functions
# called per body or per joint therefore take the small structs below (or plain scalars).
@wp.struct
class Leg:
    """One leg's geometry at q = 0 (body frames are world-aligned there)."""

    hip_offset: wp.vec3  # [m] hip anchor from the torso centre, torso frame
    hip_axis: wp.vec3  # unit axis, torso frame
    upper_com: wp.vec3  # [m] upper-limb centre from the hip anchor, upper frame
    knee_offset: wp.vec3  # [m] knee anchor from the hip anchor, upper frame
    knee_axis: wp.vec3  # unit axis, upper frame
    lower_com: wp.vec3  # [m] lower-limb centre from the knee anchor, lower frame


@wp.struct
class Contact:
    """The ground's contact law (SimConfig fields of the same names)."""

    ground: int  # 0: no ground plane
    contact_stiffness: float  # [N/m] per corner
    contact_damping: float  # [N s/m]
    friction_stiffness: float  # [N/m] tangential stick spring
    friction_damping: float  # [N s/m]
    contact_smoothing: float  # [m] 0: exact contact; > 0: softplus width for gradients
    friction_model: int  # index into sandbox.sim.config.FRICTION_MODELS: 0 cone, 1 box
    friction_reference_load: float  # [N] box only: > 0, limit mu * this (constant); 0: mu * normal force


@wp.struct
class Model:
    legs: wp.array(dtype=Leg)  # (4,)
    body_half: wp.array(dtype=wp.vec3)  # [m] (9,) box half extents
    joint_lower: vec8  # [rad]
    joint_upper: vec8  # [rad]
    motor_kv: vec8  # [N m s/rad]
    motor_v_max: vec8  # [rad/s]
    # Per world (leading size 1 or W).
    motor_tau_max: wp.array(dtype=vec8)  # [N m] (Wt,) the servos' torque limits (MJCF forcerange x motor_torque_scale)
    body_mass: wp.array2d(dtype=float)  # [kg] (Wm, 9)
    body_inertia: wp.array2d(dtype=wp.vec3)  # [kg m^2] (Wm, 9) principal moments, body frame
    gravity: wp.array(dtype=wp.vec3)  # [m/s^2] (Wg,) gravity vector
    friction: wp.array(dtype=float)  # (Wf,) Coulomb coefficient
    leg_enabled: wp.array2d(dtype=float)  # (Wl, 4) 1 = working, 0 = sensors read 0, motors off
    # Scalars.
    contact: Contact
    sim_dt: float  # [s]
    substeps: int
    limit_stiffness: float
    limit_damping: float
    joint_damping: float
    max_position: float
    max_speed: float
    fixed_base: int
    motors: int
    implicit_servos: int  # 1: unsaturated servos at the end of the step (SimConfig.integrator "implicit")
    # The readings (SimConfig fields of the same names; docs/reference/paper-choices.md), as numbers.
    readings: int  # 1: a sensor or network reading differs from the original: the kernel's extended path
    touch_force: int  # 1: touch reads the foot's normal spring force times touch_scale; 0: contact
    touch_scale: float  # [1/N] 4 / (total mass * 9.81 m/s^2), so a quarter of the standing weight reads 1
    hidden_tanh: int  # 1: tanh hidden units; 0: logistic
    angle_unit: int  # 1: angles scaled to [-1, 1] over each joint's range; 0: radians
    sensor_delay: int  # [control steps]
    clock_frequency: float  # [Hz] 0: no clock inputs
    touch_filter: float  # the touch low-pass's weight a = control_dt / (tau + control_dt); 1: unfiltered
    position_targets: int  # 1: outputs are target angles tracked at position_gain; 0: target velocities
    position_gain: float  # [1/s]


# Where the kernel finds each SimConfig field, from the fields' declarations (sandbox.sim.world_options).
CONTACT_FIELDS = world_options.names(SimConfig, kernel="contact")  # copied by name into Model.contact
SCALAR_FIELDS = world_options.names(SimConfig, kernel="scalar") + CONTACT_FIELDS  # copied by name (flags: 0/1 ints)
WORLD_FIELDS = world_options.names(SimConfig, kernel="world")  # copied by name into a (W,) float array, per world
# Settings that must agree across the worlds of one Model: its scalars, and those build_model turns
# into something else (a name into an index, a factor on the MJCF's limits, a reading's flag).
SHARED_FIELDS = world_options.names(SimConfig, batch="shared")
STANDARD_GRAVITY = 9.81  # [m/s^2] the force sensor's scale: a constant of the creature, not of the world

# Legs whose joint ranges a joint orientation mirrors, in LEG_NAMES order (FL, FR, BL, BR).
MIRRORED_LEGS = {"paper": (), "front_back": ("BL", "BR"), "left_right": ("FR", "BR"), "both": ("FR", "BL")}


def joint_signs(orientation: str) -> np.ndarray:
    """(8,) +1 or -1 per joint: -1 where the orientation mirrors the joint, whose range [lo, hi] becomes [-hi, -lo]."""
    mirrored = MIRRORED_LEGS[orientation]
    return np.repeat([-1.0 if leg in mirrored else 1.0 for leg in LEG_NAMES], 2)


def oriented_ranges(joint_range: np.ndarray, orientation: str) -> np.ndarray:
    """(8, 2) [rad] the MJCF's joint ranges with the orientation's mirrored joints' ranges [-hi, -lo]."""
    if orientation == "paper":
        return joint_range
    sign = joint_signs(orientation)[:, None]
    return np.where(sign > 0, joint_range, -joint_range[:, ::-1])


def mass_scale_factors(cfg: SimConfig) -> np.ndarray:
    """Per-body mass factors (9,) from the config's (part, factor) pairs."""
    factors = np.ones(len(BODY_NAMES))
    for part, factor in cfg.mass_scale:
        for body in MASS_GROUPS[part]:
            factors[BODY_NAMES.index(body)] *= factor
    return factors


def _per_world(values: list[np.ndarray]) -> np.ndarray:
    """Stack per-world values, collapsing to one shared row when all worlds agree."""
    stacked = np.stack(values)
    return stacked[:1] if np.all(stacked == stacked[:1]) else stacked


def build_model(configs: SimConfig | list[SimConfig], morphology: Morphology | None = None,
                gravity_vectors: np.ndarray | None = None) -> Model:
    """Build the Model for one config (shared by all worlds) or one config per world.

    `gravity_vectors` (W, 3) overrides the configs' vertical gravity, e.g. to tilt it as on an
    incline. Settings that are scalars in the kernel (step, contact, flags) must agree across
    worlds.
    """
    configs = [configs] if isinstance(configs, SimConfig) else list(configs)
    cfg = configs[0]
    morph = morphology or load_morphology(cfg.mjcf)
    for other in configs[1:]:
        for name in SHARED_FIELDS:
            if getattr(other, name) != getattr(cfg, name):
                raise ValueError(f"per-world configs must share {name}")

    com, anchor = morph.body_com, morph.joint_anchor
    legs = range(LEG_COUNT)
    m = Model()
    leg_structs = []
    for l in legs:
        leg = Leg()
        leg.hip_offset = wp.vec3(*(anchor[2 * l] - com[0]))
        leg.hip_axis = wp.vec3(*morph.joint_axis[2 * l])
        leg.upper_com = wp.vec3(*(com[1 + 2 * l] - anchor[2 * l]))
        leg.knee_offset = wp.vec3(*(anchor[2 * l + 1] - anchor[2 * l]))
        leg.knee_axis = wp.vec3(*morph.joint_axis[2 * l + 1])
        leg.lower_com = wp.vec3(*(com[2 + 2 * l] - anchor[2 * l + 1]))
        leg_structs.append(leg)
    m.legs = wp.array(leg_structs, dtype=Leg)
    m.body_half = wp.array(morph.body_half_extents, dtype=wp.vec3)
    joint_range = oriented_ranges(morph.joint_range, cfg.joint_orientation)
    m.joint_lower = vec8(*joint_range[:, 0])
    m.joint_upper = vec8(*joint_range[:, 1])
    m.motor_kv = vec8(*morph.motor_kv)
    m.motor_v_max = vec8(*(morph.motor_v_max * cfg.motor_speed_scale))

    factors = [mass_scale_factors(c) for c in configs]
    m.body_mass = wp.array(_per_world([morph.body_mass * f for f in factors]), dtype=float)
    # Uniform density: inertia scales with mass.
    m.body_inertia = wp.array(_per_world([morph.body_inertia * f[:, None] for f in factors]), dtype=wp.vec3)
    if gravity_vectors is None:
        gravity_vectors = np.array([[0.0, 0.0, -c.gravity] for c in configs])
    m.gravity = wp.array(_per_world(list(np.asarray(gravity_vectors, dtype=np.float64))), dtype=wp.vec3)
    for name in WORLD_FIELDS:  # friction
        setattr(m, name, wp.array(_per_world([np.array(getattr(c, name)) for c in configs]).reshape(-1), dtype=float))
    enabled = [np.array([0.0 if leg in c.disabled_legs else 1.0 for leg in LEG_NAMES]) for c in configs]
    m.leg_enabled = wp.array(_per_world(enabled), dtype=float)
    # float32 of the same float64 product as when it was one shared vector: bitwise the same limits
    m.motor_tau_max = wp.array(_per_world([morph.motor_tau_max * c.motor_torque_scale for c in configs]), dtype=vec8)

    m.sim_dt = cfg.sim_dt
    contact = Contact()
    for name in SCALAR_FIELDS:
        value = getattr(cfg, name)
        setattr(contact if name in CONTACT_FIELDS else m, name, int(value) if isinstance(value, (bool, int)) else float(value))
    contact.friction_model = FRICTION_MODELS.index(cfg.friction_model)
    m.implicit_servos = INTEGRATORS.index(cfg.integrator)
    m.contact = contact
    _set_readings(m, cfg, morph)
    return m


def _set_readings(m: Model, cfg: SimConfig, morph: Morphology) -> None:
    # The orientation needs no flag: it is in the joint ranges, which both paths read.
    m.readings = int(cfg.touch != "contact" or cfg.hidden_activation != "logistic" or cfg.angle_encoding != "raw"
                     or cfg.sensor_delay != 0 or cfg.clock_frequency != 0 or cfg.touch_filter != 0
                     or cfg.motor_targets != "velocity")
    m.touch_force = TOUCH_READINGS.index(cfg.touch)
    m.touch_scale = 4.0 / (morph.total_mass * STANDARD_GRAVITY)
    m.hidden_tanh = HIDDEN_ACTIVATIONS.index(cfg.hidden_activation)
    m.angle_unit = int(cfg.angle_encoding == "unit")
    m.sensor_delay = int(cfg.sensor_delay)
    m.clock_frequency = float(cfg.clock_frequency)
    m.touch_filter = float(cfg.control_dt / (cfg.touch_filter + cfg.control_dt))
    m.position_targets = MOTOR_TARGETS.index(cfg.motor_targets)
    m.position_gain = float(cfg.position_gain)
