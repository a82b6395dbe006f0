"""Assumption checks that every robot shares (static obstacles, touching surfaces)."""

from __future__ import annotations

from navstack.world.spec import MapSpec


def moving_obstacles(spec: MapSpec) -> list[str]:
    """The static-obstacle assumption of both robots, as a line naming the movers (or none)."""
    if not spec.motion:
        return []
    movers = ", ".join(sorted(spec.motion))
    return [
        f"static obstacles: {len(spec.motion)} obstacle(s) move ({movers});"
        " the proof covers static obstacles"
    ]


TOUCH = 1e-9
"""Surfaces closer than this, m, touch (or overlap): they form one wall."""
