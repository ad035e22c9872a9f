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
                            power, walker counts by exact McNemar (`sandbox.studies.compare_report`
                            builds it from the cells)
DIR/compare.md              the summary as a Markdown table
DIR/hypervolume_vs_budget.png, DIR/final_metrics.png
DIR is locked while a comparison runs in it (`sandbox.study_dir.study_directory`).
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import time

import numpy as np

from sandbox import files, study_dir
from sandbox.sim.config import SimConfig, body_record
from sandbox.evolution.driver import Evaluator, run as drive
from sandbox.errors import UsageError
from sandbox.evolution.methods import METHODS, method_class
from sandbox.evolution.methods.settings import config_dict, configs_for
from sandbox.grad.timing import GRAD_COST
from sandbox.evolution.pareto import HV_REF, hypervolume_2d, non_dominated, objectives
# the summary's names, imported from here by the command and the notebooks
from sandbox.studies.compare_report import (METRICS, MOTION_FIELDS, budget_curve, compare_markdown,  # noqa: F401
                                            compare_walkers, plot_comparison, summarize_cells)
from sandbox.evolution.termination import CreatureStepBudget

PAPER_BUDGET = 600 * 500  # the paper's 600 simulations of 500 steps, in creature-steps
MAX_STEPS = 1_000_000  # an episode longer than this (4.6 simulated hours) is a typo, not a study
HISTORY_FIELDS = ("generation", "spent", "hypervolume", "best_distance", "wall_seconds")


@dataclasses.dataclass(frozen=True)
class CompareConfig:
    methods: tuple[str, ...] = ("pde", "lamarckian", "baldwinian")  # keys of sandbox.evolution.methods.METHODS
    seeds: int = 10  # seeds 0 .. seeds-1, >= 1
    budget: float = PAPER_BUDGET  # [creature-steps] per run
    steps: int = 500  # control steps per simulation (paper: 500)
    grad_cost: float | None = GRAD_COST  # differentiated step cost in forward steps; None: measure once per DIR
    sim: SimConfig = SimConfig()
    # method -> its Config (sandbox.evolution.methods.settings); a method not named takes its defaults
    method_settings: dict = dataclasses.field(default_factory=dict)
    objective: str = "distance"  # what evolution scores: NAME or NAME:N of sandbox.sim.objectives
    motion: bool = True  # re-simulate each cell's farthest controller for 5000 steps
    # a world set (sandbox.sim.worlds: paper, random:N drawn from each cell's seed, a TOML file) that
    # every genome is scored in, and the aggregate over its worlds; None: `sim` alone
    worlds: str | None = None
    aggregate: str = "mean"

    def __post_init__(self):
        if not self.methods:
            raise UsageError(f"methods must be some of {', '.join(METHODS)}")
        twice = sorted({m for m in self.methods if list(self.methods).count(m) > 1})
        if twice:  # the same method twice would be two identical rows of every table
            raise UsageError(f"method {twice[0]} is named twice; name each method once")
        classes = [method_class(name) for name in self.methods]
        extra = sorted(set(self.method_settings) - set(self.methods))
        if extra:
            raise UsageError(f"settings for {extra[0]!r}, which is not among the methods compared")
        for method in classes:
            given = self.method_settings.get(method.name)
            if given is not None and type(given) is not method.Config:
                raise UsageError(f"{method.name}'s settings must be a {method.name}.Config, not {type(given).__name__}")
        object.__setattr__(self, "method_settings",  # frozen: filled in once, here
                           {m.name: self.method_settings.get(m.name) or m.Config() for m in classes})
        if self.seeds < 1:
            raise UsageError(f"seeds must be >= 1, not {self.seeds}")
        if not 1 <= self.steps <= MAX_STEPS:
            raise UsageError(f"steps must be in [1, {MAX_STEPS}], not {self.steps}")
        CreatureStepBudget(self.budget, 1.0 if self.grad_cost is None else self.grad_cost)  # checks both
        from sandbox.sim.objectives import Objective

        Objective.parse(self.objective).check(self.steps, self.sim)
        self._check_worlds()

    def _check_worlds(self) -> None:
        from sandbox.sim.worlds import Aggregate, check_objective

        Aggregate.parse(self.aggregate)
        check_objective(self.worlds, self.objective)
        if self.worlds is None:
            if self.aggregate != "mean":
                raise UsageError(f"aggregate {self.aggregate} needs a set of worlds to aggregate over (--worlds)")
            return
        self.world_set(0).configs(self.sim)  # a bad set or value is named now
        taking = [m for m in self.methods if method_class(m).uses_gradients]
        if taking:
            raise UsageError(f"{taking[0]} takes gradients in one world; a comparison over a set of worlds (--worlds) "
                             "needs methods without them (pde, nsga2, random_search)")

    def world_set(self, seed: int):
        """The cell of `seed`'s world set (random ones are drawn from the seed), or None."""
        from sandbox.sim.worlds import load_world_set

        return None if self.worlds is None else load_world_set(self.worlds, seed)

    def _worlds_dict(self) -> dict:
        """The world set as settings.json records it; a paper or file set with its worlds, so that a
        re-run with an edited file is refused (random sets are recorded in each cell)."""
        if self.worlds is None:
            return {}
        recorded = {"set": self.worlds, "aggregate": self.aggregate}
        if not self.worlds.startswith("random"):
            recorded["worlds"] = self.world_set(0).record()["worlds"]
        return {"worlds": recorded}

    @property
    def uses_gradients(self) -> bool:
        return any(method_class(m).uses_gradients for m in self.methods)

    def to_dict(self) -> dict:
        return {"methods": list(self.methods), "seeds": self.seeds, "budget": self.budget, "steps": self.steps,
                "grad_cost": self.grad_cost, "sim": self.sim.to_dict(),
                "method_settings": {m: config_dict(c) for m, c in self.method_settings.items()},
                # only when not the defaults, so a comparison directory of earlier versions still resumes
                **({"objective": self.objective} if self.objective != "distance" else {}),
                **({} if self.motion else {"motion": False}), **self._worlds_dict(), **body_record(self.sim)}

    def result_settings(self) -> dict:
        """The settings a cell's result depends on, but its method's (not which methods or how many seeds)."""
        data = self.to_dict()
        for key in ("methods", "seeds", "grad_cost", "method_settings", "motion"):
            data.pop(key, None)  # motion only adds figures; a re-run may switch it
        return data


def compare_config(methods=CompareConfig.methods, **changes) -> CompareConfig:
    """A CompareConfig from keywords: its own fields, and any method setting (an option key of
    `sandbox.evolution.methods.settings`, as `sandbox compare` takes it) for every method that has it."""
    own = {f.name for f in dataclasses.fields(CompareConfig)} - {"methods", "method_settings"}
    settings = {k: v for k, v in changes.items() if k not in own}
    classes = [method_class(m) for m in methods]
    return CompareConfig(methods=tuple(methods), method_settings=configs_for(classes, settings),
                         **{k: v for k, v in changes.items() if k in own})


def measure_grad_cost(sim: SimConfig, steps: int) -> dict:
    """forward+backward / forward wall time of one genome's rollout (`sandbox bench --grad`)."""
    from sandbox.grad.timing import bench_gradient

    figures = bench_gradient(sim, steps, repeats=3)
    return {"grad_cost": float(figures["forward_backward_over_forward"]), "bench": figures}


def run_compare_cell(config: CompareConfig, method_name: str, seed: int, grad_cost: float, threads: int = 1) -> dict:
    """One method and seed: run under the budget, re-score the final controllers, summarize."""
    from sandbox.evolution.driver import evaluator_for
    from sandbox.sim.objectives import Objective
    from sandbox.sim.rollout import evaluate_genomes

    from sandbox.sim.worlds import Aggregate

    start = time.perf_counter()
    method = method_class(method_name).build(config.method_settings[method_name], seed)
    budget = CreatureStepBudget(config.budget, grad_cost)
    world_set, aggregate = config.world_set(seed), Aggregate.parse(config.aggregate)
    evaluator = evaluator_for(config.steps, config.sim, threads, Objective.parse(config.objective),
                              None if world_set is None else world_set.configs(config.sim), aggregate)
    final = drive(method, evaluator, budget, seed)
    wall = time.perf_counter() - start
    X = method.controllers(final.method_state)
    ordinary = config.sim.replace(contact_smoothing=0.0)
    if world_set is None:
        distance = evaluate_genomes(X, steps=config.steps, sim=ordinary, threads=threads).distance
    else:  # re-scored as evolution scored them: the aggregate over the same worlds
        distance = evaluator_for(config.steps, ordinary, threads, None, world_set.configs(ordinary), aggregate)(X).distance
    F = objectives(distance, X.hidden_units)
    front = non_dominated(F)
    order = np.flatnonzero(front)[np.argsort(F[front, 1], kind="stable")]
    spent = budget.cost(final.spent.forward_steps, final.spent.differentiated_steps)
    counters = {"tuned": 0, "improved": 0, "non_finite": 0, **method.counters(final.method_state)}
    history = [{**{k: h[k] for k in HISTORY_FIELDS if k in h},
                "spent": budget.cost(h["forward_steps"], h["differentiated_steps"])} for h in final.history]
    return {
        "method": method_name, "seed": seed,
        "front": [{"hidden_units": int(X.hidden_units[k]), "distance": float(distance[k])} for k in order],
        "hypervolume": hypervolume_2d(F, HV_REF),
        "best_distance": float(distance.max()),
        "front_spread": int(len(set(X.hidden_units[front].tolist()))),
        "simulations": spent / config.steps,  # budget spent, in `steps`-step-simulation equivalents
        "evaluations": counters["evaluations"],  # genomes evaluated by the ordinary simulation
        "tuned": counters["tuned"],
        "improved": counters["improved"],
        "non_finite": counters["non_finite"],  # tunings stopped at a non-finite gradient
        "generations": counters["generations"],
        "spent": spent, "budget": config.budget, "grad_cost": grad_cost,
        "forward_steps": final.spent.forward_steps, "differentiated_steps": final.spent.differentiated_steps,
        **final.spent.engine_record(),  # transfer_min's MuJoCo creature-steps, outside the budget
        "wall_seconds": wall,
        "history": [{k: h[k] for k in HISTORY_FIELDS} for h in history],
        **(_best_motion(X, distance, ordinary, threads) if config.motion else {}),
        **({} if world_set is None else {"worlds": world_set.record()}),
    }


def _best_motion(X, distance: np.ndarray, sim: SimConfig, threads: int) -> dict:
    """The farthest controller's 5000-step re-simulations: best_distance_5000, best_last_fifth,
    best_still_moving (`sandbox.sim.motion`) and best_walks (the gait criterion, `sandbox.sim.gait`)."""
    from sandbox.sim.gait import judge, measure_gaits
    from sandbox.sim.motion import measure_motion

    best = X[np.array([int(np.argmax(distance))])]
    figures = measure_motion(best, sim, threads).member(0)
    return {**{f"best_{k}": figures[k] for k in ("distance_5000", "last_fifth", "still_moving")},
            "best_walks": judge(measure_gaits(best, sim, threads)[0]).walks}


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


# What the summary reads from a cell file (run_compare_cell writes it): checked when a resumed
# comparison re-reads it, so a damaged cell is one line naming it, as a sweep's are.
CELL_SHAPE = {"method": str, "seed": int, "hypervolume": files.NUMBER, "best_distance": files.NUMBER,
              "front_spread": int, "simulations": files.NUMBER, "wall_seconds": files.NUMBER, "generations": int,
              "tuned": int, "improved": (int, type(None)), "non_finite": int,
              "front": files.Items({"hidden_units": int, "distance": files.NUMBER}),
              "history": files.Items({"spent": files.NUMBER, "hypervolume": files.NUMBER}, least=1)}
MOTION_SHAPE = {"best_distance_5000": files.MAYBE_NUMBER, "best_last_fifth": files.MAYBE_NUMBER,
                "best_still_moving": (bool, type(None))}


def _load_cell(path: pathlib.Path, method: str, seed: int) -> dict:
    cell = files.read_json(path, "comparison cell")
    if not isinstance(cell, dict) or cell.get("method") != method or cell.get("seed") != seed:
        raise UsageError(f"comparison cell {path} does not hold method {method} seed {seed}; remove it to rerun it")
    motion = {key: shape for key, shape in MOTION_SHAPE.items() if key in cell}
    problem = files.shape_problem(cell, {**CELL_SHAPE, **motion})
    if problem is not None:
        raise UsageError(f"comparison cell {path} is not one the sandbox wrote: {problem}; remove it to rerun it")
    return cell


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
        done = {key: _load_cell(paths[key], *key) for key in keys if paths[key].exists()}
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
    from sandbox.sim.footprint import check_evolution_fits
    from sandbox.sim.memory import check_cells_fit
    from sandbox.evolution.termination import Progress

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
    from sandbox.studies.sweep.engines import Task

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
