"""The transfer-min objective: a genome scores the smaller of its distances in two engines.

    scores = transfer_min_scores(genomes, steps=500, sim=SimConfig(), threads=2)

Beyond the paper, after Koos, Mouret & Doncieux, "The transferability approach: crossing the
reality gap in evolutionary robotics", IEEE TEC 17(1), 2013: where they score a controller by its
simulated fitness and by how well that simulation predicts reality, here the second engine
(MuJoCo, `sandbox.sim.mujoco_engine`) stands in for reality and the score is

    transfer_min = min(d_sandbox, d_mujoco),  d = |p(T) - p(0)|, 0 for an invalid creature,

so a gait that exploits one engine's contact model scores what it walks in the other. The sandbox
half is the batched simulator's own distance (bitwise `evaluate_genomes`' without an objective); the
MuJoCo half re-simulates each genome from the same start, `threads` at a time. The evolution's
`Evaluator` calls it for this objective; `evaluate_genomes`, a floor below, knows only the sandbox. A genome is valid
when it is valid in both. MuJoCo is an optional extra: `check_available` refuses, in one line, a
run that would need it on a machine without it, or in a world it cannot reproduce.
"""

from __future__ import annotations

import numpy as np

from sandbox.errors import UsageError
from sandbox.genome import Genomes, Scores
from sandbox.sim import rollout

INSTALL_HINT = "pip install 'sandbox[mujoco]'"


def check_available(sim=None) -> None:
    """Refuse (UsageError, one line) transfer-min without MuJoCo or in a world MuJoCo cannot rebuild."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise UsageError(f"objective transfer_min needs MuJoCo: {INSTALL_HINT}") from None
    from sandbox.sim.config import SimConfig
    from sandbox.sim.mujoco_engine import check_world

    check_world(sim if sim is not None else SimConfig())


def mujoco_distances(genomes: Genomes, steps: int, sim, threads: int = 1) -> Scores:
    """Every genome's MuJoCo distance and validity (`mujoco_engine.rollouts`)."""
    from sandbox.sim.mujoco_engine import rollouts

    runs = rollouts(genomes, steps, sim, threads)
    return Scores(np.array([r.distance for r in runs], dtype=np.float64), np.array([r.valid for r in runs], dtype=bool))


def transfer_min_scores(genomes: Genomes, steps: int, sim, threads: int = 1) -> Scores:
    """min(sandbox distance, MuJoCo distance) of every genome, valid in both engines; a genome with a
    non-finite weight is invalid (distance 0) and simulated in neither."""
    sandbox = rollout.evaluate_genomes(genomes, steps, sim, threads)  # the non-finite ones: invalid, unsimulated
    finite = genomes.finite
    mujoco, mujoco_valid = np.zeros(len(genomes)), np.zeros(len(genomes), dtype=bool)
    if finite.any():
        simulated = mujoco_distances(genomes[np.flatnonzero(finite)], steps, sim, threads)
        mujoco[finite], mujoco_valid[finite] = simulated.distance, simulated.valid
    valid = np.asarray(sandbox.valid, bool) & mujoco_valid
    distance = np.minimum(np.asarray(sandbox.distance, np.float64), mujoco)
    return Scores(np.where(valid, distance, 0.0), valid)
