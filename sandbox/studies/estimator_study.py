"""How good is each gradient estimator, for what it costs? Cosine similarity to a high-sample
reference gradient against cost in creature-steps, at random, evolved and champion genomes, over
horizons (docs/studies/estimators.md, notebook 02).

    rows = study(EstimatorStudyConfig.tiny())              # or EstimatorStudyConfig() for the docs' figures
    print(estimator_markdown(rows, config)); figure(rows)

The reference is a zeroth-order estimate with `reference_pairs` antithetic pairs at the same sigma:
an estimate of the gradient of the Gaussian-smoothed objective F_sigma, which every stochastic
estimator here also estimates (the pathwise gradient is that of f itself; with sigma small the two
coincide where f is smooth). Its own standard error relative to its norm is reported, as that
limits every cosine (a reference with relative error r caps the cosine near 1 / sqrt(1 + r^2)).
Each estimator is drawn `repeats` times per genome; cosines are pooled over a set's genomes and
repeats: median and quartiles.
"""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np

from sandbox.sim.config import SimConfig
from sandbox.grad.estimators import EstimatorConfig, estimate
from sandbox.genome import Genomes
from sandbox.grad.timing import GRAD_COST


@dataclasses.dataclass(frozen=True)
class EstimatorStudyConfig:
    horizons: tuple[int, ...] = (20, 50, 100, 200, 500)  # episode steps differentiated (whole, no windows)
    random_genomes: int = 2  # from the paper's initial distribution, seed 0
    evolved_seeds: tuple[int, ...] = (0, 1)  # paper-setting PDE runs; each gives its farthest front member
    champion: str | None = "assets/champion.npz"  # relative: to the project directory
    sigma: float = 0.05  # perturbation scale of every stochastic estimator and of the reference
    reference_pairs: int = 2000
    estimators: tuple[tuple[str, int], ...] = (("pathwise", 1), ("smoothed", 4), ("smoothed", 16), ("zeroth", 16),
                                               ("zeroth", 64), ("zeroth", 256), ("alpha", 4), ("alpha", 16))
    repeats: int = 4
    grad_cost: float = GRAD_COST  # differentiated / forward step cost (sandbox.grad.timing)
    seed: int = 0
    threads: int = 2

    @staticmethod
    def tiny() -> "EstimatorStudyConfig":
        """A size for tests and the notebook's default run: seconds, not minutes."""
        return EstimatorStudyConfig(horizons=(10, 20), random_genomes=1, evolved_seeds=(), reference_pairs=200,
                           estimators=(("pathwise", 1), ("smoothed", 4), ("zeroth", 16), ("alpha", 4)), repeats=2)


def genome_sets(config: EstimatorStudyConfig) -> dict[str, Genomes]:
    from sandbox.evolution.evolve import EvolveConfig, evolve
    from sandbox.genome import load_genome

    sets = {"random": Genomes.random(np.random.default_rng(config.seed), config.random_genomes)}
    evolved = []
    for seed in config.evolved_seeds:
        state = evolve(EvolveConfig(seed=seed, threads=config.threads)).state
        evolved.append(state.X[[int(np.argmax(state.distance))]])
    if evolved:
        sets["evolved"] = Genomes.concatenate(evolved)
    if config.champion:
        sets["champion"] = load_genome(pathlib.Path(__file__).resolve().parents[2] / config.champion)
    return sets


def _cosines(estimates: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Row-wise cosine (float64 holds the squares of norms up to 1e150); nan where an estimate is
    non-finite."""
    with np.errstate(invalid="ignore", over="ignore"):
        return (estimates * reference).sum(1) / (np.linalg.norm(estimates, axis=1) * np.linalg.norm(reference, axis=1))


def study(config: EstimatorStudyConfig, sim: SimConfig | None = None, sets: dict[str, Genomes] | None = None) -> list[dict]:
    """One row per (genome set, horizon, estimator setting)."""
    sim = sim or SimConfig()
    sets = sets if sets is not None else genome_sets(config)
    rows = []
    streams = np.random.SeedSequence(config.seed)
    for label, genomes in sets.items():
        for steps in config.horizons:
            common = dict(sim=sim, steps=steps, grad_cost=config.grad_cost, threads=config.threads)
            ref = estimate(genomes, EstimatorConfig("zeroth", config.reference_pairs, config.sigma),
                           rng=np.random.default_rng(streams.spawn(1)[0]), **common)
            ref_error = np.sqrt(ref.info["variance"]) / np.linalg.norm(ref.flat, axis=1)
            for kind, samples in config.estimators:
                cosines, finite, alphas, cost = [], [], [], 0.0
                for _ in range(1 if kind == "pathwise" else config.repeats):
                    est = estimate(genomes, EstimatorConfig(kind, samples, config.sigma),
                                   rng=np.random.default_rng(streams.spawn(1)[0]), **common)
                    cosines += list(_cosines(est.flat, ref.flat))
                    finite += list(est.finite)
                    alphas += list(est.info.get("alpha", []))
                    cost = est.cost / len(genomes)
                c = np.array(cosines)
                ok = np.isfinite(c)
                q1, median, q3 = np.percentile(c[ok], [25, 50, 75]) if ok.any() else (np.nan,) * 3
                rows.append({"set": label, "genomes": len(genomes), "steps": steps, "estimator": kind,
                             "samples": samples, "cost": cost, "cosine_median": median, "cosine_q1": q1,
                             "cosine_q3": q3, "finite_share": float(np.mean(finite)),
                             "alpha_median": float(np.median(alphas)) if alphas else None,
                             "reference_relative_error": float(np.median(ref_error)),
                             "reference_cost": ref.cost / len(genomes)})
    return rows


def _label(kind: str, samples: int) -> str:
    return kind if kind == "pathwise" else f"{kind} N={samples}"


def estimator_markdown(rows: list[dict], config: EstimatorStudyConfig) -> str:
    """Cosine to the reference, median [Q1, Q3], per (set, horizon) and estimator; costs in the header."""
    settings = list(dict.fromkeys((r["estimator"], r["samples"]) for r in rows))
    first = {(r["estimator"], r["samples"]): r for r in rows}
    header = [f"{_label(*s)} ({first[s]['cost'] / first[s]['steps']:.4g} T)" for s in settings]
    lines = ["| genomes | T [steps] | ref. rel. error | " + " | ".join(header) + " |",
             "|---|---|---|" + "---|" * len(settings)]
    for label in dict.fromkeys(r["set"] for r in rows):
        for steps in config.horizons:
            cell = {(r["estimator"], r["samples"]): r for r in rows if r["set"] == label and r["steps"] == steps}
            if not cell:
                continue
            ref = next(iter(cell.values()))["reference_relative_error"]
            parts = []
            for s in settings:
                r = cell[s]
                text = "n/a" if not np.isfinite(r["cosine_median"]) else (
                    f"{r['cosine_median']:.2f} [{r['cosine_q1']:.2f}, {r['cosine_q3']:.2f}]")
                if r["finite_share"] < 1:
                    text += f" ({r['finite_share']:.0%} finite)"
                if r["alpha_median"] is not None:
                    text += f" a={r['alpha_median']:.2f}"
                parts.append(text)
            lines.append(f"| {label} ({cell[settings[0]]['genomes']}) | {steps} | {ref:.2f} | " + " | ".join(parts) + " |")
    return "\n".join(lines) + "\n"


def figure(rows: list[dict]):
    """Cosine (median, quartile bars) against cost per estimate, one panel per (set, horizon)."""
    import matplotlib.pyplot as plt

    sets = list(dict.fromkeys(r["set"] for r in rows))
    horizons = sorted({r["steps"] for r in rows})
    kinds = list(dict.fromkeys(r["estimator"] for r in rows))
    colours = dict(zip(kinds, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    fig, axes = plt.subplots(len(sets), len(horizons), figsize=(3.0 * len(horizons), 2.6 * len(sets)),
                             squeeze=False, sharey=True)
    for i, label in enumerate(sets):
        for j, steps in enumerate(horizons):
            ax = axes[i, j]
            for kind in kinds:
                sel = [r for r in rows if r["set"] == label and r["steps"] == steps and r["estimator"] == kind]
                x = [r["cost"] for r in sel]
                y = np.array([r["cosine_median"] for r in sel], dtype=float)
                err = np.abs(np.array([[r["cosine_q1"], r["cosine_q3"]] for r in sel], dtype=float).T - y)
                ax.errorbar(x, y, yerr=err, marker="o", ms=3, capsize=2, color=colours[kind], label=kind)
            ax.set_xscale("log")
            ax.axhline(0, color="grey", lw=0.5)
            ax.set_title(f"{label}, T = {steps}", fontsize=9)
            if i == len(sets) - 1:
                ax.set_xlabel("cost [creature-steps]")
            if j == 0:
                ax.set_ylabel("cosine to reference")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return fig
