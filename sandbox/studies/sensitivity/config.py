"""What the sensitivity study changes: each `ConstantReading` is one of the settings Teo & Abbass
(2002) do not give (the motors' speed and torque limits, the timestep, Vortex's contact settings)
changed from the defaults; `SensitivityConfig` is how many runs of PDE at the paper's settings each
reading gets, and how long its controllers are watched."""

from __future__ import annotations

import dataclasses

from sandbox.errors import UsageError
from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import ASSETS_DIR, load_morphology


@dataclasses.dataclass(frozen=True)
class ConstantReading:
    name: str  # also its directory name
    setting: str  # what it changes, for the table
    changes: tuple[tuple[str, object], ...] = ()  # SimConfig fields and their values

    def sim(self) -> SimConfig:
        return SimConfig().replace(**dict(self.changes))


def _standing_corner_load() -> float:
    """[N] the normal force on each of the 16 foot corners of the creature standing still."""
    return float(load_morphology().body_mass.sum() * SimConfig().gravity / 16)


# Vortex's box friction (and OpenPLX's DryBoxFriction) sets the constant limit from the normal
# force at rest: mu times the standing load of a corner, 3.07 N (61 N at friction 20).
STANDING_CORNER_LOAD = _standing_corner_load()

READINGS = (
    ConstantReading("defaults", "none (speed 3 rad/s, torque 30 N m, 1/60 s, 5000 N/m, cone)"),
    ConstantReading("speed_x0.5", "motor speed limit 1.5 rad/s", (("motor_speed_scale", 0.5),)),
    ConstantReading("speed_x2", "motor speed limit 6 rad/s", (("motor_speed_scale", 2.0),)),
    ConstantReading("torque_x0.5", "torque limit 15 N m", (("motor_torque_scale", 0.5),)),
    ConstantReading("torque_x2", "torque limit 60 N m", (("motor_torque_scale", 2.0),)),
    ConstantReading("step_1/30", "control step 1/30 s (16 substeps)", (("control_dt", 1.0 / 30.0), ("substeps", 16))),
    ConstantReading("stiffness_x0.5", "contact stiffness 2500 N/m", (("contact_stiffness", 2500.0),)),
    ConstantReading("stiffness_x4", "contact stiffness 20000 N/m", (("contact_stiffness", 20000.0),)),
    ConstantReading("box_scaled", "box friction, limit mu f_n per axis", (("friction_model", "box"),)),
    ConstantReading("box_constant", f"box friction, constant mu x {STANDING_CORNER_LOAD:.2f} N "
            f"({SimConfig().friction * STANDING_CORNER_LOAD:.0f} N) per axis",
            (("friction_model", "box"), ("friction_reference_load", STANDING_CORNER_LOAD))),
)
READING_NAMES = tuple(r.name for r in READINGS)
CHAMPION = ASSETS_DIR / "champion.npz"  # evolved with other settings, but a controller that walks
CHAMPION_WORLDS = ("defaults", "box_scaled", "box_constant")


@dataclasses.dataclass(frozen=True)
class SensitivityConfig:
    seeds: int = 10  # seeds 0 .. seeds-1 per reading, >= 1
    population: int = 30
    generations: int = 20
    crossover: float = 0.2
    mutation: float = 0.1
    steps: int = 500  # control steps per evaluation
    watch_steps: int = 5000  # control steps of the robustness study
    readings: tuple[str, ...] = READING_NAMES

    def __post_init__(self):
        if self.seeds < 1:
            raise UsageError(f"seeds must be at least 1, got {self.seeds}")
        unknown = [name for name in self.readings if name not in READING_NAMES]
        if unknown or not self.readings:
            raise UsageError(f"unknown readings {unknown}; choose from {', '.join(READING_NAMES)}")


TINY = SensitivityConfig(seeds=2, population=6, generations=2, steps=20, watch_steps=300)


def sensitivity_reading(name: str) -> ConstantReading:
    return READINGS[READING_NAMES.index(name)]
