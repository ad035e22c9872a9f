"""Simulator settings: one dataclass, saved with every result, and the CLI options that fill it.

Defaults are the paper's where it gives them (friction 20, Earth gravity, 500-step episodes) and
documented choices where it does not: one paper "timestep" is one control step of 1/60 s, split
into `substeps` physics steps. Contact and limit stiffnesses are chosen so that the standing
creature sinks about 1 mm into the ground and the accuracy tests pass at the default step.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import numbers

import numpy as np

from sandbox.errors import UsageError
from sandbox.sim.morphology import BODY_NAMES, DEFAULT_MJCF, LEG_NAMES, MorphologyError, checked_morphology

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
READING_CHOICES = {"touch": TOUCH_READINGS, "hidden_activation": HIDDEN_ACTIVATIONS,
                   "angle_encoding": ANGLE_ENCODINGS, "joint_orientation": JOINT_ORIENTATIONS}
ORIGINAL_READINGS = (("touch", "contact"), ("hidden_activation", "logistic"))
SENSOR_DELAY_MAX = 10_000  # [control steps] a bound on the delay line, far beyond any episode of interest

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


@dataclasses.dataclass(frozen=True)
class SimConfig:
    """Everything that determines a simulation, apart from the controller."""

    mjcf: str = DEFAULT_MJCF  # morphology file (relative: to the project directory)
    control_dt: float = 1.0 / 60.0  # [s] one paper timestep; motor targets are held this long
    substeps: int = 8  # physics steps per control step (sim_dt = control_dt / substeps)
    # "implicit": unsaturated velocity servos taken at the end of each physics step (stable at any
    # step); "semi_implicit": explicit servos, unstable near 8 substeps (the earlier physics).
    integrator: str = "implicit"
    gravity: float = 9.81  # [m/s^2] along -z; presets moon, mars, earth, jupiter
    friction: float = 20.0  # Coulomb coefficient of the ground (the paper's 20)
    # "cone": |f_t| <= mu f_n (isotropic); "box": |f_x|, |f_y| <= limit each, along the world axes
    # (anisotropic, Vortex's box friction), the limit mu f_n or, with a reference load, a constant.
    friction_model: str = "cone"
    # [N] box only: > 0, the limit is the constant friction * this load (Vortex's "box", whose limit
    # is set from the load at rest); 0, friction * the corner's normal force ("scaled box"). A load
    # rather than a force, so that the per-world friction scales the constant limit too.
    friction_reference_load: float = 0.0
    mass_scale: tuple[tuple[str, float], ...] = ()  # (part, factor) pairs, applied in order
    disabled_legs: tuple[str, ...] = ()  # legs whose sensors read 0 and whose motors give no torque
    drop_height: float = 0.0  # [m] start this far above the standing pose
    start_fold: float = 0.0  # [rad] start with hips at -fold, knees at +fold (feet stay flat)
    motors: bool = True  # False: every joint is passive (the "off" gait)
    ground: bool = True  # False: no ground plane (free flight)
    fixed_base: bool = False  # True: the torso is pinned where it starts
    # Factors on the MJCF's motor limits (ctrlrange: speed, forcerange: torque), for sensitivity studies.
    motor_speed_scale: float = 1.0  # (0, inf)
    motor_torque_scale: float = 1.0  # (0, inf)
    # Compliant contact at the box corners, per corner.
    contact_stiffness: float = 5000.0  # [N/m]
    contact_damping: float = 20.0  # [N s/m] explicit: 50 chatters at the default step
    friction_stiffness: float = 5000.0  # [N/m] tangential stick spring
    friction_damping: float = 20.0  # [N s/m]
    contact_smoothing: float = 0.0  # [m] 0: exact contact; > 0: softplus width for gradients
    # Joint limits (implicit penalty in joint space).
    limit_stiffness: float = 5000.0  # [N m/rad]
    limit_damping: float = 50.0  # [N m s/rad]
    joint_damping: float = 0.0  # [N m s/rad] passive damping of every joint
    # A creature is invalid (scores nothing) once its state is non-finite or beyond these.
    max_position: float = 1.0e4  # [m]
    max_speed: float = 1.0e3  # [m/s] or [rad/s]
    # Readings the paper leaves open (docs/reference/paper-choices.md). touch and hidden_activation default to
    # the readings study's choice ("force", "tanh": docs/studies/readings.md); the others to the original reading.
    # Touch sensors: "contact" reads 1 while a corner of the lower limb is below the ground, else 0;
    # "force" reads the foot's normal spring force, contact_stiffness * sum over its 8 corners of
    # max(0, -z) [N] (the damping term left out, so it is not velocity noise), over a quarter of the
    # morphology's weight at 9.81 m/s^2 (its total mass from the MJCF, unscaled, whatever the world's
    # gravity): 1.0 for a foot that carries a quarter of the standing creature. [1]
    touch: str = "force"
    hidden_activation: str = "tanh"  # hidden units: "logistic" (0, 1) or "tanh" (-1, 1); outputs stay logistic
    # Angle sensors: "raw" [rad], or "unit": 2 (q - lo) / (hi - lo) - 1, so each joint's range is [-1, 1].
    angle_encoding: str = "raw"
    # Legs whose joints turn the other way, each range [lo, hi] becoming [-hi, -lo] (hinge axes kept):
    # "paper" none (every hip [-1.57, 0], every knee [0, 1.57]); "front_back" the back legs (a real
    # quadruped's: back feet swing backwards, back knees fold forwards); "left_right" the right legs;
    # "both" the two mirrors composed (FR and BL).
    joint_orientation: str = "paper"
    sensor_delay: int = 0  # [control steps] the network reads the sensors this late (before: the first reading), >= 0
    # [Hz] beyond the paper: > 0 feeds sin and cos (2 pi f t) to the network as two more inputs (an
    # oscillator, as central pattern generators use); their weights are the genome's clock weights. 0: off.
    clock_frequency: float = 0.0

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


def _pairs(value):
    """JSON's [[part, factor], ...] as the (part, factor) tuples of `mass_scale`; anything else is
    passed on as it is, for validate to refuse by name."""
    if isinstance(value, list) and all(isinstance(p, list) and len(p) == 2 for p in value):
        return tuple((part, float(k) if _real(k) else k) for part, k in value)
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


class SettingError(UsageError):
    """A bad SimConfig setting. The message names the setting through a label, so that the command
    line can name its option instead of the field (`labelled`)."""

    def __init__(self, field: str, text):
        self.field, self.text = field, text  # text(label) -> the message
        super().__init__(text(field))

    def labelled(self, label) -> UsageError:
        return UsageError(self.text(label(self.field)))


def _shown(value) -> str:
    """A number as short as `:g` where that is exact, else in full: 100.0001 is not 'got 100'."""
    if isinstance(value, float) and math.isfinite(value):
        short = f"{value:g}"
        return short if float(short) == value else repr(value)
    return repr(value) if isinstance(value, str) else str(value)


def _real(value) -> bool:
    """A finite real number that a float can hold (not a bool, not a 400-digit integer)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def _integer(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


def _fail(field: str, rest) -> None:
    """Raise a SettingError: `rest(value)`, after the setting's label."""
    raise SettingError(field, lambda who: f"{who} {rest}")


# The kind each SimConfig field's annotation names; a field of another kind is checked by its own rule.
_KINDS = {"float": (_real, "a finite number"), "int": (_integer, "an integer"),
          "bool": (lambda v: isinstance(v, (bool, np.bool_)), "true or false"),
          "str": (lambda v: isinstance(v, str), "text")}


def _check_kinds(cfg: SimConfig) -> None:
    for field in dataclasses.fields(cfg):
        value = getattr(cfg, field.name)
        if field.type in _KINDS:
            ok, kind = _KINDS[field.type]
            if not ok(value):
                _fail(field.name, f"must be {kind}, got {_shown(value)[:40]}")
    pairs = cfg.mass_scale
    if not (isinstance(pairs, tuple) and all(isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str)
                                             and _real(p[1]) for p in pairs)):
        _fail("mass_scale", f"must be (part, factor) pairs of a name and a finite number, got {_shown(pairs)[:60]}")
    legs = cfg.disabled_legs
    if not (isinstance(legs, tuple) and all(isinstance(leg, str) for leg in legs)):
        _fail("disabled_legs", f"must be a tuple of leg names, got {_shown(legs)[:60]}")


def validate(cfg: SimConfig) -> SimConfig:
    """Check every setting, whoever made it (the CLI, a file, the Python constructor); raise a
    `SettingError` (a `UsageError`) naming the first bad one."""
    _check_kinds(cfg)
    for name in ("control_dt", "contact_stiffness", "friction_stiffness", "limit_stiffness", "max_position", "max_speed",
                 "motor_speed_scale", "motor_torque_scale"):
        if not getattr(cfg, name) > 0:
            _fail(name, f"must be a positive number, got {_shown(getattr(cfg, name))}")
    for name in ("gravity", "friction", "drop_height", "start_fold", "contact_damping", "friction_damping", "limit_damping", "joint_damping", "contact_smoothing",
                 "friction_reference_load"):
        if not getattr(cfg, name) >= 0:
            _fail(name, f"must be a non-negative number, got {_shown(getattr(cfg, name))}")
    if cfg.friction_model not in FRICTION_MODELS:
        _fail("friction_model", f"(the friction model) must be one of {', '.join(FRICTION_MODELS)}, got "
                                f"{cfg.friction_model!r}")
    if cfg.integrator not in INTEGRATORS:
        _fail("integrator", f"must be one of {', '.join(INTEGRATORS)}, got {cfg.integrator!r}")
    if cfg.friction_reference_load > 0 and cfg.friction_model != "box":
        _fail("friction_reference_load", "applies to the box friction model only")
    if not 1 <= cfg.substeps <= 1000:
        _fail("substeps", f"must be an integer in [1, 1000], got {cfg.substeps}")
    for part, factor in cfg.mass_scale:
        if part not in MASS_GROUPS:
            _fail("mass_scale", f"names an unknown part {part!r} for mass scaling; choose from {', '.join(MASS_GROUPS)}")
        if not factor > 0:
            _fail("mass_scale", f"of {part} must be a positive number, got {_shown(factor)}")
    for leg in cfg.disabled_legs:
        if leg not in LEG_NAMES:
            _fail("disabled_legs", f"names an unknown leg {leg!r}; choose from {', '.join(LEG_NAMES)}")
    _validate_readings(cfg)
    _check_bounds(cfg)
    _check_mjcf(cfg.mjcf)
    return cfg


def _check_mjcf(mjcf: str) -> None:
    """A creature other than the shipped one is read now, bounds and all (`morphology.load_morphology`),
    so that a bad file is one line before any work, not a traceback when a simulation starts."""
    if mjcf != DEFAULT_MJCF:
        try:
            checked_morphology(mjcf)
        except MorphologyError as exc:
            _fail("mjcf", f"{mjcf!r} is not a creature the simulator supports: {exc}")


def _validate_readings(cfg: SimConfig) -> None:
    for name, choices in READING_CHOICES.items():
        if getattr(cfg, name) not in choices:
            _fail(name, f"must be one of {', '.join(choices)}, got {getattr(cfg, name)!r}")
    if not 0 <= cfg.sensor_delay <= SENSOR_DELAY_MAX:
        _fail("sensor_delay", f"must be an integer in [0, {SENSOR_DELAY_MAX}] control steps, got {cfg.sensor_delay!r}")
    if not cfg.clock_frequency >= 0:
        _fail("clock_frequency", f"must be a non-negative number [Hz], got {_shown(cfg.clock_frequency)}")


# The simulator computes in float32: a setting beyond +-3.4e38 becomes inf there, and one below
# 1.2e-38 (float32's smallest normal number) vanishes to zero or loses its precision, so every float
# setting must be 0 or lie between the two. Within them a world can still be absurd, so the world
# options carry bounds of their own: each far beyond any world studied (the paper's friction 20,
# gravity up to Jupiter's 24.79, mass factors 0.5 to 2, drops of centimetres, the sensitivity
# study's torque factors 0.5 and 2) and within what the explicit integrator at the default step
# keeps finite (`tests/test_bad_input.py` tries each bound).
FLOAT32_MAX = 3.4028234663852886e38
FLOAT32_TINY = 1.1754943508222875e-38
WORLD_BOUNDS = {  # field -> (lowest, highest), both allowed
    "friction": (0.0, 1.0e4),  # a Coulomb coefficient; 20 already means the feet never slip
    "friction_reference_load": (0.0, 1.0e4),  # [N]; the creature weighs about 49 N
    "gravity": (0.0, 1.0e3),  # [m/s^2]: 40 Jupiters
    "drop_height": (0.0, 100.0),  # [m]: a 100 m fall lands at 44 m/s
    "contact_smoothing": (0.0, 0.1),  # [m]: the softplus width; the legs are 0.1 m to 0.2 m long
    "control_dt": (1.0e-4, 1.0),  # [s]: the paper's 1/60 s; a control step of 0.1 ms to 1 s
    "motor_speed_scale": (1.0e-3, 1.0e3),  # factors on the MJCF's motor limits
    "motor_torque_scale": (1.0e-3, 1.0e3),
}
MASS_SCALE_BOUNDS = (0.1, 1.0e3)  # the product of a body's factors; below 0.1 a 50 g leg on the 5000 N/m contact
# spring rings faster than the 1/480 s step can follow (the creature blows up), above 1000 the torso weighs a tonne
OPTION_NAMES = {"mass_scale": "--mass-scale", "disabled_legs": "--disable-leg"}  # the others: --name-with-dashes


def option_name(field: str) -> str:
    """The command-line option that sets a SimConfig field."""
    return OPTION_NAMES.get(field, "--" + field.replace("_", "-"))


def check_bounds(cfg: SimConfig, label=lambda field: field) -> None:
    """Every float setting representable in float32 and every world option within WORLD_BOUNDS;
    a failure raises `UsageError` naming `label(field)` (the field, or its option on the command line)."""
    try:
        _check_bounds(cfg)
    except SettingError as exc:
        raise exc.labelled(label) from None


def _check_bounds(cfg: SimConfig) -> None:
    for name, (low, high) in WORLD_BOUNDS.items():
        value = getattr(cfg, name)
        if not low <= value <= high:
            _fail(name, f"must be in [{low:g}, {high:g}], got {_shown(value)}")
    for field in dataclasses.fields(cfg):
        value = getattr(cfg, field.name)
        if field.type == "float" and _real(value) and not (value == 0 or FLOAT32_TINY <= abs(value) <= FLOAT32_MAX):
            _fail(field.name, f"{_shown(value)} does not fit float32, which the simulator computes in "
                              f"(0 or a magnitude in [{FLOAT32_TINY:.3g}, {FLOAT32_MAX:.3g}])")
    if not all(_real(k) and k > 0 for _, k in cfg.mass_scale):
        return  # validate names the factor that is not a positive number
    low, high = MASS_SCALE_BOUNDS
    factors = {body: 1.0 for body in BODY_NAMES}
    for part, factor in cfg.mass_scale:
        for body in MASS_GROUPS.get(part, ()):
            factors[body] *= factor
    for body, factor in factors.items():
        if not low <= factor <= high:
            _fail("mass_scale", f"gives {body} a mass factor of {factor:g}; it must be in [{low:g}, {high:g}]")


def parse_gravity(text: str) -> float:
    """A number [m/s^2] or a preset name (moon, mars, earth, jupiter)."""
    key = text.strip().lower()
    if key in GRAVITY_PRESETS:
        return GRAVITY_PRESETS[key]
    try:
        value = float(key)
    except ValueError:
        _fail("gravity", f"must be a number or one of {', '.join(GRAVITY_PRESETS)}, got {text!r}")
    if not (math.isfinite(value) and value >= 0):
        _fail("gravity", f"must be a non-negative number, got {text!r}")
    return value


def parse_mass_scale(text: str) -> tuple[str, float]:
    """PART=K, e.g. front_legs=2."""
    part, sep, factor = text.partition("=")
    if not sep:
        _fail("mass_scale", f"must look like PART=K, got {text!r}")
    try:
        value = float(factor)
    except ValueError:
        _fail("mass_scale", f"factor of {part!r} is not a number: {factor!r}")
    return part, value


def add_sim_arguments(parser: argparse.ArgumentParser) -> None:
    """The perturbation options shared by rollout, view, grad and finetune."""
    group = parser.add_argument_group("world and creature")
    group.add_argument("--mjcf", default=None, metavar="FILE",
                       help="the creature's MJCF file (default: the shipped quadruped); a genome or run records its "
                            "world, not its body, so replaying one in another creature takes this option")
    group.add_argument("--friction", type=float, default=None, help="ground friction coefficient (default 20)")
    group.add_argument("--friction-model", choices=FRICTION_MODELS, default=None,
                       help="cone: Coulomb cone (default); box: each horizontal axis limited separately (Vortex's box)")
    group.add_argument("--friction-reference-load", type=float, default=None, metavar="N",
                       help="box only: the limit per corner and axis is friction x this load [N], a constant, "
                            "instead of friction x the normal force")
    group.add_argument("--gravity", default=None, help="m/s^2 or moon|mars|earth|jupiter (default earth)")
    group.add_argument("--mass-scale", action="append", default=[], metavar="PART=K",
                       help="scale the mass of a body or group: torso, front_legs, back_legs, FL_BR, FR_BL, legs, FL.. or a body name")
    group.add_argument("--disable-leg", action="append", default=[], metavar="LEG", help="FL, FR, BL or BR: sensors read 0, motors off")
    group.add_argument("--drop-height", type=float, default=None, help="start this many metres above the standing pose")
    group.add_argument("--substeps", type=int, default=None, help="physics steps per 1/60 s control step (default 8)")
    group.add_argument("--integrator", choices=INTEGRATORS, default=None,
                       help="implicit: servos at the end of each physics step (default); semi_implicit: explicit "
                            "servos, the earlier physics (docs/reference/physics.md)")
    group.add_argument("--contact-smoothing", type=float, default=None, help="softplus width [m] of contact for gradients (default 0: exact)")
    readings = parser.add_argument_group("sensor and network readings (docs/reference/paper-choices.md)")
    helps = {"touch": "contact: 1 while the foot touches; force: normal force over a quarter of the weight",
             "hidden_activation": "activation of the hidden units", "angle_encoding":
             "raw: radians; unit: each joint's range scaled to [-1, 1]",
             "joint_orientation": "legs whose joints turn the other way: none, the back, the right, FR and BL"}
    for name, choices in READING_CHOICES.items():
        readings.add_argument("--" + name.replace("_", "-"), choices=choices, default=None,
                              help=f"{helps[name]} (default {choices[0]})")
    readings.add_argument("--sensor-delay", type=int, default=None, metavar="STEPS",
                          help="control steps by which the network's sensor readings lag (default 0)")
    readings.add_argument("--clock-frequency", type=float, default=None, metavar="HZ",
                          help="beyond the paper: sin, cos (2 pi f t) as two more network inputs (default 0: off)")


def sim_config_from_args(args: argparse.Namespace, base: SimConfig | None = None) -> SimConfig:
    """A validated SimConfig from the options of `add_sim_arguments`; a bad value is named by its option."""
    try:
        return dataclasses.replace(base or SimConfig(), **_changes_from_args(args))
    except SettingError as exc:  # named by its option when the command line set it
        raise exc.labelled(lambda field: option_name(field) if _given(args, field) else field) from None


def _given(args: argparse.Namespace, field: str) -> bool:
    return getattr(args, {"disabled_legs": "disable_leg"}.get(field, field), None) not in (None, [])


def _changes_from_args(args: argparse.Namespace) -> dict:
    changes = {}
    if getattr(args, "mjcf", None) is not None:
        changes["mjcf"] = args.mjcf
    if args.friction is not None:
        changes["friction"] = args.friction
    for name in ("friction_model", "friction_reference_load"):
        if getattr(args, name, None) is not None:
            changes[name] = getattr(args, name)
    if args.gravity is not None:
        changes["gravity"] = parse_gravity(args.gravity)
    if args.mass_scale:
        changes["mass_scale"] = tuple(parse_mass_scale(t) for t in args.mass_scale)
    if args.disable_leg:
        changes["disabled_legs"] = tuple(leg.upper() for leg in args.disable_leg)
    if args.drop_height is not None:
        changes["drop_height"] = args.drop_height
    if args.substeps is not None:
        changes["substeps"] = args.substeps
    if getattr(args, "integrator", None) is not None:
        changes["integrator"] = args.integrator
    if getattr(args, "contact_smoothing", None) is not None:
        changes["contact_smoothing"] = args.contact_smoothing
    for name in (*READING_CHOICES, "sensor_delay", "clock_frequency"):
        if getattr(args, name, None) is not None:
            changes[name] = getattr(args, name)
    return changes
