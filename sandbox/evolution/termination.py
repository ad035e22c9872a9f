"""When an evolution run stops: terminations as objects (after pymoo's `core/termination.py`).

The driver asks `done(progress)` before every generation, where `progress` says how far the run
has come (`Progress`): generations told, simulations, creature-steps spent, and what the next
generation would cost at worst (`next_cost`, the method's own estimate). A termination also says
how far the run is towards it, in [0, 1] (`fraction`), for progress bars.

- `MaxGenerations(G)`: G evaluated populations, the random initial one included (the paper's
  M x G = 600 genotypes; see `sandbox.evolution.evolve`).
- `CreatureStepBudget(B)`: stop before a generation whose worst-case cost would take the spent
  creature-steps past B, so the counted cost never exceeds the budget (a forward creature-step
  costs 1, a differentiated one the method's measured ratio). A generation that would cost nothing
  (PDE breeds no children once the whole population is non-dominated, and never will again) also
  ends a budgeted run: it could not spend what is left.
- `AnyOf(a, b, ...)`: whichever comes first.
"""

from __future__ import annotations

import dataclasses
import math

from sandbox.errors import UsageError
from sandbox.evolution.cost import Cost


@dataclasses.dataclass(frozen=True)
class Progress:
    generation: int  # generations told so far (evaluated populations)
    evaluations: int  # genomes simulated so far
    forward_steps: int  # creature-steps simulated forward so far
    differentiated_steps: int  # creature-steps simulated on a tape and back so far
    next_cost: Cost  # worst case of the next generation


class Termination:
    def done(self, progress: Progress) -> bool:
        raise NotImplementedError

    def fraction(self, progress: Progress) -> float:
        """How far the run is towards this termination, in [0, 1]."""
        raise NotImplementedError


@dataclasses.dataclass(frozen=True)
class MaxGenerations(Termination):
    generations: int

    def __post_init__(self):
        if self.generations < 1:
            raise UsageError(f"generations must be >= 1, not {self.generations}")

    def done(self, progress: Progress) -> bool:
        return progress.generation >= self.generations

    def fraction(self, progress: Progress) -> float:
        return min(1.0, progress.generation / self.generations)


@dataclasses.dataclass(frozen=True)
class CreatureStepBudget(Termination):
    budget: float  # [creature-steps]
    grad_cost: float = 1.0  # [forward steps] what one differentiated creature-step costs (measured)

    def __post_init__(self):
        if not (0 < self.budget < math.inf):
            raise UsageError(f"budget must be a positive finite number of creature-steps, not {self.budget}")
        if not (0 < self.grad_cost < math.inf):
            raise UsageError(f"grad_cost must be a positive finite number, not {self.grad_cost}")

    def cost(self, forward_steps: int, differentiated_steps: int) -> float:
        return forward_steps + self.grad_cost * differentiated_steps

    def spent(self, progress: Progress) -> float:
        return self.cost(progress.forward_steps, progress.differentiated_steps)

    def done(self, progress: Progress) -> bool:
        worst = self.cost(progress.next_cost.forward_steps, progress.next_cost.differentiated_steps)
        if progress.generation == 0:
            if worst > self.budget:
                raise UsageError(f"a budget of {self.budget:g} creature-steps cannot pay for the first generation "
                                 f"({worst:g} at a differentiated-step cost of {self.grad_cost:.3g})")
            return False
        return worst == 0 or self.spent(progress) + worst > self.budget

    def fraction(self, progress: Progress) -> float:
        return min(1.0, self.spent(progress) / self.budget)


@dataclasses.dataclass(frozen=True)
class AnyOf(Termination):
    terminations: tuple[Termination, ...]

    def done(self, progress: Progress) -> bool:
        return any(t.done(progress) for t in self.terminations)

    def fraction(self, progress: Progress) -> float:
        return max(t.fraction(progress) for t in self.terminations)
