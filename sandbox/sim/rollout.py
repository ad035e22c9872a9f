"""The simulator's public face: simulate one controller, or score a batch of genomes.

    result = rollout("sine", steps=500)            # a built-in gait: zero, off, sine
    result = rollout(load_genome("g.npz"))         # a genome
    scores = evaluate_genomes(genomes, threads=2)  # fitness of a population
    scores = evaluate_in_worlds(genomes, worlds)   # (n, W): every genome in every world, one batch

The fitness is the paper's: the horizontal (x-y) distance of the torso from its start after
`steps` control steps; a creature whose state became non-finite or absurd scores 0.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox import files
from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError, check_positive_int
from sandbox.genome import Genomes, Scores
from sandbox.sim.trajectory import Trajectory

GAITS = ("zero", "off", "sine")
OFF_GAIT_FOLD = 0.01  # [rad]


@dataclasses.dataclass
class RolloutResult:
    distance: float  # [m]
    valid: bool
    final_torso: np.ndarray  # [m] (3,)
    steps: int
    dt: float  # [s] control step
    sim: SimConfig
    trajectory: Trajectory | None
    motor_u: np.ndarray | None  # [rad/s] (T, 8) targets applied

    def summary(self) -> dict:
        return {
            "distance": self.distance,
            "final_torso": [float(x) for x in self.final_torso],
            "steps": self.steps,
            "dt": self.dt,
            "valid": self.valid,
            "sim": self.sim.to_dict(),
            "versions": files.versions(),
        }


def _controller_and_config(controller, sim: SimConfig):
    from sandbox.sim.simulator import Controller

    if isinstance(controller, Genomes):
        return Controller.network(controller), sim
    if isinstance(controller, str):
        if controller not in GAITS:
            raise UsageError(f"unknown gait {controller!r}; choose from {', '.join(GAITS)}")
        if controller == "off":
            # Standing with passive joints is an unstable equilibrium that a symmetric simulation
            # keeps forever; a 0.01 rad fold (unless one is set) lets it collapse as it would.
            return Controller.zero(), sim.replace(motors=False, start_fold=sim.start_fold or OFF_GAIT_FOLD)
        return (Controller.sine() if controller == "sine" else Controller.zero()), sim
    if isinstance(controller, Controller):
        return controller, sim
    raise TypeError(f"cannot simulate a {type(controller).__name__}")


def check_steps(steps: int) -> int:
    if isinstance(steps, (bool, np.bool_)) or not (isinstance(steps, (int, np.integer)) and 1 <= steps <= 1_000_000):
        raise UsageError(f"steps must be an integer in [1, 1000000], got {steps}")
    return int(steps)


def rollout(controller, steps: int = 500, sim: SimConfig | None = None, record: bool = True) -> RolloutResult:
    """Simulate one creature; `controller` is a gait name, a Genomes batch of one or a Controller."""
    from sandbox.sim.simulator import Simulator

    steps = check_steps(steps)
    ctrl, cfg = _controller_and_config(controller, sim or SimConfig())
    if isinstance(controller, Genomes) and len(controller) != 1:
        raise UsageError("rollout simulates one genome; use evaluate_genomes for a batch")
    simulator = Simulator(cfg, world_count=1, steps=steps, record=record)
    batch = simulator.run(ctrl)
    trajectory = None
    motor_u = None
    if record:
        rec = batch.record
        trajectory = Trajectory.from_record(rec, 0)
        motor_u = rec["motor_u"][0]
    return RolloutResult(float(batch.distance[0]), bool(batch.valid[0]), batch.final_torso[0], steps,
                         cfg.control_dt, cfg, trajectory, motor_u)


def evaluate_genomes(genomes: Genomes, steps: int = 500, sim: SimConfig | list[SimConfig] | None = None,
                     threads: int = 1, objective=None) -> Scores:
    """Distance and validity of every genome, each in its own world of one batched simulation:
    `sim`'s (one for all), or genome k in world `sim[k]` (a list of one per genome).

    `objective` (`sandbox.sim.objectives.Objective`; None: the paper's distance) replaces the
    distance by what it scores; long_episode simulates its own episode length instead of `steps`.
    transfer_min, which simulates in MuJoCo too, is scored a floor above, by
    `sandbox.sim.transfer_min.transfer_min_scores` (the evolution's `Evaluator` dispatches to it)."""
    from sandbox.sim.simulator import Controller, Simulator

    if not isinstance(genomes, Genomes):
        raise TypeError(f"genomes must be a sandbox.genome.Genomes batch, not {type(genomes).__name__} "
                        "(Genomes(w_ih, w_ho, rho) builds one; load_genome reads a file)")
    if isinstance(sim, (list, tuple)):
        if len(sim) != len(genomes) or not all(isinstance(c, SimConfig) for c in sim):
            raise TypeError(f"sim must list one SimConfig per genome ({len(genomes)})")
        sim = list(sim)
    elif sim is not None and not isinstance(sim, SimConfig):
        raise TypeError(f"sim must be a SimConfig, not {type(sim).__name__} "
                        "(a dict of settings: SimConfig(**settings) or SimConfig.from_dict(settings))")
    check_positive_int("threads", threads)
    steps = check_steps(steps)
    if objective is not None and objective.uses_mujoco:
        raise ValueError(f"objective {objective.spec} simulates in MuJoCo too: "
                         "sandbox.sim.transfer_min.transfer_min_scores scores it")
    if objective is not None and objective.is_distance:
        steps, objective = check_steps(objective.episode_steps(steps)), None
    if not genomes.finite.all():
        return _scored_where_finite(genomes, steps, sim, threads, objective)
    if len(genomes) == 0:
        return Scores(np.zeros(0), np.zeros(0, dtype=bool))
    path = () if objective is None else objective.check(steps).path_steps(steps)
    simulator = Simulator(sim or SimConfig(), world_count=len(genomes), steps=steps, checkpoints=path[1:-1])
    batch = simulator.run(Controller.network(genomes), threads=threads)
    if objective is None:
        return Scores(batch.distance, batch.valid)
    start = simulator.start.numpy().astype(np.float64)[:, None]
    xy = np.concatenate([start, simulator.checkpoint_torso, batch.final_torso[:, None]], axis=1)[..., :2]
    return Scores(np.where(batch.valid, objective.score(xy), 0.0), batch.valid)


def _scored_where_finite(genomes: Genomes, steps: int, sim, threads: int, objective=None) -> Scores:
    """A genome with a non-finite weight is invalid (distance 0) and never simulated: its network's
    outputs would be NaN, which the servos turn into a plausible-looking walk."""
    finite = genomes.finite
    distance, valid = np.zeros(len(genomes)), np.zeros(len(genomes), dtype=bool)
    kept = np.flatnonzero(finite)
    part = evaluate_genomes(genomes[kept], steps, [sim[k] for k in kept] if isinstance(sim, list) else sim, threads,
                            objective)
    distance[finite], valid[finite] = part.distance, part.valid
    return Scores(distance, valid)


def evaluate_in_worlds(genomes: Genomes, worlds: list[SimConfig], steps: int = 500, threads: int = 1,
                       objective=None) -> Scores:
    """Every genome in every world, as the n x W creatures of one batched simulation (genome k in
    world w is creature k W + w): distance and valid of shape (n, W), each bitwise the genome's
    score in that world simulated alone."""
    n, count = len(genomes), len(worlds)
    if count == 0:
        raise UsageError("no worlds to simulate")
    scores = evaluate_genomes(genomes[np.repeat(np.arange(n), count)], steps, list(worlds) * n, threads, objective)
    return Scores(np.reshape(scores.distance, (n, count)), np.reshape(scores.valid, (n, count)))
