"""The honest comparison: pure PDE against its gradient hybrids, same budget, several seeds.

    result = compare(CompareConfig(methods=("pde", "lamarckian"), seeds=3), out_dir="cmp")

Every (method, seed) cell runs `sandbox.hybrid.run` with the same budget of creature-steps (a
forward step costs 1, a differentiated step `grad_cost`: the measured ratio of a taped
forward+backward rollout to a plain forward one, `sandbox bench --grad`, measured once per DIR and
recorded). Its final controllers are then re-scored in the same unsmoothed 500-step forward
simulation (this scoring is not charged to the budget: every method gets it alike).

DIR/settings.json           the CompareConfig, grad_cost and versions; a re-run must match it
DIR/cells/METHOD-SEED.json  one finished cell: front, hypervolume, best distance, spread, cost,
                            wall time, history; written atomically, so a re-run skips it
DIR/compare.json            the summary: per method median and IQR, hypervolume-vs-budget curves,
                            two-sided Mann-Whitney U of each hybrid against pure PDE
DIR/compare.md              the summary as a Markdown table
DIR/hypervolume_vs_budget.png, DIR/final_metrics.png
"""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import tempfile
import time

import numpy as np

from sandbox import hybrid, pde
from sandbox.config import SimConfig
from sandbox.errors import UsageError
from sandbox.finetune import FinetuneConfig
from sandbox.pareto import hypervolume_2d, non_dominated

METRICS = ("hypervolume", "best_distance", "front_spread", "simulations", "wall_seconds")
PAPER_BUDGET = 600 * 500  # the paper's 600 simulations of 500 steps, in creature-steps


@dataclasses.dataclass(frozen=True)
class CompareConfig:
    methods: tuple[str, ...] = hybrid.STRATEGIES
    seeds: int = 10  # seeds 0 .. seeds-1, >= 1
    budget: float = PAPER_BUDGET  # [creature-steps] per run
    population: int = 30  # M (paper: 30)
    crossover: float = 0.2  # CR (paper's best setting)
    mutation: float = 0.1  # MR
    steps: int = 500  # control steps per simulation (paper: 500)
    tune_count: int = 2  # hybrids: children tuned per tuning generation
    every: int = 2  # hybrids: tune every this many generations
    finetune: FinetuneConfig = FinetuneConfig(iterations=3, horizon=50, lr=0.02)
    grad_cost: float | None = None  # differentiated step cost in forward steps; None: measure
    sim: SimConfig = SimConfig()

    def __post_init__(self):
        bad = [m for m in self.methods if m not in hybrid.STRATEGIES]
        if bad or not self.methods:
            raise UsageError(f"methods must be some of {', '.join(hybrid.STRATEGIES)}, not {','.join(self.methods)}")
        if self.seeds < 1 or self.budget <= 0 or self.steps < 1:
            raise UsageError("seeds, budget and steps must be positive")
        if self.grad_cost is not None and not self.grad_cost > 0:
            raise UsageError(f"grad_cost must be positive, not {self.grad_cost}")
        pde.PDEConfig(population=self.population, crossover=self.crossover, mutation=self.mutation)

    def to_dict(self) -> dict:
        data = dataclasses.asdict(self)
        data["methods"] = list(self.methods)
        data["sim"] = self.sim.to_dict()
        return data

    def result_settings(self) -> dict:
        """The settings a cell's result depends on (not which methods or how many seeds)."""
        data = self.to_dict()
        for key in ("methods", "seeds", "grad_cost"):
            data.pop(key)
        return data


def measure_grad_cost(sim: SimConfig, steps: int) -> dict:
    """forward+backward / forward wall time of one genome's rollout (`sandbox bench --grad`)."""
    from sandbox.commands.bench import bench_gradient

    figures = bench_gradient(sim, steps, repeats=3)
    return {"grad_cost": float(figures["forward_backward_over_forward"]), "bench": figures}


def run_cell(config: CompareConfig, method: str, seed: int, grad_cost: float, threads: int = 1) -> dict:
    """One method and seed: run under the budget, re-score the final controllers, summarise."""
    from sandbox.rollout import evaluate_genomes

    start = time.perf_counter()
    hcfg = hybrid.HybridConfig(strategy=method, tune_count=config.tune_count, every=config.every,
                               finetune=config.finetune)
    pcfg = pde.PDEConfig(population=config.population, crossover=config.crossover, mutation=config.mutation, seed=seed)
    state, history = hybrid.run(hcfg, pcfg, config.budget, grad_cost, config.sim, config.steps, threads=threads)
    wall = time.perf_counter() - start
    X = hybrid.controllers(state)
    ordinary = config.sim.replace(contact_smoothing=0.0)
    distance = evaluate_genomes(X, steps=500, sim=ordinary, threads=threads).distance
    F = pde.objectives(distance, X.hidden_units)
    front = non_dominated(F)
    order = np.flatnonzero(front)[np.argsort(F[front, 1], kind="stable")]
    spent = state.spent(grad_cost)
    return {
        "method": method, "seed": seed,
        "front": [{"hidden_units": int(X.hidden_units[k]), "distance": float(distance[k])} for k in order],
        "hypervolume": hypervolume_2d(F, hybrid.HV_REF),
        "best_distance": float(distance.max()),
        "front_spread": int(len(set(X.hidden_units[front].tolist()))),
        "simulations": spent / config.steps,  # budget spent, in 500-step-simulation equivalents
        "evaluations": len(state.pde.records),  # genomes evaluated by the ordinary simulation
        "tuned": state.tuned,
        "improved": state.improved,
        "non_finite": state.non_finite,  # tunings stopped at a non-finite gradient
        "generations": state.pde.generation,
        "spent": spent, "budget": config.budget, "grad_cost": grad_cost,
        "forward_steps": state.forward_steps, "differentiated_steps": state.differentiated_steps,
        "wall_seconds": wall,
        "history": history,
    }


def write_json(path: pathlib.Path, data) -> None:
    """Atomically: a temporary sibling, then a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(json.dumps(data, indent=2, sort_keys=True) + "\n")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _settings(config: CompareConfig, out: pathlib.Path) -> dict:
    """Load DIR/settings.json (checking it matches) or measure grad_cost and write it."""
    from sandbox.rollout import versions

    path = out / "settings.json"
    if path.exists():
        saved = json.loads(path.read_text())
        if saved["result_settings"] != json.loads(json.dumps(config.result_settings())):
            raise UsageError(f"{out} holds a comparison with other settings; use a new --out")
        if config.grad_cost is not None and config.grad_cost != saved["grad_cost"]:
            raise UsageError(f"{out} was run with grad_cost {saved['grad_cost']}, not {config.grad_cost}")
        return saved
    measured = {"grad_cost": config.grad_cost, "bench": None} if config.grad_cost else measure_grad_cost(config.sim, config.steps)
    saved = {"config": config.to_dict(), "result_settings": config.result_settings(), **measured,
             "grad_cost_source": "given" if config.grad_cost else "measured (sandbox bench --grad)",
             "versions": versions()}
    write_json(path, saved)
    return saved


def compare(config: CompareConfig, out_dir, threads: int = 1, progress=None) -> dict:
    """Run (or resume) every cell, then write the summary files; returns compare.json's content."""
    out = pathlib.Path(out_dir)
    settings = _settings(config, out)
    cells = []
    for seed in range(config.seeds):
        for method in config.methods:
            path = out / "cells" / f"{method}-{seed}.json"
            if path.exists():
                cell, skipped = json.loads(path.read_text()), True
            else:
                cell, skipped = run_cell(config, method, seed, settings["grad_cost"], threads), False
                write_json(path, cell)
            cells.append(cell)
            if progress is not None:
                progress(cell, skipped)
    summary = summarize(cells, config, settings)
    write_json(out / "compare.json", summary)
    _write_text(out / "compare.md", markdown(summary))
    plot(summary, cells, out)
    return summary


def _write_text(path: pathlib.Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-")
    with os.fdopen(fd, "w") as handle:
        handle.write(text)
    os.replace(tmp, path)


def budget_curve(cells: list[dict], grid: np.ndarray) -> dict:
    """Median and quartiles over seeds of the hypervolume reached by each budget in `grid`."""
    curves = []
    for cell in cells:
        spent = np.array([h["spent"] for h in cell["history"]])
        hv = np.array([h["hypervolume"] for h in cell["history"]])
        index = np.searchsorted(spent, grid, side="right") - 1  # last generation finished by then
        curves.append(np.where(index >= 0, hv[np.maximum(index, 0)], 0.0))
    curves = np.array(curves)
    q1, median, q3 = np.percentile(curves, [25, 50, 75], axis=0)
    return {"budget": grid.tolist(), "median": median.tolist(), "q1": q1.tolist(), "q3": q3.tolist()}


def mann_whitney(a, b) -> dict:
    """Two-sided Mann-Whitney U of a against b (scipy's, exact for small samples without ties)."""
    from scipy.stats import mannwhitneyu

    if len(a) < 1 or len(b) < 1:
        return {"U": None, "p": None}
    result = mannwhitneyu(a, b, alternative="two-sided")
    return {"U": float(result.statistic), "p": float(result.pvalue)}


def summarize(cells: list[dict], config: CompareConfig, settings: dict) -> dict:
    methods = [m for m in config.methods if any(c["method"] == m for c in cells)]
    by_method = {m: [c for c in cells if c["method"] == m] for m in methods}
    table = {}
    for m, group in by_method.items():
        table[m] = {}
        for metric in METRICS:
            values = np.array([c[metric] for c in group], dtype=np.float64)
            q1, med, q3 = np.percentile(values, [25, 50, 75])
            table[m][metric] = {"median": float(med), "q1": float(q1), "q3": float(q3), "values": values.tolist()}
    tests = {}
    if "pde" in by_method:
        for m in methods:
            if m != "pde":
                tests[m] = {metric: mann_whitney(table[m][metric]["values"], table["pde"][metric]["values"])
                            for metric in ("hypervolume", "best_distance", "wall_seconds")}
    grid = np.linspace(0, config.budget, 41)
    return {
        "settings": settings, "seeds": config.seeds, "methods": methods, "grad_cost": settings["grad_cost"],
        "summary": table, "mann_whitney_vs_pde": tests,
        "hypervolume_vs_budget": {m: budget_curve(g, grid) for m, g in by_method.items()},
        "cells": [{k: c.get(k) for k in ("method", "seed", "hypervolume", "best_distance", "front_spread",
                                         "simulations", "wall_seconds", "generations", "tuned", "improved", "non_finite", "front")}
                  for c in cells],
    }


def markdown(summary: dict) -> str:
    lines = [f"Budget {summary['settings']['config']['budget']:.0f} creature-steps per run; a differentiated step "
             f"costs {summary['grad_cost']:.2f} forward steps; {summary['seeds']} seeds; median [Q1, Q3].", "",
             "| method | hypervolume | best distance [m] | front spread | simulations | wall [s] |",
             "|---|---|---|---|---|---|"]
    for m in summary["methods"]:
        row = summary["summary"][m]
        cells = [f"{row[k]['median']:.3g} [{row[k]['q1']:.3g}, {row[k]['q3']:.3g}]" for k in METRICS]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    tuned = {m: [c for c in summary["cells"] if c["method"] == m and c["tuned"]] for m in summary["methods"]}
    counts = [f"{m} {sum(c['improved'] for c in g)} of {sum(c['tuned'] for c in g)}"
              for m, g in tuned.items() if g and all(c["improved"] is not None for c in g)]
    stopped = [f"{m} {sum(c.get('non_finite') or 0 for c in g)} of {sum(c['tuned'] for c in g)}"
               for m, g in tuned.items() if g]
    if counts:
        lines += ["", "Fine-tunings that raised the 500-step distance: " + ", ".join(counts) + ".",
                  "Fine-tunings stopped at a non-finite gradient: " + ", ".join(stopped) + "."]
    if summary["mann_whitney_vs_pde"]:
        lines += ["", "Two-sided Mann-Whitney U against pde (p):", "",
                  "| method | hypervolume | best distance | wall time |", "|---|---|---|---|"]
        for m, t in summary["mann_whitney_vs_pde"].items():
            fmt = [f"U={t[k]['U']:.1f}, p={t[k]['p']:.3g}" if t[k]["p"] is not None else "n/a"
                   for k in ("hypervolume", "best_distance", "wall_seconds")]
            lines.append(f"| {m} | " + " | ".join(fmt) + " |")
    return "\n".join(lines) + "\n"


def plot(summary: dict, cells: list[dict], out: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for m, curve in summary["hypervolume_vs_budget"].items():
        x = np.array(curve["budget"]) / summary["settings"]["config"]["steps"]
        ax.plot(x, curve["median"], label=m)
        ax.fill_between(x, curve["q1"], curve["q3"], alpha=0.2)
    ax.set_xlabel("budget spent [500-step simulation equivalents]")
    ax.set_ylabel("hypervolume (median, IQR)")
    ax.legend()
    fig.tight_layout()
    _save_png(fig, out / "hypervolume_vs_budget.png")
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.5))
    for ax, metric in zip(axes, ("hypervolume", "best_distance", "wall_seconds")):
        ax.boxplot([summary["summary"][m][metric]["values"] for m in summary["methods"]])
        ax.set_xticks(range(1, len(summary["methods"]) + 1), summary["methods"])
        ax.set_title(metric)
    fig.tight_layout()
    _save_png(fig, out / "final_metrics.png")
    plt.close("all")


def _save_png(fig, path: pathlib.Path) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=100)
    os.replace(tmp, path)
