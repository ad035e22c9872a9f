"""The convergence study's settings: one frozen dataclass, stored as DIR/study.json."""

from __future__ import annotations

import dataclasses

DEFAULT_SUBSTEPS = 8  # the step every other study simulates at (SimConfig.substeps)


@dataclasses.dataclass(frozen=True)
class ConvergenceConfig:
    # the sandbox's physics steps, as substeps of the 1/60 s control step (4: 4.2 ms .. 128: 0.13 ms)
    substeps: tuple[int, ...] = (4, 8, 16, 32, 64, 128)
    # MuJoCo's steps with its default solver and contact touch; the other three option pairs run at
    # the default step only (their spread there is what one careful model differs from another by)
    mujoco_substeps: tuple[int, ...] = (8, 16, 32, 64)
    steps: int = 5000  # control steps of every motion (the paper's Figure 4 paths)
    episode: int = 500  # the paper's fitness episode, whose distance is reported beside the long one
    runs: int = 50  # paper-setting PDE runs whose best members join the reference set
    first_seed: int = 300  # their seeds: first_seed .. first_seed + runs - 1 (no other study's)
    fine_runs: int = 10  # of those seeds, how many are evolved again at a 4x finer step
    population: int = 30  # the paper's settings of every reference run
    generations: int = 20
    crossover: float = 0.2
    mutation: float = 0.1
    mujoco: bool = True  # False: the sandbox's cells only (no MuJoCo installed, or a quick look)

    def __post_init__(self):
        from sandbox.errors import UsageError

        for name, least in (("runs", 2), ("steps", 2), ("episode", 1), ("first_seed", 0), ("population", 3),
                            ("generations", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise UsageError(f"{name} must be an integer of at least {least}, got {value!r}")
        if DEFAULT_SUBSTEPS not in self.substeps or 4 * DEFAULT_SUBSTEPS not in self.substeps:
            raise UsageError(f"substeps must include the default {DEFAULT_SUBSTEPS} and 4x finer "
                             f"{4 * DEFAULT_SUBSTEPS}, got {self.substeps}")
        if any(not (isinstance(s, int) and 1 <= s <= 1000) for s in self.substeps + self.mujoco_substeps):
            raise UsageError("every substep count must be an integer in [1, 1000]")
        if self.mujoco and DEFAULT_SUBSTEPS not in self.mujoco_substeps:
            raise UsageError(f"mujoco substeps must include the default {DEFAULT_SUBSTEPS}")
        if not (1 <= self.episode < self.steps):
            raise UsageError(f"episode must lie in [1, steps), got {self.episode} of {self.steps}")
        if not (0 <= self.fine_runs <= self.runs):
            raise UsageError(f"fine_runs must lie in [0, runs], got {self.fine_runs}")

    @property
    def seeds(self) -> range:
        return range(self.first_seed, self.first_seed + self.runs)

    def to_dict(self) -> dict:
        data = dataclasses.asdict(self)
        return {k: list(v) if isinstance(v, tuple) else v for k, v in data.items()}


# A smoke test of the whole pipeline: two tiny runs, short motions, three steps, one MuJoCo step.
TINY = ConvergenceConfig(substeps=(8, 16, 32), mujoco_substeps=(8,), steps=120, episode=60, runs=2, fine_runs=1,
                         population=6, generations=2)
