"""Guided evolution: PDE whose children get extra noise shaped by recent gradients of the distance.

Maheswaranathan, Metz, Tucker, Choi & Sohl-Dickstein (ICML 2019), "Guided evolutionary strategies:
augmenting random search with surrogate gradients", section 3.1: the search distribution

    e = sigma sqrt(alpha / n) N(0, I_n) + sigma sqrt((1 - alpha) / k) Q N(0, I_k)

with n the number of weights (13 H + 8 (H + 1) = 323 for H = 15) and Q (n, k) an orthonormal basis
of the last k gradients, so that E|e|^2 = sigma^2 whatever alpha: alpha = 1 is isotropic noise,
alpha -> 0 searches only the gradient subspace. The gradient says where to look and PDE's
selection decides what survives, so a biased gradient (exact contact, truncated windows) wastes
some children instead of taking a wrong step, which is Guided ES's argument for it.

Each generation PDE asks for children (crossover and mutation, the paper's eqs 1-9), then e is
added to each child's active weights: the w_ih columns and w_ho rows of units with rho = 1 and the
output biases (the switches stay evolutionary; a switched-off unit's weights do not act, so noise
there would only drift). The random initial population gets none, and neither does a generation
before the first gradient. After the driver's evaluation, every `every` generations the tape
gradient (`sandbox.grad.tape.GradientSimulator`: windows of `horizon` steps covering the episode,
truncated back-propagation as `sandbox.grad.finetune` does) is taken at the farthest valid child and
joins the last k. Non-finite entries are zeroed; a zero gradient is dropped.

Cost: each gradient's forward creature-steps (to reach the window starts) and differentiated ones,
returned by `tell`; `next_cost` includes one gradient whenever the next generation takes one, so a
budget is never overrun. Every random draw comes from the rng passed to ask.

Defaults (`GuidedConfig`) from a quick measurement at the paper's budget, 5 seeds, median
hypervolume (docs/studies/methods-settings.md): sigma 0.3 alpha 0.5: 49.9; sigma 1.0 alpha 0.5: 51.3; sigma 0.3
alpha 0.1: 51.6 (the default); sigma 1.0 alpha 0.5 every 3: 48.5; pure PDE 54.3. The differences
are within the seeds' spread (IQR about 5 to 10).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.errors import check_all
from sandbox.genome import active_mask, unflatten_all
from sandbox.grad.tape import window_starts
from sandbox.evolution.cost import Cost
from sandbox.evolution.methods import pde
from sandbox.evolution.methods.pde import PDE, children


@dataclasses.dataclass(frozen=True)
class GuidedConfig:
    option_prefix = "guided"  # its settings are --guided-alpha, ... (sandbox.evolution.methods.settings)
    alpha: float = 0.1  # share of the noise's variance outside the gradient subspace, [0, 1] (Guided ES: 0.5)
    sigma: float = 0.3  # noise scale, E|e|^2 = sigma^2, > 0 (PDE's mutation at MR 0.1 has E|e|^2 = 0.32)
    k: int = 3  # gradients kept: the subspace's dimension, >= 1 (Guided ES: 1 to 10)
    horizon: int | None = 50  # tape window [control steps], >= 1; None: the whole episode on one tape
    every: int = 1  # take a gradient every `every`-th generation (the initial population is 0), >= 1

    def __post_init__(self):
        check_all([
            (0 <= self.alpha <= 1, f"guided alpha must be in [0, 1], not {self.alpha}"),
            (self.sigma > 0 and np.isfinite(self.sigma), f"guided sigma must be a positive number, not {self.sigma}"),
            (self.k >= 1, f"guided k must be >= 1, not {self.k}"),
            (self.horizon is None or self.horizon >= 1, f"guided horizon must be >= 1, not {self.horizon}"),
            (self.every >= 1, f"guided every must be >= 1, not {self.every}"),
        ])


@dataclasses.dataclass(frozen=True)
class GuidedState:
    pde: pde.PDEState
    gradients: tuple = ()  # the last k gradients, unit vectors (n,) float64 in `sandbox.genome.flat_weights` order
    taken: int = 0  # gradients computed so far (zero ones included)


def orthonormal_basis(gradients) -> np.ndarray:
    """Q (n, j), j <= len(gradients): an orthonormal basis of their span (near-parallel ones dropped)."""
    G = np.column_stack(gradients)
    Q, R = np.linalg.qr(G)
    diagonal = np.abs(np.diag(R))
    return Q[:, diagonal > 1e-8 * diagonal.max()]


def guided_noise(rng: np.random.Generator, Q: np.ndarray, count: int, alpha: float, sigma: float) -> np.ndarray:
    """e (count, n) of Guided ES: sigma sqrt(alpha/n) N(0, I_n) + sigma sqrt((1-alpha)/k) Q N(0, I_k)."""
    n, k = Q.shape
    isotropic = rng.standard_normal((count, n))
    subspace = rng.standard_normal((count, k)) @ Q.T
    return sigma * np.sqrt(alpha / n) * isotropic + sigma * np.sqrt((1 - alpha) / k) * subspace


class Guided(PDE):
    name = "guided"
    uses_gradients = True

    @dataclasses.dataclass(frozen=True)
    class Config(PDE.Config, GuidedConfig):
        def __post_init__(self):
            PDE.Config.__post_init__(self)
            GuidedConfig.__post_init__(self)

    def __init__(self, config: pde.PDEConfig, guided: GuidedConfig = GuidedConfig()):
        super().__init__(config)
        self.guided = guided
        self._simulator = None  # a GradientSimulator, built at the first gradient and reused

    @classmethod
    def build(cls, config: Guided.Config, seed: int) -> Guided:
        return cls(config, config)  # a Guided.Config is a PDEConfig and a GuidedConfig

    def init(self, rng):
        return GuidedState(pde.init(self.config, rng))

    def ask(self, rng, state):
        X = pde.ask(rng, state.pde)
        if state.pde.X is None or not state.gradients:
            return X
        Q = orthonormal_basis(state.gradients)
        extras = tuple(X.extras())
        e = guided_noise(rng, Q, len(X), self.guided.alpha, self.guided.sigma) * active_mask(X.rho, extras)
        e_ih, e_ho, e_extras = unflatten_all(e, X.hidden_max, extras)
        moved = {name: getattr(X, name) + e_extras[name] for name in extras}
        return dataclasses.replace(X, w_ih=X.w_ih + e_ih, w_ho=X.w_ho + e_ho, **moved)

    def _takes_gradient(self, state: GuidedState) -> bool:
        return state.pde.generation % self.guided.every == 0

    def gradient_cost(self, steps: int) -> Cost:
        """What one gradient of a `steps`-step episode costs: the forward run to the last window
        start, then every window on the tape (the counts `GradientSimulator` reports)."""
        starts = window_starts(steps, self.guided.horizon)
        horizon = steps if len(starts) == 1 else self.guided.horizon
        return Cost(forward_steps=starts[-1], differentiated_steps=len(starts) * horizon)

    def next_cost(self, state, evaluator) -> Cost:
        count = children(state.pde)
        cost = Cost(forward_steps=count * evaluator.genome_steps)
        if count and self._takes_gradient(state):
            cost = cost + self.gradient_cost(evaluator.steps)
        return cost

    def tell(self, rng, state, X, scores, evaluator):
        told = pde.tell(state.pde, X, scores)
        valid = np.asarray(scores.valid, bool) & np.isfinite(scores.distance)
        gradients, taken, spent = state.gradients, state.taken, Cost()
        if self._takes_gradient(state) and valid.any():
            best = int(np.flatnonzero(valid)[np.argmax(np.asarray(scores.distance)[valid])])
            result = self._gradient_simulator(evaluator)(X[[best]])
            spent = Cost(result.forward_steps, result.differentiated_steps)
            taken += 1
            g = np.nan_to_num(result.flat()[0], nan=0.0, posinf=0.0, neginf=0.0)
            norm = np.linalg.norm(g)
            if norm > 0 and np.isfinite(norm):
                gradients = (gradients + (g / norm,))[-self.guided.k:]
        return GuidedState(told, gradients, taken), spent

    def _gradient_simulator(self, evaluator):
        from sandbox.sim.config import SimConfig
        from sandbox.grad.tape import GradientSimulator

        sim = evaluator.sim or SimConfig()
        key = (sim, evaluator.steps)
        if self._simulator is None or self._simulator[0] != key:
            self._simulator = (key, GradientSimulator(sim, 1, evaluator.steps, self.guided.horizon))
        return self._simulator[1]

    def objectives(self, state):
        return pde.state_objectives(state.pde)

    def controllers(self, state):
        return state.pde.X

    def counters(self, state) -> dict:
        return {**super().counters(state.pde), "gradients": state.taken}
