"""Gradient estimators of the fitness w.r.t. a genome's weights: one interface, each a setting, each
with its cost counted in creature-steps.

    config = EstimatorConfig(kind="alpha", samples=16, sigma=0.05)
    est = estimate(genomes, config, sim, steps=100, rng=np.random.default_rng(0), grad_cost=GRAD_COST)
    est.d_w_ih, est.d_w_ho   # (n, 13, H), (n, H+1, 8) float64: d objective / d weights, genome shapes
    est.cost                 # creature-steps: a forward step counts 1, a differentiated one grad_cost
    est.info["alpha"]        # per-genome diagnostics, each (n,)

`grad_cost` is the measured (tape forward + backward) / forward time of a creature-step (`sandbox
bench --grad`; `sandbox.studies.compare` records it), passed in so that budgets are reproducible. The
objective f(theta) is `sandbox.grad.tape`'s: the distance after `steps` control steps, or with
`horizon` the sum of the distances of consecutive windows of that many steps, each differentiated
from its own start state. theta is a genome's weights of active hidden units and its output biases
(d of them); switched-off units get zero gradient from every estimator, as from the tape.

With e_i = sigma z_i, z_i ~ N(0, I_d), i = 1..N (`samples`):
- "pathwise": grad f(theta) from the tape (today's gradient; `sandbox.grad.tape`). Cost: the
  tape's steps times grad_cost, plus the forward steps that reach the window starts.
- "smoothed" (bundled first order, randomized smoothing; Suh, Pang & Tedrake, RA-L 2022):
  (1/N) sum_i grad f(theta + e_i), an estimate of grad F_sigma with F_sigma(theta) = E f(theta + e).
  Cost: N pathwise gradients.
- "zeroth" (antithetic): (1 / (2 N sigma^2)) sum_i [f(theta + e_i) - f(theta - e_i)] e_i, also of
  grad F_sigma. Cost: 2N forward rollouts.
- "alpha" (Suh, Simchowitz, Zhang & Tedrake, ICML 2022): alpha g1 + (1 - alpha) g0 with g1 the mean
  of the tape gradients at the N antithetic pairs theta +- e_i and g0 the zeroth-order estimate from
  the same 2N rollouts. The zeroth-order samples are reused: they are the values the taped
  rollouts compute anyway, so g0 costs nothing beyond the 2N pathwise gradients. (Evolution's own
  evaluations are not reused: DE's children are not Gaussian perturbations around one genome.)

Choosing alpha (per genome). With per-pair samples g1_i = (grad f(theta+e_i) + grad f(theta-e_i)) / 2
and g0_i = [f(theta+e_i) - f(theta-e_i)] e_i / (2 sigma^2), var_k = trace(sample covariance of the
g_k,i) / N is the variance of the mean g_k. Suh et al. pick alpha minimising the variance
alpha^2 var1 + (1 - alpha)^2 var0 subject to a bound on the error the first-order estimate may bring
in, eps + alpha ||g1 - g0|| <= gamma (eps: the zeroth-order estimate's own confidence width, gamma:
the tolerated error). The unconstrained minimum alpha* = var0 / (var0 + var1) is kept when it meets
the constraint, else alpha = (gamma - eps) / ||g1 - g0||, and 0 if that is negative. Here the slack
gamma - eps is `bias_tolerance` standard errors of g0, bias_tolerance * sqrt(var0): a disagreement
larger than the zeroth-order noise can explain reduces alpha. This makes the rule scale-free, which
matters here: gradient norms span 30 orders of magnitude over horizons (docs/reference/gradients.md). A
non-finite g1 gives alpha = 0 (and exactly g0).

Non-finite samples are not dropped: an estimate with a non-finite entry is reported as such
(`Estimate.finite`, `info["non_finite_samples"]`), never silently repaired.

The estimators run on an `Oracle` (values, and values with gradients, of flat weight vectors), so
the same code path runs on the simulator (`SimulatorOracle`) and on toy problems in the tests.
"""

from __future__ import annotations

import dataclasses
from typing import Protocol

import numpy as np

from sandbox.sim.config import SimConfig
from sandbox.errors import UsageError, check_all
from sandbox.genome import Genomes, active_mask, flat_weights, flatten, unflatten_all

KINDS = ("pathwise", "smoothed", "zeroth", "alpha")


@dataclasses.dataclass(frozen=True)
class EstimatorConfig:
    kind: str = "pathwise"  # one of KINDS
    samples: int = 16  # N: perturbations (smoothed) or antithetic pairs (zeroth, alpha), >= 1 (alpha: >= 2)
    sigma: float = 0.05  # perturbation scale of the weights [weight units], > 0
    bias_tolerance: float = 2.0  # alpha: the slack gamma - eps in standard errors of g0, >= 0

    def __post_init__(self):
        check_all([
            (self.kind in KINDS, f"estimator must be one of {KINDS}, not {self.kind!r}"),
            (self.samples >= (2 if self.kind == "alpha" else 1),
             f"samples must be >= {2 if self.kind == 'alpha' else 1} for {self.kind}, not {self.samples}"),
            (self.sigma > 0 and np.isfinite(self.sigma), f"sigma must be a positive number, not {self.sigma}"),
            (self.bias_tolerance >= 0 and np.isfinite(self.bias_tolerance),
             f"bias_tolerance must be >= 0, not {self.bias_tolerance}"),
        ])


@dataclasses.dataclass
class Estimate:
    d_w_ih: np.ndarray  # float64 (n, 13, H)
    d_w_ho: np.ndarray  # float64 (n, H+1, 8)
    forward_steps: int  # creature-steps run forward only
    differentiated_steps: int  # creature-steps run on the tape and back
    cost: float  # forward_steps + grad_cost * differentiated_steps
    info: dict  # per-genome diagnostics, arrays of shape (n,)
    d_extras: dict = dataclasses.field(default_factory=dict)  # float64, the optional arrays' (w_io, ...) by name

    @property
    def flat(self) -> np.ndarray:
        return flat_weights(self.d_w_ih, self.d_w_ho, *self.d_extras.values())

    @property
    def finite(self) -> np.ndarray:
        return np.isfinite(self.flat).all(axis=1)


# -- flat weight vectors (`sandbox.genome.flatten` order) ------------------------------------


def as_weights(X: np.ndarray) -> np.ndarray:
    """X rounded to the float32 weights the simulator will use (so differences are the steps taken)."""
    return X.astype(np.float32).astype(np.float64)


# -- oracles -----------------------------------------------------------------------------------


class Oracle(Protocol):
    """f and its tape gradient at flat weight vectors X (m, D); row k belongs to genome owner[k]."""

    def values(self, X: np.ndarray, owner: np.ndarray) -> tuple[np.ndarray, int]:
        """f (m,) and the forward creature-steps spent."""

    def values_and_grads(self, X: np.ndarray, owner: np.ndarray) -> tuple[np.ndarray, np.ndarray, int, int]:
        """f (m,), grad f (m, D), forward and differentiated creature-steps spent."""


class SimulatorOracle:
    """The simulator's objective (`sandbox.grad.tape.objective`) and tape (`GradientSimulator`).

    Tapes are split into batches of at most `max_tape_slots` world-slots (about 2 KB each with
    their adjoints): a 500-step tape keeps 4001 states per world.
    """

    def __init__(self, rho: np.ndarray, sim: SimConfig, steps: int, horizon: int | None = None, threads: int = 1,
                 max_tape_slots: int = 250_000, extras: tuple[str, ...] = ()):
        """`extras`: the names of the genomes' optional arrays (w_io, ...), which X carries after w_ho."""
        from sandbox.grad.tape import window_starts

        self.rho, self.sim, self.steps, self.horizon, self.threads = np.asarray(rho), sim, steps, horizon, threads
        self.extras = tuple(extras)
        starts = window_starts(steps, horizon)
        length = steps if len(starts) == 1 else horizon
        self.batch = max(1, max_tape_slots // (len(starts) * (length * sim.substeps + 1)))
        self._tapes = {}

    def _genomes(self, X: np.ndarray, owner: np.ndarray) -> Genomes:
        w_ih, w_ho, extras = unflatten_all(X, self.rho.shape[1], self.extras)
        return Genomes(w_ih, w_ho, self.rho[owner], **extras)

    def values(self, X, owner):
        from sandbox.grad.tape import objective

        return objective(self._genomes(X, owner), self.steps, self.sim, self.horizon, self.threads)

    def values_and_grads(self, X, owner):
        from sandbox.grad.tape import GradientSimulator

        values, grads, forward, differentiated = [], [], 0, 0
        for lo in range(0, len(X), self.batch):
            part = slice(lo, lo + self.batch)
            count = len(X[part])
            if count not in self._tapes:
                self._tapes[count] = GradientSimulator(self.sim, count, self.steps, self.horizon)
            result = self._tapes[count](self._genomes(X[part], owner[part]))
            values.append(result.distance)
            grads.append(result.flat())
            forward += result.forward_steps
            differentiated += result.differentiated_steps
        return np.concatenate(values), np.concatenate(grads), forward, differentiated


def steps_per_estimate(config: EstimatorConfig, steps: int, horizon: int | None = None) -> tuple[int, int]:
    """(forward, differentiated) creature-steps one genome's estimate takes on the simulator: for
    budgets planned before the estimate is made (cost = forward + grad_cost * differentiated)."""
    from sandbox.grad.tape import window_starts

    starts = window_starts(steps, horizon)
    covered, lead = len(starts) * (steps if len(starts) == 1 else horizon), starts[-1]
    rollouts = {"pathwise": 1, "smoothed": config.samples, "zeroth": 2 * config.samples, "alpha": 2 * config.samples}
    k = rollouts[config.kind]
    return (k * covered, 0) if config.kind == "zeroth" else (k * lead, k * covered)


# -- the estimators ----------------------------------------------------------------------------


def estimate(genomes: Genomes, config: EstimatorConfig, sim: SimConfig | None = None, steps: int = 500,
             rng: np.random.Generator | None = None, *, grad_cost: float, horizon: int | None = None,
             threads: int = 1, oracle: Oracle | None = None) -> Estimate:
    """The gradient of every genome's objective by the estimator `config`, and what it cost."""
    if not (grad_cost > 0 and np.isfinite(grad_cost)):
        raise UsageError(f"grad_cost must be a positive number, not {grad_cost}")
    if config.kind != "pathwise" and rng is None:
        raise UsageError(f"the {config.kind} estimator needs an rng")
    extras = tuple(genomes.extras())
    oracle = oracle or SimulatorOracle(genomes.rho, sim or SimConfig(), steps, horizon, threads, extras=extras)
    theta, mask = flatten(genomes), active_mask(genomes.rho, extras)
    grad, forward, differentiated, info = ESTIMATORS[config.kind](theta, mask, oracle, config, rng)
    grad = np.where(mask, grad, 0.0)
    d_w_ih, d_w_ho, d_extras = unflatten_all(grad, genomes.hidden_max, extras)
    return Estimate(d_w_ih, d_w_ho, int(forward), int(differentiated), float(forward + grad_cost * differentiated), info,
                    d_extras)


def _pathwise(theta, mask, oracle, config, rng):
    values, grads, forward, differentiated = oracle.values_and_grads(theta, np.arange(len(theta)))
    return grads, forward, differentiated, {"value": values, "non_finite_samples": (~np.isfinite(grads).all(1)).astype(int)}


def _directions(mask: np.ndarray, samples: int, rng: np.random.Generator) -> np.ndarray:
    """z (n, N, D): standard normal on the active weights, 0 elsewhere."""
    return rng.standard_normal((len(mask), samples, mask.shape[1])) * mask[:, None, :]


def _mean_and_variance(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean over axis 1 and the variance of that mean (trace of the sample covariance / N)."""
    N = samples.shape[1]
    mean = samples.mean(axis=1)
    if N < 2:
        return mean, np.full(len(samples), np.nan)
    with np.errstate(invalid="ignore", over="ignore"):
        return mean, samples.var(axis=1, ddof=1).sum(axis=-1) / N


def _smoothed(theta, mask, oracle, config, rng):
    n, N = len(theta), config.samples
    X = as_weights(theta[:, None] + config.sigma * _directions(mask, N, rng)).reshape(n * N, -1)
    values, grads, forward, differentiated = oracle.values_and_grads(X, np.repeat(np.arange(n), N))
    grads = grads.reshape(n, N, -1)
    mean, variance = _mean_and_variance(grads)
    return mean, forward, differentiated, {
        "value": values.reshape(n, N).mean(axis=1), "variance": variance,
        "non_finite_samples": (~np.isfinite(grads).all(axis=2)).sum(axis=1)}


def _antithetic(theta, mask, config, rng):
    """Rows theta + e_i then theta - e_i (each (n, N, D)) and the steps e_i actually taken."""
    z = _directions(mask, config.samples, rng)
    plus = as_weights(theta[:, None] + config.sigma * z)
    minus = as_weights(theta[:, None] - config.sigma * z)
    return plus, minus, (plus - minus) / 2


def _zeroth_samples(f_plus, f_minus, steps, sigma):
    """g0_i = [f(theta + e_i) - f(theta - e_i)] e_i / (2 sigma^2), (n, N, D)."""
    return (f_plus - f_minus)[:, :, None] * steps / (2 * sigma ** 2)


def _zeroth(theta, mask, oracle, config, rng):
    n, N = len(theta), config.samples
    plus, minus, e = _antithetic(theta, mask, config, rng)
    X = np.concatenate([plus.reshape(n * N, -1), minus.reshape(n * N, -1)])
    values, forward = oracle.values(X, np.tile(np.repeat(np.arange(n), N), 2))
    f_plus, f_minus = values[: n * N].reshape(n, N), values[n * N:].reshape(n, N)
    mean, variance = _mean_and_variance(_zeroth_samples(f_plus, f_minus, e, config.sigma))
    return mean, forward, 0, {"value": (f_plus + f_minus).mean(axis=1) / 2, "variance": variance,
                              "non_finite_samples": (~np.isfinite(f_plus - f_minus)).sum(axis=1)}


def _alpha(theta, mask, oracle, config, rng):
    n, N = len(theta), config.samples
    plus, minus, e = _antithetic(theta, mask, config, rng)
    X = np.concatenate([plus.reshape(n * N, -1), minus.reshape(n * N, -1)])
    values, grads, forward, differentiated = oracle.values_and_grads(X, np.tile(np.repeat(np.arange(n), N), 2))
    f_plus, f_minus = values[: n * N].reshape(n, N), values[n * N:].reshape(n, N)
    first = (grads[: n * N] + grads[n * N:]).reshape(n, N, -1) / 2
    g1, var1 = _mean_and_variance(first)
    g0, var0 = _mean_and_variance(_zeroth_samples(f_plus, f_minus, e, config.sigma))
    alpha, alpha_star, gap = choose_alpha(g1, g0, var1, var0, config.bias_tolerance)
    with np.errstate(invalid="ignore", over="ignore"):
        mixed = np.where((alpha > 0)[:, None], alpha[:, None] * g1 + (1 - alpha[:, None]) * g0, g0)
    return mixed, forward, differentiated, {
        "value": (f_plus + f_minus).mean(axis=1) / 2, "alpha": alpha, "alpha_star": alpha_star, "gap": gap,
        "variance_first": var1, "variance_zeroth": var0,
        "non_finite_samples": (~np.isfinite(first).all(axis=2)).sum(axis=1)}


def choose_alpha(g1: np.ndarray, g0: np.ndarray, var1: np.ndarray, var0: np.ndarray,
                 bias_tolerance: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per genome: alpha, the unconstrained alpha* = var0 / (var0 + var1), and ||g1 - g0||."""
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        usable = np.isfinite(g1).all(axis=1) & np.isfinite(var1)
        total = var0 + var1
        alpha_star = np.where(total > 0, var0 / np.where(total > 0, total, 1.0), 1.0)  # no noise at all: g1
        gap = np.linalg.norm(np.where(usable[:, None], g1 - g0, np.inf), axis=1)
        slack = bias_tolerance * np.sqrt(var0)
        capped = np.where(gap > 0, slack / np.where(gap > 0, gap, 1.0), np.inf)
        alpha = np.where(alpha_star * gap <= slack, alpha_star, np.clip(capped, 0.0, 1.0))
    return np.where(usable, alpha, 0.0), np.where(usable, alpha_star, 0.0), gap


ESTIMATORS = {"pathwise": _pathwise, "smoothed": _smoothed, "zeroth": _zeroth, "alpha": _alpha}
