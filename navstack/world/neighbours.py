"""A neighbour list with a conservative skin: candidate pieces near a point, refreshed rarely.

As in molecular dynamics, a broad phase run at a position ``p0`` and time ``t0`` with radius
``range0 + skin`` gives every piece that can come within range of the robot until it has used
up the skin. A later query of radius ``range`` at ``p`` and ``t`` reuses that candidate set while

    range + |p - p0| + v_max |t - t0| <= range0 + skin - SLACK

(``v_max``: the fastest any obstacle moves). Proof: a piece with a point ``s`` within ``range``
of ``p`` at time ``t`` had that point at ``s - (o(t) - o(t0))`` at ``t0``, with
``|o(t) - o(t0)| <= v_max |t - t0|`` (obstacles translate, at most ``v_max``), which lies within
``range + |p - p0| + v_max |t - t0|`` of ``p0``; so the piece's bounding box overlaps the broad
phase's probe and it is a candidate. Only the robot moves relative to static pieces (no pair
of moving particles, hence no factor 1/2 on the skin as in molecular dynamics), and a query of
a smaller range is covered too; a larger range refreshes. The exact distance of every
candidate is then computed by the compiled kernel and the pieces beyond ``range`` dropped.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

DEFAULT_SKIN = 0.5
"""Skin of the neighbour list, m.

The trade: a refresh (one FCL broad phase with a Python callback per candidate, ~10-20 us)
happens about every ``skin / (v_robot + v_max) / dt`` ticks, and every tick evaluates the
candidates within ``range + skin`` instead of ``range`` (tens of nanoseconds each in the
kernel). Measured on the seed-0 Bug Trap mission (13,863 ticks, 3 m range): skins of 0.05,
0.25, 0.5, 1 and 2 m refresh 1328, 276, 138, 69 and 35 times, with 0.79, 0.84, 0.91, 1.06 and
1.47 candidates per tick; on moving_field (obstacles up to 0.5 m/s) 0.5 m refreshes once per
50 ticks. From 0.25 m on the refreshes cost well under 1 us per tick and the query's Python
wrapper dominates; 0.5 m keeps a margin for faster robots (the quad-rotor) at 15 % more
candidates than the smallest skin."""

SLACK = 1e-6
"""Margin kept inside the probe, m: covers rounding in the broad phase's bounding boxes."""

BroadPhase = Callable[[Sequence[float], float], list[int]]
"""``broad(p, radius)``: indices of every piece whose bounding box meets the ball of ``radius``
(m) about ``p`` (m), a superset of the pieces within ``radius``."""


class NeighbourList:
    """Candidate pieces for range queries, from a broad phase refreshed only when needed.

    Parameters
    ----------
    broad : BroadPhase
        The broad phase (the world's FCL manager).
    n_pieces : int
        Number of pieces the broad phase can return (sizes the index buffer).
    max_speed : float
        Fastest any piece moves, m/s (0: a static world).
    skin : float
        Skin, m (> 0).
    """

    def __init__(
        self, broad: BroadPhase, n_pieces: int, max_speed: float, skin: float = DEFAULT_SKIN
    ) -> None:
        if not (math.isfinite(skin) and skin > 0.0):
            raise ValueError(f"skin must be a positive number of metres, got {skin}")
        self.broad = broad
        self.skin = skin
        self.max_speed = max_speed
        self.refreshes = 0
        """Broad-phase refreshes so far."""
        self._idx: NDArray[np.int64] = np.zeros(max(n_pieces, 1), dtype=np.int64)
        self._n = 0
        self._origin: tuple[float, ...] | None = None
        self._time = 0.0
        self._radius = 0.0

    @property
    def origin(self) -> tuple[float, ...] | None:
        """Where the last refresh ran, m (None before the first)."""
        return self._origin

    @property
    def radius(self) -> float:
        """Radius of the last refresh, m (range + skin)."""
        return self._radius

    @property
    def time(self) -> float:
        """Time of the last refresh, s."""
        return self._time

    @property
    def count(self) -> int:
        """Number of candidates of the last refresh."""
        return self._n

    @property
    def indices(self) -> NDArray[np.int64]:
        """The candidate buffer: its first :attr:`count` entries are the candidates."""
        return self._idx

    def candidates(
        self, p: Sequence[float], distance: float, t: float
    ) -> tuple[NDArray[np.int64], int]:
        """Indices of the pieces that may lie within ``distance`` (m) of ``p`` (m) at time
        ``t`` (s): ``(idx, n)``, the first ``n`` entries of ``idx`` (a buffer reused by the
        next call), in the broad phase's order."""
        o = self._origin
        if o is not None:
            moved = math.dist(p, o)
            drift = self.max_speed * abs(t - self._time)
            if distance + moved + drift <= self._radius - SLACK:
                return self._idx, self._n
        self.refresh(p, distance, t)
        return self._idx, self._n

    def refresh(self, p: Sequence[float], distance: float, t: float) -> None:
        """Run the broad phase at ``p`` (m), time ``t`` (s), radius ``distance + skin``."""
        radius = distance + self.skin
        found = self.broad(p, radius)
        self._n = len(found)
        self._idx[: self._n] = found
        self._origin = tuple(float(x) for x in p)
        self._time = t
        self._radius = radius
        self.refreshes += 1
