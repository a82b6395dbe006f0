"""Alternative unicycle avoidance layers behind the shared controller's interface.

Contract: every layer here implements :class:`~navstack.robots.unicycle.layer.AvoidanceLayer`
exactly
as :class:`~navstack.robots.unicycle.shared.SharedController` does. It has a frozen ``config`` whose
``radius`` is the avoidance radius r (m); ``initial_memory()`` gives an immutable memory;
``step(state, goal, detections, dt, memory)`` returns ``(command, memory, info)`` from the
goal and the range sensor's detections only (it never reads the world). ``info`` is a
:class:`~navstack.robots.unicycle.shared.ControlInfo` whose ``zeta`` is 1 on the ticks the layer
intervened (changed the command it would have sent with no obstacle in sight) and whose
``mode`` is ``"tracking"`` (no intervention), ``"avoidance"`` (intervened) or ``"blocked"``
(the layer's defined fallback: no admissible command was found).

- :mod:`~navstack.robots.unicycle.layers.apf`: artificial potential field (Khatib 1986);
- :mod:`~navstack.robots.unicycle.layers.dwa`: dynamic window approach (Fox, Burgard and
  Thrun 1997);
- :mod:`~navstack.robots.unicycle.layers.cbf`: control-barrier-function safety filter (CBF-QP)
  on the thesis's tracking law.

Each detected convex piece is modelled by the half-plane beyond the tangent line at its
detected closest point (:func:`~navstack.robots.unicycle.layers.geometry.half_planes`): a convex
piece lies inside that half-plane, so the distance to the half-plane is a lower bound on the
distance to the piece. The names under which the layers are selected (``RunSpec.layer``) live
in :data:`navstack.robots.unicycle.scenario.LAYERS`.
"""

from navstack.robots.unicycle.layers.apf import APFConfig, PotentialFieldLayer
from navstack.robots.unicycle.layers.cbf import CBFConfig, CBFLayer, FilterResult, cbf_filter
from navstack.robots.unicycle.layers.dwa import DWAConfig, DynamicWindowLayer

__all__ = [
    "APFConfig",
    "CBFConfig",
    "CBFLayer",
    "DWAConfig",
    "DynamicWindowLayer",
    "FilterResult",
    "PotentialFieldLayer",
    "cbf_filter",
]
