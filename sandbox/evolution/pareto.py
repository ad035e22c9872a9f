"""The creature's objectives, Pareto dominance, the PDE survivor rule and the 2-D hypervolume, as
pure NumPy over `F`.

`F` is an objective matrix of shape (n, n_obj), one row per individual. ALL objectives are
minimised here; callers negate what they maximise (the creature's distance enters as -distance,
its hidden-unit count as is: `objectives`, which every method scores its population with).
"""

from __future__ import annotations

import numpy as np

HV_REF = (0.0, 16.0)  # hypervolume reference in F's minimised form: distance 0 m, 16 hidden units
FILLS = ("one", "front")  # how step 2(b) tops the labelled set up to three; see `pde_survivors`


def objectives(distance: np.ndarray, hidden_units: np.ndarray) -> np.ndarray:
    """F (n, 2), both minimised: (-distance [m], active hidden units)."""
    return np.column_stack([-np.asarray(distance, np.float64), np.asarray(hidden_units, np.float64)])


def dominates(a: np.ndarray, b: np.ndarray) -> bool:
    """a is no worse than b in every objective and strictly better in at least one."""
    a, b = np.asarray(a), np.asarray(b)
    return bool(np.all(a <= b) and np.any(a < b))


def dominance_matrix(F: np.ndarray) -> np.ndarray:
    """D[i, j] is True when row i dominates row j, (n, n) bool. O(n^2) memory: for small sets and checks."""
    F = np.asarray(F, dtype=np.float64)
    no_worse = np.all(F[:, None, :] <= F[None, :, :], axis=2)
    better = np.any(F[:, None, :] < F[None, :, :], axis=2)
    return no_worse & better


def non_dominated(F: np.ndarray) -> np.ndarray:
    """Mask of the rows no other row dominates, (n,) bool, in O(n) memory.

    Identical rows do not dominate each other, so duplicates of a non-dominated point are all kept.
    A row holding NaN is incomparable: it neither dominates nor is dominated (as with `dominates`).
    Two objectives take a sort and a scan, O(n log n); more are checked in blocks of rows.
    """
    F = np.asarray(F, dtype=np.float64)
    if len(F) == 0:
        return np.zeros(0, dtype=bool)
    comparable = ~np.isnan(F).any(axis=1)
    mask = np.ones(len(F), dtype=bool)
    rows = np.flatnonzero(comparable)
    if len(rows) == 0:
        return mask
    if F.shape[1] == 2:
        mask[rows] = _non_dominated_2d(F[rows])
    else:
        mask[rows] = _non_dominated_blocks(F[rows])
    return mask


def _non_dominated_2d(F: np.ndarray) -> np.ndarray:
    """Sort by (f0, f1); a row is dominated by a row of its own f0 with a lower f1, or by any row
    of a lower f0 whose f1 is no higher."""
    order = np.lexsort((F[:, 1], F[:, 0]))
    f0, f1 = F[order, 0], F[order, 1]
    starts = np.flatnonzero(np.r_[True, f0[1:] != f0[:-1]])  # first row of each f0 group
    group = np.cumsum(np.r_[True, f0[1:] != f0[:-1]]) - 1
    group_min = f1[starts]  # sorted by f1 within a group
    # over strictly lower f0; NaN for the first group, which no comparison passes (inf would, with inf)
    best_before = np.r_[np.nan, np.minimum.accumulate(group_min)[:-1]]
    dominated = (f1 > group_min[group]) | (f1 >= best_before[group])
    mask = np.empty(len(F), dtype=bool)
    mask[order] = ~dominated
    return mask


def _non_dominated_blocks(F: np.ndarray, block_bytes: int = 1 << 24) -> np.ndarray:
    """Any number of objectives: pairwise checks, a block of candidate dominators at a time."""
    n, n_obj = F.shape
    block = max(1, block_bytes // max(1, n * n_obj))
    dominated = np.zeros(n, dtype=bool)
    for lo in range(0, n, block):
        A = F[lo:lo + block]
        no_worse = np.all(A[:, None, :] <= F[None, :, :], axis=2)
        better = np.any(A[:, None, :] < F[None, :, :], axis=2)
        dominated |= (no_worse & better).any(axis=0)
    return ~dominated


DUPLICATES = ("keep", "drop")


def pde_survivors(F: np.ndarray, min_count: int = 3, fill: str = "one", duplicates: str = "keep") -> np.ndarray:
    """The paper's steps 2(a)-(c): mask of the individuals kept, (n,) bool; the rest are deleted.

    (a) label the non-dominated; (b) while fewer than `min_count` are labelled (and some remain),
    label non-dominated members of the unlabelled rest. The paper says "find a non-dominated
    solution among those not labelled ... label it", one at a time, so the default `fill="one"`
    labels a single one per pass: the one with the best (lowest) first objective, ties by index,
    which makes the choice deterministic and, with F = (-distance, hidden units), keeps the
    farthest walker of the next front. `fill="front"` labels that whole next front at once (the
    NSGA-style reading); it may then keep more than `min_count`.

    Identical objective vectors do not dominate each other, so the paper's rule keeps every copy
    (`duplicates="keep"`). Copies with the same distance and size can flood the population in long
    runs (genomes that differ only in unused weights); `duplicates="drop"` labels only the first
    of each group of identical rows in step (a), the others staying available to step (b).
    """
    if fill not in FILLS:
        raise ValueError(f"fill must be one of {FILLS}, not {fill!r}")
    if duplicates not in DUPLICATES:
        raise ValueError(f"duplicates must be one of {DUPLICATES}, not {duplicates!r}")
    F = np.asarray(F, dtype=np.float64)
    if duplicates == "keep":
        labelled = non_dominated(F)
    else:
        first = np.sort(np.unique(F, axis=0, return_index=True)[1])
        labelled = np.zeros(len(F), dtype=bool)
        labelled[first[non_dominated(F[first])]] = True
    while labelled.sum() < min(min_count, len(F)):
        rest = np.flatnonzero(~labelled)
        front = rest[non_dominated(F[rest])]
        if fill == "front":
            labelled[front] = True
        else:
            # `front` is in index order, so a stable sort breaks first-objective ties by index
            labelled[front[np.argsort(F[front, 0], kind="stable")[0]]] = True
    return labelled


def hypervolume_2d(F: np.ndarray, ref: tuple[float, float]) -> float:
    """Area dominated by the rows of F (n, 2) and bounded by the reference point `ref` (both minimised).

    Points that do not strictly dominate `ref` in both objectives contribute nothing. For the
    creature, F = (-distance [m], hidden units) and ref = (0, 16): the area is in metre-units.
    """
    F = np.asarray(F, dtype=np.float64).reshape(-1, 2)
    ref0, ref1 = float(ref[0]), float(ref[1])
    F = F[(F[:, 0] < ref0) & (F[:, 1] < ref1)]
    if len(F) == 0:
        return 0.0
    F = F[non_dominated(F)]
    F = F[np.lexsort((F[:, 1], F[:, 0]))]  # first objective ascending, so the second descends
    # horizontal slabs: between consecutive second-objective levels the width runs to ref0
    area, ceiling = 0.0, ref1
    for f0, f1 in F:
        area += (ref0 - f0) * (ceiling - f1)
        ceiling = f1
    return float(area)
