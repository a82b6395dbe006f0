"""What the alternative layers share: the half-plane model of detections and tick diagnostics."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.unicycle.laws import lyapunov
from navstack.robots.unicycle.model import UnicycleState
from navstack.robots.unicycle.shared import ControlInfo, Mode
from navstack.robots.unicycle.vectors import Vec2, safe_vector, tracking_error
from navstack.sensors.range_sensor import Detection

#: k_y used for the recorded V(ε) of (2.17) (the thesis's Fig 3.1/3.2 value), so that the
#: ``lyapunov`` column means the same for every layer.
RECORD_KY = 0.4


def half_planes(
    p: Vec2, detections: Sequence[Detection]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Outward unit normals and closest points of the detected pieces.

    A convex piece lies in ``{x : n·(x - p_o) <= 0}`` with ``n = (p - p_o) / d_o``, so
    ``n·(x - p_o)`` is a lower bound on the distance from any point x to that piece.

    Parameters
    ----------
    p : (float, float)
        Robot position, m.
    detections : sequence of Detection
        The sensor's detections (pieces at distance 0 are skipped: no normal).

    Returns
    -------
    normals, points : ndarray, shape (m, 2)
        Unit normals and closest points p_o, m.
    """
    rows = [det for det in detections if det.distance > 0.0]
    if not rows:
        return np.zeros((0, 2)), np.zeros((0, 2))
    pts = np.array([(det.point[0], det.point[1]) for det in rows], dtype=float)
    diff = np.asarray(p, dtype=float) - pts
    norm = np.linalg.norm(diff, axis=1, keepdims=True)
    return np.asarray(diff / norm, dtype=np.float64), pts


def goal_info(
    state: UnicycleState,
    goal: Sequence[float],
    zeta: int,
    mode: Mode,
    v_nominal: float,
    obstacle_id: str | None,
) -> ControlInfo:
    """Diagnostics of a tick: ε (2.11) and V (2.17) toward the goal itself, target = goal."""
    p: Vec2 = (state.x, state.y)
    pg: Vec2 = (float(goal[0]), float(goal[1]))
    eps = tracking_error(state.theta, safe_vector(p, pg))
    return ControlInfo(
        zeta, mode, lyapunov(eps, RECORD_KY), eps, pg, 0.0, 0.0, v_nominal, obstacle_id
    )


def check_positive(kind: str, obj: object, names: Sequence[str]) -> None:
    """Raise ConfigError naming the first of ``names`` that is not a positive finite number."""
    for n in names:
        v = getattr(obj, n)
        if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
            raise ConfigError(f"{kind} {n} must be a positive number, got {v}")


def check_nonnegative(kind: str, obj: object, names: Sequence[str]) -> None:
    """Raise ConfigError naming the first of ``names`` that is not a finite number >= 0."""
    for n in names:
        v = getattr(obj, n)
        if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0):
            raise ConfigError(f"{kind} {n} must be a finite number >= 0, got {v}")
