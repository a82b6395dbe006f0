"""Chapter-5 laws for the translational quad-rotor: references, tracking law, avoidance law, V.

Tracking law: the thesis writes three different disturbance terms, ``ε_i α_i`` in (5.21),
``ε̇_i(1 - α_i)`` in (5.22) and ``ε̇_i(1 + α_i)`` in its case analysis (and ``ε̇_i α_i`` in
(5.14)). The proof ((5.8) with (5.14): ``V̇ = -(1 + α_i) ε̇_i² + ε̇_i δ_i`` per axis) supports
the velocity form, so the law implemented is

    u_i = σ_i(ε_i + r̈_i + (1 + α_i) ε̇_i)        (5.14) saturated as in (5.17)/(5.21).

Avoidance law (5.9): ``U_n = U_n,max``, the largest acceleration in the box of limits pointing
*away* from the worst obstacle point p_n (Fig 5.1).

Several obstacles (:func:`shared_avoidance_command`): the thesis proves (5.9) safe for one
obstacle. Braking away from p_n alone can drive the robot into a second surface nearby (a wall
and a sphere 0.53-0.59 m apart, r = 0.25 m: the quad-field study's violations). Each obstacle
k's worst point p_k has a braking margin ``g_k`` (the quantity (5.2) tests, ``g_k > 0``: safe);
along the motion, at the fixed surface point, ``ġ_k = c_k + G_k · (u - δ)`` is affine in the
command (:func:`margin_rate`; at the minimising point the envelope theorem makes this the rate
of the minimum over the surface too). A command with ``ġ_k >= 0`` keeps g_k from falling; the
multi-obstacle law asks, for p_n and every other obstacle k near its threshold, the barrier
condition ``min_δ ġ_k(u) >= -κ g_k`` (a margin may shrink at most exponentially, and must grow
when negative; for p_n see below): the command is the closest one to U_n,max in the box of
limits that meets them all (a small QP). When U_n,max meets them it is the answer unchanged,
so wherever (5.9) keeps every margin from falling too fast the law *is* (5.9).
When no command meets them all (two surfaces closing in from opposite sides), it maximises the
smallest slack ``min_k (min_δ ġ_k(u) + κ g_k)`` instead.

p_n's own margin (``QuadAvoidanceConfig.hold_pn``, the default): the thesis's argument that
(5.9) keeps ``d_n - d_m`` from falling treats ``||U_n,max||`` as a constant, but with a box of
limits it depends on the direction to p_n, which turns as the robot moves (unless it flies
straight at p_n). Along the motion, at the fixed point p_n, ``d_m`` then changes through
``D = ||U_n,max|| - α`` at a rate first order in the angle between the velocity and that
direction, while the braking's slack is second order: (5.9) can lose margin at the boundary
of (5.2). Measured: a single sphere approached almost head-on under the worst δ loses 4 cm/s
of margin while braking and enters the region by 1.2 cm
(``tests/regressions/quad_toward_single_sphere.yaml``). So p_n's row is held to the same
barrier condition ``min_δ ġ_n >= -κ g_n`` as every other near obstacle, and the QP turns the
command toward the box's corner (the margin rate's gradient, not U_n,max, is what the corner
maximises) just enough. Once p_n's margin is below zero (5.2) has already failed (something
outside the assumptions: a weaker plant, a late or missed reading), and p_n's row goes back to
"no worse than (5.9)", braking straight away from p_n: the QP's command, just enough by a model
that is wrong by then, did worse there (the accel fault at 0.75 u_max on Fig 6.3: 100 % of 42
trials entered the region against none). ``hold_pn=False`` is the earlier rule: p_n's row no
worse than (5.9) at any margin.

The slide (``QuadAvoidanceConfig.slide``, the default; beyond the thesis). (5.9) brakes along
U_n only: its command has no component tangential to the surface (section 5.4.1 uses exactly
that, ``r̈_i = 0``, in its stability argument), so a quad flying straight at a plate much wider
than its sensing ball toward a goal behind it brakes, backs off until the switch lets tracking
take over, comes back and brakes again, until the run ends. With the slide the QP's
*objective* moves, its constraints do not: the command is the one closest (in units of u_max)
to the wish ``β U_n,max + k (s t - v_T) - k max(v · n, 0) n`` (:func:`slide_wish`) that meets
every near obstacle's row ``min_δ ġ_k(u) >= -κ g_k``, p_n's included, in the box of limits
(the same rows as above; when the wish meets them it is the answer). Here ``t`` is a unit
direction in the surface's tangent plane at p_n (``n`` its outward normal), chosen once per
avoidance episode and kept ``slide_memory`` s after it (behind a plan: while p_n stays on
one obstacle; :func:`slide_direction`: the goal
direction's projection on the plane; exactly head-on, away from the obstacle's centre, then
to the left of the goal direction), ``s`` a slide speed, ``v_T`` the tangential velocity and
``β`` the share of U_n,max (all of it while the robot approaches p_n, none at rest).

Why it keeps (5.2): the rows are what (5.2) needs in continuous time. ``g_k > 0`` is (5.2)
for obstacle k's worst point; ``ġ_k >= -κ g_k`` under every ``|δ_i| <= α_i`` keeps ``g_k(t)
>= g_k(0) e^{-κ t} > 0`` (the comparison lemma), and by the envelope theorem the rate at the
fixed minimising point is the rate of the minimum over the surface, so it holds for p_n as
it moves along the plate. The wish only chooses *which* command meeting the rows is flown;
any command meeting them keeps every near obstacle's (5.2); the obstacles left out of the rows
have ``g_k`` above ``R / κ``, where every command in the box meets their row (``|ġ_k| <= R``,
the band of ``shared_kernel._near``). Where no command meets them all the max-min
branch is unchanged and ignores the wish. Two conditions make "the rows" mean that
(:func:`~navstack.robots.quad.shared.barrier_row_point`): the envelope theorem holds at the
minimising point only, and a point searched to 1 cm a few millimetres from the surface gives a
rate wrong by tens of mm/s, in either sign (``tests/regressions/quad_field_406.yaml``: the
wish, which such a row let through, pushed the robot 3 mm into a wall it hovered beside while
braking away from a sphere), so with the slide the rows' points are refined to a tenth of the
distance; and inside a region the nearest point's fixed-point rate has the wrong sign, so
there the row is the signed distance's. The slide is off where the rows are not a model of
the truth: any row's margin below zero ((5.2) has already failed: (5.9) alone pushes out), a
moving p_n or moving near obstacle (the rows assume static points), a moving target (Fig 6.6:
a side kept while the target circles to the other one left the quad 2 m behind it).
Discrete time: the same as for the rows before (the entry test starts braking a tick early
with a 2 cm margin); measured by the property tests.

The map's bounds (with the slide; beyond the thesis, which has no avoidance region for the
walls of its flight space): the slide follows a surface wherever it leads, down through the
floor under a sphere (Fig 6.3, seed 1) or out of the box beside a wall, and a run ends
``out_of_bounds`` when the robot's centre leaves the bounds. Each face is one more row of the
same QP (:func:`bound_rows`: the per-axis braking margin of the centre to the face, exact for
an axis-aligned box and per-axis limits), so the command slides along a face instead.
``kind="thesis"`` never reaches this code: (5.9) alone, as before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad import laws_kernel as lk
from navstack.robots.quad.laws_kernel import SLIDE_BRAKE as SLIDE_BRAKE
from navstack.robots.quad.laws_kernel import SLIDE_FACE as SLIDE_FACE
from navstack.robots.quad.laws_kernel import SLIDE_KEEP as SLIDE_KEEP
from navstack.robots.quad.laws_kernel import SLIDE_OFFSET as SLIDE_OFFSET
from navstack.robots.quad.laws_kernel import SLIDE_PICK as SLIDE_PICK

Array = NDArray[np.float64]


def _f(x: object) -> Array:
    """``x`` as a float64 array (what the kernels take)."""
    return np.asarray(x, dtype=np.float64)


_ZERO3 = np.zeros(3)


@dataclass(frozen=True, slots=True)
class Reference:
    """The safe-mode reference (p_g | ṗ_g) of (5.3) and its acceleration.

    Attributes
    ----------
    position, velocity, acceleration : ndarray, shape (3,)
        m, m/s, m/s².
    """

    position: Array
    velocity: Array
    acceleration: Array


class ReferenceSource(Protocol):
    """Gives the reference at time ``t`` (s)."""

    @property
    def moving(self) -> bool:
        """Whether the reference moves (a target to follow) or is a static goal."""
        ...

    def __call__(self, t: float) -> Reference:
        """The reference at time ``t`` (s)."""
        ...


@dataclass(frozen=True)
class StaticGoal:
    """A goal at rest: velocity and acceleration zero (section 5.2)."""

    goal: tuple[float, float, float]

    @property
    def moving(self) -> bool:
        return False

    def __call__(self, t: float) -> Reference:
        return Reference(np.asarray(self.goal, dtype=float), np.zeros(3), np.zeros(3))


@dataclass(frozen=True, kw_only=True)
class CircleTarget:
    """A target moving on a horizontal circle (Fig 6.6): ``c + R (cos ωt, sin ωt, 0)``.

    Attributes
    ----------
    center : tuple of 3 float
        Circle centre, m (its z is the height).
    radius : float
        m (> 0).
    omega : float
        Angular rate, rad/s.
    phase : float
        Angle at t = 0, rad.
    """

    center: tuple[float, float, float]
    radius: float
    omega: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise ConfigError(f"circle radius must be > 0, got {self.radius}")
        if not math.isfinite(self.omega):
            raise ConfigError(f"circle omega must be finite, got {self.omega}")

    @property
    def moving(self) -> bool:
        return True

    @property
    def max_acceleration(self) -> float:
        """``r̈_max = R ω²``, m/s²."""
        return self.radius * self.omega**2

    def __call__(self, t: float) -> Reference:
        a = self.phase + self.omega * t
        c, s = math.cos(a), math.sin(a)
        r, w = self.radius, self.omega
        return Reference(
            np.array([self.center[0] + r * c, self.center[1] + r * s, self.center[2]]),
            np.array([-r * w * s, r * w * c, 0.0]),
            np.array([-r * w * w * c, -r * w * w * s, 0.0]),
        )


def tracking_command(
    position: Array, velocity: Array, ref: Reference, alpha: Array, u_max: Array
) -> Array:
    """Safe-mode law: ``u_i = σ_i(ε_i + r̈_i + (1 + α_i) ε̇_i)`` ((5.14) saturated, see above).

    Parameters
    ----------
    position, velocity : ndarray, shape (3,)
        Robot state, m and m/s.
    ref : Reference
        Target state and acceleration.
    alpha, u_max : ndarray, shape (3,)
        Disturbance bounds and acceleration limits, m/s².

    Returns
    -------
    ndarray, shape (3,)
        Commanded acceleration, m/s², within ``±u_max``.
    """
    return lk.tracking(
        _f(position), _f(velocity), _f(ref.position), _f(ref.velocity), _f(ref.acceleration),
        _f(alpha), _f(u_max),
    )  # fmt: skip


def avoidance_command(position: Array, p_n: Array, normal: Array, u_max: Array) -> Array:
    """Unsafe-mode law (5.9): ``U_n = U_n,max`` along ``p - p_n`` (away from p_n, Fig 5.1).

    Parameters
    ----------
    position : ndarray, shape (3,)
        Robot position, m.
    p_n : ndarray, shape (3,)
        Worst point on the avoidance-region surface, m.
    normal : ndarray, shape (3,)
        Outward surface normal at p_n: the direction used when the robot is on or inside the
        surface (then ``p - p_n`` does not point away).
    u_max : ndarray, shape (3,)
        Limits, m/s².
    """
    return lk.avoidance(_f(position), _f(p_n), _f(normal), _f(u_max))


AvoidanceKind = Literal["shared", "thesis"]


@dataclass(frozen=True, kw_only=True)
class QuadAvoidanceConfig:
    """How the avoidance command is chosen when several obstacles are near (module docstring).

    Attributes
    ----------
    kind : {"shared", "thesis"}
        ``"shared"``: :func:`shared_avoidance_command` over every obstacle near its threshold;
        ``"thesis"``: (5.9) alone, braking away from p_n whatever else is near.
    rate : float
        κ of the barrier condition ``ġ_k >= -κ g_k``, 1/s (> 0): how fast another obstacle's
        margin may shrink, relative to its size.
    hold_pn : bool
        With ``kind="shared"``: hold p_n's own margin to that condition too, with one obstacle
        as with several (module docstring); False: p_n's row no worse than (5.9), and one
        obstacle gets (5.9) unchanged.
    slide : bool
        With ``kind="shared"``: add the tangential wish of the slide (beyond the thesis,
        module docstring) to the QP's objective, so that a wide obstacle met head-on is passed
        along its surface, and hold the command (avoidance and tracking) to the map's bounds
        (:func:`bound_rows`); the barrier rows stay the constraints, their points refined
        near a surface (:func:`~navstack.robots.quad.shared.barrier_row_point`). True (the
        default); False: the thesis's objective U_n,max alone, no bounds, the rows as the
        committed studies ran them (they pin ``slide: false``).
    slide_speed : float or None
        Speed along the surface the slide's wish aims at, m/s (> 0); None: half the smallest
        component of the velocity cut-off (1 m/s without one).
    slide_gain : float
        Gain of the slide's wish on the tangential velocity error and on a retreat from the
        surface, 1/s (> 0).
    slide_memory : float
        How long after an avoidance episode ends its slide's side is kept for the next one,
        s (>= 0): tracking toward a goal behind a wide obstacle brings the robot back before
        it has passed the edge, and the next episode must not choose afresh (the goal's
        projection then points back). Not behind a plan: a target moving along a plan has
        chosen the side round each obstacle, so the side is picked afresh from it on each
        new obstacle of p_n and each new episode (a side kept from one piece of a window's
        frame carried the robot along the wall away from the window).
    """

    kind: AvoidanceKind = "shared"
    rate: float = 2.0
    hold_pn: bool = True
    slide: bool = True
    slide_speed: float | None = None
    slide_gain: float = 2.0
    slide_memory: float = 3.0

    def __post_init__(self) -> None:
        if self.kind not in ("shared", "thesis"):
            raise ConfigError(f"avoidance kind must be shared or thesis, got {self.kind!r}")
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise ConfigError(f"avoidance rate must be > 0, got {self.rate}")
        if self.slide_speed is not None and not (
            math.isfinite(self.slide_speed) and self.slide_speed > 0
        ):
            raise ConfigError(f"slide_speed must be > 0, got {self.slide_speed}")
        if not (math.isfinite(self.slide_gain) and self.slide_gain > 0):
            raise ConfigError(f"slide_gain must be > 0, got {self.slide_gain}")
        if not (math.isfinite(self.slide_memory) and self.slide_memory >= 0):
            raise ConfigError(f"slide_memory must be >= 0, got {self.slide_memory}")


def margin_rate(
    position: Array, velocity: Array, points: Array, u_max: Array, alpha_max: float
) -> tuple[Array, Array]:
    """Linearisation of the braking margins at fixed surface points: ``ġ_k = c_k + G_k · a``.

    ``g_k(p, v)`` is :func:`~navstack.robots.quad.geometry.braking_margin` with ``α_max``
    (the margin (5.2) tests); with ``ṗ = v`` and ``v̇ = a``, ``ġ_k = ∇_p g_k · v + ∇_v g_k ·
    a``. Both gradients are central differences of the same function (so the direction
    dependence of ``||U_k,max||`` is included), exact to O(τ²) away from the kink at
    ``θ_k = π/2``, where the average of the two sides is taken.

    Parameters
    ----------
    position, velocity : ndarray, shape (3,)
        Robot state, m and m/s.
    points : ndarray, shape (m, 3)
        Fixed points on avoidance-region surfaces, m.
    u_max : ndarray, shape (3,)
        Per-axis limits, m/s².
    alpha_max : float
        ``||α||``, m/s².

    Returns
    -------
    c : ndarray, shape (m,)
        ``∇_p g_k · v``, m/s.
    G : ndarray, shape (m, 3)
        ``∇_v g_k``, s (the change of ``ġ_k``, m/s, per m/s² of acceleration).
    """
    return lk.margin_rate(
        _f(position), _f(velocity), np.ascontiguousarray(points, dtype=np.float64), _f(u_max),
        float(alpha_max),
    )  # fmt: skip


@dataclass(frozen=True, slots=True)
class BoundRows:
    """Barrier rows of the map's bounds (:func:`bound_rows`): ``ḣ_j = c_j + G_j · (u - δ)``.

    Attributes
    ----------
    c : ndarray, shape (m,)
        m/s.
    grad : ndarray, shape (m, 3)
        s.
    margins : ndarray, shape (m,)
        ``h_j``, m.
    """

    c: Array
    grad: Array
    margins: Array


def bound_rows(
    position: Array,
    velocity: Array,
    low: Array,
    high: Array,
    u_max: Array,
    alpha: Array,
    rate: float,
) -> BoundRows:
    """The faces of the map's bounds whose barrier row can bind (beyond the thesis).

    The run ends ``out_of_bounds`` when the robot's centre leaves the box ``low <= p <=
    high``, so each face is a surface the centre may not cross (its "avoidance region" is
    the outside of the box; r plays no part: a start r from the bounds, as in Fig 6.7,
    starts with ``h = r``, not on the surface). The box is axis-aligned and the limits are
    per axis, so braking to a face is one axis of the double integrator: for the face on
    axis ``i`` on side ``s`` (+1 high, -1 low) at distance ``d`` with approach speed ``w =
    s v_i``, braking with ``u_i,max`` against ``α_i`` stops the approach within
    ``w² / (2 D_i)``, ``D_i = u_i,max - α_i``; the margin is

        h = d - w |w| / (2 D_i)           (the axis's (5.2), moving away counting as credit)

    and ``ḣ = -w - (|w| / D_i) s (u_i - δ_i)``; full braking gives ``ḣ >= 0``. A face is
    returned only when ``h <= R_i / κ + 5 cm``, ``R_i = |v_i| (1 + (u_i,max + α_i) / D_i)``
    bounding ``|ḣ|`` over every command in the box: farther faces meet their row
    ``ḣ >= -κ h`` whatever the command.

    Parameters
    ----------
    position, velocity : ndarray, shape (3,)
        Robot state, m and m/s.
    low, high : ndarray, shape (3,)
        The map's bounds, m.
    u_max, alpha : ndarray, shape (3,)
        Limits and disturbance bounds, m/s².
    rate : float
        κ, 1/s.
    """
    c, grad, h, _ = lk.bound_rows(
        _f(position), _f(velocity), _f(low), _f(high), _f(u_max), _f(alpha), float(rate)
    )
    return BoundRows(c, grad, h)


def bounds_filter(u: Array, rows: BoundRows, u_max: Array, alpha: Array, rate: float) -> Array:
    """``u`` held to the bounds' rows ``ḣ_j >= -κ h_j`` under every δ, m/s², shape (3,).

    Each row constrains one axis (:func:`bound_rows`), so the closest command in the box that
    meets them is ``u`` clipped per axis: a face on side ``s`` of axis ``i`` approached at
    ``w > 0`` allows ``s u_i <= (D_i / w) (κ h - w) - α_i``. With faces on both sides
    binding at once (a box narrower than two braking distances) the lower limit wins.
    """
    return lk.bounds_clip(
        _f(u), _f(rows.c), np.ascontiguousarray(rows.grad, dtype=np.float64), _f(rows.margins),
        _f(u_max), _f(alpha), float(rate),
    )  # fmt: skip


_NO_ROWS = BoundRows(np.zeros(0), np.zeros((0, 3)), np.zeros(0))


def shared_avoidance_command(
    position: Array,
    velocity: Array,
    u_n: Array,
    points: Array,
    margins: Array,
    u_max: Array,
    alpha: Array,
    alpha_max: float,
    rate: float,
    hold_pn: bool = True,
    wish: Array | None = None,
    bounds: BoundRows | None = None,
) -> tuple[Array, str]:
    """The avoidance command with obstacles near their thresholds (module docstring).

    Parameters
    ----------
    position, velocity : ndarray, shape (3,)
        Robot state, m and m/s.
    u_n : ndarray, shape (3,)
        U_n,max (5.9) for p_n, m/s².
    points : ndarray, shape (m, 3)
        Worst point of each near obstacle, m; row 0 is p_n.
    margins : ndarray, shape (m,)
        Their braking margins g_k, m.
    u_max, alpha : ndarray, shape (3,)
        Limits and disturbance bounds, m/s².
    alpha_max : float
        ``||α||``, m/s².
    rate : float
        κ, 1/s.
    hold_pn : bool
        Row 0 (p_n) held to ``ġ_n >= -κ g_n`` like the others while ``g_n >= 0``; False (or
        ``g_n < 0``): no worse than (5.9).
    wish : ndarray, shape (3,), optional
        What the objective aims at instead of ``u_n``, m/s²: ``U_n,max`` plus the slide's
        tangential wish (:func:`slide_wish`). The rows are the same; only the objective moves.
        None: ``u_n`` (the command without the slide).
    bounds : BoundRows, optional
        Rows of the map's bounds (:func:`bound_rows`), held to ``ḣ_j >= -κ h_j`` like the
        obstacles' rows; None: no bounds.

    Returns
    -------
    u : ndarray, shape (3,)
        Command within ``±u_max``, m/s²: ``u_n`` itself when it meets every condition (and no
        ``wish`` is given), ``wish`` itself when it lies in the box and meets them.
    how : {"thesis", "slide", "closest", "maxmin"}
        ``u_n`` unchanged (it meets every condition, or a margin is not finite: the box does
        not beat α along some direction, outside assumption 2); ``wish`` unchanged; the
        closest command to ``wish`` (or ``u_n``) that meets them; or, none meeting them all,
        the max-min of their slacks (closest to ``u_n`` among those: no slide).
    """
    b = bounds if bounds is not None else _NO_ROWS
    u, how = lk.shared_avoidance(
        _f(position), _f(velocity), _f(u_n), np.ascontiguousarray(points, dtype=np.float64),
        _f(margins), _f(u_max), _f(alpha), float(alpha_max), float(rate), bool(hold_pn),
        wish is not None, _f(wish) if wish is not None else _ZERO3, _f(b.c),
        np.ascontiguousarray(b.grad, dtype=np.float64), _f(b.margins),
    )  # fmt: skip
    if how == lk.HOW_THESIS:
        return u_n, "thesis"  # the command itself, unchanged
    if how == lk.HOW_SLIDE and wish is not None:
        return np.asarray(wish, dtype=np.float64), "slide"
    return u, lk.HOW_NAMES[how]


def slide_direction(
    normal: Array,
    position: Array,
    goal: Array,
    previous: Array | None = None,
    interior: Array | None = None,
    faces: Array | None = None,
) -> Array:
    """Unit direction of the slide along the surface at p_n (beyond the thesis).

    The slide runs in the surface's tangent plane at p_n, ``P = I - n nᵀ`` with ``n`` the
    outward surface normal there (on a flat face: the face's plane, wherever along it the
    velocity puts p_n). In order:

    1. the previous tick's direction, projected onto the plane, while it keeps at least
       :data:`SLIDE_KEEP` of its length: the side is chosen once per avoidance episode. (On a
       flat plate the goal's projection points back toward the goal's line as the robot
       slides off it; following it afresh every tick would stop the robot there.)
    2. the goal direction's projection ``P ĝ`` if ``||P ĝ|| >= SLIDE_PICK``: the side nearer
       the goal;
    3. head-on (``||P ĝ|| < SLIDE_PICK``), the tie-break: away from the obstacle's centre
       ``c``, ``P (p - c)``, if at least :data:`SLIDE_OFFSET` long (the nearer edge of a plate
       met off its centre; the robot's position, not p_n, which the search knows to 1 cm);
       else the horizontal direction to the left of the goal direction, ``P (e_z × ĝ)`` (the
       unicycle's "ties to the left"); else ``P e_x``, then ``P e_y``. Deterministic: the
       velocity, which carries the disturbance's noise, is not used.

    Near the map's bounds (``faces``, :func:`~navstack.robots.quad.laws_kernel.slide_faces`)
    each candidate is first projected onto the tangent directions that do not point out
    through a face the robot is within :data:`SLIDE_FACE` of (``t · n = 0``, ``t · f <= 0``);
    "into the box, away from those faces" joins the tie-breaks before the left turn, and the
    longest such projection of ``±e_x, ±e_y, ±e_z`` replaces ``P e_x``, ``P e_y``. The
    bound rows stop the robot at a face whatever the direction; a direction into it (a side
    kept from another obstacle, the goal's projection under a sphere) would leave the robot
    pressed into the corner of the face and the surface until the run ends.

    Parameters
    ----------
    normal : ndarray, shape (3,)
        Outward unit normal of the avoidance-region surface at p_n.
    position : ndarray, shape (3,)
        Robot position, m.
    goal : ndarray, shape (3,)
        The tracking reference's position, m.
    previous : ndarray, shape (3,), optional
        The slide direction of the previous tick of this avoidance episode.
    interior : ndarray, shape (3,), optional
        A point inside p_n's obstacle (its centre), m.
    faces : ndarray, shape (k, 3), optional
        Outward unit normals of the bounds' faces near the robot, k <= 3; None: no bounds.

    Returns
    -------
    ndarray, shape (3,)
        Unit vector normal to ``normal``.
    """
    rows = np.zeros((0, 3)) if faces is None else np.ascontiguousarray(faces, dtype=np.float64)
    if rows.ndim != 2 or rows.shape[1] != 3 or rows.shape[0] > 3 or not np.all(np.isfinite(rows)):
        raise ConfigError(
            f"faces must be at most 3 finite outward normals, shape (k, 3); got shape {rows.shape}"
        )
    return lk.slide_direction(
        _f(normal), _f(position), _f(goal), previous is not None,
        _f(previous) if previous is not None else _ZERO3, interior is not None,
        _f(interior) if interior is not None else _ZERO3, rows,
    )  # fmt: skip


def slide_wish(
    u_n: Array,
    direction: Array,
    normal: Array,
    position: Array,
    p_n: Array,
    velocity: Array,
    speed: float,
    gain: float,
) -> Array:
    """What the slide's objective aims at, m/s², shape (3,):
    ``β U_n,max + gain (speed t - v_T) - gain max(v · n, 0) n``.

    ``β = clip(v · e / SLIDE_BRAKE, 0, 1)``, ``e`` the unit vector from the robot to p_n:
    all of U_n,max (5.9) while the robot approaches p_n (``||v|| cos θ_n`` of (5.2) above
    :data:`SLIDE_BRAKE`), none once that approach has stopped ((5.9) would go on pushing the
    robot away, out of avoidance, and tracking would bring it back: the bounce in front of a
    wide obstacle). ``v_T = P v`` is the velocity's component in the surface's tangent plane
    (``P = I - n nᵀ``): the second term drives the speed along ``t`` to ``speed`` and damps
    the rest of the tangential velocity. The third damps a retreat from the surface (a
    robot drifting off the surface leaves avoidance half-way along a wide obstacle and
    tracking brings it back; at rest along ``n`` it is zero, so the wish never pulls toward
    the surface). This is only the objective: the barrier rows of
    :func:`shared_avoidance_command` decide how much of it the margins allow, and they are
    what keeps (5.2).

    Parameters
    ----------
    u_n : ndarray, shape (3,)
        U_n,max (5.9), m/s².
    direction : ndarray, shape (3,)
        The slide direction ``t`` (:func:`slide_direction`).
    normal : ndarray, shape (3,)
        Outward unit surface normal at p_n.
    position, p_n : ndarray, shape (3,)
        Robot position and worst point, m.
    velocity : ndarray, shape (3,)
        Robot velocity, m/s.
    speed : float
        Target speed along ``t``, m/s.
    gain : float
        1/s.
    """
    return lk.slide_wish(
        _f(u_n), _f(direction), _f(normal), _f(position), _f(p_n), _f(velocity), float(speed),
        float(gain),
    )  # fmt: skip


def lyapunov(error: Array) -> float:
    """V(ε) = ½ ||ε||² of (5.7) for ε = (ε_x, ε_y, ε_z, ε̇_x, ε̇_y, ε̇_z), shape (6,)."""
    return float(lk.lyapunov6(_f(error)))


def lyapunov_rate(error: Array, u: Array, ref_acceleration: Array, delta: Array) -> float:
    """V̇ of (5.8): ``Σ ε_i ε̇_i + ε̇_i (r̈_i - u_i + δ_i)``, m²/s."""
    e, de = error[:3], error[3:]
    return float(e @ de + de @ (ref_acceleration - u + delta))
