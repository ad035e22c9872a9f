"""Gradient fine-tuning of a genome's weights through the differentiable simulator.

    result = finetune(genomes, FinetuneConfig(iterations=20, horizon=50, lr=0.01))
    result.genomes, result.before, result.after, result.grad_norms

A torch optimiser (Adam by default) maximises the distance with the Warp tape's gradients
(`sandbox.grad.torch_bridge`). With a horizon H shorter than the episode, every iteration runs the
episode forward once, takes the state at each window start and differentiates every window of H
steps from its start (all windows batched as worlds), maximising the sum of window distances:
truncated back-propagation, which keeps gradients from exploding through hundreds of contact
events (SHAC, Xu et al. 2022). Each genome's gradient is clipped to a maximum norm. The rho
switches are never touched, and the weights of switched-off units get zero gradient, so Adam leaves
them exactly as they were.

The gradient is the tape's (`estimator` "pathwise", the default) or any `sandbox.grad.estimators`
estimate of the same objective (smoothed, zeroth-order, alpha-order; drawn from `seed`).

A genome whose gradient has a non-finite entry stops being tuned at that iteration (`stopped_at`):
its weights stay where they were, since a step along the remaining entries would follow a gradient
that does not exist, and the same weights would give the same non-finite gradient again.

`before` and `after` are the ordinary fitness: the unsmoothed forward simulation of `steps` (500)
steps with the given SimConfig, whatever smoothing the gradients used. With `keep_best` a genome
whose `after` is below its `before` keeps its original weights (both are measured anyway).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.sim.config import SimConfig
from sandbox.errors import check_all
from sandbox.grad.estimators import EstimatorConfig
from sandbox.genome import Genomes

OPTIMIZERS = ("adam", "sgd")


@dataclasses.dataclass(frozen=True)
class FinetuneConfig:
    iterations: int = 10  # optimiser steps, >= 0
    horizon: int | None = 50  # window length in control steps, >= 1; None: the whole episode
    steps: int = 500  # episode length for before/after and for the windows (paper: 500)
    lr: float = 0.01  # learning rate, > 0
    optimizer: str = "adam"  # "adam" | "sgd"
    clip: float | None = 1.0  # max gradient norm per genome [m per unit weight]; None: no clipping
    smoothing: float = 0.0  # [m] contact_smoothing of the gradient simulations (0: exact)
    keep_best: bool = True  # keep the original weights where tuning lowered the 500-step distance
    estimator: EstimatorConfig = EstimatorConfig()  # how the gradient is estimated (default: the tape's)
    seed: int = 0  # draws of the stochastic estimators

    def __post_init__(self):
        check_all([
            (self.iterations >= 0, f"iterations must be >= 0, not {self.iterations}"),
            (self.horizon is None or self.horizon >= 1, f"horizon must be >= 1, not {self.horizon}"),
            (self.steps >= 1, f"steps must be >= 1, not {self.steps}"),
            (self.lr > 0 and np.isfinite(self.lr), f"lr must be a positive number, not {self.lr}"),
            (self.optimizer in OPTIMIZERS, f"optimizer must be one of {OPTIMIZERS}, not {self.optimizer!r}"),
            (self.clip is None or self.clip > 0, f"clip must be positive, not {self.clip}"),
            (self.smoothing >= 0 and np.isfinite(self.smoothing), f"smoothing must be >= 0, not {self.smoothing}"),
        ])


@dataclasses.dataclass
class FinetuneResult:
    genomes: Genomes  # tuned (or, with keep_best, original where tuning did not help)
    before: np.ndarray  # [m] (n,) ordinary `steps`-step distance of the input
    after: np.ndarray  # [m] (n,) the same for the tuned weights (before keep_best)
    kept: np.ndarray  # (n,) bool: tuned weights kept in `genomes`
    objective: np.ndarray  # [m] (K, n) differentiated objective (sum of window distances) per iteration
    grad_norms: np.ndarray  # (K, n) gradient norm before clipping (nan where non-finite)
    non_finite: np.ndarray  # (K, n) share of gradient entries that were non-finite
    stopped_at: np.ndarray  # (n,) int: iteration whose gradient was non-finite, where tuning stopped; -1: never
    forward_steps: int  # creature-steps run forward only (window starts, before, after)
    differentiated_steps: int  # creature-steps run on the tape and back

    def summary(self) -> dict:
        return {
            "before": self.before.tolist(), "after": self.after.tolist(), "kept": self.kept.tolist(),
            "objective": self.objective.tolist(), "grad_norms": self.grad_norms.tolist(),
            "non_finite_share": self.non_finite.tolist(),
            "stopped_at": [None if k < 0 else int(k) for k in self.stopped_at],
            "forward_steps": self.forward_steps, "differentiated_steps": self.differentiated_steps,
        }


def finetune(genomes: Genomes, config: FinetuneConfig = FinetuneConfig(), sim: SimConfig | None = None,
             before: np.ndarray | None = None) -> FinetuneResult:
    """Tune the weights of every genome (independently, batched); `before` if already measured."""
    import torch

    from sandbox.sim.rollout import evaluate_genomes
    from sandbox.grad.torch_bridge import TorchRollout

    sim = sim or SimConfig()
    ordinary = sim.replace(contact_smoothing=0.0)
    tuning = sim.replace(contact_smoothing=config.smoothing)
    n = len(genomes)
    forward_steps = 0
    if before is None:
        before = evaluate_genomes(genomes, config.steps, ordinary).distance
        forward_steps += n * config.steps
    w_ih = torch.tensor(genomes.w_ih, requires_grad=True)
    w_ho = torch.tensor(genomes.w_ho, requires_grad=True)
    optimizer = (torch.optim.Adam if config.optimizer == "adam" else torch.optim.SGD)([w_ih, w_ho], lr=config.lr)
    pathwise = config.estimator.kind == "pathwise"
    rollout = TorchRollout(genomes.rho, config.steps, tuning, config.horizon, genomes.extras()) if pathwise else None
    rng = np.random.default_rng(config.seed)
    objective, norms, non_finite, differentiated = [], [], [], 0
    stopped_at = np.full(n, -1)
    for iteration in range(config.iterations):
        optimizer.zero_grad()
        if pathwise:
            distance = rollout(w_ih, w_ho)
            (-distance.sum()).backward()  # maximise: minimise the negated distance
            objective.append(distance.detach().numpy().astype(np.float64))
            steps = (rollout.last.forward_steps, rollout.last.differentiated_steps)
        else:
            value, steps = _estimated_ascent(w_ih, w_ho, genomes, config, tuning, rng)
            objective.append(value)
        bad = _non_finite_rows([w_ih.grad, w_ho.grad])
        stopped_at[bad & (stopped_at < 0)] = iteration
        frozen = torch.from_numpy(stopped_at >= 0)
        norms.append(_clip(w_ih.grad, w_ho.grad, config.clip, frozen, non_finite))
        held = (w_ih.detach()[frozen].clone(), w_ho.detach()[frozen].clone())
        optimizer.step()
        with torch.no_grad():  # the optimiser's momentum must not move a stopped genome either
            w_ih[frozen], w_ho[frozen] = held
        forward_steps += steps[0]
        differentiated += steps[1]
    # the optional arrays (w_io, ...) are carried, not tuned
    tuned = Genomes(w_ih.detach().numpy(), w_ho.detach().numpy(), genomes.rho, **genomes.extras())
    after = evaluate_genomes(tuned, config.steps, ordinary).distance if config.iterations else before.copy()
    forward_steps += n * config.steps if config.iterations else 0
    kept = (after >= before) if config.keep_best else np.ones(n, dtype=bool)
    final = Genomes(np.where(kept[:, None, None], tuned.w_ih, genomes.w_ih),
                    np.where(kept[:, None, None], tuned.w_ho, genomes.w_ho), genomes.rho, **genomes.extras())
    shape = (len(objective), n)
    return FinetuneResult(final, np.asarray(before, np.float64), after, kept,
                          np.array(objective).reshape(shape), np.array(norms).reshape(shape),
                          np.array(non_finite).reshape(shape), stopped_at, forward_steps, differentiated)


def _estimated_ascent(w_ih, w_ho, structure: Genomes, config: FinetuneConfig, sim: SimConfig, rng) -> tuple[np.ndarray, tuple]:
    """Set the weights' .grad to minus an estimator's gradient; the objective it saw and its steps."""
    import torch

    from sandbox.grad.estimators import estimate

    current = Genomes(w_ih.detach().numpy(), w_ho.detach().numpy(), structure.rho, **structure.extras())
    # grad_cost only weighs the two step counts into est.cost, which is not used here
    est = estimate(current, config.estimator, sim, config.steps, rng, grad_cost=1.0, horizon=config.horizon)
    w_ih.grad = torch.from_numpy(-est.d_w_ih).to(w_ih.dtype)
    w_ho.grad = torch.from_numpy(-est.d_w_ho).to(w_ho.dtype)
    return np.asarray(est.info["value"], np.float64), (est.forward_steps, est.differentiated_steps)


def _non_finite_rows(grads) -> np.ndarray:
    """(n,) bool: the genome's gradient has a non-finite entry."""
    import torch

    n = grads[0].shape[0]
    return (sum((~torch.isfinite(g)).reshape(n, -1).sum(1) for g in grads) > 0).numpy()


def _clip(g_ih, g_ho, clip: float | None, frozen, non_finite: list) -> np.ndarray:
    """Zero the gradients of stopped genomes, clip the others' norms to `clip`; the norms before
    clipping (nan where non-finite)."""
    import torch

    grads = [g_ih, g_ho]
    n = grads[0].shape[0]
    bad = sum((~torch.isfinite(g)).reshape(n, -1).sum(1) for g in grads)
    total = sum(g[0].numel() for g in grads)
    non_finite.append((bad.double() / total).numpy())
    norm = torch.sqrt(sum((g.nan_to_num(nan=0.0, posinf=0.0, neginf=0.0) ** 2).reshape(n, -1).sum(1) for g in grads))
    # float32 squares overflow above 1.8e19, and clip / inf would silently zero a finite gradient:
    # there (only there, so other steps stay bitwise as they were) the norm is taken in float64
    wide = torch.sqrt(sum((g.double().nan_to_num(nan=0.0, posinf=0.0, neginf=0.0) ** 2).reshape(n, -1).sum(1)
                          for g in grads))
    overflowed = ~torch.isfinite(norm)
    scale = torch.clamp(clip / (norm + 1e-12), max=1.0) if clip is not None else None
    if clip is not None and overflowed.any():
        scale = torch.where(overflowed, torch.clamp(clip / wide, max=1.0).to(norm.dtype), scale)
    for g in grads:
        g[frozen] = 0.0
        if scale is not None:
            g.mul_(scale.reshape((n,) + (1,) * (g.dim() - 1)))
    reported = torch.where(overflowed, wide, norm.double()).numpy().copy()
    reported[bad.numpy() > 0] = np.nan
    return reported


def planned_cost(config: FinetuneConfig, count: int) -> tuple[int, int]:
    """(forward, differentiated) creature-steps that `finetune` spends on `count` genomes whose
    `before` is given: per iteration, one estimate (for the pathwise default: the forward run to
    the last window start and every window on the tape); then one forward `after` run. Equal to the
    counts it reports (a test checks)."""
    from sandbox.grad.estimators import steps_per_estimate

    forward, differentiated = steps_per_estimate(config.estimator, config.steps, config.horizon)
    after = config.steps if config.iterations else 0
    return count * (config.iterations * forward + after), count * config.iterations * differentiated
