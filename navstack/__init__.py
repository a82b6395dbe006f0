"""navstack: global planning combined with a switching shared controller.

The package is split by role (see each subpackage's docstring for its contract):

- :mod:`navstack.world`: map files -> :class:`~navstack.world.World` (static geometry in FCL).
- :mod:`navstack.sensors`: range sensor; the only way a controller learns about obstacles.
- :mod:`navstack.robots`: robot models and their integrators.
- :mod:`navstack.control`: switch rule, tracking laws, safety guard, shared controller.
- :mod:`navstack.sim`: :func:`~navstack.sim.simulate`, exit statuses, results and metrics.
- :mod:`navstack.viz`: figures drawn from results only; nothing in the core imports it.
"""

__version__ = "0.1.0"
