"""Print the gradient tables of docs/studies/gradient-tables.md: norm against horizon, tape against
finite differences, and fine-tuning of random genomes. Everything is seeded; timings are not part
of the tables.

    .venv/bin/python scripts/gradient_tables.py > gradient_tables.md

Genomes: `Genomes.random(np.random.default_rng(0), 6)` (the paper's initial distribution), and the
same with every weight times 0.1 ("small weights"). Fine-tuning: genomes 0 to 2, 20 Adam
iterations, lr 0.02, clip 1, keep_best off, windows of 50 steps and the whole 500-step episode.
"""

from __future__ import annotations

import time

import numpy as np

from sandbox.grad import tape
from sandbox.sim.config import SimConfig
from sandbox.grad.finetune import FinetuneConfig, finetune
from sandbox.genome import Genomes

HORIZONS = (10, 25, 50, 100, 200, 500)


def fmt(x: float) -> str:
    return "nan" if not np.isfinite(x) else (f"{x:.2g}" if abs(x) < 100 else f"{x:.1e}")


def norm_table(sets: dict[str, Genomes]) -> list[str]:
    lines = ["| horizon [steps] | " + " | ".join(str(h) for h in HORIZONS) + " |",
             "|---|" + "---|" * len(HORIZONS)]
    for label, genomes in sets.items():
        rows = tape.norm_vs_horizon(genomes, HORIZONS, SimConfig())
        lines.append(f"| median norm (max), {label} | " + " | ".join(
            f"{fmt(r['median_norm'])} ({fmt(r['max_norm'])})" for r in rows) + " |")
        lines.append(f"| share non-finite, {label} | " + " | ".join(f"{r['non_finite_share']:.0%}" for r in rows) + " |")
    return lines


def agreement_table(sets: dict[str, Genomes]) -> list[str]:
    cases = tape.smooth_cases()
    columns = [(label, steps) for label in sets for steps in (20, 60)]
    lines = ["| case | " + " | ".join(f"{label}, {steps} steps" for label, steps in columns) + " |",
             "|---|" + "---|" * len(columns)]
    results = {(label, steps): {r["case"]: r for r in tape.fd_agreement(sets[label], steps, cases)}
               for label, steps in columns}
    for case in cases:
        lines.append(f"| {case} | " + " | ".join(
            f"{results[c][case]['median_relative_error']:.2g} (signs {results[c][case]['median_sign_agreement']:.2f})"
            for c in columns) + " |")
    return lines


def finetune_lines(genomes: Genomes) -> list[str]:
    lines = []
    for horizon in (50, None):
        config = FinetuneConfig(iterations=20, horizon=horizon, lr=0.02, clip=1.0, keep_best=False)
        start = time.perf_counter()
        result = finetune(genomes, config, SimConfig())
        pairs = ", ".join(f"{b:.3f} -> {a:.3f}" for b, a in zip(result.before, result.after))
        share = float(np.mean(result.non_finite))
        lines.append(f"- {'windows of %d steps' % horizon if horizon else 'whole episode'}: {pairs} m "
                     f"({share:.0%} non-finite gradient entries, {time.perf_counter() - start:.0f} s)")
    return lines


def main() -> None:
    genomes = Genomes.random(np.random.default_rng(0), 6)
    sets = {"N(0,1)": genomes, "x0.1": tape.small_weights(genomes, 0.1)}
    print("\n".join(norm_table(sets)), end="\n\n")
    print("\n".join(agreement_table(sets)), end="\n\n")
    print("\n".join(finetune_lines(genomes[:3])))


if __name__ == "__main__":
    main()
