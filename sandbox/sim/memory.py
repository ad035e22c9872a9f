"""The machine's memory, checked before any work starts: a request it cannot hold is refused in
one line instead of dying in a raw allocation error hours later.

What a request takes is measured where it is made: a simulator's arrays by the simulator itself
(`sandbox.sim.simulator.simulator_bytes`), an evolution run's population by
`sandbox.sim.footprint`; this module only knows what the machine has.
"""

from __future__ import annotations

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


# -- studies: checked in evolve, compare, sweep, bench and paper before anything is written

# A study's bookkeeping per cell, held in memory until its summary is written: a compare cell's
# result dict takes about 3.5 KB with 2 generations of history and grows about 0.6 KB a generation
# (measured with tracemalloc), so 16 KiB covers the paper's 20 generations with room.
CELL_BYTES = 16 * 1024


def check_cells_fit(count: int, what: str) -> None:
    """Refuse a study of more cells than their bookkeeping can keep in memory."""
    check_fits(count * CELL_BYTES, what)
