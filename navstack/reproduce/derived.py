"""Metrics the thesis's figure texts talk about, computed from a run's recorded ticks.

The thesis's statements about a figure ("the angular velocity rapidly switches between
positive and negative", "almost always providing velocities at the cutoff value", "V ...
between switches", "closely track") become numbers here, so an experiment spec can state
them as claims. Pure functions of the result arrays; nothing here runs or writes anything.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

OMEGA_VISIBLE = 0.1
"""Smallest |ω| counted in a sign reversal, rad/s: a switch visible on the thesis's ω plots
(their axes span about ±1.6 rad/s)."""

CUTOFF_TOLERANCE = 1e-3
"""A forward command within this of the cut-off counts as at the cut-off, m/s."""

LYAPUNOV_TOLERANCE = 1e-9
"""A tick-to-tick rise of V up to this counts as not rising (round-off), m²."""

SETTLED_ERROR = 0.25
"""Tracking error below which a moving-target run has left its transient, m."""

MET_BAND = 0.5
"""An unplanned obstacle counts as met when the robot centre comes within ``r + MET_BAND`` of
its surface, m: within half a metre of its avoidance region."""


def omega_reversals_per_s(t: NDArray[np.float64], omega: NDArray[np.float64], dt: float) -> float:
    """Sign reversals of ω per second, counting only values with ``|ω| >= OMEGA_VISIBLE``.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Tick times, s.
    omega : ndarray, shape (n,)
        Angular velocity command, rad/s.
    dt : float
        Tick period, s.

    Returns
    -------
    float
        Reversals per second of the run (0 for an empty run).
    """
    if t.size == 0:
        return 0.0
    signs = np.sign(omega[np.abs(omega) >= OMEGA_VISIBLE])
    reversals = int(np.count_nonzero(np.diff(signs))) if signs.size > 1 else 0
    return reversals / (float(t[-1]) + dt)


def omega_rate_ratio(omega: NDArray[np.float64], zeta: NDArray[Any], dt: float) -> float:
    """How much faster ω changes in avoidance than in tracking.

    The 90th percentile of ``|ω[k+1] - ω[k]| / dt`` over tick pairs within avoidance
    (ζ = 1 at both ticks) divided by the same over tracking (ζ = 0 at both).

    Parameters
    ----------
    omega : ndarray, shape (n,)
        Angular velocity command, rad/s.
    zeta : ndarray, shape (n,)
        Switch signal per tick.
    dt : float
        Tick period, s.

    Returns
    -------
    float
        The ratio (NaN when either mode has no tick pair, inf when tracking's is 0).
    """
    if omega.size < 2:
        return math.nan
    rate = np.abs(np.diff(omega)) / dt
    avoid = rate[(zeta[1:] == 1) & (zeta[:-1] == 1)]
    track = rate[(zeta[1:] == 0) & (zeta[:-1] == 0)]
    if avoid.size == 0 or track.size == 0:
        return math.nan
    a, t = float(np.percentile(avoid, 90)), float(np.percentile(track, 90))
    return a / t if t > 0 else math.inf


def fraction_at(values: NDArray[np.float64], level: float) -> float:
    """Fraction of ticks with ``values >= level - CUTOFF_TOLERANCE`` (NaN for no ticks)."""
    if values.size == 0:
        return math.nan
    return float(np.mean(values >= level - CUTOFF_TOLERANCE))


def lyapunov_rises(
    lyapunov: NDArray[np.float64], zeta: NDArray[Any], goal_index: NDArray[Any], mode: int
) -> tuple[float, int]:
    """Largest tick-to-tick rise of V between switches in mode ``mode``, and how many rise.

    Only consecutive ticks with the same ζ (= ``mode``) and the same goal (waypoint index)
    count: a switch or a new waypoint may raise V by design.

    Parameters
    ----------
    lyapunov : ndarray, shape (n,)
        V per tick, m².
    zeta : ndarray, shape (n,)
        Switch signal per tick.
    goal_index : ndarray, shape (n,)
        Waypoint index per tick (-1 without a sequencer).
    mode : int
        0 (tracking) or 1 (avoidance).

    Returns
    -------
    (float, int)
        The largest rise (m², 0 when V never rises by more than ``LYAPUNOV_TOLERANCE``) and
        the number of ticks whose V rose by more than that.
    """
    if lyapunov.size < 2:
        return 0.0, 0
    same = (zeta[1:] == mode) & (zeta[:-1] == mode) & (goal_index[1:] == goal_index[:-1])
    rise = np.diff(lyapunov)[same]
    rise = rise[np.isfinite(rise)]
    if rise.size == 0:
        return 0.0, 0
    rising = rise > LYAPUNOV_TOLERANCE
    return (float(rise.max()) if rising.any() else 0.0), int(np.count_nonzero(rising))


def avoidance_rise_analysis(
    lyapunov: NDArray[np.float64],
    zeta: NDArray[Any],
    goal_index: NDArray[Any],
    error: NDArray[np.float64],
    velocity: NDArray[np.float64],
    p_n: NDArray[np.float64],
    dt: float,
) -> dict[str, float | int]:
    """Why and by how much the quad-rotor's V (5.7) rises between two avoidance ticks.

    In avoidance V is that of the unsafe mode's error ``ε = (p_n - p, ε_ν)``, ``ε_ν`` the
    velocity component along the obstacle normal (section 5.2). The proof of (5.10)-(5.11)
    takes ``ε_ν`` and ``U_n,max`` to point the same way and the reference ``p_n`` to move with
    the robot's tangential velocity. A rise is counted as *receding* when ``ε · ε_ν > 0`` at
    its first tick (the braking has reversed the normal velocity: the robot moves away from the
    obstacle and the premise fails) and as *closing* otherwise (the robot still approaches;
    the package's ``p_n`` is held or re-chosen rather than moved tangentially, so the robot's
    tangential step lengthens ``p_n - p``). A rise whose ``p_n`` stepped farther than the
    robot (``|Δp_n| > dt |v|``: the nearest point re-chosen, a new reference) is counted as
    *re-chosen* instead.

    Every rise is compared with the bound that expanding (5.7) over one tick gives:
    ``ΔV <= |ε| s + |ε_ν| |Δv| + (s² + |Δv|²) / 2`` with ``s = dt |v| + |Δp_n|``, i.e. V grows
    no faster than the robot's own motion and its reference's step allow
    (``|Δ(p_n - p)| <= s``, ``|Δε_ν| <= |Δv|``).

    Parameters
    ----------
    lyapunov : ndarray, shape (n,)
        V per tick, m².
    zeta, goal_index : ndarray, shape (n,)
        Switch signal and waypoint index per tick.
    error : ndarray, shape (n, 6)
        ε per tick: position part (m) then velocity part (m/s).
    velocity : ndarray, shape (n, 3)
        Robot velocity per tick, m/s.
    p_n : ndarray, shape (n, 3)
        The avoidance reference (nearest point on the avoidance region) per tick, m.
    dt : float
        Tick, s.

    Returns
    -------
    dict
        ``lyapunov_rising_ticks_avoidance_receding``, ``..._closing`` and ``..._rechosen``
        (counts),
        ``lyapunov_rise_max_avoidance_closing`` (m²), ``lyapunov_rise_bound_ratio_avoidance``
        (the largest rise over its bound, 0 when V never rises).
    """
    zero: dict[str, float | int] = {
        "lyapunov_rising_ticks_avoidance_receding": 0,
        "lyapunov_rising_ticks_avoidance_closing": 0,
        "lyapunov_rising_ticks_avoidance_rechosen": 0,
        "lyapunov_rise_max_avoidance_closing": 0.0,
        "lyapunov_rise_bound_ratio_avoidance": 0.0,
    }
    if lyapunov.size < 2:
        return zero
    same = (zeta[1:] == 1) & (zeta[:-1] == 1) & (goal_index[1:] == goal_index[:-1])
    rise = np.diff(lyapunov)
    k = np.nonzero(same & np.isfinite(rise) & (rise > LYAPUNOV_TOLERANCE))[0]
    if k.size == 0:
        return zero
    eps, eps_nu = error[k, :3], error[k, 3:]
    receding = np.einsum("ij,ij->i", eps, eps_nu) > 0.0
    speed = np.linalg.norm(velocity[k], axis=1)
    dv = np.linalg.norm(velocity[k + 1] - velocity[k], axis=1)
    dpn = np.linalg.norm(p_n[k + 1] - p_n[k], axis=1)
    step = dt * speed + dpn
    bound = (
        np.linalg.norm(eps, axis=1) * step
        + np.linalg.norm(eps_nu, axis=1) * dv
        + 0.5 * (step**2 + dv**2)
    )
    dpn_far = dpn > dt * speed
    closing = rise[k][~receding & ~dpn_far]
    ratio = np.where(bound > 0.0, rise[k] / np.maximum(bound, 1e-300), math.inf)
    return {
        "lyapunov_rising_ticks_avoidance_receding": int(np.count_nonzero(receding & ~dpn_far)),
        "lyapunov_rising_ticks_avoidance_closing": int(closing.size),
        "lyapunov_rising_ticks_avoidance_rechosen": int(np.count_nonzero(dpn_far)),
        "lyapunov_rise_max_avoidance_closing": float(closing.max()) if closing.size else 0.0,
        "lyapunov_rise_bound_ratio_avoidance": float(ratio.max()),
    }


def tracking_start(t: NDArray[np.float64], reference: NDArray[np.float64]) -> float:
    """When the moving target starts moving horizontally (the end of a take-off's climb), s.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Tick times, s.
    reference : ndarray, shape (n, 3)
        The target's position per tick, m.

    Returns
    -------
    float
        The time of the tick before the first horizontal step of the target (``t[0]`` when
        it moves from the first tick; NaN when it never moves horizontally).
    """
    if t.size < 2:
        return math.nan
    step = np.linalg.norm(np.diff(reference[:, :2], axis=0), axis=1)
    moved = np.flatnonzero(step > 1e-12)
    return float(t[moved[0]]) if moved.size else math.nan


def settled_rms(
    t: NDArray[np.float64], error: NDArray[np.float64], after: float = -math.inf
) -> tuple[float, float, float]:
    """RMS and largest tracking error after the transient, and when the transient ended.

    The transient ends at the first tick at or after ``after`` whose error is below
    ``SETTLED_ERROR``.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Tick times, s.
    error : ndarray, shape (n,)
        Distance from the body to the moving target, m.
    after : float
        Time before which the transient has not ended (e.g. a take-off's end), s.

    Returns
    -------
    (float, float, float)
        RMS (m) and maximum (m) of the error from that tick on, and its time (s); all NaN when
        the error never falls below ``SETTLED_ERROR``.
    """
    below = np.flatnonzero((error < SETTLED_ERROR) & (t >= after))
    if below.size == 0:
        return math.nan, math.nan, math.nan
    tail = error[below[0] :]
    return float(np.sqrt(np.mean(tail**2))), float(tail.max()), float(t[below[0]])


def obstacles_met(
    positions: NDArray[np.float64],
    centers: NDArray[np.float64],
    radii: NDArray[np.float64],
    r: float,
    band: float = MET_BAND,
) -> int:
    """How many static circles (spheres) the robot came within ``r + band`` of (surface to
    centre).

    Parameters
    ----------
    positions : ndarray, shape (n, >= d)
        Robot centre per tick, m (its first d coordinates are compared).
    centers : ndarray, shape (k, d)
        Circle (d = 2) or sphere (d = 3) centres, m.
    radii : ndarray, shape (k,)
        Circle radii, m.
    r : float
        Avoidance radius, m.
    band : float, optional
        Distance beyond ``r`` that still counts as met, m.

    Returns
    -------
    int
        The number of circles met (0 for no ticks or no circles).
    """
    if positions.size == 0 or centers.size == 0:
        return 0
    dim = centers.shape[1]
    d = np.linalg.norm(positions[:, None, :dim] - centers[None, :, :], axis=2) - radii[None, :]
    return int(np.count_nonzero(d.min(axis=0) <= r + band))


def derived_metrics(result: Any) -> dict[str, Any]:
    """The derived metrics a run's result supports (an empty dict for none).

    Parameters
    ----------
    result : object
        A unicycle ``SimResult`` (``command`` of shape (n, 2)), a ``QuadResult``
        (``position`` and ``reference``), or anything else (no metrics).

    Returns
    -------
    dict
        ``mean_speed`` (m/s), ``omega_reversals_per_s``, ``v_at_cutoff_fraction``,
        ``low_omega_fraction`` (ticks with ``|ω| < OMEGA_VISIBLE``), ``omega_rate_ratio``
        (unicycle);
        ``tracking_error_rms_settled``, ``tracking_error_max_settled`` (m), ``settled_at`` (s),
        ``tracking_starts_at`` (s, :func:`tracking_start`) and ``takeoff_error_max`` (m, the
        largest error before it; NaN without a take-off) (a quad following a moving target);
        ``lyapunov_rise_max_tracking``,
        ``lyapunov_rise_max_avoidance`` (m²) and ``lyapunov_rising_ticks_*`` (both robots);
        the quad-rotor's avoidance rises by cause and against their bound
        (:func:`avoidance_rise_analysis`).
    """
    out: dict[str, Any] = {}
    t = getattr(result, "t", None)
    if t is None or not isinstance(t, np.ndarray) or t.size == 0:
        return out
    command = getattr(result, "command", None)
    if isinstance(command, np.ndarray) and command.ndim == 2 and command.shape[1] == 2:
        from navstack.robots.unicycle.laws import SensorNoiseGains

        out["mean_speed"] = float(np.mean(command[:, 0]))
        out["omega_reversals_per_s"] = omega_reversals_per_s(t, command[:, 1], result.dt)
        out["v_at_cutoff_fraction"] = fraction_at(command[:, 0], SensorNoiseGains().v_max)
        out["low_omega_fraction"] = float(np.mean(np.abs(command[:, 1]) < OMEGA_VISIBLE))
        zeta = getattr(result, "zeta", np.zeros(t.size))
        out["omega_rate_ratio"] = omega_rate_ratio(command[:, 1], zeta, result.dt)
    if getattr(result, "moving", False):
        err = np.linalg.norm(result.position - result.reference, axis=1)
        start = tracking_start(t, result.reference)
        rms, worst, at = settled_rms(t, err, after=start)
        out["tracking_error_rms_settled"] = rms
        out["tracking_error_max_settled"] = worst
        out["settled_at"] = at
        out["tracking_starts_at"] = start
        climb = t < start
        out["takeoff_error_max"] = float(err[climb].max()) if climb.any() else math.nan
    lyap, zeta = getattr(result, "lyapunov", None), getattr(result, "zeta", None)
    goal_index = getattr(result, "goal_index", None)
    if isinstance(lyap, np.ndarray) and isinstance(zeta, np.ndarray):
        gi = goal_index if isinstance(goal_index, np.ndarray) else np.zeros_like(zeta)
        for mode, name in ((0, "tracking"), (1, "avoidance")):
            rise, n = lyapunov_rises(lyap, zeta, gi, mode)
            out[f"lyapunov_rise_max_{name}"] = rise
            out[f"lyapunov_rising_ticks_{name}"] = n
        error, velocity = getattr(result, "error", None), getattr(result, "velocity", None)
        p_n = getattr(result, "p_n", None)
        if (
            isinstance(error, np.ndarray)
            and error.ndim == 2
            and error.shape[1] == 6
            and isinstance(velocity, np.ndarray)
            and isinstance(p_n, np.ndarray)
        ):
            args = (lyap, zeta, gi, error, velocity, p_n, result.dt)
            out.update(avoidance_rise_analysis(*args))
    return out
