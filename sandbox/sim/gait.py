"""The gait criterion: does a creature walk, as a roboticist or a biologist would say it?

    gait = measure_gait(trajectory)            # per leg: duty factor, stride frequency, spans, ...
    verdict = judge(gait)                      # each part of the criterion: value, threshold, passed
    verdict.walks                              # every part passed
    slid, travel = stance_slip(trajectory, 1000, 5000)   # [m] per foot, [m] the torso's
    gaits = measure_gaits(genomes, sim, threads=2)        # re-simulated for 5000 steps, recorded

`sandbox.sim.motion`'s "still moving" asks only that the torso moves late in a long episode; a
creature that skids, rocks or hops passes it. The criterion asks what a gait is made of, from the
locomotion literature (Hildebrand's footfall diagrams: stance and swing per foot, duty factor,
stride frequency; stance feet that do not slide; Alexander's Froude number for what a walk is at
a given speed). Every quantity, threshold and the reason for it: docs/reference/gait.md, "The gait
criterion". The measure needs only a recorded `Trajectory`: no physics of its own.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.sim.morphology import LEG_COUNT, Morphology, load_morphology
from sandbox.sim.trajectory import Trajectory

LONG_STEPS = 5000  # the re-simulation, as long as the paper's Figure 4 paths and still-moving's
WINDOW = (1000, 5000)  # control steps measured: after the start-up push of the first 1000
# The criterion's thresholds; why each: docs/reference/gait.md, "The gait criterion".
SWING_RAD = 0.2  # [rad] a joint's cycle is a rise and a fall of at least this much
CYCLE_RATE_HZ = 0.25  # [1/s] a leg cycles when its hip or knee makes this many such cycles a second
CYCLING_LEGS = 3  # legs that must cycle: all four step in a gait; the paper disables one and asks again
CLEARANCE_M = 0.02  # [m] a foot (and the torso) is off the ground when its lowest corner is this high
STEP_SHARE = 0.5  # a cycling foot must step (land, and clear CLEARANCE_M) in more than this share of its strides
SLIP_SHARE = 0.25  # no loaded foot may slide more than this share of the torso's travel
PACE_STEPS, PACE_M = 1000, 1.0  # [m] the torso travels at least this far in every PACE_STEPS steps
TILT_DEG = 45.0  # [deg] the torso's up axis stays within this of the vertical
AIRBORNE_SHARE = 0.05  # samples with no foot on the ground, at most
CONTACT_BAND_M = 0.005  # [m] corners this close to the ground (or to the lowest) count as in contact
GRAVITY = 9.81  # [m/s^2] for the Froude number, which is reported, not judged
HIP_HEIGHT_M = 2.0  # [m] the Froude number's leg length: the MJCF's hips stand 2 m above the soles at q = 0
# Worlds recorded at once: a recorded 5000-step world holds about 1.5 MB on the device and 3 MB
# of float64 host copies, so a batch stays under 40 MB however large the front.
GAIT_BATCH = 8
# A piece of the torso's path is measured by its chord, not by its step-by-step length: the torso
# sways at the stride frequency, and the path of a sway is not travel. 4 s is the period of the
# slowest stride the criterion accepts (CYCLE_RATE_HZ), so a piece spans at least one sway.
TRAVEL_PIECE_S = 4.0


def _rotate(quat: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vectors v (..., 3) rotated by unit quaternions quat (..., 4), (x, y, z, w) as Warp's."""
    u, w = quat[..., :3], quat[..., 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def box_corners(traj: Trajectory, body: int, half_extents: np.ndarray) -> np.ndarray:
    """[m] (T+1, 8, 3) world positions of the 8 corners of box `body` at every sample."""
    signs = np.array([[(i & 1) * 2 - 1, ((i >> 1) & 1) * 2 - 1, ((i >> 2) & 1) * 2 - 1] for i in range(8)], float)
    local = signs * half_extents  # (8, 3), the simulator's corner order (dynamics.box_corner)
    quat = traj.body_quat[:, body, None, :].astype(np.float64)
    return traj.body_pos[:, body, None, :] + _rotate(np.broadcast_to(quat, (len(quat), 8, 4)), local)


def foot_corners(traj: Trajectory, morph: Morphology) -> np.ndarray:
    """[m] (T+1, 4, 8, 3) the corners of every lower limb (the foot: the box that touches)."""
    return np.stack([box_corners(traj, 2 + 2 * leg, morph.body_half_extents[2 + 2 * leg])
                     for leg in range(LEG_COUNT)], axis=1)


def torso_travel(traj: Trajectory, begin: int, end: int) -> float:
    """[m] the torso's horizontal travel over samples [begin, end]: the sum of the chords of its
    path over pieces of TRAVEL_PIECE_S seconds (the last one shorter)."""
    dt = float(traj.t[1] - traj.t[0])
    piece = max(1, int(round(TRAVEL_PIECE_S / dt)))
    marks = np.unique(np.r_[np.arange(begin, end, piece), end])
    xy = traj.torso_pos[marks, :2].astype(np.float64)
    return float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())


def stance_slip(traj: Trajectory, begin: int, end: int, morph: Morphology | None = None):
    """Distance slid by loaded feet and the torso's travel over samples [begin, end].

    Returns (slid, travel): slid [m] (4,) per foot (FL, FR, BL, BR), travel [m] (`torso_travel`).
    A foot slides between two samples when it is in stance (touch) at both: the horizontal
    displacement of its corners that are in contact (below the ground plane or within
    CONTACT_BAND_M of it) at both, averaged over them. A foot that rolls over an edge or a corner
    does not slide (those corners stay put); one that skids or twists does."""
    morph = morph or load_morphology()
    if not 0 <= begin < end <= traj.steps:
        raise ValueError(f"the window [{begin}, {end}] must lie within the trajectory's [0, {traj.steps}]")
    corners = foot_corners(traj, morph)[begin:end + 1]  # (n, 4, 8, 3)
    stance = traj.touch[begin:end + 1] > 0.5  # (n, 4)
    # a stance foot's contact corners: those below the ground plane (the touch sensor's own test),
    # or within CONTACT_BAND_M of it or of the lowest corner, so that a contact model that touches
    # at zero depth (or a touch reported at a small height) finds the same corners as one that sinks
    z = corners[..., 2]
    level = np.maximum(z.min(axis=-1, keepdims=True), 0.0) + CONTACT_BAND_M
    contact = (z <= level) & stance[..., None]  # (n, 4, 8)
    # the corners in contact at both samples; where there are none (the foot has rocked onto
    # another edge), those in contact at the later one, which have just come down
    both = contact[:-1] & contact[1:]  # (n-1, 4, 8)
    both = np.where(both.any(axis=-1, keepdims=True), both, contact[1:])
    step = np.linalg.norm(np.diff(corners[..., :2], axis=0), axis=-1)  # (n-1, 4, 8)
    shared = both.sum(axis=-1)
    slide = np.where(shared > 0, (step * both).sum(axis=-1) / np.maximum(shared, 1), 0.0)
    slide = np.where(stance[:-1] & stance[1:], slide, 0.0)
    return slide.sum(axis=0), torso_travel(traj, begin, end)


def reversals(x: np.ndarray, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """Turning points of x (n,) that reverse by at least `threshold`: (indices, kinds), kind +1 a
    peak, -1 a trough, alternating. A cycle is a rise of `threshold` or more and a fall of as much
    (a zigzag filter): no centre or detrending to choose, drift is not a cycle, and wobbles smaller
    than the threshold never count however fast they are."""
    indices, kinds = [], []
    hi = lo = float(x[0])
    hi_i = lo_i = 0
    direction = 0  # +1 rising (tracking a peak), -1 falling (tracking a trough), 0 not yet known
    for i in range(1, len(x)):
        v = float(x[i])
        if direction >= 0 and v > hi:
            hi, hi_i = v, i
        if direction <= 0 and v < lo:
            lo, lo_i = v, i
        if direction >= 0 and hi - v >= threshold:
            indices.append(hi_i), kinds.append(1)
            direction, lo, lo_i = -1, v, i
        elif direction <= 0 and v - lo >= threshold:
            indices.append(lo_i), kinds.append(-1)
            direction, hi, hi_i = 1, v, i
    return np.array(indices, dtype=int), np.array(kinds, dtype=int)


@dataclasses.dataclass
class LegGait:
    """One leg over the window: its joints' motion, its foot's footfalls."""

    duty_factor: float  # share of the window in stance (touch), Hildebrand's duty factor
    stride_frequency: float  # [Hz] cycles a second of its cycling joint (the wider one), 0 if none
    span: tuple[float, float]  # [rad] hip, knee: 5th to 95th percentile of the angle
    cycle_rate: tuple[float, float]  # [Hz] hip, knee: cycles of SWING_RAD or more a second
    clearance: np.ndarray  # [m] (strides,) per stride of its cycling joint: the foot's highest lowest corner
    landed: np.ndarray  # (strides,) bool: the foot was in stance at some time in the stride
    slid: float  # [m] distance its foot slid while loaded (`stance_slip`)

    @property
    def cycling(self) -> bool:
        return max(self.cycle_rate) >= CYCLE_RATE_HZ

    @property
    def lift_share(self) -> float:
        """Share of its strides in which the foot cleared CLEARANCE_M (nan without strides)."""
        return float(np.mean(self.clearance >= CLEARANCE_M)) if len(self.clearance) else float("nan")

    @property
    def step_share(self) -> float:
        """Share of its strides that are steps: the foot landed and cleared CLEARANCE_M (nan without strides)."""
        return float(np.mean((self.clearance >= CLEARANCE_M) & self.landed)) if len(self.clearance) else float("nan")

    def to_dict(self) -> dict:
        median = float(np.median(self.clearance)) if len(self.clearance) else float("nan")
        return {"duty_factor": self.duty_factor, "stride_frequency": self.stride_frequency,
                "hip_span": self.span[0], "knee_span": self.span[1], "hip_cycle_rate": self.cycle_rate[0],
                "knee_cycle_rate": self.cycle_rate[1], "cycling": self.cycling, "strides": len(self.clearance),
                "lift_share": self.lift_share, "step_share": self.step_share, "clearance_median": median,
                "slid": self.slid}


@dataclasses.dataclass
class Gait:
    """A trajectory's gait over samples [begin, end]."""

    begin: int
    end: int
    duration: float  # [s]
    legs: tuple[LegGait, ...]  # FL, FR, BL, BR
    travel: float  # [m] the torso's (`torso_travel`)
    pace: tuple[float, ...]  # [m] its travel in each PACE_STEPS-step piece of the window
    tilt_max: float  # [deg] the largest angle of the torso's up axis from the vertical
    torso_lowest: float  # [m] the lowest height of a torso corner
    airborne_share: float  # share of samples with no foot on the ground

    @property
    def froude(self) -> float:
        """v^2 / (g h), v the mean speed, h the hip height: under about 0.5 animals walk."""
        return (self.travel / self.duration) ** 2 / (GRAVITY * HIP_HEIGHT_M)

    def to_dict(self) -> dict:
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "legs"}
        return {**fields, "pace": list(self.pace), "froude": self.froude,
                "legs": [leg.to_dict() for leg in self.legs]}


def _leg(angles: np.ndarray, touch: np.ndarray, lowest: np.ndarray, slid: float, duration: float) -> LegGait:
    """One leg from its hip and knee angles (n, 2), touch (n,) and foot's lowest height (n,)."""
    turns = [reversals(angles[:, j], SWING_RAD) for j in range(2)]
    rates = tuple(max(0, len(turns[j][0]) - 1) / 2 / duration for j in range(2))
    span = tuple(float(np.percentile(angles[:, j], 95) - np.percentile(angles[:, j], 5)) for j in range(2))
    clearance, landed, frequency = np.zeros(0), np.zeros(0, dtype=bool), 0.0
    cycling = [j for j in range(2) if rates[j] >= CYCLE_RATE_HZ]
    if cycling:
        j = max(cycling, key=lambda k: span[k])
        troughs = turns[j][0][turns[j][1] == -1]  # a stride: from one trough of the joint to the next
        strides = list(zip(troughs[:-1], troughs[1:]))
        clearance = np.array([lowest[a:b].max() for a, b in strides])
        landed = np.array([touch[a:b].any() for a, b in strides], dtype=bool)
        frequency = rates[j]
    return LegGait(float(touch.mean()), float(frequency), span, rates, clearance, landed, float(slid))


def measure_gait(traj: Trajectory, begin: int = WINDOW[0], end: int = WINDOW[1],
                 morph: Morphology | None = None) -> Gait:
    """The gait of `traj` over samples [begin, end] (at least PACE_STEPS of them)."""
    morph = morph or load_morphology()
    if end - begin < PACE_STEPS:
        raise ValueError(f"a gait is measured over {PACE_STEPS} steps or more, not [{begin}, {end}]")
    slid, travel = stance_slip(traj, begin, end, morph)
    window = slice(begin, end + 1)
    duration = float(traj.t[end] - traj.t[begin])
    lowest = foot_corners(traj, morph)[window, ..., 2].min(axis=-1)  # (n, 4)
    touch = traj.touch[window] > 0.5
    legs = tuple(_leg(traj.joint_angle[window, 2 * leg:2 * leg + 2], touch[:, leg], lowest[:, leg], slid[leg],
                      duration) for leg in range(LEG_COUNT))
    pace = tuple(torso_travel(traj, a, a + PACE_STEPS) for a in range(begin, end - PACE_STEPS + 1, PACE_STEPS))
    quat = traj.body_quat[window, 0].astype(np.float64)
    up_z = 1.0 - 2.0 * (quat[:, 0] ** 2 + quat[:, 1] ** 2)  # the torso's z axis, its world z
    tilt = np.degrees(np.arccos(np.clip(up_z, -1.0, 1.0)))
    torso = box_corners(traj, 0, morph.body_half_extents[0])[window, :, 2].min(axis=-1)
    return Gait(begin, end, duration, legs, travel, pace, float(tilt.max()), float(torso.min()),
                float(np.mean(~touch.any(axis=1))))


@dataclasses.dataclass(frozen=True)
class Part:
    """One part of the criterion: what it asks, the measured value and whether it passed."""

    name: str
    asks: str  # the part in words
    value: float | None  # None: nothing to measure (no cycling legs, an invalid creature)
    relation: str  # ">=", ">", "<=" or "<": how value must stand to threshold
    threshold: float
    unit: str

    @property
    def passed(self) -> bool:
        if self.value is None or np.isnan(self.value):
            return False
        return {">=": self.value >= self.threshold, ">": self.value > self.threshold,
                "<=": self.value <= self.threshold, "<": self.value < self.threshold}[self.relation]

    def to_dict(self) -> dict:
        return {**dataclasses.asdict(self), "passed": self.passed}


@dataclasses.dataclass(frozen=True)
class Verdict:
    parts: tuple[Part, ...]

    @property
    def walks(self) -> bool:
        return all(part.passed for part in self.parts)

    def to_dict(self) -> dict:
        return {"walks": self.walks, "parts": [part.to_dict() for part in self.parts]}


def judge(gait: Gait | None) -> Verdict:
    """The criterion's parts for `gait` (None, an invalid creature: every part without a value)."""
    measured = gait is not None
    cycling = [leg for leg in gait.legs if leg.cycling] if measured else []
    slip = (max(leg.slid for leg in gait.legs) / gait.travel if gait.travel > 0 else float("inf")) if measured else None

    def value(get):
        return float(get()) if measured else None

    return Verdict((
        Part("legs_cycle", f"legs whose hip or knee swings {SWING_RAD:g} rad at {CYCLE_RATE_HZ:g} cycles/s or more",
             value(lambda: len(cycling)), ">=", CYCLING_LEGS, "legs"),
        Part("feet_step", f"the least share of a cycling leg's strides in which its foot lands and clears "
             f"{CLEARANCE_M * 100:g} cm", value(lambda: min(leg.step_share for leg in cycling)) if cycling else None,
             ">", STEP_SHARE, ""),
        Part("feet_grip", "the largest distance a loaded foot slid, over the torso's travel",
             slip, "<=", SLIP_SHARE, ""),
        Part("pace", f"the torso's least travel in {PACE_STEPS} steps", value(lambda: min(gait.pace)),
             ">=", PACE_M, "m"),
        Part("upright", "the torso's largest tilt from upright", value(lambda: gait.tilt_max), "<", TILT_DEG, "deg"),
        Part("torso_clear", "the lowest height of the torso", value(lambda: gait.torso_lowest), ">=", CLEARANCE_M, "m"),
        Part("grounded", "the share of time with no foot on the ground", value(lambda: gait.airborne_share),
             "<=", AIRBORNE_SHARE, ""),
    ))


def trajectories_of(record: dict, worlds) -> list[Trajectory]:
    """The `Trajectory` of each world in `worlds` from a recording `Simulator`'s `records()`."""
    return [Trajectory.from_record(record, w) for w in worlds]


def measure_gaits(genomes, sim=None, threads: int = 1) -> list[Gait | None]:
    """Every genome re-simulated for LONG_STEPS steps, recorded, and its gait over WINDOW; None for
    a genome that is not finite (never simulated) or a creature that went invalid. Batches of
    GAIT_BATCH worlds bound the recording's memory (each world's motion is bitwise its own)."""
    from sandbox.sim.config import SimConfig
    from sandbox.sim.simulator import Controller, Simulator

    gaits: list[Gait | None] = [None] * len(genomes)
    finite = np.flatnonzero(genomes.finite)
    sim = sim or SimConfig()
    morph = load_morphology(sim.mjcf)
    for chunk in np.array_split(finite, max(1, -(-len(finite) // GAIT_BATCH))) if len(finite) else []:
        simulator = Simulator(sim, world_count=len(chunk), steps=LONG_STEPS, record=True)
        batch = simulator.run(Controller.network(genomes[chunk]), threads=threads)
        for w, (k, traj) in enumerate(zip(chunk, trajectories_of(batch.record, range(len(chunk))))):
            gaits[k] = measure_gait(traj, morph=morph) if batch.valid[w] else None
    return gaits
