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
their intersection and leaves ω alone. Non-convex obstacles are split into convex pieces by
the world, and every piece in sensor range is constrained, so the bound holds for the union.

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

from navstack.errors import ConfigError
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


def _interval(c: float, a: float, b: float) -> tuple[float, float] | None:
    """``{ν : ν c + |ν| a <= b}`` as (lo, hi), or None if empty (a >= 0)."""
    inf = math.inf
    if b >= 0.0:
        hi = b / (c + a) if c + a > 0.0 else inf
        lo = b / (c - a) if c - a < 0.0 else -inf
        return (lo, hi)
    if c + a < 0.0:
        return (b / (c + a), inf)
    if c - a > 0.0:
        return (-inf, b / (c - a))
    return None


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
    gamma = min(1.0, config.rate * dt)
    ch, sh = math.cos(theta), math.sin(theta)
    eta = config.noise_bound
    a0 = (abs(omega) + config.angular_bound) * dt / 2.0
    lo, hi = -v_limit, v_limit
    rows: list[tuple[float, float, float]] = []
    binding: list[int] = []
    feasible = True
    for i, det in enumerate(detections):
        d = det.distance
        if d <= 0.0:
            continue
        c = ((det.point[0] - p[0]) * ch + (det.point[1] - p[1]) * sh) / d  # cos θ_o
        a = a0 + eta / max(d, eta) if eta > 0 else a0
        e = config.forward_bound * (abs(c) + a) + config.lateral_bound
        b = gamma * (d - r - eta) / dt - e
        vo = det.velocity
        if vo[0] or vo[1]:  # a moving piece: its tangent half-plane closes in at n · v_o
            b -= ((p[0] - det.point[0]) * vo[0] + (p[1] - det.point[1]) * vo[1]) / d
        rows.append((c, a, b))
        if v * c + abs(v) * a > b:
            binding.append(i)
        iv = _interval(c, a, b)
        if iv is None:
            feasible = False
            continue
        lo, hi = max(lo, iv[0]), min(hi, iv[1])
    if feasible and lo <= hi:
        return GuardOutcome(min(max(v, lo), hi), tuple(binding))

    def worst(u: float) -> float:
        return max(u * c + abs(u) * a - b for c, a, b in rows)

    candidates = [0.0, -v_limit, v_limit] + [x for x in (lo, hi) if -v_limit <= x <= v_limit]
    return GuardOutcome(min(candidates, key=worst), tuple(binding))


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
