"""One evolution run: `sandbox.evolution.driver.run` with a method of the registry (PDE by default)
for G generations, and its run directory (what it holds: `sandbox.evolution.results`).

The objective (`objective`, `sandbox.sim.objectives`) is recorded in the config only when it is not the paper's
distance, so a default run's run.json keeps its form.

Nothing is lost to an interruption. DIR is built in a hidden sibling, `.DIR.partial`, locked
while a process works on it (a second command on the same DIR fails at once, naming the holder),
with a checkpoint after every generation (the whole run state, random generator included; signed,
so that a planted or damaged one is refused unread: `sandbox.checkpoint`). Run
the same command again after Ctrl-C or kill -9 and it continues from the last checkpoint to the
same files, byte for byte apart from `wall_seconds`; when complete, the sibling is renamed to DIR.
The simulator is imported only when no evaluator is given, so tests can drive a fake one.

Counting generations. `generations` G is the number of evaluated populations, the random initial
one included: G asks and G tells, so the final population is the one bred in round G - 1 and
evaluated in generation G - 1. The paper runs M = 30 for 20 generations and M = 20 for 30 and
keeps "the total number of genotypes over the entire span of the evolutionary process ... constant
at 600": M x G = 600 for both only if the initial population is one of the G (20 breeding rounds
after it would make 21 populations, 630 genotypes). Survivors keep their scores, so a run
simulates fewer than M x G creatures: the initial M plus M - survivors per later generation, about
500 at the paper's settings (`run.json`'s `evaluations` is the exact count, and the benchmark
gives random search that same count).
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
from collections.abc import Callable

from sandbox import checkpoint as signed, files, study_dir
from sandbox.evolution.driver import Evaluator, RunState, run as drive
from sandbox.errors import UsageError
from sandbox.evolution.methods import method_class
from sandbox.evolution.methods.base import Method
from sandbox.evolution.methods.settings import config_dict, make_config
from sandbox.evolution.results import (CSV_FIELDS, RUN_SHAPE, Population, evolution_figure, front, genome_path,
                                       pde_state, population_of, still_moving_count, summary, walking_count,
                                       with_motion, with_test_worlds, write_files, write_run)
from sandbox.evolution.termination import MaxGenerations

# the run's outputs, imported from here by the commands, the studies and the tests
__all__ = ["CSV_FIELDS", "RUN_SHAPE", "EvolveConfig", "Population", "RunResult", "build_method", "check_fits_memory",
           "evolution_figure", "evolve", "evolve_config", "genome_path", "partial_dir", "simulator_evaluator",
           "still_moving_count", "summary", "walking_count", "write_run"]

HISTORY_FIELDS = ("generation", "front_size", "best_distance", "hypervolume", "evaluations")  # run.json's
CHECKPOINT = "checkpoint.pkl"
RUN_FILES = ("genomes", "evaluations.csv", "front.png", "run.json")  # what write_files puts in a run directory
MOTION = ("front", "best", "none")  # whose 5000-step motion a run measures: every front member, the farthest, nobody
GENERATIONS = 20  # the paper's at population 30 (30 at population 20)


@dataclasses.dataclass(frozen=True)
class EvolveConfig:
    method: str = "pde"  # a key of sandbox.evolution.methods.METHODS
    settings: object = None  # the method's settings, its `Config`; None: its defaults (then set to them)
    generations: int = GENERATIONS  # evaluated populations incl. the initial one, >= 1 (paper: 30, 20)
    seed: int = 0  # of the run's random stream (the method's `make_rng`), >= 0
    steps: int = 500  # control steps per rollout, >= 1 (paper: 500)
    threads: int = 1  # simulator CPU threads, >= 1; changes the speed, never the result
    sim: object = None  # sandbox.sim.config.SimConfig; None: the simulator's defaults
    objective: str = "distance"  # what a rollout scores: a spec of sandbox.sim.objectives (NAME or NAME:N)
    motion: str = "none"  # which front members' sustained motion to measure: one of MOTION
    # sandbox.sim.worlds.WorldSet: every genome is scored in each of its worlds (`sim` changed by
    # each condition) within one batch, its fitness their `aggregate`; None: in `sim` alone
    worlds: object = None
    aggregate: str = "mean"  # mean, min or quantile:Q over the worlds (sandbox.sim.worlds.Aggregate)
    test_worlds: object = None  # a WorldSet, held out from the training worlds, the final front is re-scored in

    def __post_init__(self):
        from sandbox.sim.objectives import Objective
        from sandbox.sim.worlds import Aggregate, check_held_out, check_objective

        for name in ("steps", "threads"):  # a bool is not a count: steps=True is refused
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int):
                raise UsageError(f"{name} must be an integer, not {value!r}")
        if self.sim is not None and type(self.sim).__name__ != "SimConfig":
            raise UsageError(f"sim must be a SimConfig or None, not {type(self.sim).__name__}")
        Objective.parse(self.objective).check(self.steps, self.sim)
        Aggregate.parse(self.aggregate)
        check_objective(self.worlds, self.objective)
        if self.worlds is None and self.aggregate != "mean":
            raise UsageError(f"aggregate {self.aggregate} needs a set of worlds to aggregate over (--worlds)")
        if self.worlds is not None and method_class(self.method).uses_gradients:
            raise UsageError(f"{self.method} takes gradients in one world; evolution over a set of worlds "
                             "(--worlds) needs a method without them (pde, nsga2, random_search)")
        self.world_configs()  # a value a world cannot take is named now
        if self.test_worlds is not None:
            check_held_out(self.worlds, self.test_worlds, self.base_world)
        if self.motion not in MOTION:
            raise UsageError(f"motion must be one of {', '.join(MOTION)}, not {self.motion!r}")
        if self.steps < 1:
            raise UsageError(f"steps must be >= 1, not {self.steps}")
        if self.threads < 1:
            raise UsageError(f"threads must be >= 1, not {self.threads}")
        for name, least in (("generations", 1), ("seed", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise UsageError(f"{name} must be an integer >= {least}, not {value!r}")
        cls = method_class(self.method)
        if self.settings is None:
            object.__setattr__(self, "settings", cls.Config())
        if type(self.settings) is not cls.Config:
            raise UsageError(f"{self.method}'s settings must be a {self.method}.Config, "
                             f"not {type(self.settings).__name__}")

    @property
    def base_world(self):
        """The run's world (`sim`, or the default one), which every world of a set changes."""
        from sandbox.sim.config import SimConfig

        return self.sim if self.sim is not None else SimConfig()

    def world_configs(self) -> list | None:
        """One SimConfig per training world, or None for a run in its base world alone."""
        return None if self.worlds is None else self.worlds.configs(self.base_world)


def evolve_config(method: str = "pde", settings: dict | None = None, generations: int = GENERATIONS,
                  seed: int = 0, steps: int = 500, threads: int = 1, sim=None, where: str = "settings",
                  objective: str = "distance", motion: str = "none", worlds: str | None = None,
                  aggregate: str = "mean", test_worlds: str | None = None) -> EvolveConfig:
    """An EvolveConfig from a method's name and its settings (option key -> value, as `sandbox evolve`
    and a sweep grid spell them), each checked; what is not given takes the method's default.
    `worlds` and `test_worlds` are world sets as `sandbox.sim.worlds.load_world_set` reads them
    (random ones drawn from `seed`, the test set from a stream of its own)."""
    from sandbox.sim.worlds import TEST_STREAM, load_world_set

    cls = method_class(method)
    sets = {"worlds": None if worlds is None else load_world_set(worlds, seed),
            "test_worlds": None if test_worlds is None else load_world_set(test_worlds, seed, TEST_STREAM),
            "aggregate": aggregate}
    config = make_config(cls, settings or {}, where)
    clock = sim is not None and sim.clock_frequency > 0
    if clock != (config.clock_inputs == "on"):  # the clock's weights and its signal go together
        raise UsageError(f"{where}: clock_frequency > 0 needs clock_inputs on, and clock_inputs on a clock_frequency > 0")
    return EvolveConfig(method=method, settings=config, generations=generations, seed=seed, steps=steps,
                        threads=threads, sim=sim, objective=objective, motion=motion, **sets)


@dataclasses.dataclass
class RunResult:
    state: object  # the method's state after the last generation (for pde: the PDEState, every record)
    run: dict  # the contents of run.json
    out_dir: pathlib.Path | None  # where it was written, if anywhere
    population: Population | None = None


def check_fits_memory(config: EvolveConfig, what: str, at_once: int = 1) -> None:
    """Refuse (one line) a run whose population the machine cannot hold, before anything is written."""
    from sandbox.sim.config import SimConfig
    from sandbox.sim.footprint import check_evolution_fits

    settings = config.settings
    worlds = 1 if config.worlds is None else len(config.worlds)  # a population is simulated in every world at once
    check_evolution_fits(config.sim if config.sim is not None else SimConfig(), settings.population * worlds,
                         config.steps, settings.hidden_max, what, at_once)


def simulator_evaluator(config: EvolveConfig) -> tuple[Callable, dict]:
    """The batched simulator as an evaluator, and its settings for run.json."""
    from sandbox.sim.config import SimConfig

    from sandbox.evolution.driver import evaluator_for
    from sandbox.sim.objectives import Objective

    from sandbox.sim.worlds import Aggregate

    sim = config.sim if config.sim is not None else SimConfig()
    return evaluator_for(config.steps, sim, config.threads, Objective.parse(config.objective),
                         config.world_configs(), Aggregate.parse(config.aggregate)), sim.to_dict()


def evolve(config: EvolveConfig, evaluator: Callable | None = None,
           progress: Callable[[dict], None] | None = None, out_dir: str | os.PathLike | None = None,
           method: Method | None = None, resuming: Callable[[int], None] | None = None) -> RunResult:
    """Run the configured method; `progress(info)` is called after every generation; write (or resume)
    `out_dir` if given, calling `resuming(generations_done)` before a resumed run goes on. `method`
    replaces the one built from `config` by a variant with the same state (benchmarks time one)."""
    simulated = evaluator is None  # only then is sustained motion measured (a fake has no physics)
    if evaluator is None:
        evaluator, sim_dict = simulator_evaluator(config)
    else:
        sim_dict = config.sim.to_dict() if config.sim is not None else None
    if not isinstance(evaluator, Evaluator):  # a bare callable (a fake, a timer): give it the episode's settings
        worlds = config.world_configs()  # a fake scores once per genome, but its cost counts every world
        evaluator = Evaluator(steps=config.steps, sim=config.sim, threads=config.threads, evaluate=evaluator,
                              worlds=None if worlds is None else tuple(worlds))
    from sandbox.sim.config import body_record

    run_config = {"method": config.method, **method_record(config), "steps": config.steps,
                  "threads": config.threads, "sim": sim_dict, **world_record(config), **body_record(config.sim)}
    if config.objective != "distance":
        from sandbox.sim.objectives import Objective

        run_config["objective"] = Objective.parse(config.objective).spec
    motion = config.motion if simulated else "none"
    held_out = simulated and config.test_worlds is not None  # the front re-scored in the test worlds
    method = method or build_method(config)
    if out_dir is None:
        return _evolve(config, method, evaluator, run_config, progress, None, None, motion, held_out)
    out_dir = pathlib.Path(out_dir)
    files.check_output_dir(out_dir)  # before the run, not after minutes of simulation
    signed.key()  # and the checkpoint key: created now, or refused before any work
    partial = partial_dir(out_dir)
    # the partial build is evolve's own: without a checkpoint, the run's files it holds (or a first
    # checkpoint's temporary) were left by a kill (scratch), and are removed; anything else is refused
    with study_dir.study_directory(partial, CHECKPOINT, run_config, "an interrupted run", key="config",
                               load=_read_checkpoint, scratch=(*RUN_FILES, CHECKPOINT)) as build:
        resume = build.stored["run"] if build.stored is not None else None
        if resume is not None and resuming is not None:
            resuming(resume.generation)
        result = _evolve(config, method, evaluator, run_config, progress, partial, resume, motion, held_out)
        write_files(partial, result.run, result.population, figure=True)
        files.check_output_dir(out_dir)
        (partial / CHECKPOINT).unlink(missing_ok=True)
        build.lock.move(out_dir)  # one rename: DIR appears complete; its lock is removed on release
    result.out_dir = out_dir
    return result


def build_method(config: EvolveConfig) -> Method:
    return method_class(config.method).build(config.settings, config.seed)


def method_record(config: EvolveConfig) -> dict:
    """run.json's record of the method's settings: under its name, with the run's generations and seed."""
    return {config.method: {**config_dict(config.settings), "generations": config.generations, "seed": config.seed}}


def world_record(config: EvolveConfig) -> dict:
    """run.json's record of the world sets, only when the run has them (so a plain run's keeps its form):
    each world's changes, the aggregate, and the test episode's length."""
    from sandbox.sim.objectives import Objective
    from sandbox.sim.worlds import Aggregate

    record = {}
    if config.worlds is not None:
        record["worlds"] = {**config.worlds.record(), "aggregate": Aggregate.parse(config.aggregate).spec}
    if config.test_worlds is not None:
        record["test_worlds"] = {**config.test_worlds.record(),
                                 "steps": Objective.parse(config.objective).episode_steps(config.steps)}
    return record


def partial_dir(out_dir: pathlib.Path) -> pathlib.Path:
    return out_dir.parent / f".{out_dir.name}.partial"


def _evolve(config, method, evaluator, run_config, progress, partial, resume, motion="none",
            held_out=False) -> RunResult:
    def report(state: RunState):
        if progress is not None:
            survivors = pde_state(state.method_state)
            progress({**_run_history(state.history[-1]), "generations": config.generations,
                      **({} if survivors is None else {"survivors": int(survivors.survived.sum())})})

    def checkpoint(state: RunState):
        files.write_bytes(partial / CHECKPOINT, signed.dumps({"config": run_config, "run": state}))

    final = drive(method, evaluator, MaxGenerations(config.generations), config.seed,
                  progress=report, checkpoint=checkpoint if partial is not None else None, resume=resume)
    state = final.method_state
    population = population_of(method, state)
    run = {
        "config": run_config,
        "front": with_test_worlds(with_motion(front(method, state, population), population, motion, config),
                                  population, config if held_out else None),
        "history": [_run_history(h) for h in final.history],
        "evaluations": final.evaluations,
        **final.spent.engine_record(),  # transfer_min's creature-steps per engine; nothing otherwise
        "wall_seconds": final.wall_seconds,
        "versions": files.versions(),
    }
    return RunResult(state=state, run=run, out_dir=None, population=population)


def _run_history(entry: dict) -> dict:
    return {k: entry[k] for k in HISTORY_FIELDS}


def _read_checkpoint(path: pathlib.Path) -> dict:
    start_over = f"remove {path.parent} to start afresh"
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read {path}: {exc.strerror}; {start_over}") from None
    stored = signed.loads(data, path, start_over)
    if not (isinstance(stored, dict) and set(stored) == {"config", "run"} and isinstance(stored["run"], RunState)
            and isinstance(stored["config"], dict)):
        raise UsageError(f"cannot resume from {path}: it holds no run state this version can read; {start_over}")
    return stored


