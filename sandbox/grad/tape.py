"""Gradients of the fitness with respect to a genome's weights, through the differentiable simulator.

    result = distance_grad(genomes, steps=60, sim=SimConfig())   # batched: one world per genome
    result.distance, result.d_w_ih, result.d_w_ho                 # (n,), (n, 13, H), (n, H+1, 8)
    check = check_grad(genome, steps=30, sim=cfg)                 # tape vs central differences

The gradient is of exactly the quantity `sandbox rollout --steps N` reports as `distance` with the
same `SimConfig` (smoothed contact included, if set), computed with `wp.Tape` over a simulator that
keeps every physics substep (`Simulator(differentiable=True)`). Hidden units switched off (rho=0)
get zero gradient for their weights: they do not act, and evolution, not the gradient, owns rho.

Windows (`window_starts`): the episode from the reset state is run forward once, the physics state
at each window start is taken (`Simulator.get_state`) and every window of H steps is differentiated
from its start state, all windows and genomes as worlds of one batched tape; a window's distance is
measured from its own start (truncated back-propagation, as SHAC truncates its horizon).

Non-finite gradients have two causes, told apart by `non_finite_origin`: an operation whose adjoint
is undefined at a point the gait reaches (the logistic's, where exp(-x) overflowed, was one: fixed by
a custom adjoint in `sandbox.sim.control`), or the known explosion, where the adjoint grows by orders
of magnitude per step through stiff, sliding contact (friction 20) until it overflows float32.

Precision: the simulator's kernels are written in float32 (`float`); a float64 simulation would need
a float64 copy of every kernel, so it is not offered and everything here is float32. Central
differences therefore use a step of ~1e-3 on O(1) weights (float32 round-off ~1e-7 times the
distance's sensitivity would swamp smaller steps) and are meaningful only where the rollout is smooth
on that scale: free flight, small motor targets, or contact_smoothing > 0. Contact that makes or
breaks between the +eps and -eps rollouts makes the two disagree; `diagnostics` measures this rather
than hiding it (Suh et al. 2022; Metz et al. 2021).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sandbox.sim.config import SimConfig
from sandbox.genome import HIDDEN_MAX, SENSOR_COUNT, Genomes, flat_weights


@dataclasses.dataclass
class GradResult:
    distance: np.ndarray  # [m] (n,) float64, per genome (summed over its windows)
    valid: np.ndarray  # (n,) bool: every window of the genome stayed valid
    d_w_ih: np.ndarray  # [m] float64 (n, 13, H): d distance / d w_ih, 0 for switched-off units
    d_w_ho: np.ndarray  # [m] float64 (n, H+1, 8): d distance / d w_ho, 0 rows for switched-off units
    differentiated_steps: int  # creature control steps run on the tape (and back)
    forward_steps: int  # creature control steps run forward only (to reach window starts)
    # [m] float64, the genomes' optional arrays' gradients by name (w_io, w_ch, w_co; EXTRAS order)
    d_extras: dict = dataclasses.field(default_factory=dict)

    def flat(self) -> np.ndarray:
        """(n, weights) the whole gradient in `sandbox.genome.flat_weights` order."""
        return flat_weights(self.d_w_ih, self.d_w_ho, *self.d_extras.values())

    @property
    def finite(self) -> np.ndarray:
        """(n,) bool: every entry of the genome's gradient is finite."""
        return np.isfinite(self.flat()).all(axis=1)

    @property
    def norm(self) -> np.ndarray:
        """Euclidean norm of each genome's whole gradient, (n,); nan where any entry is non-finite."""
        return np.sqrt((self.flat() ** 2).sum(axis=1))


def window_starts(steps: int, horizon: int | None) -> list[int]:
    """Starts of the windows of `horizon` steps covering an episode of `steps` (one if None).

    Windows have equal length; the last `steps % horizon` steps are not differentiated.
    """
    if horizon is None or horizon >= steps:
        return [0]
    return list(range(0, steps - horizon + 1, horizon))


def to_padded(grad_ih: np.ndarray, grad_ho: np.ndarray, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Map the simulator's padded gradients (W, 13, 15), (W, 16, 8) back to a genome's shape, masked by rho."""
    hidden = rho.shape[1]
    on = rho.astype(np.float64)
    d_ih = grad_ih[:, :, :hidden] * on[:, None, :]
    d_ho = np.concatenate([grad_ho[:, :hidden] * on[:, :, None], grad_ho[:, HIDDEN_MAX:]], axis=1)
    return d_ih, d_ho


class GradientSimulator:
    """Simulators reused across calls: a forward one to reach window starts, a taped one per window.

    Building a `Simulator` is cheap (~20 ms) but a fine-tuning loop calls this hundreds of times.
    """

    def __init__(self, sim: SimConfig, genome_count: int, steps: int, horizon: int | None = None):
        from sandbox.sim.simulator import Simulator

        self.sim, self.steps, self.genome_count = sim, steps, genome_count
        self.starts = window_starts(steps, horizon)
        self.horizon = steps if len(self.starts) == 1 else horizon
        self.window_count = len(self.starts)
        # Only windows after the first need the forward run; a differentiable simulator without a
        # tape keeps every slot, so one forward pass yields every window's start state.
        self.lead = self.starts[-1]
        self.forward = Simulator(sim, genome_count, self.lead, differentiable=True) if self.lead > 0 else None
        self.taped = Simulator(sim, genome_count * self.window_count, self.horizon, differentiable=True)

    def __call__(self, genomes: Genomes, as_torch: bool = False) -> GradResult:
        """Distances and gradients of `genomes`; with `as_torch` the gradients are torch tensors
        read through `wp.to_torch` views of the tape's adjoints (no copy) and reduced in torch."""
        import warp as wp

        from sandbox.sim.simulator import Controller

        n, J = self.genome_count, self.window_count
        if len(genomes) != n:
            raise ValueError(f"built for {n} genomes, got {len(genomes)}")
        self.taped.reset()
        if self.forward is not None:
            self.forward.reset()
            self.forward.simulate(self.forward.upload(Controller.network(genomes)))
            substeps = self.sim.substeps
            states = [self.forward.get_state(s * substeps) for s in self.starts]  # each (n, ...)
            # world order: genome-major, window-minor
            stacked = {name: np.stack([st[name] for st in states], axis=1).reshape((n * J,) + states[0][name].shape[1:])
                       for name in states[0]}
            self.taped.set_state(stacked)
        device = self.taped.upload(Controller.network(genomes[np.repeat(np.arange(n), J)]), requires_grad=True)
        tape = wp.Tape()
        with tape:
            self.taped.simulate(device)
        tape.backward(grads={self.taped.distance: wp.ones(n * J, dtype=float)})
        if as_torch:
            d_ih, d_ho = _torch_grads(device, genomes.rho, n, J)
        else:
            grad_ih = device.w_ih.grad.numpy().astype(np.float64).reshape(n, J, 13, HIDDEN_MAX).sum(axis=1)
            grad_ho = device.w_ho.grad.numpy().astype(np.float64).reshape(n, J, HIDDEN_MAX + 1, 8).sum(axis=1)
            d_ih, d_ho = to_padded(grad_ih, grad_ho, genomes.rho)
        d_extras = _extra_grads(device, genomes, n, J)
        window_distance = self.taped.distance.numpy().astype(np.float64).reshape(n, J)
        valid = self.taped.state.alive.numpy()[:, self.taped.final_slot].astype(bool).reshape(n, J).all(axis=1)
        tape.zero()
        tape.reset()
        self.last = GradResult(window_distance.sum(axis=1), valid, d_ih, d_ho,
                               differentiated_steps=n * J * self.horizon, forward_steps=n * self.lead,
                               d_extras=d_extras)
        return self.last


def _extra_grads(device, genomes: Genomes, n: int, J: int) -> dict:
    """The optional arrays' gradients in genome shapes (float64, summed over windows): w_io and
    w_co from the kernel's combined (14, 8) array, w_ch masked by rho like w_ih."""
    grads = {}
    if device.w_io.shape[1] > 1:
        g_io = device.w_io.grad.numpy().astype(np.float64).reshape((n, J) + device.w_io.shape[1:]).sum(axis=1)
        if genomes.w_io is not None:
            grads["w_io"] = g_io[:, :SENSOR_COUNT]
    if genomes.w_ch is not None:
        g_ch = device.w_ch.grad.numpy().astype(np.float64).reshape((n, J) + device.w_ch.shape[1:]).sum(axis=1)
        grads["w_ch"] = g_ch[:, :, :genomes.hidden_max] * genomes.rho[:, None, :].astype(np.float64)
    if genomes.w_co is not None:
        grads["w_co"] = g_io[:, SENSOR_COUNT:]
    return grads


def _torch_grads(device, rho: np.ndarray, n: int, J: int):
    import torch
    import warp as wp

    hidden = rho.shape[1]
    on = torch.from_numpy(rho.astype(np.float32))
    g_ih = wp.to_torch(device.w_ih.grad).reshape(n, J, 13, HIDDEN_MAX).sum(dim=1)  # sum: a new tensor
    g_ho = wp.to_torch(device.w_ho.grad).reshape(n, J, HIDDEN_MAX + 1, 8).sum(dim=1)
    d_ih = g_ih[:, :, :hidden] * on[:, None, :]
    d_ho = torch.cat([g_ho[:, :hidden] * on[:, :, None], g_ho[:, HIDDEN_MAX:]], dim=1)
    return d_ih, d_ho


def distance_grad(genomes: Genomes, steps: int = 500, sim: SimConfig | None = None,
                  horizon: int | None = None) -> GradResult:
    """Distance after `steps` (or summed over windows of `horizon`) and its gradient, per genome."""
    return GradientSimulator(sim or SimConfig(), len(genomes), steps, horizon)(genomes)


def objective(genomes: Genomes, steps: int, sim: SimConfig | None = None, horizon: int | None = None,
              threads: int = 1) -> tuple[np.ndarray, int]:
    """The quantity `distance_grad` differentiates, forward only, and the creature-steps it took.

    Windows are consecutive, so each one is run from where the last one ended, two state slots
    each (no tape): bitwise the tape's distances (a test checks it), at a fraction of the memory.
    """
    from sandbox.sim.simulator import Controller, Simulator

    sim = sim or SimConfig()
    starts = window_starts(steps, horizon)
    length = steps if len(starts) == 1 else horizon
    simulator = Simulator(sim, len(genomes), length)
    controller = simulator.upload(Controller.network(genomes))
    total = np.zeros(len(genomes))
    for k in range(len(starts)):
        if k:
            simulator.set_state(simulator.get_state())
        simulator.simulate(controller, threads)
        total += simulator.distance.numpy().astype(np.float64)
    return total, len(genomes) * len(starts) * length


# -- where a gradient turns non-finite ---------------------------------------------------------

# Largest |entry| of a window's weight gradient one step before it turns non-finite, above which the
# cause is overflow: float32 ends at 3.4e38 and the explosion grows the adjoint ~100-fold per control
# step, while an undefined adjoint (0 * inf, 0 / 0) strikes at whatever size the gradient has.
# Measured on the ten paper runs' fronts: 8e30 to 4e36 before overflow (the state adjoint, which
# overflows first, runs ahead of the weights'); 0.09 before the logistic's NaN on the champion.
OVERFLOW_PEAK = 1e25


def _window_peaks(genome: Genomes, states: list[dict], length: int, sim: SimConfig) -> np.ndarray:
    """max |entry| of each window's weight gradient (inf if any entry is non-finite), (len(states),)."""
    import warp as wp

    from sandbox.sim.simulator import Controller, Simulator

    count = len(states)
    taped = Simulator(sim, count, length, differentiable=True)
    taped.set_state({name: np.concatenate([st[name] for st in states]) for name in states[0]})
    device = taped.upload(Controller.network(genome[np.zeros(count, dtype=int)]), requires_grad=True)
    tape = wp.Tape()
    with tape:
        taped.simulate(device)
    tape.backward(grads={taped.distance: wp.ones(count, dtype=float)})
    grads = np.concatenate([a.grad.numpy().reshape(count, -1) for a in (device.w_ih, device.w_ho, device.w_io, device.w_ch)
                            if a.grad is not None], 1)
    finite = np.isfinite(grads).all(axis=1)
    return np.where(finite, np.abs(np.where(np.isfinite(grads), grads, 0.0)).max(axis=1), np.inf)


def non_finite_origin(genome: Genomes, steps: int, sim: SimConfig | None = None,
                      horizon: int | None = None) -> list[dict]:
    """Each window of a one-genome batch whose gradient is non-finite: where and why.

    The shortest non-finite prefix of the window is found by bisection (a non-finite adjoint stays
    non-finite as the window grows); `peak_before` is the largest gradient entry one step shorter.
    cause: "overflow" (peak_before above OVERFLOW_PEAK: the explosion) or "undefined adjoint".
    """
    sim = sim or SimConfig()
    starts = window_starts(steps, horizon)
    length = steps if len(starts) == 1 else horizon
    return _classify(genome, starts, _start_states(genome, starts, length, sim), length, sim)


def _start_states(genome: Genomes, starts: list[int], length: int, sim: SimConfig) -> list[dict]:
    """The physics state at every window start, by consecutive forward windows."""
    from sandbox.sim.simulator import Controller, Simulator

    forward = Simulator(sim, 1, length)
    controller = forward.upload(Controller.network(genome))
    states = [forward.get_state(0)]
    for _ in starts[1:]:
        forward.simulate(controller)
        states.append(forward.get_state())
        forward.set_state(states[-1])
    return states


def _classify(genome: Genomes, starts: list[int], states: list[dict], length: int, sim: SimConfig) -> list[dict]:
    rows = []
    peaks = _window_peaks(genome, states, length, sim)
    for start, state, peak in zip(starts, states, peaks):
        if np.isfinite(peak):
            continue
        good, bad, good_peak = 0, length, 0.0
        while bad - good > 1:
            mid = (good + bad) // 2
            mid_peak = _window_peaks(genome, [state], mid, sim)[0]
            good, bad, good_peak = (mid, bad, mid_peak) if np.isfinite(mid_peak) else (good, mid, good_peak)
        rows.append({"start": start, "non_finite_from": start + bad, "peak_before": float(good_peak),
                     "cause": "overflow" if good_peak > OVERFLOW_PEAK else "undefined adjoint"})
    return rows


# -- finite differences --------------------------------------------------------------------


def _entries(genome: Genomes, count: int, rng: np.random.Generator) -> list[tuple[str, tuple]]:
    """`count` weights of active units (and output biases), drawn without replacement."""
    on = np.flatnonzero(genome.rho[0])
    candidates = [("w_ih", (i, h)) for i in range(13) for h in on]
    candidates += [("w_ho", (h, o)) for h in list(on) + [genome.hidden_max] for o in range(8)]
    for name, values in genome.extras().items():  # w_ch's columns of switched-off units do not act
        candidates += [(name, tuple(int(i) for i in index)) for index in np.ndindex(values.shape[1:])
                       if name != "w_ch" or genome.rho[0, index[1]]]
    pick = rng.choice(len(candidates), size=min(count, len(candidates)), replace=False)
    return [candidates[k] for k in pick]


def perturbed(genome: Genomes, entries, eps: float) -> Genomes:
    """2 * len(entries) copies of a one-genome batch, entry k moved by +eps (row 2k) and -eps (2k+1)."""
    batch = genome[np.zeros(2 * len(entries), dtype=int)]
    arrays = {"w_ih": batch.w_ih.copy(), "w_ho": batch.w_ho.copy(),  # a genome's own arrays are read-only
              **{name: values.copy() for name, values in batch.extras().items()}}
    for k, (name, index) in enumerate(entries):
        arrays[name][(2 * k,) + index] += eps
        arrays[name][(2 * k + 1,) + index] -= eps
    return batch.replace(**arrays)


def check_grad(genome: Genomes, steps: int, sim: SimConfig | None = None, entries: int = 8, eps: float = 1e-3,
               seed: int = 0) -> dict:
    """Tape gradient vs central differences of ordinary forward rollouts on `entries` random weights.

    Returns per entry (name, index, tape, fd) and summary figures: relative error of the vector
    ||tape - fd|| / max(||fd||, ||tape||), cosine, and the share of entries whose sign agrees.
    """
    from sandbox.sim.rollout import evaluate_genomes

    sim = sim or SimConfig()
    picked = _entries(genome, entries, np.random.default_rng(seed))
    grad = distance_grad(genome, steps, sim)
    # the perturbed weight is stored in float32, so difference by the step actually taken
    batch = perturbed(genome, picked, eps)
    scores = evaluate_genomes(batch, steps=steps, sim=sim).distance
    rows, tape, fd = [], [], []
    for k, (name, index) in enumerate(picked):
        step = float(getattr(batch, name)[(2 * k,) + index]) - float(getattr(batch, name)[(2 * k + 1,) + index])
        g = float({"w_ih": grad.d_w_ih, "w_ho": grad.d_w_ho, **grad.d_extras}[name][(0,) + index])
        f = (scores[2 * k] - scores[2 * k + 1]) / step
        rows.append({"name": name, "index": [int(i) for i in index], "tape": g, "fd": float(f)})
        tape.append(g)
        fd.append(f)
    tape, fd = np.array(tape), np.array(fd)
    scale = max(np.linalg.norm(fd), np.linalg.norm(tape), 1e-30)
    finite = bool(np.all(np.isfinite(tape)))
    return {
        "steps": steps,
        "eps": eps,
        "distance": float(grad.distance[0]),
        "finite": finite,  # False: the tape's gradient has a non-finite entry; the two figures are then None
        "relative_error": float(np.linalg.norm(tape - fd) / scale) if finite else None,
        "cosine": float(tape @ fd / max(np.linalg.norm(fd) * np.linalg.norm(tape), 1e-30)) if finite else None,
        "sign_agreement": float(np.mean(np.sign(tape) == np.sign(fd))),
        "entries": rows,
    }


# -- diagnostics ---------------------------------------------------------------------------


def norm_vs_horizon(genomes: Genomes, horizons, sim: SimConfig | None = None) -> list[dict]:
    """Gradient norm of the distance after T steps from the start, for each T in `horizons`.

    Per horizon: median, max, and the share of genomes whose gradient has a non-finite entry.
    """
    sim = sim or SimConfig()
    rows = []
    for steps in horizons:
        result = distance_grad(genomes, int(steps), sim)
        norms = result.norm
        finite = np.isfinite(norms)
        rows.append({
            "steps": int(steps),
            "median_norm": float(np.median(norms[finite])) if finite.any() else float("nan"),
            "max_norm": float(np.max(norms[finite])) if finite.any() else float("nan"),
            "non_finite_share": float(1.0 - finite.mean()),
            "median_distance": float(np.median(result.distance)),
        })
    return rows


def fd_agreement(genomes: Genomes, steps: int, cases: dict[str, SimConfig], entries: int = 8,
                 eps: float = 1e-3) -> list[dict]:
    """`check_grad` for every genome in every named simulator set-up; one summary row per case."""
    rows = []
    for label, sim in cases.items():
        checks = [check_grad(genomes[k], steps, sim, entries, eps, seed=k) for k in range(len(genomes))]
        rel = np.array([np.nan if c["relative_error"] is None else c["relative_error"] for c in checks])
        rows.append({
            "case": label,
            "steps": steps,
            "median_relative_error": float(np.nanmedian(rel)) if np.isfinite(rel).any() else float("nan"),
            "share_within_10_percent": float(np.mean(rel < 0.1)),
            "median_sign_agreement": float(np.median([c["sign_agreement"] for c in checks])),
            "non_finite_share": float(np.mean(~np.isfinite(rel))),
        })
    return rows


def smooth_cases(base: SimConfig | None = None) -> dict[str, SimConfig]:
    """The set-ups of the agreement table: free flight, exact contact, smoothed contact."""
    base = base or SimConfig()
    return {
        "free flight (no ground)": base.replace(ground=False),
        "exact contact": base,
        "contact_smoothing 0.005 m": base.replace(contact_smoothing=0.005),
    }


def small_weights(genomes: Genomes, scale: float) -> Genomes:
    """The same genomes with weights times `scale`: small motor targets that neither saturate the
    servos nor drive joints into their limits."""
    return Genomes(genomes.w_ih * scale, genomes.w_ho * scale, genomes.rho,
                   **{name: values * scale for name, values in genomes.extras().items()})
