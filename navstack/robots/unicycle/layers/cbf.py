"""A control-barrier-function safety filter (CBF-QP) on the thesis's tracking law.

**Nominal command.** The tracking law of the shared controller
(:mod:`navstack.robots.unicycle.laws`, (2.19) or (2.25)) toward the goal, with ν_d = ω_d = 0 (a
static goal or waypoint), clipped to the robot's limits: ``u_n = (ν_n, ω_n)``.

**Barrier: look-ahead point, half-plane per piece.** The unicycle's position has relative
degree 2 in ω, so a barrier on the centre alone never lets the filter turn. A point
``p_l = p + ℓ (cos θ, sin θ)`` ahead of the centre has ``ṗ_l = J(θ) u`` with
``J = [[cos θ, -ℓ sin θ], [sin θ, ℓ cos θ]]``, invertible for ℓ > 0: relative degree 1 in
both inputs. Each detected piece i, with outward normal ``n_i = (p - p_o,i)/d_o,i`` at its
detected closest point p_o,i, gets

    h_i = n_i·(p_l - p_o,i) - (r + ℓ).

The piece is convex, so it lies beyond its tangent line and ``n_i·(x - p_o,i)`` bounds the
distance from any x to it from below; ``h_i >= 0`` gives ``n_i·(p - p_o,i) >= r + ℓ -
ℓ n_i·(cos θ, sin θ) >= r``: the centre is outside the avoidance region. (The closest-point
form ``|p_l - p_o|² - (r + ℓ)²`` bounds only the distance to the one detected point, which a
long wall does not honour; the half-plane form holds for the whole convex piece.) The price is
conservatism: heading straight at a piece the filter acts at ``d_o = r + 2ℓ``, driving along
it at ``d_o = r + ℓ``, so a passage needs a width of ``2(r + ℓ)`` to be driven through. Hence
the small default ℓ = 0.1 m: with ℓ = 0.2 m the Bug Trap's 1 m corridor between the bottom
wall and the unplanned rock (``2(r + ℓ) = 1.1`` m) stalls the robot (measured).

**Constraint.** With n_i held for the tick, ``ḣ_i = n_i·J u = a_i·u``. The filter asks ``a_i·u >= -γ
h_i + δ``, where ``δ = δ̄_1 + δ̄_2 + ℓ δ̄_3`` (``margin``) bounds what the velocity disturbance can
take off ḣ_i, so the robustified condition holds for every disturbance realisation. The condition is
a continuous-time one, imposed at each tick and held for the tick (γ dt = 0.01 at 100 Hz);
``tests/robots/unicycle/test_layer_maps.py`` measures the clearance it keeps on the project maps.

**QP.** ``min ½ (u - u_n)ᵀ W (u - u_n)``, ``W = diag(1, ℓ²)`` (the change of the
look-ahead point's velocity: braking 1 m/s costs as much as turning 1/ℓ rad/s), subject to
the barrier rows and ``|ν| <= v_limit``, ``|ω| <= omega_limit``. Solved with ``quadprog``
(Goldfarb-Idnani dual active set): the problems have 2 variables and a handful of rows, an
exact active-set method leaves the active rows tight to machine precision, and one call costs
microseconds (no setup, no iteration limits or tolerances to tune, unlike a first-order solver
such as OSQP). A nominal command that already keeps every row is returned as it is, without
calling the solver.

**Moving obstacles.** A piece translating at the sensed velocity ``v_o,i`` has
``ḣ_i = a_i·u - n_i·v_o,i``, so its row becomes ``a_i·u >= -γ h_i + δ + n_i·v_o,i``: an
approaching piece (``n_i·v_o,i > 0``) asks for more, a receding one for less. This is exact
for a translating convex piece while its velocity holds; a piece closing faster than the robot
can retreat makes the QP infeasible and the fallback takes over.

**Fallback.** When the QP is infeasible (the disturbance or a newly seen piece left some
``h_i`` so negative that no admissible command satisfies its row) the filter brakes fully:
``ν = 0`` (a kinematic unicycle stops at once, so its centre, and with it the true clearance,
stays where it is) and turns at ``omega_limit`` the way that increases the smallest barrier
(``ḣ_i = ℓ ω n_i·(-sin θ, cos θ)`` at ν = 0; to the left when that is 0). Mode
``"blocked"``. The unfiltered command is never sent.

The layer intervenes (ζ = 1) on ticks where the filtered command differs from the nominal.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import quadprog
from numpy.typing import NDArray

from navstack.robots.unicycle.laws import TrackingLaw, lyapunov
from navstack.robots.unicycle.layers.geometry import check_nonnegative, check_positive
from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared import ControlInfo, Mode
from navstack.robots.unicycle.vectors import Vec2, safe_vector, tracking_error
from navstack.sensors.range_sensor import Detection

F64 = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class CBFConfig:
    """Settings of the CBF safety filter.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m.
    lookahead : float
        ℓ, m: distance of the look-ahead point ahead of the centre.
    rate : float
        γ, 1/s: each barrier may decay at most like ``exp(-γ t)``.
    margin : float
        δ, m/s: disturbance allowance on ḣ (``δ̄_1 + δ̄_2 + ℓ δ̄_3`` for the run's bounds).
    v_limit, omega_limit : float
        The robot's limits, m/s and rad/s.
    """

    radius: float
    lookahead: float = 0.1
    rate: float = 1.0
    margin: float = 0.0
    v_limit: float = 1.5
    omega_limit: float = math.pi

    def __post_init__(self) -> None:
        check_positive("cbf", self, ("radius", "lookahead", "rate", "v_limit", "omega_limit"))
        check_nonnegative("cbf", self, ("margin",))


class FilterResult(NamedTuple):
    """One filtered command.

    Attributes
    ----------
    command : UnicycleCommand
        What is sent, (ν m/s, ω rad/s).
    feasible : bool
        False when the QP had no solution and the fallback was used.
    barriers : ndarray, shape (m,)
        h_i of each detected piece (detection order, pieces at distance 0 skipped), m.
    rows : ndarray, shape (m, 2)
        a_i of each barrier row.
    bounds : ndarray, shape (m,)
        Right-hand sides ``-γ h_i + δ`` of the rows, m/s.
    """

    command: UnicycleCommand
    feasible: bool
    barriers: F64
    rows: F64
    bounds: F64


def barrier_rows(
    state: UnicycleState, detections: Sequence[Detection], config: CBFConfig
) -> tuple[F64, F64, F64]:
    """h_i, a_i and ``-γ h_i + δ`` of every detected piece (see the module docstring)."""
    ell = config.lookahead
    ct, st = math.cos(state.theta), math.sin(state.theta)
    rows = [det for det in detections if det.distance > 0.0]
    if not rows:
        return np.zeros(0), np.zeros((0, 2)), np.zeros(0)
    po = np.array([(det.point[0], det.point[1]) for det in rows], dtype=float)
    p = np.array([state.x, state.y])
    n = (p - po) / np.array([det.distance for det in rows])[:, None]
    pl = p + ell * np.array([ct, st])
    h = np.einsum("md,md->m", n, pl - po) - (config.radius + ell)
    a = np.column_stack((n[:, 0] * ct + n[:, 1] * st, ell * (-n[:, 0] * st + n[:, 1] * ct)))
    b = -config.rate * h + config.margin
    vo = np.array([(det.velocity[0], det.velocity[1]) for det in rows], dtype=float)
    if vo.any():  # a moving piece: ḣ_i = a_i·u - n_i·v_o,i, so its row asks n_i·v_o,i more
        b = b + np.einsum("md,md->m", n, vo)
    return h, a, b


def cbf_filter(
    state: UnicycleState,
    nominal: UnicycleCommand,
    detections: Sequence[Detection],
    config: CBFConfig,
) -> FilterResult:
    """The command closest to ``nominal`` (in the W metric) that keeps every barrier row.

    Parameters
    ----------
    state : UnicycleState
        Pose (m, m, rad).
    nominal : UnicycleCommand
        The tracking command, (ν m/s, ω rad/s), within the limits.
    detections : sequence of Detection
        The sensor's detections.
    config : CBFConfig
        Barrier and limits.

    Returns
    -------
    FilterResult
        The command, whether the QP was feasible, and the rows it was solved with.
    """
    h, a, b = barrier_rows(state, detections, config)
    un = np.array([nominal.v, nominal.omega], dtype=float)
    if h.size == 0 or bool(np.all(a @ un >= b)):  # nothing to do: the nominal is admissible
        return FilterResult(nominal, True, h, a, b)
    ell = config.lookahead
    w = np.diag([1.0, ell * ell])
    vl, wl = config.v_limit, config.omega_limit
    box = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    cmat = np.vstack((a, box)).T
    bvec = np.concatenate((b, [-vl, -vl, -wl, -wl]))
    try:
        x = quadprog.solve_qp(w, w @ un, cmat, bvec, 0)[0]
    except ValueError:  # "constraints are inconsistent": the QP is infeasible
        i = int(np.argmin(h))
        turn = a[i, 1]
        omega = wl if turn >= 0.0 else -wl
        return FilterResult(UnicycleCommand(0.0, omega), False, h, a, b)
    v = min(max(float(x[0]), -vl), vl)
    omega = min(max(float(x[1]), -wl), wl)
    return FilterResult(UnicycleCommand(v, omega), True, h, a, b)


class CBFLayer:
    """The thesis's tracking law behind a CBF-QP safety filter (see the module docstring).

    Parameters
    ----------
    law : TrackingLaw
        The tracking law, e.g. :class:`~navstack.robots.unicycle.laws.SaturationLaw`.
    config : CBFConfig
        Barrier, rate, margin and limits.
    """

    def __init__(self, law: TrackingLaw, config: CBFConfig) -> None:
        self.law = law
        self.config = config

    def initial_memory(self) -> tuple[()]:
        """The filter keeps no memory."""
        return ()

    def nominal(self, state: UnicycleState, goal: Sequence[float]) -> UnicycleCommand:
        """The tracking law's command toward ``goal`` (ν_d = ω_d = 0), within the limits."""
        cfg = self.config
        p: Vec2 = (state.x, state.y)
        eps = tracking_error(state.theta, safe_vector(p, (float(goal[0]), float(goal[1]))))
        v, w = self.law.command(eps, 0.0, 0.0)
        return UnicycleCommand(
            min(max(v, -cfg.v_limit), cfg.v_limit),
            min(max(w, -cfg.omega_limit), cfg.omega_limit),
        )

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: tuple[()],
    ) -> tuple[UnicycleCommand, tuple[()], ControlInfo]:
        """One tick: the nominal tracking command, filtered.

        Parameters
        ----------
        state : UnicycleState
            Pose (m, m, rad).
        goal : sequence of float, shape (2,)
            Goal, m.
        detections : sequence of Detection
            The sensor's detections.
        dt : float
            Control period, s (unused: the filter is static).
        memory : tuple
            Unused.

        Returns
        -------
        command, memory, info
            See :class:`~navstack.robots.unicycle.layer.AvoidanceLayer`.
        """
        un = self.nominal(state, goal)
        res = cbf_filter(state, un, detections, self.config)
        changed = res.command != un
        zeta = int(changed or not res.feasible)
        mode: Mode = "blocked" if not res.feasible else ("avoidance" if changed else "tracking")
        top = None
        if res.barriers.size:
            ids = [det.obstacle_id for det in detections if det.distance > 0.0]
            top = ids[int(np.argmin(res.barriers))]
        p: Vec2 = (state.x, state.y)
        pg: Vec2 = (float(goal[0]), float(goal[1]))
        eps = tracking_error(state.theta, safe_vector(p, pg))
        info = ControlInfo(zeta, mode, lyapunov(eps, self.law.ky), eps, pg, 0.0, 0.0, un.v, top)
        return res.command, memory, info
