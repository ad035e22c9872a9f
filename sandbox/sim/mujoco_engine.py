"""A second engine: the same creature, sensors, network and servos simulated in MuJoCo.

MuJoCo loads the shipped MJCF itself, so its bodies, joints, limits and velocity servos (`velocity`
actuators, torque = clamp(kv (u - qd), forcerange), |u| <= ctrlrange) are the file's and its own
contact and friction (elliptic cone) replace the sandbox's compliant corners. What is shared with the
sandbox is everything around the physics:

- the control step (SimConfig.control_dt = 1/60 s) split into `substeps` physics steps of MuJoCo's
  timestep control_dt / substeps (the file's 0.00208333 s at the default 8); targets are held for
  a control step;
- the sensors, read at the start of each control step: the 8 joint angles (raw, or the unit
  encoding) and 4 touches from the lower limbs' contacts with the ground: 1 while MuJoCo reports a
  penetrating contact between the lower limb's box and the ground plane ("contact"), or the foot's normal
  contact force over a quarter of the morphology's standing weight at 9.81 m/s^2 ("force", the
  MJCF's touch sensors); zero for a disabled leg;
- the network (`sandbox.sim.control.network` / `network_readings`), evaluated in NumPy float64 from
  the genome's float32 weights: logistic (or tanh) hidden units gated by rho, the optional direct
  weights w_io and clock weights w_ch, w_co, outputs u = v_max (2 logistic - 1);
- the fitness: the torso's horizontal distance from its start.

`rollouts` simulates a batch of genomes, threads at a time on one shared model (the
transfer_min objective, `sandbox transfer`); `rollout(..., record=True)` also returns the frames
in the sandbox's `Trajectory` layout (`sandbox view --compare-engine mujoco`).

World settings that only the sandbox's contact model has (its stiffnesses, box friction, smoothing)
or that this path does not rebuild (joint orientation, fixed base) are refused by
`check_world`, one line. `mujoco` is imported inside the functions that need it, never at import.
"""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np

from sandbox.errors import UsageError
from sandbox.genome import Genomes
from sandbox.sim import world_options
from sandbox.sim.config import MASS_GROUPS, SimConfig
from sandbox.sim.control import SINE_FREQUENCY, SINE_KNEE_LEAD
from sandbox.sim.morphology import BASE_DIR, BODY_NAMES, LEG_NAMES
from sandbox.sim.trajectory import Trajectory

STANDARD_GRAVITY = 9.81  # [m/s^2] the force touch's scale, as the sandbox's (model.touch_scale)
# The settings this path reproduces, from their declarations (sandbox.sim.world_options); every
# other SimConfig field must keep its default.
REPRODUCED = world_options.names(SimConfig, mujoco="rebuilt")
# The sandbox's own numerics, which MuJoCo replaces by its own (the MJCF's implicitfast integrator):
# a world recorded under either sandbox integrator is rebuilt the same way.
ENGINE_OWN = world_options.names(SimConfig, mujoco="own")


def check_world(sim: SimConfig) -> None:
    """Refuse (UsageError, one line) a world setting that the MuJoCo path cannot reproduce."""
    default = SimConfig()
    changed = [f.name for f in dataclasses.fields(SimConfig)
               if f.name not in REPRODUCED + ENGINE_OWN and getattr(sim, f.name) != getattr(default, f.name)]
    if changed:
        shown = ", ".join(f"{name}={getattr(sim, name)!r}" for name in changed)
        raise UsageError(f"the MuJoCo engine cannot reproduce the world setting {shown} (it has its own contact "
                         f"model and rebuilds only {', '.join(REPRODUCED)})")


@dataclasses.dataclass(frozen=True)
class MujocoOptions:
    """MuJoCo's own settings, which no SimConfig field holds: its spread over them says how far
    one careful model of the creature is from another (the convergence study runs each)."""

    solver: str = "default"  # "default": the MJCF's (Newton, tolerance 1e-8); "tight": Newton, tolerance 1e-12
    # Where a foot's touch reading comes from: "contacts", the ground contacts of the lower limb's box
    # (their normal force, or "penetrating" for the contact reading); "site", the MJCF's touch sensor,
    # a site box 1 cm larger than the lower limb (the normal forces of contacts inside it).
    touch_sensor: str = "contacts"
    # (time constant [s], damping ratio) of every contact, MuJoCo's solref; None: the MJCF's (its
    # default, 0.02 s critically damped). The sandbox's corners are stiffer and less damped.
    solref: tuple[float, float] | None = None

    def __post_init__(self):
        if self.solref is not None and not (len(self.solref) == 2 and all(
                isinstance(v, (int, float)) and 0 < v < 1e3 for v in self.solref)):
            raise UsageError(f"MuJoCo solref must be two positive numbers (time constant, damping ratio), "
                             f"got {self.solref!r}")
        if self.solver not in SOLVERS:
            raise UsageError(f"MuJoCo solver must be one of {', '.join(SOLVERS)}, got {self.solver!r}")
        if self.touch_sensor not in TOUCH_SENSORS:
            raise UsageError(f"MuJoCo touch sensor must be one of {', '.join(TOUCH_SENSORS)}, got {self.touch_sensor!r}")

    @property
    def label(self) -> str:
        solref = "" if self.solref is None else f"/solref {self.solref[0]:g},{self.solref[1]:g}"
        return f"{self.solver}/{self.touch_sensor}{solref}"


SOLVERS = ("default", "tight")
TOUCH_SENSORS = ("contacts", "site")
TIGHT_TOLERANCE = 1e-12
TIGHT_ITERATIONS = 1000


def _mjcf_path(sim: SimConfig) -> pathlib.Path:
    path = pathlib.Path(sim.mjcf)
    return path if path.is_absolute() or path.exists() else BASE_DIR / path


@dataclasses.dataclass
class MujocoWorld:
    """A MuJoCo model set up for one SimConfig, and the indices the control loop reads."""

    model: object  # mujoco.MjModel
    sim: SimConfig
    joint_qpos: np.ndarray  # (8,) int: qpos address of each joint, in the sandbox's joint order
    joint_range: np.ndarray  # [rad] (8, 2) each joint's lower and upper limit
    lower_geoms: np.ndarray  # (4,) int: the lower limbs' geom ids, FL FR BL BR
    leg_of_geom: np.ndarray  # (model.ngeom,) int: the leg (0..3) whose lower limb a geom is, else -1
    ground_geom: int
    leg_on: np.ndarray  # (8,) float: 1 where the joint's leg is enabled
    v_max: np.ndarray  # [rad/s] (8,) the servos' speed limits
    actuators: np.ndarray  # (8,) int: each joint's servo, in the sandbox's joint order
    touch_scale: float  # [1/N] a quarter of the standing weight reads 1
    options: MujocoOptions = MujocoOptions()
    touch_sensors: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4, int))  # (4,) sensordata address


def build_world(sim: SimConfig, options: MujocoOptions = MujocoOptions()) -> MujocoWorld:
    """The MJCF loaded in MuJoCo with the world `sim` applied (checked first)."""
    import mujoco

    check_world(sim)
    model = mujoco.MjModel.from_xml_path(str(_mjcf_path(sim)))
    name = lambda kind, n: mujoco.mj_name2id(model, kind, n)  # noqa: E731
    model.opt.timestep = sim.control_dt / sim.substeps
    if options.solref is not None:
        model.geom_solref[:] = options.solref
    if options.solver == "tight":
        model.opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
        model.opt.tolerance = TIGHT_TOLERANCE
        model.opt.iterations = TIGHT_ITERATIONS
        model.opt.ls_tolerance = TIGHT_TOLERANCE
    model.opt.gravity[:] = (0.0, 0.0, -sim.gravity)
    model.geom_friction[:, 0] = sim.friction  # MuJoCo takes the larger of a pair's two: every geom carries it
    mass = model.body_mass.copy()
    total_mass = float(sum(mass[name(mujoco.mjtObj.mjOBJ_BODY, b)] for b in BODY_NAMES))
    for part, factor in sim.mass_scale:  # a box's inertia scales with its mass
        for body in MASS_GROUPS[part]:
            b = name(mujoco.mjtObj.mjOBJ_BODY, body)
            model.body_mass[b] *= factor
            model.body_inertia[b] *= factor
    joints = [f"{leg}_{j}" for leg in LEG_NAMES for j in ("hip", "knee")]
    actuators = [name(mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in joints]
    model.actuator_ctrlrange[actuators] *= sim.motor_speed_scale
    model.actuator_forcerange[actuators] *= sim.motor_torque_scale
    leg_on = np.array([0.0 if (not sim.motors or leg in sim.disabled_legs) else 1.0
                       for leg in LEG_NAMES for _ in range(2)])
    sensors_on = np.array([0.0 if leg in sim.disabled_legs else 1.0 for leg in LEG_NAMES for _ in range(2)])
    for a, on in zip(actuators, leg_on):
        if not on:  # a passive joint: no servo torque (gain and velocity bias zero), as the sandbox's
            model.actuator_gainprm[a, 0] = 0.0
            model.actuator_biasprm[a, 2] = 0.0
    model.dof_damping[6:] = sim.joint_damping
    ground = name(mujoco.mjtObj.mjOBJ_GEOM, "ground")
    if not sim.ground:
        model.geom_conaffinity[ground] = 0
        model.geom_contype[ground] = 0
    lower_geoms = np.array([name(mujoco.mjtObj.mjOBJ_GEOM, f"{leg}_lower") for leg in LEG_NAMES])
    leg_of_geom = np.full(model.ngeom, -1)
    leg_of_geom[lower_geoms] = np.arange(len(LEG_NAMES))
    return MujocoWorld(
        model=model, sim=sim,
        joint_qpos=np.array([model.jnt_qposadr[name(mujoco.mjtObj.mjOBJ_JOINT, j)] for j in joints]),
        joint_range=np.array([model.jnt_range[name(mujoco.mjtObj.mjOBJ_JOINT, j)] for j in joints]),
        lower_geoms=lower_geoms, leg_of_geom=leg_of_geom,
        ground_geom=ground, leg_on=sensors_on, actuators=np.array(actuators), v_max=model.actuator_ctrlrange[actuators, 1].copy(),
        touch_scale=4.0 / (total_mass * STANDARD_GRAVITY), options=options,
        touch_sensors=np.array([model.sensor_adr[name(mujoco.mjtObj.mjOBJ_SENSOR, f"{leg}_touch")] for leg in LEG_NAMES]))


def read_sensors(world: MujocoWorld, data) -> np.ndarray:
    """(12,) float64: the 8 angles, then the 4 touches, under the world's readings."""
    import mujoco

    sim = world.sim
    angles = data.qpos[world.joint_qpos].copy()
    if sim.angle_encoding == "unit":
        lo, hi = world.joint_range[:, 0], world.joint_range[:, 1]
        angles = 2.0 * (angles - lo) / (hi - lo) - 1.0
    touch = np.zeros(4)
    force = np.zeros(6)
    if world.options.touch_sensor == "site":
        touch = data.sensordata[world.touch_sensors] * world.touch_scale
        if sim.touch != "force":
            touch = (touch > 0).astype(float)
    elif data.ncon:  # the contact list's arrays at once: a wrapper per contact costs more than the physics
        contacts = data.contact
        geom1, geom2 = contacts.geom1, contacts.geom2
        for i in np.flatnonzero((geom1 == world.ground_geom) | (geom2 == world.ground_geom)):
            other = geom2[i] if geom1[i] == world.ground_geom else geom1[i]
            leg = world.leg_of_geom[other]
            if leg < 0:  # a contact of the ground with a box that is no lower limb
                continue
            if sim.touch == "force":
                mujoco.mj_contactForce(world.model, data, i, force)
                touch[leg] += abs(force[0]) * world.touch_scale
            elif contacts.dist[i] < 0:  # penetrating, as the sandbox's "a corner below the ground" (MuJoCo
                touch[leg] = 1.0  # also reports the start pose's feet at z = 0 exactly, which the sandbox reads 0)
    legs = world.leg_on[::2]
    return np.concatenate([angles * world.leg_on, touch * legs])


def logistic(x: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):  # exp(-x) = inf for a very negative x gives 0, as in float32
        return 1.0 / (1.0 + np.exp(-x))


def network(genome: Genomes, sim: SimConfig, v_max: np.ndarray, s: np.ndarray, time: float,
            q: np.ndarray | None = None, joint_range: np.ndarray | None = None) -> np.ndarray:
    """[rad/s] (8,) motor targets of genome 0 from the 12 sensors `s`: `control.network_readings` in
    float64 (position targets need the joint angles `q` and ranges (8, 2))."""
    return Network(genome)(sim, v_max, s, time, q, joint_range)


def low_pass_touch(sim: SimConfig, previous: np.ndarray, s: np.ndarray) -> np.ndarray:
    """`control.low_pass_touch`: the touches (the last 4 of 12) low-passed, the angles as read."""
    a = sim.control_dt / (sim.touch_filter + sim.control_dt)
    return np.concatenate([s[:8], previous[8:] + a * (s[8:] - previous[8:])])


class Network:
    """Genome 0's weights in float64, converted once per rollout rather than at every control step."""

    def __init__(self, genome: Genomes):
        as64 = lambda w: None if w is None else w[0].astype(np.float64)  # noqa: E731
        self.on = genome.rho[0].astype(bool)
        self.w_ih, w_ho = as64(genome.w_ih), as64(genome.w_ho)
        self.w_ho_bias, self.w_ho_on = w_ho[-1], np.where(self.on[:, None], w_ho[:-1], 0.0)
        self.w_ch, self.w_io, self.w_co = as64(genome.w_ch), as64(genome.w_io), as64(genome.w_co)

    def __call__(self, sim: SimConfig, v_max: np.ndarray, s: np.ndarray, time: float,
                 q: np.ndarray | None = None, joint_range: np.ndarray | None = None) -> np.ndarray:
        clock = np.zeros(2)
        if sim.clock_frequency > 0:
            phase = 2.0 * np.pi * sim.clock_frequency * time
            clock = np.array([np.sin(phase), np.cos(phase)])
        a = self.w_ih[12] + s @ self.w_ih[:12]
        if self.w_ch is not None:
            a = a + clock @ self.w_ch
        h = np.tanh(a) if sim.hidden_activation == "tanh" else logistic(a)
        out = self.w_ho_bias + np.where(self.on, h, 0.0) @ self.w_ho_on
        if self.w_io is not None:
            out = out + s @ self.w_io
        if self.w_co is not None:
            out = out + clock @ self.w_co
        if sim.motor_targets == "position":
            lo, hi = joint_range[:, 0], joint_range[:, 1]
            return np.clip(sim.position_gain * (lo + (hi - lo) * logistic(out) - q), -v_max, v_max)
        return v_max * (2.0 * logistic(out) - 1.0)


@dataclasses.dataclass
class MujocoRollout:
    distance: float  # [m] horizontal torso distance from its start; 0 if invalid
    valid: bool  # False once the state is non-finite or beyond the world's max_position / max_speed
    torso_path: np.ndarray  # [m] (T+1, 3) the torso centre at the start of each control step, and at the end
    # every sample in the sandbox's `Trajectory` layout, up to the last valid one; None unless recorded
    trajectory: Trajectory | None = None
    # [N] (samples, 5) when recorded: the ground's normal force on each lower limb (FL FR BL BR), then on
    # every other box together, from the contact list at each sample
    ground_force: np.ndarray | None = None


def sine_gait(v_max: np.ndarray, time: float) -> np.ndarray:
    """[rad/s] (8,) the built-in open-loop trot, as `sandbox.sim.control.sine_gait`."""
    phase = 2.0 * np.pi * SINE_FREQUENCY * time + np.array([0.0, np.pi, np.pi, 0.0])  # FL BR with, FR BL against
    u = np.stack([-np.sin(phase), np.sin(phase + SINE_KNEE_LEAD)], axis=1).reshape(8)
    return v_max * u


def rollout(genome: Genomes | str | None, steps: int, sim: SimConfig | None = None, world: MujocoWorld | None = None,
            record: bool = False) -> MujocoRollout:
    """Simulate genome 0 of `genome` (None or "zero": hold zero targets; "sine": the built-in trot)
    for `steps` control steps in MuJoCo; in `world` if given (it is only read, so threads may share
    one), else one built for `sim`. `record` keeps every sample as a `Trajectory`."""
    import mujoco

    sim = world.sim if world is not None else (sim or SimConfig())
    if isinstance(genome, Genomes) and sim.clock_frequency > 0 and genome.w_ch is None:
        raise UsageError("clock_frequency > 0 needs genomes with clock weights (a method's --clock-inputs on)")
    world = world if world is not None else build_world(sim)
    model = world.model
    data = mujoco.MjData(model)
    data.qpos[2] += sim.drop_height
    data.qpos[world.joint_qpos] = sim.start_fold * np.tile([-1.0, 1.0], 4)  # hips forward, knees back: feet flat
    mujoco.mj_forward(model, data)
    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    actuators = world.actuators
    path = np.zeros((steps + 1, 3))
    recorder = _Recorder(world, steps) if record else None
    net = Network(genome) if isinstance(genome, Genomes) else None
    history = []
    valid = True
    for t in range(steps):
        path[t] = data.xpos[torso]
        if recorder is not None:
            recorder.sample(t, data)
        s = read_sensors(world, data)
        if sim.touch_filter > 0 and history:
            s = low_pass_touch(sim, history[-1], s)
        history.append(s)
        s = history[max(t - sim.sensor_delay, 0)]
        if net is not None:
            u = net(sim, world.v_max, s, t * sim.control_dt, data.qpos[world.joint_qpos], world.joint_range)
        else:
            u = sine_gait(world.v_max, t * sim.control_dt) if genome == "sine" else np.zeros(8)
        data.ctrl[actuators] = u
        mujoco.mj_step(model, data, nstep=sim.substeps)
        # MuJoCo resets a state whose acceleration is not finite or huge and goes on from the reset
        # pose (a "Nan, Inf or huge value in QACC" warning): that rollout blew up, however sane it looks
        blew_up = data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0
        if blew_up or not (np.all(np.isfinite(data.qpos)) and np.abs(data.qpos[:3]).max() <= sim.max_position
                           and np.abs(data.qvel).max() <= sim.max_speed):
            valid = False
            path[t + 1:] = np.nan
            break
    else:
        path[steps] = data.xpos[torso]
        if recorder is not None:
            recorder.sample(steps, data)
    distance = float(np.hypot(*(path[steps, :2] - path[0, :2]))) if valid else 0.0
    if recorder is None:
        return MujocoRollout(distance, valid, path)
    return MujocoRollout(distance, valid, path, recorder.trajectory(sim.control_dt), recorder.ground_force[:recorder.samples])


def rollouts(genomes: Genomes, steps: int, sim: SimConfig, threads: int = 1, record: bool = False,
             options: MujocoOptions = MujocoOptions()) -> list[MujocoRollout]:
    """Every genome's `rollout`, `threads` at a time in one shared world. mj_step releases the GIL
    (the network and the sensors, in Python, do not), so threads overlap the physics; each genome's
    result does not depend on `threads`."""
    import concurrent.futures

    world = build_world(sim, options)
    if threads == 1 or len(genomes) < 2:
        return [rollout(genomes[i], steps, world=world, record=record) for i in range(len(genomes))]
    with concurrent.futures.ThreadPoolExecutor(threads) as pool:
        return list(pool.map(lambda i: rollout(genomes[i], steps, world=world, record=record), range(len(genomes))))


class _Recorder:
    """The sandbox's trajectory arrays, filled one sample at a time: box centres (the geoms'
    positions; every box geom sits unrotated in its body), the bodies' orientations, the joint
    angles and the feet's contacts (as the "contact" reading: 1 while penetrating the ground)."""

    def __init__(self, world: MujocoWorld, steps: int):
        import mujoco

        model = world.model
        self.world = world
        self.geoms = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, b) for b in BODY_NAMES])
        self.bodies = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in BODY_NAMES])
        self.body_pos = np.zeros((steps + 1, len(BODY_NAMES), 3))
        self.body_quat = np.zeros((steps + 1, len(BODY_NAMES), 4))
        self.joint_angle = np.zeros((steps + 1, 8))
        self.touch = np.zeros((steps + 1, 4))
        self.ground_force = np.zeros((steps + 1, 5))
        self.samples = 0

    def sample(self, t: int, data) -> None:
        self.body_pos[t] = data.geom_xpos[self.geoms]
        self.body_quat[t] = data.xquat[self.bodies][:, [1, 2, 3, 0]]  # MuJoCo's (w, x, y, z) to (x, y, z, w)
        self.joint_angle[t] = data.qpos[self.world.joint_qpos]
        import mujoco

        force = np.zeros(6)
        for i in range(data.ncon):
            contact = data.contact[i]
            if self.world.ground_geom not in (contact.geom1, contact.geom2):
                continue
            other = contact.geom2 if contact.geom1 == self.world.ground_geom else contact.geom1
            leg = self.world.leg_of_geom[other]
            if contact.dist < 0 and leg >= 0:
                self.touch[t, leg] = 1.0
            mujoco.mj_contactForce(self.world.model, data, i, force)
            self.ground_force[t, leg if leg >= 0 else 4] += abs(force[0])
        self.samples = t + 1

    def trajectory(self, control_dt: float) -> Trajectory:
        n = self.samples
        return Trajectory(t=np.arange(n) * control_dt, torso_pos=self.body_pos[:n, 0].copy(),
                          body_pos=self.body_pos[:n], body_quat=self.body_quat[:n],
                          joint_angle=self.joint_angle[:n], touch=self.touch[:n])
