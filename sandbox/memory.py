"""Memory estimates, checked before any work starts: a request the machine cannot hold is refused
in one line instead of dying in a raw allocation error hours later.

The simulator's footprint is measured from the simulator itself: the arrays of a one-world
simulator of one and of two control steps give the bytes per world and per step (the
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
    for value in vars(simulator).values():
        if isinstance(value, wp.array):
            total += value.capacity + (value.grad.capacity if value.grad is not None else 0)
    return total


@functools.lru_cache(maxsize=None)
def _per_world(sim, differentiable: bool, record: bool) -> tuple[int, int]:
    """(fixed bytes, bytes per control step) of one world's simulator arrays."""
    from sandbox.sim.simulator import Simulator

    one, two = (_array_bytes(Simulator(sim, 1, steps, differentiable=differentiable, record=record))
                for steps in (1, 2))
    return one - (two - one), two - one


def simulator_bytes(sim, world_count: int, steps: int, differentiable: bool = False, record: bool = False) -> int:
    """Bytes of the arrays of `Simulator(sim, world_count, steps, differentiable, record)`."""
    fixed, per_step = _per_world(sim, differentiable, record)
    return world_count * (fixed + steps * per_step)
