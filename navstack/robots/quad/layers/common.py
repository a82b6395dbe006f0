"""Pieces the quad-rotor alternative layers share: sensed pieces as tangent planes, the sensing
reach, the velocity cut-off, the per-tick diagnostics.

Each sensed obstacle's avoidance region (the obstacle grown by r; spheres and rounded boxes,
both convex) is taken at its point ``q`` nearest the robot, with the unit normal ``n`` there
pointing at the robot. The region lies beyond the tangent plane at ``q``, so ``n·(x - q)``
bounds the distance from any point x to the region from below: a robot that keeps
``n·(p - q) >= 0`` is outside that region (the plane is re-taken every tick).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad.laws import Reference, lyapunov
from navstack.robots.quad.laws_kernel import cutoff
from navstack.robots.quad.sensing import Candidate
from navstack.robots.quad.shared import QuadControlInfo
from navstack.robots.quad.translational import TranslationalConfig

Array = NDArray[np.float64]
_NAN3 = np.full(3, np.nan)


@dataclass(frozen=True, slots=True)
class Piece:
    """One sensed avoidance region at its point nearest the robot.

    Attributes
    ----------
    distance : float
        Signed distance from the robot to the region's surface, m (negative inside).
    point : ndarray, shape (3,)
        The nearest surface point q, m.
    normal : ndarray, shape (3,)
        Unit normal at q pointing toward the robot (outward).
    obstacle_id : str
        The obstacle.
    velocity : ndarray, shape (3,)
        The obstacle's velocity when sensed, m/s (zeros: static).
    """

    distance: float
    point: Array
    normal: Array
    obstacle_id: str
    velocity: Array = field(default_factory=lambda: np.zeros(3))


def pieces(position: Array, candidates: Sequence[Candidate]) -> list[Piece]:
    """Each candidate's region at its point nearest ``position`` (shape (3,), m)."""
    out = []
    for c in candidates:
        d, q = c.region.signed_distance(position)
        w = position - q
        norm = float(np.linalg.norm(w))
        if d > 0.0 and norm > 1e-12:
            n = w / norm
        else:  # on or inside the surface: the region's outward normal at q
            n = np.asarray(c.region.normal(q[None, :])[0], dtype=np.float64)
        out.append(Piece(float(d), q, n, c.region.obstacle_id, c.velocity))
    return out


def speed_cap(model: TranslationalConfig) -> float:
    """Largest speed the cut-off allows, ``||v_max||`` (m/s); ``inf`` without a cut-off."""
    if model.v_max is None:
        return math.inf
    return math.sqrt(sum(x * x for x in model.v_max))


def default_reach(model: TranslationalConfig, radius: float) -> float:
    """A sensing reach that sees every surface the robot could brake short of at top speed:
    ``r + V²/(2 (u_min - α_max)) + V · 1 s + 0.5 m`` with ``V = ||v_max||`` (10 m + r without
    a cut-off)."""
    cap = speed_cap(model)
    if not math.isfinite(cap):
        return radius + 10.0
    decel = max(min(model.u_max) - model.alpha_max, 0.1)
    return radius + cap * cap / (2.0 * decel) + cap + 0.5


def velocity_cutoff(u: Array, v: Array, dt: float, model: TranslationalConfig) -> Array:
    """The velocity cut-off of section 6.1, as the shared controller applies it
    (:meth:`~navstack.robots.quad.shared.QuadSharedController.velocity_cutoff`): each
    ``u_i`` limited so that ``v_i + u_i dt`` stays within ``±v_i,max`` (an axis beyond it is
    pulled back), within ``±u_i,max``."""
    vm = model.v_max
    if vm is None:
        return u
    return cutoff(
        np.asarray(u, dtype=np.float64),
        np.asarray(v, dtype=np.float64),
        float(dt),
        np.asarray(vm, dtype=np.float64),
        np.asarray(model.u_max, dtype=np.float64),
    )


def layer_info(
    *,
    zeta: int,
    worst: Piece | None,
    u_tracking: Array,
    ref: Reference,
    position: Array,
    velocity: Array,
    candidates: int,
) -> QuadControlInfo:
    """The per-tick diagnostics of an alternative layer: ``margin`` is the nearest region's
    distance (inf if none sensed), ``p_n`` its nearest point; the error is the tracking error."""
    error = np.concatenate([ref.position - position, ref.velocity - velocity])
    return QuadControlInfo(
        zeta=zeta,
        margin=worst.distance if worst is not None else math.inf,
        p_n=worst.point if worst is not None else _NAN3,
        d_n=worst.distance if worst is not None else math.nan,
        d_m=math.nan,
        obstacle_id=worst.obstacle_id if worst is not None else "",
        u_tracking=u_tracking,
        error=error,
        lyapunov=lyapunov(error),
        reference=ref,
        candidates=candidates,
    )


def check_positive(prefix: str, obj: object, names: Sequence[str]) -> None:
    """Raise a one-line :class:`ConfigError` for the first field that is not finite and > 0."""
    for n in names:
        v = getattr(obj, n)
        if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
            raise ConfigError(f"{prefix} {n} must be a positive number, got {v!r}")
