"""The quad-rotor's sense-and-control step in one kernel (a world without moving obstacles).

:func:`sense_and_control` runs, for one tick, what the Python path runs through four
wrappers: the sensing ball (:func:`~navstack.robots.quad.shared_kernel.sensing_ball`), its
range rounded up to the sensor's ladder, the neighbour list's reuse test, the exact distances
of the candidate pieces (:func:`~navstack.kernels.batch.within_range`), each obstacle's
nearest piece (:func:`~navstack.kernels.batch.first_per_group`), the candidates' rows of the
sensor's region table, and the controller's tick
(:func:`~navstack.robots.quad.shared_kernel.shared_step`). The same functions on the same
values, so the outputs are those of the Python path bit for bit.

The broad phase stays FCL's: when the neighbour list cannot be reused the kernel stops before
sensing (``NEEDS_REFRESH``) and hands back the query (centre and rounded range) for
``NeighbourList.refresh``; the caller then calls it again.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.batch import first_per_group, within_range
from navstack.kernels.jit import ieee_kernel
from navstack.kernels.scalar import dist_rows
from navstack.robots.quad.search_kernel import R_SIZE
from navstack.robots.quad.shared_kernel import sensing_ball, shared_step
from navstack.world.neighbours import SLACK, NeighbourList

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

DONE, NEEDS_REFRESH, NONFINITE_DETECTION = 0, 1, 2
"""Status codes of :func:`sense_and_control`."""

# neighbour-list state layout (``nb``)
N_VALID = 0  # 1: a refresh has run
N_ORIGIN = 1  # 3 entries
N_RADIUS = 4
N_TIME = 5
N_SPEED = 6  # fastest obstacle, m/s
N_SLACK = 7
N_COUNT = 8  # candidates in the index buffer
N_SIZE = 9


def neighbour_state(nbl: NeighbourList, buf: NDArray[np.float64]) -> NDArray[np.float64]:
    """A neighbour list's state in the ``N_*`` layout, written into ``buf`` (shape
    (``N_SIZE``,)) and returned."""
    o = nbl.origin
    buf[N_VALID] = 0.0 if o is None else 1.0
    if o is not None:
        buf[N_ORIGIN : N_ORIGIN + 3] = o
    buf[N_RADIUS] = nbl.radius
    buf[N_TIME] = nbl.time
    buf[N_SPEED] = nbl.max_speed
    buf[N_SLACK] = SLACK
    buf[N_COUNT] = nbl.count
    return buf


@ieee_kernel
def sense_and_control(
    prm: Array,
    p: Array,
    v: Array,
    t: float,
    dt: float,
    refs: Array,
    ref_moving: bool,
    ref_path: bool,
    mem: Array,
    step: float,
    nb: Array,
    idx: IntArray,
    kind: IntArray,
    param: Array,
    ring: IntArray,
    verts: Array,
    offset: Array,
    out_d: Array,
    out_pt: Array,
    out_row: IntArray,
    piece_obstacle: IntArray,
    r_params: Array,
    r_samples: Array,
    r_starts: IntArray,
    r_counts: IntArray,
    r_keys: IntArray,
    rows: IntArray,
    clear: Array,
    centre_out: Array,
    out_buf: Array,
) -> tuple[int, float, int]:
    """One tick's sensing and control: ``(status, range, k)``; the sensing ball's centre
    goes to ``centre_out``, the tick's outputs to ``out_buf`` and the new memory to ``mem``
    (arrays written in place: a kernel's returned arrays cost a microsecond each to box).

    Parameters
    ----------
    prm : ndarray, shape (P_SIZE,)
        Controller settings (:func:`navstack.robots.quad.shared.controller_params`).
    p, v : ndarray, shape (3,)
        State the controller sees, m and m/s.
    t, dt : float
        Time and control period, s.
    refs : ndarray, shape (j, 9)
        Reference rows (:func:`~navstack.robots.quad.shared_kernel.shared_step`).
    ref_moving : bool
        Whether the reference moves.
    ref_path : bool
        Whether the reference is a target along a plan's path (the slide's side rule).
    mem : ndarray, shape (M_SIZE,)
        Controller memory (replaced by the next tick's when ``DONE``).
    step : float
        The sensor's range ladder, m.
    nb : ndarray, shape (N_SIZE,)
        The neighbour list's state (``N_*`` layout); ``idx`` its candidate pieces.
    kind, param, ring, verts, offset
        The world's piece table.
    out_d, out_pt, out_row
        The world's buffers of pieces in range (filled).
    piece_obstacle : ndarray of int64
        Obstacle row of each piece.
    r_params, r_samples, r_starts, r_counts, r_keys
        The sensor's region table and the controller's obstacle keys per row.
    rows, clear
        Filled with the candidates' obstacle rows and clearances (the first ``k``).
    centre_out : ndarray, shape (3,)
        Filled with the centre of the sensing ball, m.
    out_buf : ndarray, shape (O_SIZE,)
        Filled with :func:`~navstack.robots.quad.shared_kernel.shared_step`'s outputs when
        ``DONE``.

    Returns
    -------
    status : int
        ``DONE``; ``NEEDS_REFRESH`` (refresh the neighbour list at ``centre_out`` with
        ``range`` and call again); ``NONFINITE_DETECTION`` (a clearance is not finite).
    range : float
        The sensing range rounded up to the ladder, m.
    k : int
        Number of candidates.
    """
    zeta = int(mem[0])
    centre, reach = sensing_ball(prm, p, v, refs[0], dt, zeta, 0.0)
    h = step * math.ceil(max(reach, step) / step)
    centre_out[0], centre_out[1], centre_out[2] = centre[0], centre[1], centre[2]
    if nb[N_VALID] == 0.0:
        return NEEDS_REFRESH, h, 0
    moved = dist_rows(centre, nb[N_ORIGIN : N_ORIGIN + 3], 3)
    drift = nb[N_SPEED] * abs(t - nb[N_TIME])
    if not (h + moved + drift <= nb[N_RADIUS] - nb[N_SLACK]):
        return NEEDS_REFRESH, h, 0
    m = within_range(
        centre, h, idx, int(nb[N_COUNT]), kind, param, ring, verts, offset, out_d, out_pt,
        out_row,
    )  # fmt: skip
    k = first_per_group(out_row, out_d, m, piece_obstacle, rows, clear)
    for j in range(k):
        if not math.isfinite(clear[j]):
            return NONFINITE_DETECTION, h, k
    params = np.empty((k, R_SIZE))
    starts = np.empty(k, dtype=np.int64)
    counts = np.empty(k, dtype=np.int64)
    ids = np.empty(k, dtype=np.int64)
    for j in range(k):
        i = rows[j]
        params[j] = r_params[i]
        starts[j] = r_starts[i]
        counts[j] = r_counts[i]
        ids[j] = r_keys[i]
    origin = centre.copy() if k > 0 else np.zeros(3)
    out, new = shared_step(
        prm, p, v, t, dt, refs, ref_moving, ref_path, params, r_samples, starts, counts,
        clear[:k].copy(),
        origin, np.zeros((k, 3)), np.zeros(k, dtype=np.bool_), ids, mem,
    )  # fmt: skip
    out_buf[:] = out
    mem[:] = new
    return DONE, h, k
