"""Artificial potential field (Khatib 1986) turned into a unicycle command.

The field is a velocity field, m/s, at the robot's centre p:

- attraction toward the goal p_g, quadratic near the goal and conic far from it:
  ``F_att = k_att (p_g - p)``, its length capped at ``attract_cap`` (beyond
  ``attract_cap / k_att`` metres the well is a cone, so far goals do not swamp the repulsion);
- repulsion from every detected piece with ``ρ = d_o - r < ρ_0`` (Khatib's FIRAS function,
  measured from the *avoidance region* rather than the surface, so the repulsion is unbounded
  at the region's edge): ``F_rep = η (1/ρ - 1/ρ_0) / ρ² · n``, ``n = (p - p_o)/d_o``, the
  negative gradient of ``U_rep = ½ η (1/ρ - 1/ρ_0)²``. Inside the region ρ is floored at
  ``rho_floor``.

The unicycle cannot follow F directly; it turns toward it and drives only while facing it:
``e = wrap(atan2 F - θ)``, ``ω = clip(k_heading e, ±omega_limit)``,
``ν = min(|F|, v_limit) max(cos e, 0)``. Where ``|F|`` vanishes (the known local minimum:
the goal behind a wall or a concave obstacle, attraction and repulsion cancelling) the
command is (0, 0); the robot sits still and the simulation ends the run as ``STALLED`` at the
end of its stall window. Nothing here tries to escape the minimum: that is the method.

The layer intervenes (ζ = 1) on the ticks where some detection lies within the influence
distance, i.e. the repulsion is not zero.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from navstack.kernels.scalar import wrap_angle
from navstack.robots.unicycle.layers.geometry import check_positive, goal_info, half_planes
from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared import ControlInfo
from navstack.sensors.range_sensor import Detection


@dataclass(frozen=True, kw_only=True)
class APFConfig:
    """Settings of the potential-field layer.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m.
    k_att : float
        Attractive gain, 1/s: the attraction is ``k_att`` m/s per metre to the goal.
    attract_cap : float
        Largest attraction, m/s (the conic part of the well).
    eta : float
        Repulsive gain η, m⁴/s (so that ``η (1/ρ - 1/ρ_0)/ρ²`` is a velocity).
    influence : float
        Influence distance ρ_0, m, measured from the edge of the avoidance region. With
        ρ_0 = 1 m the robot stalls in the Bug Trap's 1 m corridor between the bottom wall and
        the unplanned rock, where the two repulsions and the attraction balance (measured);
        0.5 m gets through it.
    rho_floor : float
        Smallest ρ used, m (inside the region ρ would be <= 0).
    k_heading : float
        Heading gain, 1/s: ``ω = k_heading · e``.
    v_limit, omega_limit : float
        The robot's limits, m/s and rad/s.
    """

    radius: float
    k_att: float = 0.5
    attract_cap: float = 0.8
    eta: float = 0.02
    influence: float = 0.5
    rho_floor: float = 0.01
    k_heading: float = 2.0
    v_limit: float = 1.5
    omega_limit: float = math.pi

    def __post_init__(self) -> None:
        check_positive(
            "apf",
            self,
            (
                "radius",
                "k_att",
                "attract_cap",
                "eta",
                "influence",
                "rho_floor",
                "k_heading",
                "v_limit",
                "omega_limit",
            ),
        )


class PotentialFieldLayer:
    """Artificial potential field avoidance layer (see the module docstring).

    Parameters
    ----------
    config : APFConfig
        Radius, gains and limits.
    """

    def __init__(self, config: APFConfig) -> None:
        self.config = config

    def initial_memory(self) -> tuple[()]:
        """The layer keeps no memory."""
        return ()

    def force(
        self, p: tuple[float, float], goal: Sequence[float], detections: Sequence[Detection]
    ) -> tuple[tuple[float, float], tuple[float, float], str | None]:
        """The field at ``p``: (total F, repulsive part, id of the largest repeller), m/s."""
        cfg = self.config
        gx, gy = float(goal[0]) - p[0], float(goal[1]) - p[1]
        dist = math.hypot(gx, gy)
        scale = cfg.k_att if cfg.k_att * dist <= cfg.attract_cap else cfg.attract_cap / dist
        fx, fy = scale * gx, scale * gy
        normals, _pts = half_planes(p, detections)
        if normals.shape[0] == 0:
            return (fx, fy), (0.0, 0.0), None
        d = np.array([det.distance for det in detections if det.distance > 0.0])
        rho = np.maximum(d - cfg.radius, cfg.rho_floor)
        mag = np.where(
            rho < cfg.influence, cfg.eta * (1.0 / rho - 1.0 / cfg.influence) / rho**2, 0.0
        )
        rep = (mag[:, None] * normals).sum(axis=0)
        ids = [det.obstacle_id for det in detections if det.distance > 0.0]
        top = ids[int(np.argmax(mag))] if float(mag.max()) > 0.0 else None
        rx, ry = float(rep[0]), float(rep[1])
        return (fx + rx, fy + ry), (rx, ry), top

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: tuple[()],
    ) -> tuple[UnicycleCommand, tuple[()], ControlInfo]:
        """One tick: the field at the robot, turned into (ν, ω).

        Parameters
        ----------
        state : UnicycleState
            Pose (m, m, rad).
        goal : sequence of float, shape (2,)
            Goal, m.
        detections : sequence of Detection
            The sensor's detections.
        dt : float
            Control period, s (unused: the field is static).
        memory : tuple
            Unused.

        Returns
        -------
        command, memory, info
            See :class:`~navstack.robots.unicycle.layer.AvoidanceLayer`.
        """
        cfg = self.config
        (fx, fy), (rx, ry), top = self.force((state.x, state.y), goal, detections)
        zeta = int(rx != 0.0 or ry != 0.0)
        f = math.hypot(fx, fy)
        if f < 1e-12:  # the local minimum: nowhere to go
            v, w = 0.0, 0.0
        else:
            e = wrap_angle(math.atan2(fy, fx) - state.theta)
            w = min(max(cfg.k_heading * e, -cfg.omega_limit), cfg.omega_limit)
            v = min(f, cfg.v_limit) * max(math.cos(e), 0.0)
        info = goal_info(state, goal, zeta, "avoidance" if zeta else "tracking", v, top)
        return UnicycleCommand(v, w), memory, info
