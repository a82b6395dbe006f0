"""A tick's memo of the worst-point searches: each candidate's coarse samples and refined
point at the last state it was searched at.

One control tick searches the same candidate at the same state several times: the sticky
basin's coarse comparison, the full search and the near obstacles' band all start from the
coarse samples at the current state, and the full search and the band both refine to 1 cm
there. :func:`cached_search` is
:func:`~navstack.robots.quad.search_kernel.closest_point` with that memo: a candidate's slot
holds the state ``(q, w)`` it was last searched at (compared bit for bit, the sign of a zero
included), its signed distance and nearest point, its coarse samples with their margins and
distances, and, once asked for, its refinement with one start to 1 cm. A search at another
state overwrites the slot. Every value returned is the one ``closest_point`` computes from
the same inputs (the same kernels in the same order), so the memo changes no bit of a search.

The coarse margins are computed by
:func:`~navstack.robots.quad.search_kernel.margins_pruned`: samples proved above the
smallest margin (the braking-ball bound) are stored as ``inf`` (``C_PARTIAL``), which leaves
the first minimum, all a one-start refinement reads, unchanged; a two-start refinement
recomputes the full margins first. A box's own samples are read in place (``C_DIRECT``).
:func:`cached_at_most` answers the exit test's look-ahead, which only asks whether a margin
is at most a threshold, with a search capped there (not stored).

The memo is a tuple of arrays (:func:`new_cache`): ``scalars`` (k, C_SIZE) laid out by the
``C_*`` indices, ``offsets`` (k,) each candidate's first row in ``points`` (S, 3), ``g``
(S,) and ``d`` (S,) (a sphere takes one row per coarse sample, a box one per precomputed
sample).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import ieee_kernel
from navstack.robots.quad.search_kernel import (
    R_KIND,
    R_SHIFTED,
    R_SPACING,
    SPHERE,
    SPHERE_FRACTIONS,
    _first_min,
    coarse,
    coarse_at_most,
    margins,
    margins_pruned,
    refine_samples,
    signed_distance,
)

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
Cache = tuple[Array, IntArray, Array, Array, Array]

C_STATE = 0  # 0 empty, 1 coarse, 2 coarse and the 1 cm refinement
C_KEY = 1  # 6 entries: the state (q, w) searched at
C_SD = 7
C_NEAR = 8  # 3 entries
C_H = 11
C_FIRST = 12  # index of the first smallest coarse margin
C_COUNT = 13  # number of coarse samples
C_POINT = 14  # 3 entries: the 1 cm refinement
C_MARGIN = 17
C_DIST = 18
C_DIRECT = 19  # 1: the coarse samples are the region's own (a box not shifted), not copied
C_PARTIAL = 20  # 1: some margins were pruned (inf; see search_kernel.margins_pruned)
C_SIZE = 21

REFINE_STARTS = 1
REFINE_TOL = 1e-2
"""The refinement the memo keeps (one start, 1 cm final step)."""


@ieee_kernel
def new_cache(params: Array, s_count: IntArray) -> Cache:
    """An empty memo for candidates with region parameters ``params`` (k, R_SIZE) and
    ``s_count`` (k,) precomputed samples each."""
    n = params.shape[0]
    offsets = np.empty(n, dtype=np.int64)
    total = 0
    for c in range(n):
        offsets[c] = total
        total += SPHERE_FRACTIONS.shape[0] if params[c, R_KIND] == SPHERE else s_count[c]
    return np.zeros((n, C_SIZE)), offsets, np.empty((total, 3)), np.empty(total), np.empty(total)


@ieee_kernel
def _same(a: float, b: float) -> bool:
    """``a`` and ``b`` are the same float (a zero's sign counts; NaN never matches)."""
    return a == b and (a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b))


@ieee_kernel
def _holds(row: Array, q: Array, w: Array) -> bool:
    """Whether the slot ``row`` was searched at the state ``(q, w)``."""
    if row[C_STATE] == 0.0:
        return False
    return (
        _same(row[C_KEY], q[0])
        and _same(row[C_KEY + 1], q[1])
        and _same(row[C_KEY + 2], q[2])
        and _same(row[C_KEY + 3], w[0])
        and _same(row[C_KEY + 4], w[1])
        and _same(row[C_KEY + 5], w[2])
    )


@ieee_kernel
def cached_search(
    cache: Cache,
    c: int,
    prm: Array,
    samples: Array,
    q: Array,
    w: Array,
    u_max: Array,
    alpha: float,
    refine: bool,
    starts: int,
    tol: float,
) -> tuple[Array, float, float, float]:
    """:func:`~navstack.robots.quad.search_kernel.closest_point` of candidate row ``c``
    (region ``prm``, its ``samples``) at the state ``(q, w)`` (m, m/s), through the memo:
    ``(point, margin, distance, spacing)``."""
    scalars, offsets, points, gs, ds = cache
    row = scalars[c]
    o = offsets[c]
    if not _holds(row, q, w):
        sd, near = signed_distance(prm, q)
        row[C_SD] = sd
        row[C_NEAR], row[C_NEAR + 1], row[C_NEAR + 2] = near[0], near[1], near[2]
        if sd > 0.0:
            direct = prm[R_KIND] != SPHERE and prm[R_SHIFTED] == 0.0
            if direct:  # coarse() would hand back the samples themselves
                pts, h = samples, prm[R_SPACING]
            else:
                pts, h = coarse(prm, samples, q)
            n = pts.shape[0]
            if not direct:
                points[o : o + n] = pts
            pruned = margins_pruned(q, w, pts, u_max, alpha, math.inf, gs[o : o + n], ds[o : o + n])
            row[C_H] = h
            row[C_FIRST] = _first_min(gs[o : o + n])
            row[C_COUNT] = n
            row[C_DIRECT] = 1.0 if direct else 0.0
            row[C_PARTIAL] = 1.0 if pruned else 0.0
        for i in range(3):
            row[C_KEY + i] = q[i]
            row[C_KEY + 3 + i] = w[i]
        row[C_STATE] = 1.0
    sd = row[C_SD]
    if sd <= 0.0:
        return row[C_NEAR : C_NEAR + 3].copy(), sd, sd, 0.0
    h = row[C_H]
    n = int(row[C_COUNT])
    src = samples if row[C_DIRECT] != 0.0 else points[o : o + n]
    if not refine:
        k = int(row[C_FIRST])
        return src[k].copy(), gs[o + k], ds[o + k], h
    kept = starts == REFINE_STARTS and tol == REFINE_TOL
    if kept and row[C_STATE] == 2.0:
        return row[C_POINT : C_POINT + 3].copy(), row[C_MARGIN], row[C_DIST], h
    if starts != 1 and row[C_PARTIAL] != 0.0:  # more than the first minimum is looked at
        g_all, d_all = margins(q, w, src, u_max, alpha)
        gs[o : o + n] = g_all
        ds[o : o + n] = d_all
        row[C_PARTIAL] = 0.0
    pt, g1, d1, h1 = refine_samples(prm, q, w, u_max, alpha, src, gs[o : o + n], h, starts, tol)
    if kept:
        row[C_POINT], row[C_POINT + 1], row[C_POINT + 2] = pt[0], pt[1], pt[2]
        row[C_MARGIN], row[C_DIST] = g1, d1
        row[C_STATE] = 2.0
    return pt, g1, d1, h1


@ieee_kernel
def cached_at_most(
    cache: Cache,
    c: int,
    prm: Array,
    samples: Array,
    q: Array,
    w: Array,
    u_max: Array,
    alpha: float,
    cap: float,
) -> tuple[Array, float, float, float]:
    """The coarse search of candidate row ``c`` at ``(q, w)`` where its margin is at most
    ``cap`` (m): from the memo if it holds that state, else
    :func:`~navstack.robots.quad.search_kernel.coarse_at_most` (not stored: its pruned
    margins answer only that question). ``(point, margin, distance, spacing)``, the
    unpruned search's bits when the margin is at most ``cap``."""
    if _holds(cache[0][c], q, w):
        return cached_search(cache, c, prm, samples, q, w, u_max, alpha, False, 2, 5e-5)
    return coarse_at_most(prm, samples, q, w, u_max, alpha, cap)
