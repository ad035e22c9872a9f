"""One-at-a-time sweep of a hybrid's settings at the paper's budget; prints the sweep table of
docs/studies/hybrid-sweep.md. Each variant changes one setting of `sandbox compare`'s default and is
compared with pure PDE on the same seeds, paired by seed (pure PDE's cells are computed once, in the
first directory): the Hodges-Lehmann relative difference of the hypervolume with its 95 % interval,
the Wilcoxon signed-rank p and the smallest relative difference the test could detect.

    .venv/bin/python scripts/hybrid_sweep.py --work runs/hybrid-sweep --threads 2                         # Lamarckian
    .venv/bin/python scripts/hybrid_sweep.py --work runs/hybrid-sweep --method baldwinian --threads 2     # Baldwinian

The cost of a differentiated step is fixed (--grad-cost, default `sandbox.grad.timing.GRAD_COST`, the value measured on this
project's machine for the comparison in docs/studies/hybrids.md), so budgets do not depend
on the machine.
"""

from __future__ import annotations

import argparse
import pathlib

import numpy as np

from sandbox.studies.compare import CompareConfig, compare, compare_config
from sandbox.studies.statistics import paired_effect
from sandbox.grad.timing import GRAD_COST
from sandbox.options import add_threads_argument

VARIANTS = {
    "default": {},
    "every 2": {"every": 2},  # the default before docs/studies/hybrid-retune.md
    "1 child": {"tune_count": 1},
    "1 iteration": {"iterations": 1},
    "10 iterations": {"iterations": 10},
    "lr 0.005": {"lr": 0.005},
    "horizon 20": {"horizon": 20},
    "smoothing 0.005": {"smoothing": 0.005},
}


def config_for(changes: dict, seeds: int, grad_cost: float, methods) -> CompareConfig:
    """`sandbox compare`'s defaults with one variant's changes (the hybrids' settings, as its options spell them)."""
    return compare_config(tuple(methods), seeds=seeds, grad_cost=grad_cost, **changes)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--work", required=True, help="a directory for the comparisons (resumed if it exists)")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--grad-cost", type=float, default=GRAD_COST)
    parser.add_argument("--method", choices=("lamarckian", "baldwinian"), default="lamarckian",
                        help="the hybrid whose settings are swept (default lamarckian)")
    add_threads_argument(parser, 1)
    args = parser.parse_args()
    work = pathlib.Path(args.work)
    pde_cells = None
    rows = []
    for name, changes in VARIANTS.items():
        out = work / args.method / name.replace(" ", "_")
        methods = ("pde", args.method) if pde_cells is None else (args.method,)
        summary = compare(config_for(changes, args.seeds, args.grad_cost, methods), out, threads=args.threads)
        cells = sorted(summary["cells"], key=lambda c: c["seed"])
        if pde_cells is None:
            pde_cells = [c for c in cells if c["method"] == "pde"]
        hybrid = [c for c in cells if c["method"] == args.method]
        assert [c["seed"] for c in hybrid] == [c["seed"] for c in pde_cells], "the pairs are seeds"
        hv = np.array([c["hypervolume"] for c in hybrid])
        effect = paired_effect(hv, [c["hypervolume"] for c in pde_cells])
        rows.append((name, np.median(hv), np.percentile(hv, 25), np.percentile(hv, 75),
                     np.median([c["best_distance"] for c in hybrid]), sum(c["improved"] or 0 for c in hybrid),
                     sum(c["tuned"] for c in hybrid), int(np.median([c["generations"] for c in hybrid])), effect))
    pde_hv = np.array([c["hypervolume"] for c in pde_cells])
    print(f"pure PDE: hypervolume {np.median(pde_hv):.1f} [{np.percentile(pde_hv, 25):.1f}, "
          f"{np.percentile(pde_hv, 75):.1f}], best {np.median([c['best_distance'] for c in pde_cells]):.2f} m\n")
    print(f"| {args.method} variant | hypervolume, median [IQR] | best distance [m] | tunings that helped | generations "
          "| hypervolume vs pde, paired [95 % interval] | p (paired) | detectable |")
    print("|---|---|---|---|---|---|---|---|")
    for name, med, q1, q3, best, improved, tuned, generations, e in rows:
        rel = e["relative"]
        shown = f"{rel['estimate']:+.1f} % [{rel['low']:+.1f}, {rel['high']:+.1f}]" if rel else "-"
        detect = f"{e['detectable_relative']:.1f} %" if e["detectable_relative"] is not None else "-"
        print(f"| {name} | {med:.1f} [{q1:.1f}, {q3:.1f}] | {best:.2f} | {improved} of {tuned} | {generations} "
              f"| {shown} | {e['p']:.3g} | {detect} |")


if __name__ == "__main__":
    main()
