"""Simulator settings: one dataclass, saved with every result; each field declared once with
everything the sandbox knows of it (`sandbox.sim.world_options`), and the CLI options derived from it.

Defaults are the paper's where it gives them (friction 20, Earth gravity, 500-step episodes) and
documented choices where it does not: one paper "timestep" is one control step of 1/60 s, split
into `substeps` physics steps. Contact and limit stiffnesses are chosen so that the standing
creature sinks about 1 mm into the ground and the accuracy tests pass at the default step.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from sandbox.errors import UsageError
from sandbox.sim import world_options
from sandbox.sim.morphology import BODY_NAMES, DEFAULT_MJCF, LEG_NAMES, MorphologyError, checked_morphology
# FLOAT32_MAX, FLOAT32_TINY and SettingError are read from here too
from sandbox.sim.world_options import FLOAT32_MAX, FLOAT32_TINY, SettingError, fail, real, world_option  # noqa: F401

FRICTION_MODELS = ("cone", "box")  # index = the kernel's Contact.friction_model
# How a physics step integrates the servos (docs/reference/physics.md, "The integrator"); index = the
# kernel's Model.implicit_servos. "semi_implicit": servo torques explicit, the physics every page
# measured before the implicit step existed; "implicit": unsaturated servos at the end of the step.
INTEGRATORS = ("semi_implicit", "implicit")
GRAVITY_PRESETS = {"moon": 1.62, "mars": 3.71, "earth": 9.81, "jupiter": 24.79}
# The readings of the sensors and the network that the paper leaves open (docs/reference/paper-choices.md,
# "Readings that decide between a push and a gait"); the first choice of each is the original one.
# The defaults are the readings study's choice (force touch, tanh hidden units); ORIGINAL_READINGS
# is what the sandbox read before it, one setting away.
TOUCH_READINGS = ("contact", "force")
HIDDEN_ACTIVATIONS = ("logistic", "tanh")
ANGLE_ENCODINGS = ("raw", "unit")
JOINT_ORIENTATIONS = ("paper", "front_back", "left_right", "both")
ORIGINAL_READINGS = (("touch", "contact"), ("hidden_activation", "logistic"))
MOTOR_TARGETS = ("velocity", "position")  # index = the kernel's Model.position_targets
TOUCH_FILTER_MAX = 10.0  # [s]
POSITION_GAIN_MAX = 1.0e3  # [1/s]
SENSOR_DELAY_MAX = 10_000  # [control steps] a bound on the delay line, far beyond any episode of interest
# The product of a body's mass factors; below 0.1 a 50 g leg on the 5000 N/m contact spring rings
# faster than the 1/480 s step can follow (the creature blows up), above 1000 the torso weighs a tonne.
MASS_SCALE_BOUNDS = (0.1, 1.0e3)

# Named groups of bodies for mass scaling; every body and leg name is a part too.
_LEG_BODIES = {leg: (f"{leg}_upper", f"{leg}_lower") for leg in LEG_NAMES}
MASS_GROUPS = {
    "torso": ("torso",),
    "legs": sum(_LEG_BODIES.values(), ()),
    "front_legs": _LEG_BODIES["FL"] + _LEG_BODIES["FR"],
    "back_legs": _LEG_BODIES["BL"] + _LEG_BODIES["BR"],
    "FL_BR": _LEG_BODIES["FL"] + _LEG_BODIES["BR"],
    "FR_BL": _LEG_BODIES["FR"] + _LEG_BODIES["BL"],
    "all": BODY_NAMES,
    **_LEG_BODIES,
    **{name: (name,) for name in BODY_NAMES},
}


def parse_gravity(text: str) -> float:
    """A number [m/s^2] or a preset name (moon, mars, earth, jupiter)."""
    key = text.strip().lower()
    if key in GRAVITY_PRESETS:
        return GRAVITY_PRESETS[key]
    try:
        value = float(key)
    except ValueError:
        fail("gravity", f"must be a number or one of {', '.join(GRAVITY_PRESETS)}, got {text!r}")
    if not (math.isfinite(value) and value >= 0):
        fail("gravity", f"must be a non-negative number, got {text!r}")
    return value


def parse_mass_scale(text: str) -> tuple[str, float]:
    """PART=K, e.g. front_legs=2."""
    part, sep, factor = text.partition("=")
    if not sep:
        fail("mass_scale", f"must look like PART=K, got {text!r}")
    try:
        value = float(factor)
    except ValueError:
        fail("mass_scale", f"factor of {part!r} is not a number: {factor!r}")
    return part, value


# The world options' bounds: each far beyond any world studied (the paper's friction 20, gravity up
# to Jupiter's 24.79, mass factors 0.5 to 2, drops of centimetres, the sensitivity study's torque
# factors 0.5 and 2) and within what the explicit integrator at the default step keeps finite
# (`tests/test_bad_input.py` tries each bound). Every float setting must also fit float32.
@dataclasses.dataclass(frozen=True)
class SimConfig:
    """Everything that determines a simulation, apart from the controller. Each field's declaration
    is its one home: `world_option(default, what it is, ...)` (sandbox.sim.world_options)."""

    mjcf: str = world_option(
        DEFAULT_MJCF, "the creature's MJCF file (relative: to the project directory)", mujoco="rebuilt",
        metavar="FILE", help="the creature's MJCF file (default: the shipped quadruped); a genome or run records its "
                             "world, not its body, so replaying one in another creature takes this option")
    control_dt: float = world_option(  # the paper's 1/60 s; a control step of 0.1 ms to 1 s
        1.0 / 60.0, "one paper timestep; motor targets are held this long", unit="s", sign="positive",
        bounds=(1.0e-4, 1.0), mujoco="rebuilt")
    substeps: int = world_option(
        8, "physics steps per control step (sim_dt = control_dt / substeps)", bounds=(1, 1000), kernel="scalar",
        mujoco="rebuilt", help="physics steps per 1/60 s control step (default {default})")
    # "implicit": unsaturated velocity servos taken at the end of each physics step (stable at any
    # step); "semi_implicit": explicit servos, unstable near 8 substeps (the earlier physics).
    integrator: str = world_option(
        "implicit", "how a physics step integrates the servos (docs/reference/physics.md)", choices=INTEGRATORS, mujoco="own",
        help="implicit: servos at the end of each physics step (default); semi_implicit: explicit servos, the "
             "earlier physics (docs/reference/physics.md)")
    gravity: float = world_option(  # bounded at 40 Jupiters
        9.81, "gravity along -z; presets moon, mars, earth, jupiter", unit="m/s^2", sign="non_negative",
        bounds=(0.0, 1.0e3), batch="per_world", mujoco="rebuilt", parse=parse_gravity,
        help="m/s^2 or moon|mars|earth|jupiter (default earth)")
    friction: float = world_option(  # 20 already means the feet never slip
        20.0, "Coulomb coefficient of the ground (the paper's 20)", sign="non_negative", bounds=(0.0, 1.0e4),
        batch="per_world", kernel="world", mujoco="rebuilt", help="ground friction coefficient (default {default})")
    # "cone": |f_t| <= mu f_n (isotropic); "box": |f_x|, |f_y| <= limit each, along the world axes
    # (anisotropic, Vortex's box friction), the limit mu f_n or, with a reference load, a constant.
    friction_model: str = world_option(
        "cone", "cone: the Coulomb cone; box: each horizontal axis limited separately", choices=FRICTION_MODELS,
        help="cone: Coulomb cone (default); box: each horizontal axis limited separately (Vortex's box)")
    # box only: > 0, the limit is the constant friction * this load (Vortex's "box", whose limit is
    # set from the load at rest); 0, friction * the corner's normal force ("scaled box"). A load
    # rather than a force, so that the per-world friction scales the constant limit too. The
    # creature weighs about 49 N.
    friction_reference_load: float = world_option(
        0.0, "box only: > 0, the constant limit friction x this load; 0: friction x the normal force", unit="N",
        sign="non_negative", bounds=(0.0, 1.0e4), kernel="contact", metavar="N",
        help="box only: the limit per corner and axis is friction x this load [N], a constant, instead of friction "
             "x the normal force")
    mass_scale: tuple[tuple[str, float], ...] = world_option(
        (), "(part, factor) pairs, applied in order; each body's product in [0.1, 1000]", batch="per_world",
        combine="append", mujoco="rebuilt", flag="--mass-scale", metavar="PART=K", parse=parse_mass_scale,
        repeat=True, help="scale the mass of a body or group: torso, front_legs, back_legs, FL_BR, FR_BL, legs, "
                          "FL.. or a body name")
    disabled_legs: tuple[str, ...] = world_option(
        (), "legs whose sensors read 0 and whose motors give no torque", batch="per_world", combine="add",
        mujoco="rebuilt", flag="--disable-leg", metavar="LEG", parse=str.upper, repeat=True,
        help="FL, FR, BL or BR: sensors read 0, motors off")
    drop_height: float = world_option(  # a 100 m fall lands at 44 m/s
        0.0, "start this far above the standing pose", unit="m", sign="non_negative", bounds=(0.0, 100.0),
        batch="start", mujoco="rebuilt", help="start this many metres above the standing pose")
    start_fold: float = world_option(
        0.0, "start with hips at -fold, knees at +fold (feet stay flat)", unit="rad", sign="non_negative",
        batch="start", mujoco="rebuilt")
    motors: bool = world_option(True, "false: every joint is passive (the \"off\" gait)", kernel="scalar",
                                mujoco="rebuilt")
    ground: bool = world_option(True, "false: no ground plane (free flight)", kernel="contact", mujoco="rebuilt")
    fixed_base: bool = world_option(False, "true: the torso is pinned where it starts", kernel="scalar")
    # Factors on the MJCF's motor limits (ctrlrange: speed, forcerange: torque), for sensitivity studies.
    motor_speed_scale: float = world_option(
        1.0, "factor on the MJCF's motor speed limits (ctrlrange)", sign="positive", bounds=(1.0e-3, 1.0e3),
        mujoco="rebuilt")
    motor_torque_scale: float = world_option(
        1.0, "factor on the MJCF's motor torque limits (forcerange)", sign="positive", bounds=(1.0e-3, 1.0e3),
        batch="per_world", mujoco="rebuilt")
    # Compliant contact at the box corners, per corner.
    contact_stiffness: float = world_option(5000.0, "normal spring of a box corner", unit="N/m", sign="positive",
                                            kernel="contact")
    contact_damping: float = world_option(  # explicit: 50 chatters at the default step
        20.0, "normal damper of a box corner", unit="N s/m", sign="non_negative", kernel="contact")
    friction_stiffness: float = world_option(5000.0, "tangential stick spring of a box corner", unit="N/m",
                                             sign="positive", kernel="contact")
    friction_damping: float = world_option(20.0, "tangential stick damper of a box corner", unit="N s/m",
                                           sign="non_negative", kernel="contact")
    contact_smoothing: float = world_option(  # the legs are 0.1 m to 0.2 m long
        0.0, "0: exact contact; > 0: softplus width for gradients", unit="m", sign="non_negative", bounds=(0.0, 0.1),
        kernel="contact", help="softplus width [m] of contact for gradients (default {default}: exact)")
    # Joint limits (implicit penalty in joint space).
    limit_stiffness: float = world_option(5000.0, "joint-limit penalty spring", unit="N m/rad", sign="positive",
                                          kernel="scalar")
    limit_damping: float = world_option(50.0, "joint-limit penalty damper", unit="N m s/rad", sign="non_negative",
                                        kernel="scalar")
    joint_damping: float = world_option(0.0, "passive damping of every joint", unit="N m s/rad",
                                        sign="non_negative", kernel="scalar", mujoco="rebuilt")
    # A creature is invalid (scores nothing) once its state is non-finite or beyond these.
    max_position: float = world_option(1.0e4, "a creature farther out is invalid", unit="m", sign="positive",
                                       kernel="scalar", mujoco="rebuilt")
    max_speed: float = world_option(1.0e3, "a creature faster is invalid", unit="m/s, rad/s", sign="positive",
                                    kernel="scalar", mujoco="rebuilt")
    # Readings the paper leaves open (docs/reference/paper-choices.md). touch and hidden_activation default to
    # the readings study's choice ("force", "tanh": docs/studies/readings.md); the others to the original reading.
    # Touch sensors: "contact" reads 1 while a corner of the lower limb is below the ground, else 0;
    # "force" reads the foot's normal spring force, contact_stiffness * sum over its 8 corners of
    # max(0, -z) [N] (the damping term left out, so it is not velocity noise), over a quarter of the
    # morphology's weight at 9.81 m/s^2 (its total mass from the MJCF, unscaled, whatever the world's
    # gravity): 1.0 for a foot that carries a quarter of the standing creature. [1]
    touch: str = world_option(
        "force", "what a touch sensor reads: contact (0 or 1) or force (over a quarter of the weight)",
        choices=TOUCH_READINGS, mujoco="rebuilt", group="readings",
        help="contact: 1 while the foot touches; force: normal force over a quarter of the weight (default {default})")
    hidden_activation: str = world_option(
        "tanh", "hidden units: logistic (0, 1) or tanh (-1, 1); outputs stay logistic", choices=HIDDEN_ACTIVATIONS,
        mujoco="rebuilt", group="readings", help="activation of the hidden units (default {default})")
    # Angle sensors: "raw" [rad], or "unit": 2 (q - lo) / (hi - lo) - 1, so each joint's range is [-1, 1].
    angle_encoding: str = world_option(
        "raw", "angle sensors: raw (rad) or unit (each joint's range scaled to [-1, 1])", choices=ANGLE_ENCODINGS,
        mujoco="rebuilt", group="readings",
        help="raw: radians; unit: each joint's range scaled to [-1, 1] (default {default})")
    # Legs whose joints turn the other way, each range [lo, hi] becoming [-hi, -lo] (hinge axes kept):
    # "paper" none (every hip [-1.57, 0], every knee [0, 1.57]); "front_back" the back legs (a real
    # quadruped's: back feet swing backwards, back knees fold forwards); "left_right" the right legs;
    # "both" the two mirrors composed (FR and BL).
    joint_orientation: str = world_option(
        "paper", "legs whose joints turn the other way: none, the back, the right, FR and BL",
        choices=JOINT_ORIENTATIONS, group="readings",
        help="legs whose joints turn the other way: none, the back, the right, FR and BL (default {default})")
    sensor_delay: int = world_option(  # before the first reading: the first reading
        0, "the network reads the sensors this late", unit="control steps", bounds=(0, SENSOR_DELAY_MAX),
        mujoco="rebuilt", group="readings", metavar="STEPS",
        help="control steps by which the network's sensor readings lag (default {default})")
    # Beyond the paper: > 0 feeds sin and cos (2 pi f t) to the network as two more inputs (an
    # oscillator, as central pattern generators use); their weights are the genome's clock weights.
    clock_frequency: float = world_option(
        0.0, "beyond the paper: > 0 feeds sin, cos (2 pi f t) to the network; 0: off", unit="Hz",
        sign="non_negative", mujoco="rebuilt", group="readings", metavar="HZ",
        help="beyond the paper: sin, cos (2 pi f t) as two more network inputs (default {default}: off)")
    # The touch sensors read through a first-order low-pass of this time constant (0: off): the
    # network sees a load that builds and fades over a few control steps rather than every bounce
    # of a corner. Applied at each control step: f += a (s - f), a = control_dt / (touch_filter + control_dt).
    # Bounded at 10 s, far slower than any stride: beyond it the touch reading is a constant.
    touch_filter: float = world_option(
        0.0, "time constant of a first-order low-pass on the touch readings; 0: off", unit="s",
        sign="non_negative", bounds=(0.0, TOUCH_FILTER_MAX), mujoco="rebuilt", group="readings", metavar="SECONDS",
        help="time constant of a low-pass on the touch readings (default {default}: off)")
    # What the outputs set. "velocity" (the paper's velocity motors): u = v_max (2 y - 1).
    # "position" (beyond the paper): the output places a target angle in the joint's range,
    # q* = lo + (hi - lo) y, which the velocity servo tracks, u = clamp(position_gain (q* - q), +-v_max).
    motor_targets: str = world_option(
        "velocity", "velocity: outputs set servo velocities (the paper's); position: target angles in each range",
        choices=MOTOR_TARGETS, mujoco="rebuilt", group="readings",
        help="velocity: the outputs set servo velocities (the paper's, default); position (beyond the paper): "
             "target angles in each joint's range, tracked by the servo")
    # Bounded at 1000 /s, beyond the physics step's rate (480 Hz): the servo would only chatter.
    position_gain: float = world_option(  # a 0.3 rad error asks for the full 3 rad/s
        10.0, "position targets only: servo velocity per radian of error", unit="1/s", sign="positive",
        bounds=(1.0e-3, POSITION_GAIN_MAX), mujoco="rebuilt", group="readings", metavar="PER_SECOND",
        help="position targets: servo velocity per radian of error (default {default})")

    @property
    def sim_dt(self) -> float:
        return self.control_dt / self.substeps

    def to_dict(self) -> dict:
        data = dataclasses.asdict(self)
        data["mass_scale"] = [list(p) for p in self.mass_scale]
        data["disabled_legs"] = list(self.disabled_legs)
        return data

    @staticmethod
    def from_dict(data: dict) -> "SimConfig":
        known = {f.name for f in dataclasses.fields(SimConfig)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise UsageError(f"unknown simulator settings: {', '.join(unknown)}")
        data = dict(data)
        # A record without it was written before the implicit integrator existed, under the physics
        # that is now "semi_implicit": it replays as it was made.
        data.setdefault("integrator", "semi_implicit")
        if "mass_scale" in data:
            data["mass_scale"] = _pairs(data["mass_scale"])
        if "disabled_legs" in data:
            legs = data["disabled_legs"]
            data["disabled_legs"] = tuple(legs) if isinstance(legs, list) else legs  # else refused as it is
        return SimConfig(**data)

    def replace(self, **changes) -> "SimConfig":
        return validate(dataclasses.replace(self, **changes))

    def __post_init__(self):  # the one validator, for a world made anywhere (Python, a file, the CLI)
        validate(self)


# The lists of world options that other modules read (model.SHARED_FIELDS, worlds.PER_WORLD,
# mujoco_engine.REPRODUCED derive theirs alike), all from the declarations above.
WORLD_BOUNDS = world_options.bounds(SimConfig)  # field -> (lowest, highest), both allowed


def _pairs(value):
    """JSON's [[part, factor], ...] as the (part, factor) tuples of `mass_scale`; anything else is
    passed on as it is, for validate to refuse by name."""
    if isinstance(value, list) and all(isinstance(p, list) and len(p) == 2 for p in value):
        return tuple((part, float(k) if real(k) else k) for part, k in value)
    return value


def recorded_world(data: dict) -> SimConfig:
    """The world a file recorded (a genome's `sim`, run.json's `config.sim`), checked as every world
    is. A file records its world, not its body: its creature is the shipped one whatever the file
    names, so a file cannot make the simulator read another (`--mjcf` on the command line can)."""
    if isinstance(data, dict):
        data = {key: value for key, value in data.items() if key != "mjcf"}
    return SimConfig.from_dict(data)


def body_record(sim) -> dict:
    """What a resumable result records of a creature other than the shipped one: the SHA-256 of its
    MJCF, so that a resume after the file was edited is refused; {} for the shipped creature, whose
    records keep their form."""
    from sandbox.files import file_sha256
    from sandbox.sim.morphology import mjcf_path

    if sim is None or sim.mjcf == DEFAULT_MJCF:
        return {}
    return {"mjcf_sha256": file_sha256(mjcf_path(sim.mjcf))}


def validate(cfg: SimConfig) -> SimConfig:
    """Check every setting, whoever made it (the CLI, a file, the Python constructor); raise a
    `SettingError` (a `UsageError`) naming the first bad one. What a field's declaration says (its
    kind, sign, choices, bounds) is checked in `world_options`; the rules between settings here."""
    world_options.check_kinds(cfg)
    _check_pairs(cfg)
    world_options.check_signs_and_choices(cfg)
    if cfg.friction_reference_load > 0 and cfg.friction_model != "box":
        fail("friction_reference_load", "applies to the box friction model only")
    for part, factor in cfg.mass_scale:
        if part not in MASS_GROUPS:
            fail("mass_scale", f"names an unknown part {part!r} for mass scaling; choose from {', '.join(MASS_GROUPS)}")
        if not factor > 0:
            fail("mass_scale", f"of {part} must be a positive number, got {world_options.shown(factor)}")
    for leg in cfg.disabled_legs:
        if leg not in LEG_NAMES:
            fail("disabled_legs", f"names an unknown leg {leg!r}; choose from {', '.join(LEG_NAMES)}")
    world_options.check_bounds(cfg)
    _check_mass_factors(cfg)
    _check_mjcf(cfg.mjcf)
    return cfg


def _check_pairs(cfg: SimConfig) -> None:
    pairs = cfg.mass_scale
    if not (isinstance(pairs, tuple) and all(isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str)
                                             and real(p[1]) for p in pairs)):
        fail("mass_scale", f"must be (part, factor) pairs of a name and a finite number, got "
                           f"{world_options.shown(pairs)[:60]}")
    legs = cfg.disabled_legs
    if not (isinstance(legs, tuple) and all(isinstance(leg, str) for leg in legs)):
        fail("disabled_legs", f"must be a tuple of leg names, got {world_options.shown(legs)[:60]}")


def _check_mass_factors(cfg: SimConfig) -> None:
    low, high = MASS_SCALE_BOUNDS
    factors = {body: 1.0 for body in BODY_NAMES}
    for part, factor in cfg.mass_scale:
        for body in MASS_GROUPS[part]:
            factors[body] *= factor
    for body, factor in factors.items():
        if not low <= factor <= high:
            fail("mass_scale", f"gives {body} a mass factor of {factor:g}; it must be in [{low:g}, {high:g}]")


def _check_mjcf(mjcf: str) -> None:
    """A creature other than the shipped one is read now, bounds and all (`morphology.load_morphology`),
    so that a bad file is one line before any work, not a traceback when a simulation starts."""
    if mjcf != DEFAULT_MJCF:
        try:
            checked_morphology(mjcf)
        except MorphologyError as exc:
            fail("mjcf", f"{mjcf!r} is not a creature the simulator supports: {exc}")


def option_name(field: str) -> str:
    """The command-line option that sets a SimConfig field."""
    return world_options.option_name(SimConfig, field)


def add_sim_arguments(parser: argparse.ArgumentParser) -> None:
    """The world options, for every command that simulates a world (docs/reference/commands.md, "World options")."""
    world_options.add_arguments(parser, SimConfig)


def sim_config_from_args(args: argparse.Namespace, base: SimConfig | None = None) -> SimConfig:
    """A validated SimConfig from the options of `add_sim_arguments`; a bad value is named by its option."""
    try:
        return dataclasses.replace(base or SimConfig(), **world_options.changes_from_args(args, SimConfig))
    except SettingError as exc:  # named by its option when the command line set it
        raise exc.labelled(lambda field: option_name(field) if world_options.given(args, SimConfig, field)
                           else field) from None
