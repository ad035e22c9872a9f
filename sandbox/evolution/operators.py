"""Differential Evolution's variation on the paper's genome: parent choice, crossover and mutation.

Teo & Abbass (2002), section "Controller Evolution Using PDE", step 2(d): a child is bred from a
main parent alpha_1 and two supporting parents alpha_2, alpha_3 by crossover (eqs 1-6) then
mutation (eqs 7-9). PDE (`sandbox.evolution.methods.pde`) is these operators plus its survivor
rule; another method can breed with them as pymoo's algorithms share `pymoo/operators/`. Each
operator takes its settings as arguments and draws from the `rng` it is given, in a fixed order,
so that a run is the same bit for bit whoever calls it.

A child is a dict of float64 arrays named as `Genomes`' fields (w_ih, w_ho, rho and the extras
w_io, w_ch, w_co); the caller casts it back to a genome. The settings' meanings and why each
default reads the paper as it does: `sandbox.evolution.methods.pde` and docs/reference/evolution.md.
"""

from __future__ import annotations

import numpy as np

from sandbox.genome import INPUT_COUNT, OUTPUT_COUNT, Genomes

STEPS = ("unit", "child", "weight")  # what one N(0, 1) ratio of eqs 1, 2, 5 is drawn for
FORCES = ("nonzero_cr", "always", "never")  # when a child with no crossed unit gets one
MUTATION_SCOPES = ("weight", "unit", "child")  # what one draw of the probability MR decides for


def pick_parents(rng: np.random.Generator, parent_count: int, child_count: int) -> np.ndarray:
    """(child_count, 3) indices alpha_1, alpha_2, alpha_3, all distinct.

    With fewer than three parents (impossible in PDE: M >= 3 and step 2(b) keeps three) they repeat.
    """
    if parent_count < 3:
        return rng.integers(parent_count, size=(child_count, 3))
    # a random permutation per child, first three taken: uniform alpha_1, distinct supporters
    return np.argsort(rng.random((child_count, parent_count)), axis=1)[:, :3]


def de_crossover(rng: np.random.Generator, parents: Genomes, index: np.ndarray, rate: float,
                 step: str = "unit", force: str = "nonzero_cr") -> dict:
    """Eqs 1-6 in float64: per hidden unit (its w_ih column and rho bit) and per output unit (its
    w_ho column), with probability `rate` (CR), alpha_1 + N(0, 1) (alpha_2 - alpha_3); else alpha_1.
    `index` is `pick_parents`'s; `step` and `force` are one of STEPS and FORCES."""
    n, hidden = len(index), parents.hidden_max
    a = [
        {name: getattr(parents, name)[index[:, k]].astype(np.float64) for name in ("w_ih", "w_ho", "rho")}
        for k in range(3)  # alpha_1, alpha_2, alpha_3
    ]
    cross_h = rng.random((n, hidden)) < rate
    cross_o = rng.random((n, OUTPUT_COUNT)) < rate
    _force_one(rng, cross_h, cross_o, rate, force)
    s_ih, s_rho, s_ho = _steps(rng, n, hidden, step)
    trial_ih = a[0]["w_ih"] + s_ih * (a[1]["w_ih"] - a[2]["w_ih"])  # eq 1
    trial_rho = (a[0]["rho"] + s_rho * (a[1]["rho"] - a[2]["rho"]) >= 0.5).astype(np.float64)  # eq 2
    trial_ho = a[0]["w_ho"] + s_ho * (a[1]["w_ho"] - a[2]["w_ho"])  # eq 5
    child = {
        "w_ih": np.where(cross_h[:, None, :], trial_ih, a[0]["w_ih"]),  # eqs 1, 3
        "rho": np.where(cross_h, trial_rho, a[0]["rho"]),  # eqs 2, 4
        "w_ho": np.where(cross_o[:, None, :], trial_ho, a[0]["w_ho"]),  # eqs 5, 6
    }
    for name, values in parents.extras().items():  # after every draw of the paper's arrays
        p = [values[index[:, k]].astype(np.float64) for k in range(3)]
        to_hidden = name == "w_ch"
        ratio = s_ih if to_hidden else s_ho
        if step == "weight":  # s_ih, s_ho are shaped for w_ih, w_ho: one ratio per weight of this array
            ratio = rng.standard_normal(p[0].shape)
        cross = cross_h if to_hidden else cross_o
        child[name] = np.where(cross[:, None, :], p[0] + ratio * (p[1] - p[2]), p[0])  # eqs 1, 3 or 5, 6
    return child


def _force_one(rng: np.random.Generator, cross_h: np.ndarray, cross_o: np.ndarray, rate: float, force: str) -> None:
    """'At least one variable must be changed': cross one random unit of each child that has none."""
    # drawn whatever the setting, so the random stream (and the run) differs only where forcing acts
    unit = rng.integers(cross_h.shape[1] + cross_o.shape[1], size=len(cross_h))
    if force == "never" or (force == "nonzero_cr" and rate == 0):
        return
    none = ~(cross_h.any(axis=1) | cross_o.any(axis=1))
    hidden = none & (unit < cross_h.shape[1])
    cross_h[np.flatnonzero(hidden), unit[hidden]] = True
    output = none & ~hidden
    cross_o[np.flatnonzero(output), unit[output] - cross_h.shape[1]] = True


def _steps(rng: np.random.Generator, n: int, hidden: int, step: str):
    """The N(0, 1) ratios for w_ih (n, 13, H), rho (n, H) and w_ho (n, H+1, 8), broadcastable."""
    if step == "child":
        s = rng.standard_normal(n)
        return s[:, None, None], s[:, None], s[:, None, None]
    if step == "unit":  # a hidden unit's weights and its bit share one ratio
        s_h, s_o = rng.standard_normal((n, hidden)), rng.standard_normal((n, OUTPUT_COUNT))
        return s_h[:, None, :], s_h, s_o[:, None, :]
    shapes = ((n, INPUT_COUNT, hidden), (n, hidden), (n, hidden + 1, OUTPUT_COUNT))
    return tuple(rng.standard_normal(shape) for shape in shapes)


def mutate(rng: np.random.Generator, child: dict, rate: float, scope: str = "weight") -> dict:
    """Eqs 7-9: with probability `rate` (MR) add N(0, MR) to a weight (eqs 7, 8) and flip a bit
    (eq 9); `scope` (one of MUTATION_SCOPES) is what one draw of the probability decides for."""
    n, hidden = child["rho"].shape
    if scope == "weight":
        m_ih = rng.random(child["w_ih"].shape) < rate
        m_rho = rng.random(child["rho"].shape) < rate
        m_ho = rng.random(child["w_ho"].shape) < rate
    elif scope == "unit":  # a hidden unit's column and its bit together
        m_rho = rng.random((n, hidden)) < rate
        m_ih, m_ho = m_rho[:, None, :], (rng.random((n, OUTPUT_COUNT)) < rate)[:, None, :]
    else:
        m = rng.random(n) < rate
        m_ih, m_rho, m_ho = m[:, None, None], m[:, None], m[:, None, None]
    # the noise is multiplied by the mask, so unmutated weights stay bit-identical
    mutated = {
        "w_ih": child["w_ih"] + m_ih * rng.normal(0.0, rate, child["w_ih"].shape),  # eq 7
        "w_ho": child["w_ho"] + m_ho * rng.normal(0.0, rate, child["w_ho"].shape),  # eq 8
        "rho": np.where(m_rho, 1.0 - child["rho"], child["rho"]),  # eq 9
    }
    for name in (n for n in ("w_io", "w_ch", "w_co") if n in child):  # after the paper's draws
        values = child[name]
        mask = m_ih if name == "w_ch" else m_ho  # the unit's (or the child's) decision
        if scope == "weight":
            mask = rng.random(values.shape) < rate
        mutated[name] = values + mask * rng.normal(0.0, rate, values.shape)  # eqs 7, 8
    return mutated
