"""Discrete-time safety guard: a forward-speed limit that keeps the robot out of the
avoidance region between control ticks.

Why it exists: the thesis's switch (2.4) and laws are analysed in continuous time. Sampled at
100 Hz, a literal implementation enters the avoidance region (DESIGN.md records up to half of
r), because the robot keeps driving toward the obstacle while it turns away. The guard closes
that gap with a discrete-time barrier condition on each detected convex obstacle piece i:

    h_i = d_i - r - η            (clearance to the avoidance region, less the sensor bound η)
    h_i(t) >= (1 - γ) h_i(0)     for all t in [0, dt],   γ = min(1, κ dt)

For a convex piece the distance is a convex function, so it never falls below its tangent
plane: d(p + Δ) >= d_i + n_i·Δ with n_i = (p - p_i)/d_i. Over one tick of constant (ν, ω) plus
a disturbance bounded by (δ̄_1, δ̄_2, δ̄_3) the displacement along -n_i is at most

    dt [ν cos θ_o + |ν| a + δ̄_1 |cos θ_o| + δ̄_2 + δ̄_1 a],   a = (|ω| + δ̄_3) dt / 2 + η / d_i

(the arc departs from its tangent by at most |ν| t (|ω| t)/2). Requiring that to be at most
γ h_i gives an interval of admissible ν for every piece; the guard clamps the nominal ν into
their intersection and leaves ω alone.

When that intersection is empty (pieces on opposite sides, each near its region, and a
disturbance that may push toward either: the worst case differs per piece) the guard relaxes
the rate before it gives up: it retries with γ doubled, up to γ = 1, and takes the first γ
whose intersection is not empty. Safety needs only ``h_i(t) >= 0``; any γ <= 1 keeps
``h_i(t) >= (1 - γ) h_i(0) >= 0`` over the tick, so the relaxed condition is still the
discrete-time guarantee, with a faster permitted approach for that tick only. The smallest
such γ is taken so that the approach stays as gradual as the pieces allow. Only when even
γ = 1 leaves no speed (both pieces within about one tick's worst-case push of their regions)
does the guard take the speed with the smallest worst-case violation.

Non-convex obstacles are split into convex pieces by the world, and every piece in sensor
range is constrained, so the bound holds for the union.

Moving pieces (translation at the detection's velocity ``v_o``, constant over the tick): the
distance to the moved piece is still convex in the relative position, so
``d(t) >= d_i + n_i·(Δ - v_o t)`` and the piece's closing speed ``n_i·v_o`` is subtracted from
``b`` exactly (a receding piece gives slack). A static detection (zero velocity) leaves ``b``
untouched, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.kernels.jit import kernel
from navstack.sensors.range_sensor import Detection


@dataclass(frozen=True, kw_only=True)
class GuardConfig:
    """Settings of the safety guard.

    Attributes
    ----------
    enabled : bool
        False gives the thesis's controller unguarded (for comparison runs).
    rate : float
        κ, 1/s: the clearance to the region may shrink by at most a fraction κ dt per tick
        (an exponential approach with time constant 1/κ).
    forward_bound, lateral_bound : float
        Disturbance bounds the controller assumes on forward and lateral velocity, m/s.
    angular_bound : float
        Assumed bound on the turn-rate disturbance, rad/s.
    noise_bound : float
        Assumed bound on the sensor's closest-point error, m.
    """

    enabled: bool = True
    rate: float = 2.0
    forward_bound: float = 0.03
    lateral_bound: float = 0.0
    angular_bound: float = 0.03
    noise_bound: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise ConfigError(f"guard rate must be a positive number of 1/s, got {self.rate}")
        for n in ("forward_bound", "lateral_bound", "angular_bound", "noise_bound"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"guard {n} must be a finite number >= 0, got {v}")


@kernel
def _interval(c: float, a: float, b: float) -> tuple[bool, float, float]:
    """``{ν : ν c + |ν| a <= b}`` as (non-empty, lo, hi) (a >= 0)."""
    inf = math.inf
    if b >= 0.0:
        hi = b / (c + a) if c + a > 0.0 else inf
        lo = b / (c - a) if c - a < 0.0 else -inf
        return True, lo, hi
    if c + a < 0.0:
        return True, b / (c + a), inf
    if c - a > 0.0:
        return True, -inf, b / (c - a)
    return False, 0.0, 0.0


@kernel
def _admissible(
    rows: NDArray[np.float64], m: int, shift: float, v_limit: float
) -> tuple[bool, float, float]:
    """The speeds every row admits, with each row's ``b`` raised by ``shift`` times its
    ``max(h, 0) / dt`` (``shift = γ' - γ``: the rate relaxed to γ'; 0: as computed).

    Returns (non-empty, lo, hi): ``lo, hi`` intersect ``[-v_limit, v_limit]`` with the
    intervals of the rows that have one; non-empty only when every row has one and lo <= hi.
    """
    lo, hi = -v_limit, v_limit
    feasible = True
    for k in range(m):
        b = rows[k, 2] + shift * rows[k, 3] if shift != 0.0 else rows[k, 2]
        ok, ilo, ihi = _interval(rows[k, 0], rows[k, 1], b)
        if not ok:
            feasible = False
            continue
        lo, hi = max(lo, ilo), min(hi, ihi)
    return feasible and lo <= hi, lo, hi


@kernel
def guard_kernel(
    v: float,
    omega: float,
    theta: float,
    px: float,
    py: float,
    points: NDArray[np.float64],
    distances: NDArray[np.float64],
    velocities: NDArray[np.float64],
    r: float,
    dt: float,
    v_limit: float,
    enabled: bool,
    rate: float,
    forward_bound: float,
    lateral_bound: float,
    angular_bound: float,
    noise_bound: float,
    binding: NDArray[np.int64],
) -> tuple[float, int]:
    """The guarded forward speed and the pieces that bind it (the module's barrier condition).

    Parameters
    ----------
    v, omega : float
        Nominal command, m/s and rad/s.
    theta : float
        Heading, rad.
    px, py : float
        Robot position, m.
    points : ndarray, shape (n, 2)
        Detected closest points, m, nearest first.
    distances : ndarray, shape (n,)
        Their distances, m.
    velocities : ndarray, shape (n, 2)
        Their pieces' velocities, m/s (zeros: static).
    r : float
        Avoidance radius, m.
    dt : float
        Control period, s.
    v_limit : float
        Largest admissible |ν|, m/s.
    enabled, rate, forward_bound, lateral_bound, angular_bound, noise_bound
        :class:`GuardConfig`'s fields.
    binding : ndarray of int64, shape (>= n,)
        Filled with the indices of the detections whose admissible interval excludes ``v``.

    Returns
    -------
    speed : float
        The forward speed closest to ``v`` that keeps every piece's condition at γ, or else at
        the smallest relaxed γ <= 1 that admits a speed, m/s; when none does, the one with the
        smallest worst-case violation at γ = 1.
    n_binding : int
        How many entries of ``binding`` are filled.
    """
    n = distances.shape[0]
    if not enabled or n == 0:
        return v, 0
    gamma = min(1.0, rate * dt)
    ch, sh = math.cos(theta), math.sin(theta)
    eta = noise_bound
    a0 = (abs(omega) + angular_bound) * dt / 2.0
    rows = np.empty((n, 4))  # c, a, b at γ, max(h, 0) / dt
    m = 0
    nb = 0
    for i in range(n):
        d = distances[i]
        if d <= 0.0:
            continue
        c = ((points[i, 0] - px) * ch + (points[i, 1] - py) * sh) / d  # cos θ_o
        a = a0 + eta / max(d, eta) if eta > 0 else a0
        e = forward_bound * (abs(c) + a) + lateral_bound
        b = gamma * (d - r - eta) / dt - e
        vx, vy = velocities[i, 0], velocities[i, 1]
        if vx or vy:  # a moving piece: its tangent half-plane closes in at n · v_o
            b -= ((px - points[i, 0]) * vx + (py - points[i, 1]) * vy) / d
        # h / dt for the relaxed rate; a piece already inside (h < 0) keeps its γ recovery
        rows[m, 0], rows[m, 1], rows[m, 2], rows[m, 3] = c, a, b, max(d - r - eta, 0.0) / dt
        m += 1
        if v * c + abs(v) * a > b:
            binding[nb] = i
            nb += 1
    ok, lo, hi = _admissible(rows, m, 0.0, v_limit)
    if ok:
        return min(max(v, lo), hi), nb
    # empty at γ: relax the rate, doubling up to γ = 1 (any γ <= 1 keeps h >= 0; module doc)
    g = gamma
    while g < 1.0:
        g = min(1.0, 2.0 * g)
        ok, rlo, rhi = _admissible(rows, m, g - gamma, v_limit)
        if ok:
            return min(max(v, rlo), rhi), nb
    # no admissible speed even at γ = 1: the candidate with the smallest worst violation of
    # the γ = 1 rows, the deepest worst-case entry over the tick (first of ties)
    best, best_worst = 0.0, math.inf
    for j in range(5):
        u = (0.0, -v_limit, v_limit, lo, hi)[j]
        if j >= 3 and not (-v_limit <= u <= v_limit):
            continue
        worst = -math.inf
        for k in range(m):
            b1 = rows[k, 2] + (1.0 - gamma) * rows[k, 3]
            worst = max(worst, u * rows[k, 0] + abs(u) * rows[k, 1] - b1)
        if worst < best_worst:
            best, best_worst = u, worst
    return best, nb


class GuardOutcome(NamedTuple):
    """What the guard made of a nominal forward speed.

    Attributes
    ----------
    speed : float
        The guarded forward speed, m/s (see :func:`guard_speed`).
    binding : tuple of int
        Indices into the detections whose barrier condition the *nominal* speed breaks (the
        pieces that made the guard cut it), nearest first as the detections are given.
    """

    speed: float
    binding: tuple[int, ...]


def detection_arrays(
    detections: Sequence[Detection],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Points (n, 2) m, distances (n,) m and velocities (n, 2) m/s of planar detections."""
    n = len(detections)
    points = np.empty((n, 2))
    distances = np.empty(n)
    velocities = np.zeros((n, 2))
    for i, det in enumerate(detections):
        points[i, 0], points[i, 1] = det.point[0], det.point[1]
        distances[i] = det.distance
        vo = det.velocity
        velocities[i, 0], velocities[i, 1] = vo[0], vo[1]
    return points, distances, velocities


def guard_check(
    v: float,
    omega: float,
    theta: float,
    p: Sequence[float],
    detections: Sequence[Detection],
    r: float,
    dt: float,
    v_limit: float,
    config: GuardConfig,
) -> GuardOutcome:
    """The guarded speed and the pieces that bind (parameters as :func:`guard_speed`).

    Returns
    -------
    GuardOutcome
        ``speed`` is exactly :func:`guard_speed`'s; ``binding`` lists the pieces whose
        admissible interval excludes the nominal ``v`` (empty when ``v`` is admissible or the
        guard is off).
    """
    if not config.enabled or not detections:
        return GuardOutcome(v, ())
    points, distances, velocities = detection_arrays(detections)
    binding = np.empty(len(detections), dtype=np.int64)
    c = config
    speed, nb = guard_kernel(
        float(v), float(omega), float(theta), float(p[0]), float(p[1]),
        points, distances, velocities, float(r), float(dt), float(v_limit),
        c.enabled, c.rate, c.forward_bound, c.lateral_bound, c.angular_bound, c.noise_bound,
        binding,
    )  # fmt: skip
    return GuardOutcome(float(speed), tuple(int(i) for i in binding[:nb]))


def guard_speed(
    v: float,
    omega: float,
    theta: float,
    p: Sequence[float],
    detections: Sequence[Detection],
    r: float,
    dt: float,
    v_limit: float,
    config: GuardConfig,
) -> float:
    """The forward speed closest to ``v`` that keeps every detected piece's barrier condition.

    Parameters
    ----------
    v, omega : float
        Nominal command, m/s and rad/s.
    theta : float
        Heading, rad.
    p : sequence of float, shape (2,)
        Robot position, m.
    detections : sequence of Detection
        What the sensor sees.
    r : float
        Avoidance radius, m.
    dt : float
        Control period, s.
    v_limit : float
        Largest admissible |ν|, m/s.
    config : GuardConfig
        Rate and assumed bounds.

    Returns
    -------
    float
        The guarded forward speed, m/s. When no speed satisfies every piece (the disturbance
        alone could push the robot in), the speed with the smallest worst-case violation.
    """
    return guard_check(v, omega, theta, p, detections, r, dt, v_limit, config).speed
