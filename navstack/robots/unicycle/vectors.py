"""Tracking vectors and the switch geometry of thesis sections 2.2-2.4 (planar).

Every function works on plain floats and tuples and is a compiled kernel
(:func:`navstack.kernels.jit.kernel`): the shared controller's compiled tick calls them, and so
does Python.
"""

from __future__ import annotations

import math

from navstack.kernels.jit import kernel
from navstack.kernels.scalar import wrap_angle

Vec2 = tuple[float, float]
Mat2 = tuple[tuple[float, float], tuple[float, float]]


@kernel
def obstacle_vector(p: Vec2, p_o: Vec2) -> Vec2:
    """∇φ_o = p - p_o (2.2): from the obstacle's closest point to the robot, m."""
    return (p[0] - p_o[0], p[1] - p_o[1])


@kernel
def theta_o(theta: float, p: Vec2, p_o: Vec2) -> float:
    """θ_o = θ - atan2(y_o - y, x_o - x) (section 2.2), wrapped to (-π, π], rad."""
    return wrap_angle(theta - math.atan2(p_o[1] - p[1], p_o[0] - p[0]))


@kernel
def switch_literal(d_o: float, th_o: float, r: float) -> int:
    """ζ of (2.4) for one obstacle: 1 (unsafe) unless |θ_o| >= π/2 or d_o > r / sin|θ_o|."""
    a = abs(th_o)
    if a >= math.pi / 2:
        return 0
    return 0 if d_o * math.sin(a) > r else 1  # d_o > r/sin|θ_o|, without dividing by zero


@kernel
def heading_unsafe(p: Vec2, heading: float, p_o: Vec2, r: float, reach: float) -> bool:
    """Whether driving ``reach`` metres along ``heading`` comes within ``r`` of ``p_o``.

    This is (2.4) with the heading ray cut at ``reach``: for ``reach = inf`` it is exactly
    ζ = 1 of (2.4) (the ray passes within r of p_o, obstacle ahead). Cutting the ray at the
    distance to the goal keeps a goal that lies in front of a wall from counting as unsafe.

    Parameters
    ----------
    p : (float, float)
        Robot position, m.
    heading : float
        Direction of travel, rad.
    p_o : (float, float)
        Obstacle point, m.
    r : float
        Avoidance radius, m.
    reach : float
        Length of the ray, m.
    """
    dx, dy = p_o[0] - p[0], p_o[1] - p[1]
    c, s = math.cos(heading), math.sin(heading)
    along = dx * c + dy * s  # = d_o cos θ_o
    if along <= 0.0:  # |θ_o| >= π/2: obstacle behind or abeam
        return False
    if along <= reach:
        return abs(dx * s - dy * c) <= r  # d_o sin|θ_o| <= r
    ex, ey = dx - reach * c, dy - reach * s  # beyond the end of the ray: distance to its tip
    return ex * ex + ey * ey <= r * r


@kernel
def safe_vector(p: Vec2, p_g: Vec2) -> Vec2:
    """∇φ_s = p_g - p (2.5): from the robot to the goal, m."""
    return (p_g[0] - p[0], p_g[1] - p[1])


@kernel
def left_pseudo_inverse(g: Vec2) -> Vec2:
    """∇φ_o⁺ = ∇φ_oᵀ / d_o² (2.6, with the square the thesis's middle step drops), 1/m."""
    d2 = g[0] * g[0] + g[1] * g[1]
    return (g[0] / d2, g[1] / d2)


@kernel
def null_space_projection(g: Vec2) -> Mat2:
    """N_L = I - ∇φ_o ∇φ_o⁺ (2.7): projection onto the obstacle's tangent line."""
    pinv = left_pseudo_inverse(g)
    return (
        (1.0 - g[0] * pinv[0], -g[0] * pinv[1]),
        (-g[1] * pinv[0], 1.0 - g[1] * pinv[1]),
    )


@kernel
def project(n_l: Mat2, v: Vec2) -> Vec2:
    """∇φ_u = N_L ∇φ_s (2.8)."""
    return (n_l[0][0] * v[0] + n_l[0][1] * v[1], n_l[1][0] * v[0] + n_l[1][1] * v[1])


@kernel
def unified_vector(zeta: int, grad_u: Vec2, grad_s: Vec2) -> Vec2:
    """Δp = ζ ∇φ_u + (1 - ζ) ∇φ_s (2.9)."""
    return (zeta * grad_u[0] + (1 - zeta) * grad_s[0], zeta * grad_u[1] + (1 - zeta) * grad_s[1])


@kernel
def tracking_error(theta: float, dp: Vec2) -> tuple[float, float, float]:
    """ε = R(θ) [Δp; θ_d - θ] with θ_d = atan2(Δp_y, Δp_x) (2.10)-(2.11).

    ε_θ is wrapped to (-π, π]; for Δp = 0 the desired angle is the current heading.

    Returns
    -------
    (float, float, float)
        (ε_x m, ε_y m, ε_θ rad).
    """
    c, s = math.cos(theta), math.sin(theta)
    th_d = math.atan2(dp[1], dp[0]) if (dp[0] or dp[1]) else theta
    return (c * dp[0] + s * dp[1], -s * dp[0] + c * dp[1], wrap_angle(th_d - theta))
