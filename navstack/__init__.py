"""navstack: global planning combined with a switching shared controller.

The package is split by role (see each subpackage's docstring for its contract):

- :mod:`navstack.world`: map files -> :class:`~navstack.world.World` (static geometry in FCL).
- :mod:`navstack.sensors`: range sensor; the only way a controller learns about obstacles.
- :mod:`navstack.robots`: one package per robot (model, controller, laws, layers, faults, run
  spec, assumptions, result, figures) behind the :data:`~navstack.robots.ROBOTS` registry.
- :mod:`navstack.control`: control pieces every robot shares (the saturation function).
- :mod:`navstack.sim`: the one closed loop (:class:`~navstack.sim.loop.Simulation`),
  exit statuses, metrics.
- :mod:`navstack.viz`: figures drawn from results only; nothing in the core imports it.
"""

__version__ = "0.1.0"
