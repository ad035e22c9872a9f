"""Evolve a Pareto front of walking controllers with the paper's PDE, through the public API.

    .venv/bin/python examples/evolve_front.py                     # the paper's settings, about 10 s
    .venv/bin/python examples/evolve_front.py --generations 5 --steps 100

Teo & Abbass (2002) evolve the weights and the hidden-unit switches of the quadruped's network
together, maximising the torso's horizontal distance after 500 control steps while minimising the
number of active hidden units. One run therefore gives a whole front: the farthest controller for
each network size. This script is that loop, one generation at a time: PDE asks for genomes, the
batched simulator scores them, PDE is told the scores. Then it prints the final front and watches
its farthest member for the paper's 5000 steps. Everything here is what `sandbox evolve` does,
without the run directory, checkpoints and reports.
"""

from __future__ import annotations

import argparse

import numpy as np

from sandbox.evolution.methods import pde
from sandbox.sim.config import SimConfig
from sandbox.sim.gait import judge, measure_gait
from sandbox.sim.rollout import evaluate_genomes, rollout


def evolve(population: int, generations: int, steps: int, seed: int, threads: int) -> pde.PDEState:
    """The paper's loop: ask, simulate, tell, for `generations` evaluated populations."""
    config = pde.PDEConfig(population=population, crossover=0.2, mutation=0.1)  # the paper's CR and MR
    rng = np.random.default_rng(seed)
    state = pde.init(config, rng)
    world = SimConfig()  # the default world: friction 20, Earth's gravity, the implicit integrator
    for generation in range(generations):
        X = pde.ask(rng, state)  # the first call gives the random initial population
        scores = evaluate_genomes(X, steps=steps, sim=world, threads=threads)  # one batched simulation
        state = pde.tell(state, X, scores)
        front = pde.front_mask(state)
        print(f"generation {generation + 1:2d}/{generations}: best {state.distance.max():6.2f} m, "
              f"front of {int(front.sum())}")
    return state


def print_front(state: pde.PDEState) -> int:
    """The final non-dominated set, by hidden units; returns the farthest member's row."""
    rows = np.flatnonzero(pde.front_mask(state))
    hidden = state.X.hidden_units[rows]
    order = rows[np.lexsort((-state.distance[rows], hidden))]
    print("\nhidden units  distance [m]")
    for k in order:
        print(f"{state.X.hidden_units[k]:12d}  {state.distance[k]:12.3f}")
    return int(rows[np.argmax(state.distance[rows])])


def watch(state: pde.PDEState, member: int, steps: int = 5000) -> None:
    """Re-simulate one controller for the paper's 5000 steps and judge its gait."""
    genome = state.X[[member]]
    result = rollout(genome, steps=steps)
    verdict = judge(measure_gait(result.trajectory)) if steps >= 5000 else None
    print(f"\nthe farthest member over {steps} steps: {result.distance:.2f} m")
    if verdict is not None:
        failed = [part.name for part in verdict.parts if not part.passed]
        print("walks by the gait criterion" if verdict.walks else f"does not walk (fails: {', '.join(failed)})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--population", type=int, default=30, help="genomes per generation (paper: 30)")
    parser.add_argument("--generations", type=int, default=20, help="evaluated populations (paper: 20)")
    parser.add_argument("--steps", type=int, default=500, help="control steps per rollout (paper: 500)")
    parser.add_argument("--watch-steps", type=int, default=5000, help="the farthest member's re-simulation")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2, help="simulator threads; the result is the same")
    args = parser.parse_args()
    state = evolve(args.population, args.generations, args.steps, args.seed, args.threads)
    watch(state, print_front(state), args.watch_steps)


if __name__ == "__main__":
    main()
