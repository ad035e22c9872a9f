"""What an episode scores: the paper's distance, or an objective that pays for a gait.

    objective = Objective.parse("min_windows:5")
    objective.path_steps(500)               # (0, 100, 200, 300, 400, 500): where the torso is sampled
    objective.score(xy)                     # (n,) from the torso's horizontal path xy (n, len, 2) [m]

p(t) is the torso's horizontal (x, y) position after t control steps of a T-step episode; |.| the
Euclidean norm. Every objective is maximised, is 0 for an invalid creature, and is measured at
no extra simulation: only the torso's position at a few steps is kept (`Simulator` checkpoints).

distance           |p(T) - p(0)|, the paper's fitness (Teo & Abbass 2002), the default; computed by
                   the simulator's own distance kernel, so its results are bitwise unchanged.
last_window:L      |p(T) - p(T - L)|, the displacement over the last L <= T steps (default 100): the
                   sliding speed window of old Revolve (ci-group/revolve, pyrevolve's
                   `online_old_revolve` fitness over the robot manager's `speed_window`), times the
                   window's length. Alone it can select a push timed to the window.
weighted_windows:K K * sum_k w_k d_k with d_k = |p(kT/K) - p((k-1)T/K)|, k = 1..K (default 5), and
                   w_k = 2k / (K(K+1)) (proportional to k, summing to 1): Sims (1994), "giving the
                   velocities during the final phase of the test period a stronger relative weight".
                   A straight walk at constant speed scores its distance.
min_windows:K      K * min_k d_k (default K = 5): zero for anything that stops in some window, a
                   straight constant-speed walk scores its distance.
long_episode:S     |p(S) - p(0)| over an episode of S steps instead of T (default 2500): every
                   evaluation costs S creature-steps, and budgets count them (`episode_steps`).
transfer_min       min(|p(T) - p(0)| in the sandbox, the same in MuJoCo), beyond the paper (after Koos,
                   Mouret & Doncieux 2013, `sandbox.sim.transfer_min`): the only objective that
                   simulates a second engine, at T MuJoCo creature-steps per evaluation besides the
                   sandbox's T; needs the `mujoco` extra. Also spelt transfer-min.
Window boundaries are k*T//K (integer steps); K must not exceed T. A name may be spelt with
hyphens for underscores (min-windows:5); the spec recorded is the underscored one.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.errors import UsageError

DEFAULT_PARAMETER = {"distance": None, "last_window": 100, "weighted_windows": 5, "min_windows": 5,
                     "long_episode": 2500, "transfer_min": None}
OBJECTIVES = tuple(DEFAULT_PARAMETER)
PARAMETER_MEANING = {"last_window": "window length L [steps]", "weighted_windows": "window count K",
                     "min_windows": "window count K", "long_episode": "episode length S [steps]"}
MAX_STEPS = 1_000_000


@dataclasses.dataclass(frozen=True)
class Objective:
    name: str = "distance"  # one of OBJECTIVES
    parameter: int | None = None  # see PARAMETER_MEANING; None for distance

    @staticmethod
    def parse(spec: str) -> "Objective":
        """`NAME` (its default parameter) or `NAME:N`; a bad spec is a `UsageError`."""
        name, _, given = str(spec).partition(":")
        name = name.replace("-", "_")
        if name not in DEFAULT_PARAMETER:
            raise UsageError(f"unknown objective {name!r}; choose from {', '.join(OBJECTIVES)}")
        if DEFAULT_PARAMETER[name] is None:
            if given:
                raise UsageError(f"the {name} objective takes no parameter")
            return Objective(name)
        try:
            parameter = int(given) if given else DEFAULT_PARAMETER[name]
        except ValueError:
            raise UsageError(f"objective {name}'s {PARAMETER_MEANING[name]} must be an integer, not {given!r}") from None
        if not 1 <= parameter <= MAX_STEPS or (name in ("weighted_windows", "min_windows") and parameter < 2):
            raise UsageError(f"objective {name}'s {PARAMETER_MEANING[name]} must be in "
                             f"[{2 if 'windows' in name else 1}, {MAX_STEPS}], not {parameter}")
        return Objective(name, parameter)

    @property
    def spec(self) -> str:
        """The canonical text, as run.json and sweep.csv record it."""
        return self.name if self.parameter is None else f"{self.name}:{self.parameter}"

    @property
    def is_distance(self) -> bool:
        """Scored as the paper's distance by the simulator's kernel (long_episode too, over S steps)."""
        return self.name in ("distance", "long_episode")

    @property
    def uses_mujoco(self) -> bool:
        """Also simulated in MuJoCo (transfer_min): scored by `sandbox.sim.transfer_min`, not `score`."""
        return self.name == "transfer_min"

    def mujoco_steps(self, steps: int) -> int:
        """MuJoCo control steps one evaluation simulates (and costs, apart from the sandbox's)."""
        return steps if self.uses_mujoco else 0

    def episode_steps(self, steps: int) -> int:
        """Control steps one evaluation simulates (and costs)."""
        return self.parameter if self.name == "long_episode" else steps

    def check(self, steps: int, sim=None) -> "Objective":
        """This objective, if it fits a `steps`-step episode (and, for transfer_min, MuJoCo is
        installed and can rebuild the world `sim`, None: the default one); else a `UsageError`."""
        if self.uses_mujoco:
            from sandbox.sim.transfer_min import check_available

            check_available(sim)
        if self.name == "last_window" and self.parameter > steps:
            raise UsageError(f"objective last_window:{self.parameter} needs episodes of at least {self.parameter} "
                             f"steps, not {steps}")
        if self.name in ("weighted_windows", "min_windows") and self.parameter > steps:
            raise UsageError(f"objective {self.spec} needs episodes of at least {self.parameter} steps, not {steps}")
        return self

    def path_steps(self, steps: int) -> tuple[int, ...]:
        """The control steps, 0 and the episode's end included, at which the torso is sampled."""
        T = self.episode_steps(steps)
        if self.name == "last_window":  # a window of the whole episode starts at 0, already sampled
            return (0, T - self.parameter, T) if self.parameter < T else (0, T)
        if self.name in ("weighted_windows", "min_windows"):
            return tuple(k * T // self.parameter for k in range(self.parameter + 1))
        return (0, T)

    def score(self, xy: np.ndarray) -> np.ndarray:
        """(n,) from the torso's horizontal positions xy (n, len(path_steps), 2) [m]."""
        xy = np.asarray(xy, dtype=np.float64)
        if self.name == "last_window":  # from T - L (or 0, for L = T) to T
            return _norm(xy[:, -1] - xy[:, -2])
        if self.name in ("weighted_windows", "min_windows"):
            d = _norm(np.diff(xy, axis=1))  # (n, K) window displacements
            K = d.shape[1]
            if self.name == "min_windows":
                return K * d.min(axis=1)
            w = 2.0 * np.arange(1, K + 1) / (K * (K + 1))
            return K * (d @ w)
        return _norm(xy[:, -1] - xy[:, 0])


def _norm(v: np.ndarray) -> np.ndarray:
    return np.hypot(v[..., 0], v[..., 1])
