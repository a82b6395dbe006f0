"""World: map files in, obstacle geometry in FCL out.

Contract: :func:`load_map` turns a YAML map file into a validated :class:`MapSpec` (or raises a
one-line :class:`~navstack.errors.MapError`); :meth:`World.from_map` holds its obstacles in an
FCL broad-phase manager and answers clearance, validity and segment queries in world
coordinates. A planner gets ``World.from_map(spec)`` (static obstacles only); the simulated
robot and its sensor live in ``World.from_map(spec, include_unplanned=True)``.
"""

from navstack.world.fcl_world import Clearance, World, signed_distance
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere
from navstack.world.spec import MapSpec

__all__ = [
    "Box",
    "Circle",
    "Clearance",
    "MapSpec",
    "Obstacle",
    "Polygon",
    "Sphere",
    "World",
    "signed_distance",
]
