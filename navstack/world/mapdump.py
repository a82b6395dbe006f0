"""The map-file form of a 2-D :class:`~navstack.world.MapSpec` (the inverse of
:func:`~navstack.world.mapfile.parse_map` for static maps): a JSON/YAML-ready mapping."""

from __future__ import annotations

import math
from typing import Any

from navstack.errors import MapError
from navstack.world.shapes import Box, Circle, Obstacle, Polygon
from navstack.world.spec import MapSpec


def _obstacle(ob: Obstacle, source: str) -> dict[str, Any]:
    if isinstance(ob, Circle):
        return {"id": ob.id, "type": "circle", "center": list(ob.center), "radius": ob.radius}
    if isinstance(ob, Box):
        return {
            "id": ob.id,
            "type": "box",
            "center": list(ob.center),
            "size": list(ob.size),
            "yaw_deg": math.degrees(ob.yaw),
        }
    if isinstance(ob, Polygon):
        return {"id": ob.id, "type": "polygon", "vertices": [list(v) for v in ob.vertices]}
    raise MapError(source, ob.id, f"{type(ob).__name__} has no 2-D map-file form")


def map_document(spec: MapSpec) -> dict[str, Any]:
    """``spec`` as a map file's mapping (angles in degrees).

    Parameters
    ----------
    spec : MapSpec
        A 2-D map whose obstacles are circles, boxes and polygons.

    Returns
    -------
    dict
        ``parse_map(map_document(spec))`` gives back ``spec``'s geometry, start and goal.

    Raises
    ------
    MapError
        For a 3-D map or a map with moving obstacles (not written here).
    """
    if spec.dim != 2:
        raise MapError(spec.source, "dimension", f"only 2-D maps are written, got {spec.dim}-D")
    if spec.motion:
        raise MapError(spec.source, "motion", "moving obstacles are not written")
    doc: dict[str, Any] = {
        "name": spec.name,
        "dimension": 2,
        "bounds": {"low": list(spec.bounds_low), "high": list(spec.bounds_high)},
        "robot_radius": spec.robot_radius,
        "start": {"position": list(spec.start), "heading_deg": math.degrees(spec.start_heading)},
        "goal": list(spec.goal),
        "obstacles": [_obstacle(o, spec.source) for o in spec.obstacles],
    }
    if spec.unplanned:
        doc["unplanned"] = [_obstacle(o, spec.source) for o in spec.unplanned]
    return doc
