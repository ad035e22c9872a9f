"""Memory estimates, checked before any work starts: a request the machine cannot hold is refused
in one line instead of dying in a raw allocation error hours later.

The simulator's footprint is measured from the simulator itself: the arrays of three tiny
simulators give the bytes shared, per world and per world and step (the
differentiable simulator keeps every substep's state and its adjoint, about 15 MB per 1000 steps
of one creature), so the estimate follows any change to the state it keeps.
"""

from __future__ import annotations

import functools
import os

from sandbox.errors import UsageError

GIB = 1 << 30


def available_bytes() -> int:
    """Memory the machine can give a new allocation now: MemAvailable, else the physical memory."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def check_fits(estimate: float, what: str, available: int | None = None) -> None:
    """Refuse (UsageError) when `estimate` bytes exceed the available memory."""
    available = available_bytes() if available is None else available
    if estimate > available:
        raise UsageError(f"{what} would need about {estimate / GIB:.3g} GiB of memory; "
                         f"{available / GIB:.3g} GiB are available")


def _array_bytes(simulator) -> int:
    import warp as wp

    total = 0
    values = list(vars(simulator).values())
    state = getattr(simulator, "state", None)
    if state is not None:  # the physics state's arrays live in sandbox.sim.state.State
        values += list(vars(state).values())
    for value in values:
        if isinstance(value, wp.array):
            total += value.capacity + (value.grad.capacity if value.grad is not None else 0)
    return total


@functools.lru_cache(maxsize=None)
def _footprint(sim, differentiable: bool, record: bool) -> tuple[int, int, int]:
    """(bytes shared by all worlds, per world, per world and control step) of a simulator's arrays,
    from three tiny simulators: one world of one step, one of two steps, two worlds of one step."""
    from sandbox.sim.simulator import Simulator

    def size(worlds, steps):
        return _array_bytes(Simulator(sim, worlds, steps, differentiable=differentiable, record=record))

    one, longer, wider = size(1, 1), size(1, 2), size(2, 1)
    per_step, per_world = longer - one, wider - one
    return one - per_world, per_world - per_step, per_step


def simulator_bytes(sim, world_count: int, steps: int, differentiable: bool = False, record: bool = False) -> int:
    """Bytes of the arrays of `Simulator(sim, world_count, steps, differentiable, record)`."""
    shared, per_world, per_step = _footprint(sim, differentiable, record)
    return shared + world_count * (per_world + steps * per_step)


# -- studies: checked in evolve, compare, sweep, bench and paper before anything is written

# Host copies of a population's genomes alive at once in a generation (parents, children, trial
# batch, the flat float64 weights of the variation step, survivors): a generous count, so that a
# request near the limit is refused rather than swapped.
GENOME_COPIES = 8
# A study's bookkeeping per cell, held in memory until its summary is written: a compare cell's
# result dict takes about 3.5 KB with 2 generations of history and grows about 0.6 KB a generation
# (measured with tracemalloc), so 16 KiB covers the paper's 20 generations with room.
CELL_BYTES = 16 * 1024


def genome_bytes(hidden_max: int) -> int:
    """Bytes of one genome as float64 host arrays (w_ih, w_ho and rho)."""
    from sandbox.genome import INPUT_COUNT, OUTPUT_COUNT

    return 8 * (INPUT_COUNT * hidden_max + (hidden_max + 1) * OUTPUT_COUNT + hidden_max)


def evolution_bytes(sim, population: int, steps: int, hidden_max: int) -> int:
    """Bytes of one evolution run: the simulator of a whole population and its genomes' host copies."""
    return simulator_bytes(sim, population, steps) + GENOME_COPIES * population * genome_bytes(hidden_max)


def check_evolution_fits(sim, population: int, steps: int, hidden_max: int, what: str, at_once: int = 1) -> None:
    """Refuse a run (or `at_once` concurrent runs) whose population the machine cannot hold. The
    genomes alone are checked first: they need no simulator, and a population of billions would make
    even the tiny simulators' measurement pointless."""
    check_fits(at_once * GENOME_COPIES * population * genome_bytes(hidden_max), what)
    check_fits(at_once * evolution_bytes(sim, population, steps, hidden_max), what)


def check_cells_fit(count: int, what: str) -> None:
    """Refuse a study of more cells than their bookkeeping can keep in memory."""
    check_fits(count * CELL_BYTES, what)
