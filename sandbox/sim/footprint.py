"""What an evolution run holds in memory: the simulator of its whole population and its genomes'
host copies, checked in evolve, compare, sweep, bench and paper before anything is written."""

from __future__ import annotations

from sandbox.sim.memory import check_fits
from sandbox.sim.simulator import simulator_bytes

# Host copies of a population's genomes alive at once in a generation (parents, children, trial
# batch, the flat float64 weights of the variation step, survivors): a generous count, so that a
# request near the limit is refused rather than swapped.
GENOME_COPIES = 8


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
