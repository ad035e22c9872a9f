"""The quick measurement behind the defaults of the guided and nsga2 methods: one method with one
set of its settings at the paper's budget over seeds 0..N-1; prints one JSON line (median
hypervolume and best distance, per-seed values, generations, differentiated steps, wall time).

    .venv/bin/python scripts/methods_sweep.py guided 5 '{"guided_sigma": 0.3, "guided_alpha": 0.1}'
    .venv/bin/python scripts/methods_sweep.py nsga2 5 '{"nsga2_weight_bound": 40.0}'
    .venv/bin/python scripts/methods_sweep.py pde 5

The settings JSON holds the method's settings as `sandbox compare`'s options spell them (the
method's `Config`); the rest are its defaults. A differentiated step costs
`sandbox.grad.timing.GRAD_COST` forward steps (fixed, so budgets do not depend on the machine).
Cells run in-process (`run_compare_cell`); nothing is written.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from sandbox.studies.compare import CompareConfig, compare_config, run_compare_cell
from sandbox.grad.timing import GRAD_COST


def config_for(method: str, overrides: dict) -> CompareConfig:
    return compare_config((method,), grad_cost=GRAD_COST, **overrides)


def main(argv: list[str]) -> None:
    method, seeds = argv[0], int(argv[1])
    overrides = json.loads(argv[2]) if len(argv) > 2 else {}
    config = config_for(method, overrides)
    start = time.perf_counter()
    cells = [run_compare_cell(config, method, seed, GRAD_COST, threads=2) for seed in range(seeds)]
    print(json.dumps({
        "method": method, "overrides": overrides,
        "hv_median": float(np.median([c["hypervolume"] for c in cells])), "hv": [c["hypervolume"] for c in cells],
        "best_median": float(np.median([c["best_distance"] for c in cells])),
        "generations": [c["generations"] for c in cells], "differentiated": [c["differentiated_steps"] for c in cells],
        "wall": time.perf_counter() - start,
    }), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
