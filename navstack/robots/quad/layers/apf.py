"""An artificial potential field (Khatib 1986) for the quad-rotor's double integrator.

The command is the force of the potential field plus damping, as an acceleration:

    u = sat( ε + r̈ + (1 + α) ε̇ + Σ_i F_i )

where ``ε = p_g - p`` (its norm capped at ``attraction_cap``: a conic well far from the goal),
the first three terms are the chapter-5 tracking law (5.14) (the attractive well and its
damping, so that with nothing sensed the layer *is* the tracking law) and ``F_i`` is the
repulsion of each sensed avoidance region i within the influence distance ρ_0 of its surface:

    F_i = η (1/ρ_i - 1/ρ_0) / ρ_i² n_i,     ρ_i < ρ_0

(ρ_i the distance from the robot to region i, n_i the unit normal there pointing at the robot;
:func:`~navstack.robots.quad.layers.common.pieces`). On or inside a region the
repulsion is the box's full acceleration along n_i. ``sat`` clips each axis to ±u_i,max; the
velocity cut-off of section 6.1 follows, as in the shared controller.

Known properties, kept as they are (measured in ``tests/robots/quad/test_quad_layers.py``): the
field has no notion of braking distance, so a fast approach can run into the region (the repulsion
is bounded by u_max); and where attraction and repulsion balance (a goal straight behind a wall or
sphere) the robot comes to rest short of it, a local minimum. The quad loop has no stall rule: such
a run hovers there until its time limit (status ``timeout``), never loops forever.

The layer intervenes (ζ = 1) on the ticks where some repulsion acts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navstack.robots.quad.laws import Reference, ReferenceSource, tracking_command
from navstack.robots.quad.layers.cbf import QuadLayerMemory
from navstack.robots.quad.layers.common import (
    Piece,
    check_positive,
    layer_info,
    pieces,
    velocity_cutoff,
)
from navstack.robots.quad.sensing import Candidate
from navstack.robots.quad.shared import QuadControlInfo
from navstack.robots.quad.translational import TranslationalConfig, TranslationalModel

Array = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class QuadAPFConfig:
    """Settings of the quad-rotor potential field.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m.
    model : TranslationalConfig
        Limits u_max, v_max and disturbance bounds α.
    gain : float
        η, m³/s²: repulsion strength.
    influence : float
        ρ_0, m: repulsion acts within this distance of a region's surface.
    attraction_cap : float
        Largest ``||ε||`` the attraction uses, m.
    """

    radius: float
    model: TranslationalConfig
    gain: float = 0.5
    influence: float = 1.0
    attraction_cap: float = 2.0

    def __post_init__(self) -> None:
        check_positive("quad apf", self, ("radius", "gain", "influence", "attraction_cap"))


def repulsion(found: Sequence[Piece], config: QuadAPFConfig) -> tuple[Array, bool]:
    """Sum of the repulsions (m/s², shape (3,)) and whether any acts."""
    total = np.zeros(3)
    active = False
    u_max = np.asarray(config.model.u_max, dtype=float)
    rho0 = config.influence
    for pc in found:
        rho = pc.distance
        if rho >= rho0:
            continue
        active = True
        if rho <= 1e-6:  # on or inside: the box's full acceleration along the normal
            total += pc.normal * float(np.max(u_max))
            continue
        total += config.gain * (1.0 / rho - 1.0 / rho0) / (rho * rho) * pc.normal
    return total, active


def field_command(
    position: Array, velocity: Array, ref: Reference, found: Sequence[Piece], config: QuadAPFConfig
) -> tuple[Array, Array, bool]:
    """(command before the cut-off, the tracking law's command, whether repulsion acts)."""
    alpha = np.asarray(config.model.alpha, dtype=float)
    u_max = np.asarray(config.model.u_max, dtype=float)
    eps = ref.position - position
    norm = float(np.linalg.norm(eps))
    if norm > config.attraction_cap:
        eps = eps * (config.attraction_cap / norm)
    u_track = tracking_command(position, velocity, ref, alpha, u_max)
    push, active = repulsion(found, config)
    raw = eps + ref.acceleration + (1.0 + alpha) * (ref.velocity - velocity) + push
    return np.clip(raw, -u_max, u_max), u_track, active


class QuadPotentialFieldLayer:
    """The potential field as a quad-rotor avoidance layer (module docstring).

    Parameters
    ----------
    config : QuadAPFConfig
        Radius, limits, gains.
    """

    def __init__(self, config: QuadAPFConfig) -> None:
        self.config = config
        self.model = TranslationalModel(config.model)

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
        """A ball round the robot reaching ρ_0 beyond every region (plus 5 cm and one tick of
        the fastest obstacle's motion)."""
        reach = self.config.radius + self.config.influence + 0.05 + obstacle_speed * dt
        return np.asarray(position, dtype=float), reach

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
        """One tick: the field's command (after the velocity cut-off)."""
        ref = reference(t)
        found = pieces(position, candidates)
        u, u_track, active = field_command(position, velocity, ref, found, self.config)
        u = velocity_cutoff(u, velocity, dt, self.config.model)
        worst = min(found, key=lambda pc: pc.distance, default=None)
        info = layer_info(
            zeta=int(active),
            worst=worst,
            u_tracking=u_track,
            ref=ref,
            position=position,
            velocity=velocity,
            candidates=len(candidates),
        )
        return u, QuadLayerMemory(int(active)), info
