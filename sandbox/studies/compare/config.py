"""What a comparison compares: the methods (each with its own settings), the seeds, the budget of
creature-steps, the episode, the objective and the world or set of worlds (`CompareConfig`), and
`compare_config`, which builds one from keywords as `sandbox compare` spells them."""

from __future__ import annotations

import dataclasses

from sandbox.errors import UsageError
from sandbox.evolution.methods import METHODS, method_class
from sandbox.evolution.methods.settings import config_dict, configs_for
from sandbox.evolution.termination import CreatureStepBudget
from sandbox.grad.timing import GRAD_COST
from sandbox.sim.config import SimConfig, body_record
from sandbox.sim.objectives import Objective
from sandbox.sim.worlds import Aggregate, check_objective, load_world_set

PAPER_BUDGET = 600 * 500  # the paper's 600 simulations of 500 steps, in creature-steps
MAX_STEPS = 1_000_000  # an episode longer than this (4.6 simulated hours) is a typo, not a study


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
        Objective.parse(self.objective).check(self.steps, self.sim)
        self._check_worlds()

    def _check_worlds(self) -> None:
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
