"""The dynamic window approach (Fox, Burgard and Thrun 1997) for the unicycle.

Every ``interval`` seconds (the paper's 0.25 s), from the command held so far (ν_0, ω_0):

1. **Dynamic window.** ``ν ∈ [ν_0 - a_v Δ, ν_0 + a_v Δ] ∩ [0, v_max]`` and
   ``ω ∈ [ω_0 - a_ω Δ, ω_0 + a_ω Δ] ∩ [-ω_max, ω_max]`` with Δ = ``interval``: the
   velocities reachable within one interval under the acceleration limits, sampled on a
   ``v_samples × omega_samples`` grid (window edges included). The chosen command is held for
   the interval (the simulated unicycle is kinematic: the velocity steps, its average
   acceleration over the interval stays within the limits). On the ticks in between, the held
   arc is checked against the new detections; if it is no longer admissible the layer decides
   again at once. (A window of one 10 ms tick, tried first, makes the search a tiny local step
   in velocity space: heading straight at the Fig 3.1 rock, no turn within ±a_ω dt ever pays
   for its heading loss, and the robot brakes to a stop in front of the rock.)
2. **Rollout.** Each sample (ν, ω) is held over ``horizon`` seconds: a circular arc sampled
   at ``steps`` points. By default (``obstacle_model="half_plane"``) each detected piece is
   the half-plane beyond the tangent line at its detected closest point p_o: a convex piece
   lies inside it, so the half-plane distance is a lower bound on the true distance and an
   arc that keeps it is clear of the real piece. The arc *hits* a piece where that distance
   falls below r (or below the current distance, when the robot already is within r: it may
   not go deeper). ``obstacle_model="point"`` is the paper's model, whose obstacles are the
   sensor's points: here each piece's one closest point, so an arc can pass beside that point
   and still cut the piece (measured: with α = 0.2 it enters the avoidance region by 9 cm on
   the obstacle field).
   ``dist(ν, ω)`` is the arc length to the last sample point before the first hit; arcs that
   hit nothing get ``dist_cap``.
3. **Admissible velocities.** ``ν Δ + ν²/(2 a_v) <= dist(ν, ω)``: driving the interval and
   then braking at ``a_v`` along the same arc (the curvature ω/ν is kept while braking) stops
   the robot before the hit (the paper's ``ν <= sqrt(2 dist a_v)`` plus the interval driven
   before braking starts). The
   paper's second condition, on ω, is not used: braking along the arc needs no extra turn.
   Added (not in the paper, whose robot stopped at goals by a higher rule):
   ``ν <= sqrt(2 |p_g - p| a_v)``, so the robot can stop at the goal rather than circle it.
4. **Objective.** ``G = α heading + β dist + γ velocity``, each term normalised to [0, 1] by
   fixed ranges: ``heading = 1 - |angle to the goal|/π`` at the pose reached after one
   interval at (ν, ω) and braking to a stop along the arc, ``dist / dist_cap`` (clipped to
   1), ``ν / v_max``. The admissible sample with the largest G is commanded.

   **Weights.** Default α = β = γ = 0.2 (equal weights). The paper's own values could not be
   checked: the copies of Fox, Burgard and Thrun (1997) searched for this (the paper's abstract and
   introduction, secondary summaries of ``G = σ(α heading + β dist + γ vel)``) name the three terms
   (progress toward the goal, forward velocity, distance to the next obstacle on the trajectory) but
   not the weights of its experiments; the values α = 2, β = γ = 0.2 used here before were recalled,
   not verified, and are kept only as a tested setting. They are not a sound default for these maps
   whatever their source: with α = 2 the robot stops in front of an obstacle that sits on its line
   to the goal and stays there (standing still facing the goal scores α + β; no arc round the
   obstacle wins back the heading it gives up), measured on all three project maps
   (``tests/robots/unicycle/test_layer_maps.py``). With equal weights the same layer reaches every
   goal. (The summaries smooth G with σ; not done here.)

If no sample is admissible (a new piece appears close ahead, or the disturbance pushed the
robot) the layer brakes as hard as the limit allows along the current arc:
``ν = max(0, ν_0 - a_v dt)`` this tick, the curvature kept, mode ``"blocked"``, and decides
again next tick.

The layer intervenes (ζ = 1) when the commanded sample differs from the one the same
objective picks with no obstacle in sight (every sample admissible, every ``dist`` at cap).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.unicycle.layers.geometry import (
    check_nonnegative,
    check_positive,
    goal_info,
    half_planes,
)
from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared import ControlInfo, Mode
from navstack.sensors.range_sensor import Detection

F64 = NDArray[np.float64]
ObstacleModel = Literal["half_plane", "point"]


@dataclass(frozen=True, kw_only=True)
class DWAConfig:
    """Settings of the dynamic window layer.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m.
    v_max : float
        Largest forward speed searched, m/s (ν >= 0: the paper's robot drives forward only).
    omega_max : float
        Largest turn rate searched, rad/s.
    accel : float
        Translational acceleration and braking limit a_v, m/s².
    omega_accel : float
        Rotational acceleration limit a_ω, rad/s².
    interval : float
        Δ, s: time between decisions, and the window's reach (the paper's 0.25 s).
    horizon : float
        Length of the rolled-out arcs, s.
    steps : int
        Sample points per arc.
    v_samples, omega_samples : int
        Grid of the dynamic window (>= 2 each).
    heading_weight, clearance_weight, velocity_weight : float
        α, β, γ of the objective (default 0.2 each; see the module docstring).
    dist_cap : float
        ``dist`` of an arc that hits nothing within the horizon, and the normaliser of the
        clearance term, m.
    obstacle_model : {"half_plane", "point"}
        What a detection stands for in the rollout: ``"half_plane"`` (default: the half-plane
        beyond the tangent line at the detected closest point, a sound bound for a convex
        piece) or ``"point"`` (the paper's model: obstacles are the sensed points, here each
        piece's detected closest point; see the module docstring).
    """

    radius: float
    v_max: float = 0.8
    omega_max: float = math.pi / 2
    accel: float = 0.5
    omega_accel: float = math.pi / 2
    interval: float = 0.25
    horizon: float = 2.0
    steps: int = 20
    v_samples: int = 7
    omega_samples: int = 15
    heading_weight: float = 0.2
    clearance_weight: float = 0.2
    velocity_weight: float = 0.2
    dist_cap: float = 2.0
    obstacle_model: ObstacleModel = "half_plane"

    def __post_init__(self) -> None:
        if self.obstacle_model not in ("half_plane", "point"):
            raise ConfigError(
                f"dwa obstacle_model must be 'half_plane' or 'point', got {self.obstacle_model!r}"
            )
        check_positive(
            "dwa",
            self,
            (
                "radius",
                "v_max",
                "omega_max",
                "accel",
                "omega_accel",
                "interval",
                "horizon",
                "dist_cap",
            ),
        )
        check_nonnegative("dwa", self, ("heading_weight", "clearance_weight", "velocity_weight"))
        for n in ("steps", "v_samples", "omega_samples"):
            v = getattr(self, n)
            if not (isinstance(v, int) and v >= 2):
                raise ConfigError(f"dwa {n} must be an integer >= 2, got {v!r}")


class DWAMemory(NamedTuple):
    """What the layer carries between ticks.

    Attributes
    ----------
    v, omega : float
        The command held, m/s and rad/s: the centre of the next dynamic window.
    hold : float
        Time left before the next decision, s.
    zeta : int
        Whether the last decision intervened.
    """

    v: float = 0.0
    omega: float = 0.0
    hold: float = 0.0
    zeta: int = 0


def arc_points(state: UnicycleState, v: F64, w: F64, t: F64) -> F64:
    """Positions along constant-(ν, ω) arcs from ``state``.

    Parameters
    ----------
    state : UnicycleState
        Start pose.
    v, w : ndarray, shape (n,)
        Forward speeds (m/s) and turn rates (rad/s).
    t : ndarray, shape (k,)
        Times, s.

    Returns
    -------
    ndarray, shape (n, k, 2)
        Positions, m.
    """
    phi = w[:, None] * t[None, :]
    small = np.abs(phi) < 1e-6
    safe = np.where(small, 1.0, phi)
    s = np.where(small, 1.0 - phi * phi / 6.0, np.sin(safe) / safe)
    c1 = np.where(small, phi / 2.0, (1.0 - np.cos(safe)) / safe)
    length = v[:, None] * t[None, :]
    bx, by = length * s, length * c1
    ct, st = math.cos(state.theta), math.sin(state.theta)
    out = np.empty((*phi.shape, 2))
    out[..., 0] = state.x + ct * bx - st * by
    out[..., 1] = state.y + st * bx + ct * by
    return out


class DWAEvaluation(NamedTuple):
    """The window of one tick, scored (all arrays of shape (n,), one entry per sample)."""

    v: F64
    omega: F64
    dist: F64
    admissible: NDArray[np.bool_]
    score: F64
    free_score: F64


class DynamicWindowLayer:
    """Dynamic window approach avoidance layer (see the module docstring).

    Parameters
    ----------
    config : DWAConfig
        Radius, limits, window and weights.
    """

    def __init__(self, config: DWAConfig) -> None:
        self.config = config
        k = np.arange(1, config.steps + 1, dtype=float)
        self._t = k * (config.horizon / config.steps)

    def initial_memory(self) -> DWAMemory:
        """At rest."""
        return DWAMemory()

    def window(self, memory: DWAMemory) -> tuple[F64, F64]:
        """The sampled dynamic window around the held command: (ν, ω), shape (n,) each."""
        cfg = self.config
        dv, dw = cfg.accel * cfg.interval, cfg.omega_accel * cfg.interval
        v_lo = max(0.0, memory.v - dv)
        v_hi = min(cfg.v_max, memory.v + dv)
        w_lo = max(-cfg.omega_max, memory.omega - dw)
        w_hi = min(cfg.omega_max, memory.omega + dw)
        vs = np.linspace(v_lo, max(v_lo, v_hi), cfg.v_samples)
        ws = np.linspace(w_lo, max(w_lo, w_hi), cfg.omega_samples)
        vv, ww = np.meshgrid(vs, ws, indexing="ij")
        return vv.ravel(), ww.ravel()

    def evaluate(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        v: F64,
        w: F64,
    ) -> DWAEvaluation:
        """Roll out and score samples (ν, ω), shape (n,) each (steps 2-4 of the module
        docstring)."""
        cfg = self.config
        delta = cfg.interval
        p = (state.x, state.y)
        normals, pts = half_planes(p, detections)
        # a piece farther than the longest arc plus r cannot be hit: leave it out
        near = np.linalg.norm(pts - np.asarray(p), axis=1) <= (
            float(v.max(initial=0.0)) * cfg.horizon + cfg.radius
        )
        normals, pts = normals[near], pts[near]
        dist = np.full(v.shape, cfg.dist_cap)
        admissible = np.ones(v.shape, dtype=bool)
        if normals.shape[0]:
            xy = arc_points(state, v, w, self._t)  # (n, k, 2)
            d_now = np.linalg.norm(np.asarray(p)[None, :] - pts, axis=1)
            thr = np.minimum(cfg.radius, d_now - 1e-9)
            if cfg.obstacle_model == "half_plane":  # distance of every arc point, (n, k, m)
                c = np.einsum("nkd,md->nkm", xy, normals) - np.einsum("md,md->m", pts, normals)
                hit = (c < thr).any(axis=2)  # (n, k)
            else:  # squared distances of every arc point to every point, (n, k, m)
                dx = xy[:, :, None, 0] - pts[None, None, :, 0]
                dy = xy[:, :, None, 1] - pts[None, None, :, 1]
                hit = (dx * dx + dy * dy < np.maximum(thr, 0.0) ** 2).any(axis=2)
            any_hit = hit.any(axis=1)
            first = np.argmax(hit, axis=1)  # index of the first hit point
            # arc length up to the last free point before the hit (t = 0 for the first)
            t_free = np.where(first > 0, self._t[np.maximum(first - 1, 0)], 0.0)
            dist = np.where(any_hit, np.minimum(v * t_free, cfg.dist_cap), cfg.dist_cap)
            stop = v * delta + v * v / (2.0 * cfg.accel)
            admissible = ~any_hit | (stop <= dist)
        g = (float(goal[0]), float(goal[1]))
        d_goal = math.hypot(g[0] - p[0], g[1] - p[1])
        goal_ok = v * v <= 2.0 * cfg.accel * d_goal + 1e-12
        # heading at the pose after one interval and braking to rest along the arc
        tp = delta + v / (2.0 * cfg.accel)
        phi = w * tp
        small = np.abs(phi) < 1e-6
        safe = np.where(small, 1.0, phi)
        s = np.where(small, 1.0 - phi * phi / 6.0, np.sin(safe) / safe)
        c1 = np.where(small, phi / 2.0, (1.0 - np.cos(safe)) / safe)
        ct, st = math.cos(state.theta), math.sin(state.theta)
        bx, by = v * tp * s, v * tp * c1
        px = state.x + ct * bx - st * by
        py = state.y + st * bx + ct * by
        th = state.theta + phi
        err = np.abs(np.angle(np.exp(1j * (np.arctan2(g[1] - py, g[0] - px) - th))))
        heading = 1.0 - err / math.pi
        vel = v / cfg.v_max
        base = cfg.heading_weight * heading + cfg.velocity_weight * vel
        score = base + cfg.clearance_weight * np.minimum(dist / cfg.dist_cap, 1.0)
        ok = admissible & goal_ok
        score = np.where(ok, score, -np.inf)
        free_score = np.where(goal_ok, base + cfg.clearance_weight, -np.inf)
        return DWAEvaluation(v, w, dist, ok, score, free_score)

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: DWAMemory,
    ) -> tuple[UnicycleCommand, DWAMemory, ControlInfo]:
        """One tick: the admissible sample of the dynamic window with the best objective.

        Parameters
        ----------
        state : UnicycleState
            Pose (m, m, rad).
        goal : sequence of float, shape (2,)
            Goal, m.
        detections : sequence of Detection
            The sensor's detections.
        dt : float
            Control period, s (the window's time interval).
        memory : DWAMemory
            The previous command.

        Returns
        -------
        command, memory, info
            See :class:`~navstack.robots.unicycle.layer.AvoidanceLayer`.
        """
        cfg = self.config
        top = detections[0].obstacle_id if detections else None
        if memory.hold > 1e-9:  # between decisions: keep the arc while it stays admissible
            held = self.evaluate(
                state, goal, detections, np.array([memory.v]), np.array([memory.omega])
            )
            if bool(held.admissible[0]):
                mode: Mode = "avoidance" if memory.zeta else "tracking"
                info = goal_info(state, goal, memory.zeta, mode, memory.v, top)
                cmd = UnicycleCommand(memory.v, memory.omega)
                return cmd, memory._replace(hold=memory.hold - dt), info
        v_s, w_s = self.window(memory)
        ev = self.evaluate(state, goal, detections, v_s, w_s)
        if not ev.admissible.any():
            v = max(0.0, memory.v - cfg.accel * dt)
            if memory.v > 0.0:
                w = memory.omega * v / memory.v
            else:
                turn = cfg.omega_accel * dt
                w = memory.omega - min(max(memory.omega, -turn), turn)
            info = goal_info(state, goal, 1, "blocked", v, top)
            return UnicycleCommand(v, w), DWAMemory(v, w, 0.0, 1), info
        best = int(np.argmax(ev.score))
        free = int(np.argmax(ev.free_score))
        v, w = float(ev.v[best]), float(ev.omega[best])
        zeta = int(best != free)
        info = goal_info(state, goal, zeta, "avoidance" if zeta else "tracking", v, top)
        return UnicycleCommand(v, w), DWAMemory(v, w, cfg.interval - dt, zeta), info
