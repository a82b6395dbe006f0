"""The map's bounds as surfaces the quad's centre may not cross (with the slide; beyond the
thesis): the tracking command held to the bounds' rows, closed loop and per tick."""

from __future__ import annotations

import numpy as np
import pytest

from navstack.robots.quad.laws import QuadAvoidanceConfig, bound_rows, bounds_filter
from navstack.robots.quad.scenario import QuadRunSpec, run_quad
from navstack.world.spec import MapSpec

U_MAX = np.array([1.0, 1.0, 1.5])
ALPHA = np.array([0.1, 0.1, 0.2])


def _floor_map() -> MapSpec:
    """A goal 5 cm above the floor, 3 m ahead of a start 2.5 m above it; nothing else."""
    return MapSpec(
        name="floor",
        dim=3,
        bounds_low=(-1.0, -1.0, 0.0),
        bounds_high=(4.0, 1.0, 3.0),
        robot_radius=0.2,
        start=(0.0, 0.0, 2.5),
        start_heading=0.0,
        goal=(3.0, 0.0, 0.05),
        obstacles=(),
    )


@pytest.mark.parametrize("slide", [False, True])
def test_tracking_to_a_goal_beside_the_floor_stays_inside(slide: bool) -> None:
    """The Q-Drone's per-axis saturated tracking law closes z long before x and overshoots
    (damping ratio (1 + α_z) / 2 = 0.6): without the bounds it dips 1.3 mm through the floor
    and the run ends ``out_of_bounds``, in tracking mode (no obstacle, no switch). With them
    the floor's row holds the descent and the quad arrives."""
    res = run_quad(
        _floor_map(),
        QuadRunSpec(preset="qdrone", duration=30.0, avoidance=QuadAvoidanceConfig(slide=slide)),
    )
    m = res.metrics()
    assert m.switches == 0
    if not slide:
        assert m.status == "out_of_bounds"
        return
    assert m.reached_goal, m.status
    assert float(np.min(res.position[:, 2])) >= 0.0


def test_bounds_filter_is_the_closest_command_meeting_the_rows() -> None:
    """Falling at 0.3 m/s 5 cm above the floor: the filter raises u_z to the row's limit
    (the row then holds with equality under the worst δ); x and y, and a command that
    already meets the row, are unchanged."""
    low, high = np.array([-5.0, -5.0, 0.0]), np.array([5.0, 5.0, 5.0])
    p, v = np.array([0.0, 0.0, 0.05]), np.array([0.1, 0.0, -0.3])
    rows = bound_rows(p, v, low, high, U_MAX, ALPHA, 2.0)
    assert len(rows.c) == 1
    u = np.array([0.3, -0.2, -1.5])
    out = bounds_filter(u, rows, U_MAX, ALPHA, 2.0)
    np.testing.assert_allclose(out[:2], u[:2])
    assert 1.0 < out[2] < 1.5  # braking upward, short of the limit
    slack = rows.c + rows.grad @ out - np.abs(rows.grad) @ ALPHA + 2.0 * rows.margins
    np.testing.assert_allclose(slack, 0.0, atol=1e-12)
    up = np.array([0.0, 0.0, 1.5])
    np.testing.assert_allclose(bounds_filter(up, rows, U_MAX, ALPHA, 2.0), up)
