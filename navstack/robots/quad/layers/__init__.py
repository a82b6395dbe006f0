"""Alternative quad-rotor avoidance layers behind
:class:`~navstack.robots.quad.layer.QuadAvoidanceLayer`."""
