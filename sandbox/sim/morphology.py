"""The quadruped's morphology, read from its MJCF file (`assets/quadruped.xml`).

The simulator supports one topology, the paper's: a torso and four legs of two hinged limbs each.
Everything else about the creature (box sizes, masses, anchors, hinge axes, ranges, motor gains)
comes from the file, so an edited MJCF gives an edited creature. The world (ground friction,
gravity) is `SimConfig`'s: the file's values are for MuJoCo, and a test keeps them equal to
SimConfig's defaults.

Order conventions used everywhere in the sandbox:
  bodies: torso, FL_upper, FL_lower, FR_upper, FR_lower, BL_upper, BL_lower, BR_upper, BR_lower
  joints: FL_hip, FL_knee, FR_hip, FR_knee, BL_hip, BL_knee, BR_hip, BR_knee (joint j moves body j+1)
  legs:   FL, FR, BL, BR (leg l owns bodies 1+2l, 2+2l and joints 2l, 2l+1)
"""

from __future__ import annotations

import dataclasses
import functools
import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np


def _find_assets_dir() -> pathlib.Path:
    """The shipped assets: sandbox/assets in an installed wheel (pyproject maps the top-level
    assets/ into the package there), else the checkout's top-level assets/ (an editable install or
    PYTHONPATH). Located from this file, not by import, so a checkout never reads another's."""
    package_dir = pathlib.Path(__file__).resolve().parents[1]  # sandbox/, this file being sandbox/sim/
    installed = package_dir / "assets"
    return installed if installed.is_dir() else package_dir.parent / "assets"


ASSETS_DIR = _find_assets_dir()
# A relative MJCF path that does not exist from the working directory resolves against the
# directory holding assets/ (the checkout, or the installed package), so the default names the
# shipped file from any directory. The default stays relative: configs record it as it is.
BASE_DIR = ASSETS_DIR.parent
DEFAULT_MJCF = "assets/quadruped.xml"

LEG_NAMES = ("FL", "FR", "BL", "BR")
BODY_NAMES = ("torso",) + tuple(f"{leg}_{part}" for leg in LEG_NAMES for part in ("upper", "lower"))
JOINT_NAMES = tuple(f"{leg}_{kind}" for leg in LEG_NAMES for kind in ("hip", "knee"))
BODY_COUNT = len(BODY_NAMES)  # 9
JOINT_COUNT = len(JOINT_NAMES)  # 8
LEG_COUNT = len(LEG_NAMES)  # 4
CORNER_COUNT = 8 * BODY_COUNT  # contact points: the 8 corners of every box


class MorphologyError(ValueError):
    """The MJCF file does not describe the supported quadruped."""


@dataclasses.dataclass(frozen=True)
class Morphology:
    """Geometry and inertia of the quadruped at q = 0, in the world frame (Z-up), SI units."""

    body_half_extents: np.ndarray  # [m], (9, 3): half sizes of each box, in its own frame
    body_mass: np.ndarray  # [kg], (9,)
    body_inertia: np.ndarray  # [kg m^2], (9, 3): principal inertia of a solid box about its centre
    body_rgba: np.ndarray  # (9, 4): colours from the file, for viewers
    body_com: np.ndarray  # [m], (9, 3): box centres at q = 0 (world)
    joint_anchor: np.ndarray  # [m], (8, 3): hinge points at q = 0 (world)
    joint_axis: np.ndarray  # (8, 3): unit hinge axes in the parent body's frame
    joint_range: np.ndarray  # [rad], (8, 2): lower, upper limits
    motor_kv: np.ndarray  # [N m s / rad], (8,)
    motor_tau_max: np.ndarray  # [N m], (8,)
    motor_v_max: np.ndarray  # [rad / s], (8,)
    source: str  # path of the MJCF file

    @property
    def total_mass(self) -> float:
        return float(self.body_mass.sum())


def box_inertia(mass: float, half_extents: np.ndarray) -> np.ndarray:
    """Principal moments of a solid box: m (b^2 + c^2) / 12 with full side lengths b, c."""
    size = 2.0 * np.asarray(half_extents, dtype=np.float64)
    sq = size**2
    return mass / 12.0 * np.array([sq[1] + sq[2], sq[0] + sq[2], sq[0] + sq[1]])


def _floats(text: str | None, count: int, what: str) -> np.ndarray:
    if text is None:
        raise MorphologyError(f"{what}: missing attribute")
    try:
        values = np.array([float(x) for x in text.split()], dtype=np.float64)
    except ValueError:
        raise MorphologyError(f"{what}: not a list of numbers: {text!r}") from None
    if values.size != count:
        raise MorphologyError(f"{what}: expected {count} numbers, got {values.size}")
    return values


def _default(root: ET.Element, tag: str, attr: str) -> str | None:
    node = root.find(f"default/{tag}")
    return None if node is None else node.get(attr)


def _attr(node: ET.Element, root: ET.Element, attr: str) -> str | None:
    value = node.get(attr)
    return value if value is not None else _default(root, node.tag, attr)


def mjcf_path(path: str | pathlib.Path) -> pathlib.Path:
    """Where an MJCF name points: as given, or, relative and not found from here, under BASE_DIR."""
    path = pathlib.Path(path)
    return BASE_DIR / path if not path.is_absolute() and not path.exists() else path


def load_morphology(path: str | pathlib.Path = DEFAULT_MJCF) -> Morphology:
    """Parse the MJCF file into a `Morphology`; raise `MorphologyError` on anything unsupported."""
    path = mjcf_path(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise MorphologyError(f"cannot read MJCF {path}: {exc}") from None

    bodies = {b.get("name"): b for b in root.iter("body")}
    missing = [name for name in BODY_NAMES if name not in bodies]
    if missing:
        raise MorphologyError(f"{path}: missing bodies {missing}")

    half, mass, rgba, com = [], [], [], []
    body_origin = {}
    joint_anchor, joint_axis, joint_range = [], [], []
    torso = bodies["torso"]
    body_origin["torso"] = _floats(torso.get("pos", "0 0 0"), 3, "torso pos")
    for name in BODY_NAMES:
        body = bodies[name]
        if name != "torso":
            leg, part = name.split("_")
            parent = "torso" if part == "upper" else f"{leg}_upper"
            if body not in list(bodies[parent].findall("body")):
                raise MorphologyError(f"{path}: body {name} must be a child of {parent}")
            body_origin[name] = body_origin[parent] + _floats(body.get("pos", "0 0 0"), 3, f"{name} pos")
            joints = body.findall("joint")
            if len(joints) != 1 or joints[0].get("type", "hinge") != "hinge":
                raise MorphologyError(f"{path}: body {name} needs exactly one hinge joint")
            joint = joints[0]
            axis = _floats(_attr(joint, root, "axis") or "0 0 1", 3, f"{name} joint axis")
            if not (np.all(np.isfinite(axis)) and np.linalg.norm(axis) > 0):
                raise MorphologyError(f"{path}: {name} joint axis {axis.tolist()} is not a direction")
            joint_axis.append(axis / np.linalg.norm(axis))
            joint_anchor.append(body_origin[name] + _floats(joint.get("pos", "0 0 0"), 3, f"{name} joint pos"))
            joint_range.append(_floats(_attr(joint, root, "range"), 2, f"{name} joint range"))
        geoms = body.findall("geom")
        if len(geoms) != 1 or _attr(geoms[0], root, "type") != "box":
            raise MorphologyError(f"{path}: body {name} needs exactly one box geom")
        geom = geoms[0]
        half.append(_floats(geom.get("size"), 3, f"{name} geom size"))
        mass.append(float(_floats(geom.get("mass"), 1, f"{name} geom mass")[0]))
        rgba.append(_floats(geom.get("rgba", "0.7 0.7 0.7 1"), 4, f"{name} geom rgba"))
        com.append(body_origin[name] + _floats(geom.get("pos", "0 0 0"), 3, f"{name} geom pos"))

    if root.find("worldbody") is None or root.find("actuator") is None:
        raise MorphologyError(f"{path}: needs a worldbody and an actuator section")
    expected_joints = [j.get("name") for j in root.find("worldbody").iter("joint")]
    if expected_joints != list(JOINT_NAMES):
        raise MorphologyError(f"{path}: joints must be {list(JOINT_NAMES)}, got {expected_joints}")

    kv, tau_max, v_max = [], [], []
    actuators = {a.get("joint"): a for a in root.find("actuator").iter("velocity")}
    for name in JOINT_NAMES:
        if name not in actuators:
            raise MorphologyError(f"{path}: no velocity actuator for joint {name}")
        act = actuators[name]
        kv.append(float(_floats(_attr(act, root, "kv"), 1, f"{name} kv")[0]))
        tau_max.append(np.abs(_floats(_attr(act, root, "forcerange"), 2, f"{name} forcerange")).max())
        v_max.append(np.abs(_floats(_attr(act, root, "ctrlrange"), 2, f"{name} ctrlrange")).max())

    half_arr = np.array(half)
    mass_arr = np.array(mass)
    if np.any(half_arr <= 0) or np.any(mass_arr <= 0):
        raise MorphologyError(f"{path}: box sizes and masses must be positive")
    morphology = Morphology(
        body_half_extents=half_arr,
        body_mass=mass_arr,
        body_inertia=np.array([box_inertia(m, h) for m, h in zip(mass_arr, half_arr)]),
        body_rgba=np.array(rgba),
        body_com=np.array(com),
        joint_anchor=np.array(joint_anchor),
        joint_axis=np.array(joint_axis),
        joint_range=np.array(joint_range),
        motor_kv=np.array(kv),
        motor_tau_max=np.array(tau_max),
        motor_v_max=np.array(v_max),
        source=str(path),
    )
    check_morphology_bounds(morphology)
    return morphology


# Bounds on what an MJCF file may give the creature, as the world options have theirs: each far
# beyond the shipped creature (a 1 kg torso of 4 x 4 x 1 m, 0.5 kg limbs of 1 m, kv 50, 30 N m,
# 3 rad/s, hinges within [-1.57, 1.57]) and within what float32 and the explicit integrator at the
# default step keep finite (with the mass factors of SimConfig on top).
MJCF_BOUNDS = {  # Morphology field -> (lowest, highest) of every entry, both allowed
    "body_half_extents": (1.0e-3, 10.0),  # [m]
    "body_mass": (1.0e-2, 1.0e2),  # [kg]
    "body_inertia": (1.0e-9, 1.0e5),  # [kg m^2], from the box and its mass
    "body_com": (-1.0e2, 1.0e2),  # [m]
    "joint_anchor": (-1.0e2, 1.0e2),  # [m]
    "joint_range": (-math.pi, math.pi),  # [rad]
    "motor_kv": (1.0e-2, 1.0e3),  # [N m s / rad]
    "motor_tau_max": (1.0e-2, 1.0e3),  # [N m]
    "motor_v_max": (1.0e-2, 1.0e2),  # [rad / s]
}


def check_morphology_bounds(morphology: Morphology) -> None:
    """Every number finite and within MJCF_BOUNDS and each hinge's range lower < upper; else a
    one-line MorphologyError naming the body or joint."""
    names = {"joint_range": JOINT_NAMES, "motor_kv": JOINT_NAMES, "motor_tau_max": JOINT_NAMES,
             "motor_v_max": JOINT_NAMES, "joint_anchor": JOINT_NAMES}
    for field, (low, high) in MJCF_BOUNDS.items():
        values = np.asarray(getattr(morphology, field), dtype=np.float64)
        bad = ~(np.isfinite(values) & (values >= low) & (values <= high))
        if bad.any():
            row = int(np.argwhere(bad)[0][0])
            who = names.get(field, BODY_NAMES)[row]
            raise MorphologyError(f"{morphology.source}: {who}'s {field} {values[row].tolist()} is outside "
                                  f"[{low:g}, {high:g}]")
    for name, (lower, upper) in zip(JOINT_NAMES, morphology.joint_range):
        if not lower < upper:
            raise MorphologyError(f"{morphology.source}: {name}'s range [{lower:g}, {upper:g}] is empty")


@functools.lru_cache(maxsize=32)
def _checked(path: str, stamp: tuple) -> Morphology:
    return load_morphology(path)


def checked_morphology(path: str) -> Morphology:
    """`load_morphology`, remembered per file and modification time, so that checking a SimConfig's
    `mjcf` on every construction reads a file once."""
    resolved = mjcf_path(path)
    try:
        info = resolved.stat()
    except OSError as exc:
        raise MorphologyError(f"cannot read MJCF {resolved}: {exc.strerror}") from None
    return _checked(str(resolved), (info.st_mtime_ns, info.st_size, info.st_ino))
