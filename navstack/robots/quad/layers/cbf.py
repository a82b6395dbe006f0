"""A control-barrier-function safety filter (CBF-QP) for the quad-rotor's double integrator.

**Nominal command.** The chapter-5 tracking law (5.14)/(5.21)
(:func:`~navstack.robots.quad.laws.tracking_command`) toward the reference: ``u_n``.

**Barrier: tangent plane, second order.** Each sensed avoidance region (the obstacle grown by
r; convex) is taken at its point q nearest the robot with the unit normal n there
(:func:`~navstack.robots.quad.layers.common.pieces`); the region lies beyond the
tangent plane, so

    h = n·(p - q) - b

(b = ``buffer``, m) bounds the distance to the region from below less b: ``h >= 0`` keeps
the robot outside it. With n and q held for the tick, ``ḣ = n·v`` and, for the model (4.1)
``p̈ = u - δ`` with ``|δ_i| <= α_i``, ``ḧ = n·u - n·δ >= n·u - ᾱ_n`` where
``ᾱ_n = Σ |n_i| α_i``. h has relative degree 2, so the filter uses the exponential
(higher-order) barrier ``ψ_1 = ḣ + k h`` with both poles at -k and asks
``ψ̇_1 + k ψ_1 >= 0`` for every disturbance realisation:

    n·u >= ᾱ_n - 2 k n·v - k² h          (one row per sensed region)

**Moving obstacles.** A region translating at constant velocity ``v_o`` (sensed with the
candidate) has ``ḣ = n·(v - v_o)`` and the same ``ḧ``, so the row uses the relative
velocity: ``n·u >= ᾱ_n - 2 k n·(v - v_o) - k² h``. It holds while ``v_o`` does; a region
closing faster than the box can brake makes the QP infeasible and the fallback brakes.

**Gain.** While ``ψ_1 >= 0`` (the approach speed ``s = -n·v`` is at most ``k h``) the row
asks at most ``ᾱ_n + k s``, and the box offers ``Σ |n_i| u_i,max >= ᾱ_n + (u_min - α_max)``
along n; so ``k = (u_min - α_max) / ||v_max||`` (the default) keeps a single row feasible at
every speed the cut-off allows. Several rows at once (a corner) can still conflict.

**QP.** ``min ½ ||u - u_n||²`` subject to the barrier rows and ``|u_i| <= u_i,max``, solved
with ``quadprog`` (Goldfarb-Idnani dual active set; 3 variables, exact, no tolerances to
tune). A nominal command that keeps every row is returned as it is, without a solve. The
result then goes through the velocity cut-off of section 6.1, as the shared controller's does.

**Fallback.** When the QP is infeasible the filter brakes as hard as the box allows,
``u_i = -u_i,max sign(v_i)`` (an axis slower than one tick of braking is stopped exactly,
``u_i = -v_i / dt``): never the unfiltered command.

The layer intervenes (ζ = 1) on the ticks where the sent command differs from ``u_n`` before
the cut-off (the filter changed it, or the fallback ran).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import quadprog
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad.laws import ReferenceSource, tracking_command
from navstack.robots.quad.layers.common import (
    Piece,
    check_positive,
    default_reach,
    layer_info,
    pieces,
    speed_cap,
    velocity_cutoff,
)
from navstack.robots.quad.sensing import Candidate
from navstack.robots.quad.shared import QuadControlInfo
from navstack.robots.quad.translational import TranslationalConfig, TranslationalModel

Array = NDArray[np.float64]
FilterStatus = Literal["untouched", "filtered", "fallback"]


@dataclass(frozen=True, kw_only=True)
class QuadCBFConfig:
    """Settings of the quad-rotor CBF filter.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m.
    model : TranslationalConfig
        Limits u_max, v_max and disturbance bounds α.
    gain : float or None
        k of the exponential barrier, 1/s (None: ``(u_min - α_max) / ||v_max||``, or 1 /s
        without a cut-off; see the module docstring).
    buffer : float
        b, m: kept beyond the region's surface (the discrete tick, the plane re-taken).
    reach : float or None
        Sensing reach, m (None: :func:`~navstack.robots.quad.layers.common.default_reach`).
    """

    radius: float
    model: TranslationalConfig
    gain: float | None = None
    buffer: float = 0.02
    reach: float | None = None
    _k: float = field(init=False, repr=False, default=0.0)

    def __post_init__(self) -> None:
        check_positive("quad cbf", self, ("radius",))
        if self.gain is not None:
            check_positive("quad cbf", self, ("gain",))
        if self.reach is not None:
            check_positive("quad cbf", self, ("reach",))
        if not (math.isfinite(self.buffer) and self.buffer >= 0):
            raise ConfigError(f"quad cbf buffer must be a number >= 0, got {self.buffer!r}")
        if min(self.model.u_max) <= self.model.alpha_max:
            raise ConfigError(
                f"quad cbf: u_max {self.model.u_max} must exceed the disturbance bound "
                f"{self.model.alpha_max:g} on every axis"
            )
        k = self.gain
        if k is None:
            cap = speed_cap(self.model)
            k = (min(self.model.u_max) - self.model.alpha_max) / cap if math.isfinite(cap) else 1.0
        object.__setattr__(self, "_k", float(k))

    @property
    def k(self) -> float:
        """The barrier gain in use, 1/s."""
        return self._k


@dataclass(frozen=True, slots=True)
class QuadFilterResult:
    """What :func:`hocbf_filter` did.

    Attributes
    ----------
    u : ndarray, shape (3,)
        The command, m/s².
    status : {"untouched", "filtered", "fallback"}
        The nominal kept, the QP's solution, or maximum braking (QP infeasible).
    rows : ndarray, shape (m, 3)
        The barrier rows ``a_i`` (``a_i·u >= b_i``).
    bounds : ndarray, shape (m,)
        Their right-hand sides ``b_i``, m/s².
    """

    u: Array
    status: FilterStatus
    rows: Array
    bounds: Array


def barrier_rows(
    velocity: Array, found: Sequence[Piece], config: QuadCBFConfig
) -> tuple[Array, Array]:
    """The rows ``n_i·u >= ᾱ_n,i - 2 k n_i·(v - v_o,i) - k² h_i`` of the sensed regions."""
    if not found:
        return np.zeros((0, 3)), np.zeros(0)
    k = config.k
    alpha = np.asarray(config.model.alpha, dtype=float)
    a = np.stack([pc.normal for pc in found])
    h = np.array([pc.distance for pc in found]) - config.buffer
    closing = a @ velocity
    vo = np.stack([pc.velocity for pc in found])
    if vo.any():  # relative velocity: ḣ = n·(v - v_o) for a translating region
        closing = closing - np.einsum("md,md->m", a, vo)
    b = np.abs(a) @ alpha - 2.0 * k * closing - k * k * h
    return a, b


def max_braking(velocity: Array, u_max: Array, dt: float) -> Array:
    """``u_i = -u_i,max sign(v_i)``; an axis slower than one tick of it is stopped exactly."""
    u = np.empty(3)
    for i in range(3):
        vi, um = float(velocity[i]), float(u_max[i])
        u[i] = -vi / dt if abs(vi) <= um * dt else -math.copysign(um, vi)
    return u


def hocbf_filter(
    velocity: Array,
    u_nominal: Array,
    found: Sequence[Piece],
    config: QuadCBFConfig,
    dt: float,
) -> QuadFilterResult:
    """Minimally modify ``u_nominal`` (shape (3,), m/s²) so every barrier row holds.

    Returns the nominal itself when it keeps every row, the QP's solution otherwise, and
    :func:`max_braking` when the QP is infeasible.
    """
    a, b = barrier_rows(velocity, found, config)
    u_max = np.asarray(config.model.u_max, dtype=float)
    if a.shape[0] == 0 or bool(np.all(a @ u_nominal >= b - 1e-12)):
        return QuadFilterResult(u_nominal.copy(), "untouched", a, b)
    eye = np.eye(3)
    c = np.concatenate([a, eye, -eye]).T  # quadprog: C^T x >= b
    rhs = np.concatenate([b, -u_max, -u_max])
    try:
        u = quadprog.solve_qp(eye, np.asarray(u_nominal, dtype=float), c, rhs, 0)[0]
    except ValueError:  # "constraints are inconsistent, no solution"
        return QuadFilterResult(max_braking(velocity, u_max, dt), "fallback", a, b)
    return QuadFilterResult(np.asarray(u, dtype=np.float64), "filtered", a, b)


@dataclass(frozen=True, slots=True)
class QuadLayerMemory:
    """Memory of the quad alternative layers: whether the last tick intervened."""

    zeta: int = 0


class QuadCBFLayer:
    """The chapter-5 tracking law behind the second-order CBF-QP filter (module docstring).

    Parameters
    ----------
    config : QuadCBFConfig
        Radius, limits, barrier gain and buffer.
    """

    def __init__(self, config: QuadCBFConfig) -> None:
        self.config = config
        self.model = TranslationalModel(config.model)
        self.u_max = np.asarray(config.model.u_max, dtype=float)
        self.alpha = np.asarray(config.model.alpha, dtype=float)
        self.reach = (
            config.reach if config.reach is not None else default_reach(config.model, config.radius)
        )

    def initial_memory(self) -> QuadLayerMemory:
        """Memory at the start of a run."""
        return QuadLayerMemory()

    def sensing_ball(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        dt: float,
        memory: QuadLayerMemory,
        obstacle_speed: float = 0.0,
    ) -> tuple[Array, float]:
        """A ball of radius ``reach`` round the robot (grown by what the fastest obstacle
        covers in 1 s)."""
        return np.asarray(position, dtype=float), self.reach + obstacle_speed

    def step(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        candidates: Sequence[Candidate],
        dt: float,
        memory: QuadLayerMemory,
    ) -> tuple[Array, QuadLayerMemory, QuadControlInfo]:
        """One tick: the filtered tracking command (after the velocity cut-off)."""
        ref = reference(t)
        u_n = tracking_command(position, velocity, ref, self.alpha, self.u_max)
        found = pieces(position, candidates)
        res = hocbf_filter(velocity, u_n, found, self.config, dt)
        zeta = 0 if res.status == "untouched" else 1
        u = velocity_cutoff(res.u, velocity, dt, self.config.model)
        worst = min(found, key=lambda pc: pc.distance, default=None)
        info = layer_info(
            zeta=zeta,
            worst=worst,
            u_tracking=u_n,
            ref=ref,
            position=position,
            velocity=velocity,
            candidates=len(candidates),
        )
        return u, QuadLayerMemory(zeta), info
