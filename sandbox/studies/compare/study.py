"""The honest comparison: evolution methods at the same budget, several seeds.

    result = compare(CompareConfig(methods=("pde", "lamarckian"), seeds=3), out_dir="cmp")

Every (method, seed) cell runs `sandbox.evolution.driver.run` with a method from the registry
(`sandbox.evolution.methods.METHODS`: pure PDE, its Lamarckian and Baldwinian hybrids, random search, and
whatever is added there) and the same budget of creature-steps (`CreatureStepBudget`: a forward
step costs 1, a differentiated step `grad_cost`, the ratio of a taped forward+backward rollout to a
plain forward one: `sandbox.grad.timing.GRAD_COST` as `sandbox bench --grad` measured it, or, with
grad_cost None, measured once per DIR; recorded either way). Each method takes its own settings
(`method_settings`: its `Config`, defaults where not given). Its
final controllers are then re-scored in the same unsmoothed `steps`-step forward simulation (this
scoring is not charged to the budget: every method gets it alike). The farthest of them is then
re-simulated for 5000 steps (`sandbox.sim.motion`, not charged either; `motion=False` skips it):
its 5000-step distance and whether it still moves over steps 4000-5000. `objective` (a spec of
`sandbox.sim.objectives`) is what evolution scores; the re-scoring is always the paper's distance.
With `worlds` (a set of `sandbox.sim.worlds`, random ones drawn from each cell's seed, so every
method of a seed meets the same worlds) every genome is scored in each world, the budget pays for
every world's creature-steps, and the re-scoring is the same aggregate over the same worlds; methods
that take gradients are refused then (they would tune in one world).

DIR/settings.json           the CompareConfig, each method's settings, grad_cost and versions; a
                            re-run must match it (it may add methods)
DIR/cells/METHOD-SEED.json  one finished cell: front, hypervolume, best distance, spread, cost,
                            wall time, history; written atomically, so a re-run skips it
DIR/compare.json            the summary: per method median and IQR, hypervolume-vs-budget curves,
                            each method against pure PDE paired by seed: Wilcoxon signed-rank
                            (Holm), Hodges-Lehmann differences with 95 % intervals, each test's
                            power, walker counts by exact McNemar (`report`
                            builds it from the cells)
DIR/compare.md              the summary as a Markdown table
DIR/hypervolume_vs_budget.png, DIR/final_metrics.png
DIR is locked while a comparison runs in it (`sandbox.study_dir.study_directory`).
"""

from __future__ import annotations

import json
import pathlib

from sandbox import files, study_dir
from sandbox.errors import UsageError
from sandbox.evolution.driver import Evaluator
from sandbox.evolution.methods import method_class
from sandbox.evolution.termination import CreatureStepBudget, Progress
from sandbox.grad.timing import GRAD_COST, bench_gradient
from sandbox.sim.config import SimConfig
from sandbox.sim.memory import check_cells_fit
from sandbox.studies.compare.cells import load_cell, run_compare_cell
from sandbox.studies.compare.config import CompareConfig
from sandbox.studies.compare.report import compare_markdown, plot_comparison, summarize_cells
from sandbox.studies.sweep.engines import Task


def measure_grad_cost(sim: SimConfig, steps: int) -> dict:
    """forward+backward / forward wall time of one genome's rollout (`sandbox bench --grad`)."""
    figures = bench_gradient(sim, steps, repeats=3)
    return {"grad_cost": float(figures["forward_backward_over_forward"]), "bench": figures}


def _settings(config: CompareConfig, out: pathlib.Path, saved: dict | None) -> dict:
    """DIR/settings.json as `study_dir.study_directory` found it (its result settings match; each method
    already run there must keep its settings, methods may be added), or, for a new comparison,
    measure grad_cost if asked to and write it."""
    path = out / "settings.json"
    if saved is not None:
        if not isinstance(saved, dict) or not {"result_settings", "grad_cost", "method_settings"} <= set(saved):
            raise UsageError(f"comparison settings {path} are incomplete; use a new --out")
        current = json.loads(files.to_json({"method_settings": config.to_dict()["method_settings"]}))
        changed = [m for m in config.methods if m in saved["method_settings"]
                   and saved["method_settings"][m] != current["method_settings"][m]]
        if changed:
            raise UsageError(f"{out} holds a comparison with other settings of {changed[0]}; use a new --out")
        if config.grad_cost is not None and config.grad_cost != saved["grad_cost"]:
            raise UsageError(f"{out} was run with grad_cost {saved['grad_cost']}, not {config.grad_cost}")
        saved["method_settings"] = {**saved["method_settings"], **current["method_settings"]}  # methods added
        files.write_json(path, saved)
        return saved
    if config.grad_cost is not None:
        measured = {"grad_cost": config.grad_cost, "bench": None, "grad_cost_source": "given (default: "
                    "sandbox.grad.timing.GRAD_COST, measured by sandbox bench --grad)"}
    elif not config.uses_gradients:  # nothing would be priced by it: no need to spend the measurement
        measured = {"grad_cost": GRAD_COST, "bench": None, "grad_cost_source": "not measured: no method uses "
                    "gradients (sandbox.grad.timing.GRAD_COST)"}
    else:
        measured = {**measure_grad_cost(config.sim, config.steps), "grad_cost_source": "measured (sandbox bench --grad)"}
    saved = {"config": config.to_dict(), "result_settings": config.result_settings(),
             "method_settings": config.to_dict()["method_settings"], **measured, "versions": files.versions()}
    files.write_json(path, saved)
    return saved


def compare(config: CompareConfig, out_dir, threads: int = 1, progress=None, engine=None) -> dict:
    """Run (or resume) every cell, then write the summary files; returns compare.json's content.

    `engine` (`sandbox.studies.sweep.engines.make_engine`: "local" processes or "ray") runs the unfinished
    cells in parallel, `threads` simulator threads each; None runs them here, one after another.
    Either way this process alone writes the cell files, so remote workers need no shared disk.
    """
    out = pathlib.Path(out_dir)
    check_before_writing(config, at_once=1 if engine is None else engine.workers)
    with study_dir.study_directory(out, "settings.json", config.result_settings(), "a comparison",
                               key="result_settings") as study:
        settings = _settings(config, out, study.stored)
        if engine is None and config.uses_gradients:
            import torch  # noqa: F401  (imported before the cells, so no cell's wall time includes it)
        keys = [(method, seed) for seed in range(config.seeds) for method in config.methods]
        paths = {key: out / "cells" / f"{key[0]}-{key[1]}.json" for key in keys}
        done = {key: load_cell(paths[key], *key) for key in keys if paths[key].exists()}
        for key in done:
            if progress is not None:
                progress(done[key], True)

        def finished(key, cell):
            files.write_json(paths[key], cell)
            done[key] = cell
            if progress is not None:
                progress(cell, False)

        todo = [key for key in keys if key not in done]
        if engine is None:
            for key in todo:
                finished(key, run_compare_cell(config, *key, settings["grad_cost"], threads))
        else:
            _run_on(engine, config, todo, settings["grad_cost"], threads, finished)
        cells = [done[key] for key in keys]
        summary = summarize_cells(cells, config, settings)
        files.write_json(out / "compare.json", summary)
        files.write_text(out / "compare.md", compare_markdown(summary))
        plot_comparison(summary, cells, out)
    return summary


def check_before_writing(config: CompareConfig, at_once: int = 1) -> None:
    """What can be known before DIR is touched: the cells' bookkeeping and each method's population
    fit in memory (`at_once` cells at a time), and the budget pays for each method's first
    generation. With grad_cost None (measured later) a gradient method's first generation is
    checked once the cost is measured, by the run itself."""
    from sandbox.sim.footprint import check_evolution_fits  # the simulator's: Warp

    cells = config.seeds * len(config.methods)
    check_cells_fit(cells, f"a comparison of {cells} cells")
    world_set = config.world_set(0)
    worlds = None if world_set is None else tuple(world_set.configs(config.sim))
    for name in config.methods:
        settings = config.method_settings[name]
        check_evolution_fits(config.sim, settings.population * (1 if worlds is None else len(worlds)), config.steps,
                             settings.hidden_max, f"{name}'s population of {settings.population}", at_once)
    for name in config.methods:
        method = method_class(name).build(config.method_settings[name], 0)
        if config.grad_cost is None and method.uses_gradients:
            continue
        evaluator = Evaluator(steps=config.steps, sim=config.sim, worlds=worlds)
        first = method.next_cost(method.init(method.make_rng(0)), evaluator)
        budget = CreatureStepBudget(config.budget, 1.0 if config.grad_cost is None else config.grad_cost)
        budget.done(Progress(generation=0, evaluations=0, forward_steps=0, differentiated_steps=0, next_cost=first))


def _run_on(engine, config: CompareConfig, todo: list, grad_cost: float, threads: int, finished) -> None:
    """The cells through a sweep engine; a failed cell is named, the others kept for a re-run."""
    tasks = [Task(f"{method}-{seed}", run_compare_cell, (config, method, seed, grad_cost, threads)) for method, seed in todo]
    by_name = {f"{method}-{seed}": (method, seed) for method, seed in todo}
    failed = []

    def on_result(result):
        if result.ok:
            finished(by_name[result.key], {**result.value, "host": result.host})
        else:
            failed.append(f"{result.key} ({result.error})")

    engine.run(tasks, on_result)
    if failed:
        raise CellsFailed(f"{len(failed)} of {len(todo)} cells failed: {'; '.join(failed)}; the finished ones "
                          "are kept, run the same command again to retry the rest")


class CellsFailed(RuntimeError):
    """Some cells raised or lost their worker; the command reports it in one line (exit 1)."""
