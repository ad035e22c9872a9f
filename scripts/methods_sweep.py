"""The quick measurement behind the defaults of the guided and nsga2 methods: one method with one
set of its settings at the paper's budget over seeds 0..N-1; prints one JSON line (median
hypervolume and best distance, per-seed values, generations, differentiated steps, wall time).

    .venv/bin/python scripts/methods_sweep.py guided 5 '{"sigma": 0.3, "alpha": 0.1}'
    .venv/bin/python scripts/methods_sweep.py nsga2 5 '{"weight_bound": 40.0}'
    .venv/bin/python scripts/methods_sweep.py pde 5

The settings JSON fills `GuidedConfig` for guided, `NSGA2Config` for nsga2, and `CompareConfig`
otherwise; the rest are `sandbox compare`'s defaults. A differentiated step costs 5.5 forward
steps (fixed, so budgets do not depend on the machine). Cells run in-process (`run_compare_cell`); nothing
is written.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

import numpy as np

from sandbox.studies.compare import CompareConfig, run_compare_cell
from sandbox.evolution.methods.guided import GuidedConfig
from sandbox.evolution.methods.nsga2 import NSGA2Config
from sandbox.grad.timing import GRAD_COST


def config_for(method: str, overrides: dict) -> CompareConfig:
    base = CompareConfig(methods=(method,), grad_cost=GRAD_COST)
    if method == "guided":
        return dataclasses.replace(base, guided=GuidedConfig(**overrides))
    if method == "nsga2":
        return dataclasses.replace(base, nsga2=NSGA2Config(**overrides))
    return dataclasses.replace(base, **overrides)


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
