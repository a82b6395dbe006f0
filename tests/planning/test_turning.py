"""Plans over OMPL's Dubins and Reeds-Shepp state spaces: curvature bounded by the robot's
turning radius, the start heading kept, every point clear, straight replans."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.experiments.kinds.base import planner_fingerprint
from navstack.mission import plan_map, planner_world
from navstack.planning import PlannerConfig, PlanStatus, load_preset, path_is_valid, plan
from navstack.planning.ompl_planner import PlanningError
from navstack.robots import get_robot
from navstack.world import Circle, MapSpec
from navstack.world.mapfile import load_map

R_TURN = get_robot("unicycle").turning_radius(None)


def _spec(heading: float = 0.0) -> MapSpec:
    return MapSpec(
        name="turning",
        dim=2,
        bounds_low=(-3.0, -3.0),
        bounds_high=(9.0, 9.0),
        robot_radius=0.3,
        start=(0.0, 0.0),
        start_heading=heading,
        goal=(6.0, 6.0),
        obstacles=(Circle(id="rock", center=(3.0, 3.0), radius=1.0),),
    )


def _turns(path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Turning angle at each interior sample (rad) and the step lengths (m)."""
    d = np.diff(path, axis=0)
    steps = np.linalg.norm(d, axis=1)
    ang = np.arctan2(d[:, 1], d[:, 0])
    return np.abs(np.angle(np.exp(1j * np.diff(ang)))), steps


def test_turning_radius_is_the_unicycles_speed_over_turn_rate_limit() -> None:
    assert pytest.approx(1.5 / math.pi) == R_TURN
    assert get_robot("quad").turning_radius(None) is None


@pytest.mark.parametrize("heading", [0.0, math.pi, -math.pi / 2])
def test_dubins_path_starts_along_the_heading_bends_no_tighter_than_r_and_is_clear(
    heading: float,
) -> None:
    spec = _spec(heading)
    res = plan_map(spec, load_preset("dubins"), seed=1, turning_radius=R_TURN)
    assert res.status is PlanStatus.EXACT and res.planner == "rrt"
    path = res.path
    assert path[0] == pytest.approx(spec.start) and np.hypot(*(path[-1] - spec.goal)) <= 0.05
    first = path[1] - path[0]
    assert first @ (math.cos(heading), math.sin(heading)) > 0.99 * np.linalg.norm(first)
    turn, steps = _turns(path)
    assert steps.max() <= 0.11  # sampled every 0.1 m
    # a chord of length h on a circle of radius R turns the direction by about h / R
    bound = (steps[:-1] + steps[1:]) / (2 * R_TURN)
    assert bool(np.all(turn <= bound * 1.05 + 1e-6)), float(np.max(turn - bound))
    assert path_is_valid(planner_world(spec), path, spec.robot_radius + res.margin)


def test_dubins_is_repeatable_from_the_seed() -> None:
    a = plan_map(_spec(), load_preset("dubins"), seed=4, turning_radius=R_TURN)
    b = plan_map(_spec(), load_preset("dubins"), seed=4, turning_radius=R_TURN)
    assert np.array_equal(a.path, b.path)


def test_reeds_shepp_may_reverse_and_keeps_its_curvature_bound() -> None:
    spec = _spec(math.pi)  # facing away from the goal: reversing is allowed
    res = plan_map(spec, load_preset("reeds_shepp"), seed=0, turning_radius=R_TURN)
    assert res.status is PlanStatus.EXACT and res.planner == "rrt"
    turn, steps = _turns(res.path)
    bound = (steps[:-1] + steps[1:]) / (2 * R_TURN)
    # a gear change between two samples reverses the chord: π less the bend on either side
    cusp = turn >= math.pi - 2 * bound * 1.05 - 1e-6
    assert bool(np.all((turn <= bound * 1.05 + 1e-6) | cusp))
    assert path_is_valid(planner_world(spec), res.path, spec.robot_radius + res.margin)


def test_the_turning_radius_comes_from_the_preset_or_the_robot() -> None:
    cfg = replace(load_preset("dubins"), turning_radius=2.0)
    res = plan_map(_spec(), cfg, seed=1)  # the preset's own: no robot needed
    turn, steps = _turns(res.path)
    assert bool(np.all(turn <= (steps[:-1] + steps[1:]) / 4.0 * 1.05 + 1e-6))
    with pytest.raises(ConfigError, match="give the preset a turning_radius"):
        plan_map(_spec(), load_preset("dubins"), seed=1)  # neither


def test_bad_settings_are_one_line_errors() -> None:
    with pytest.raises(ConfigError, match="state_space must be one of real, dubins, reeds_shepp"):
        PlannerConfig(state_space="dubin")
    with pytest.raises(ConfigError, match="turning_radius must be a positive number"):
        PlannerConfig(state_space="dubins", turning_radius=0.0)
    spec3 = load_map("fig6_3")
    with pytest.raises(PlanningError, match="needs a 2-D world"):
        plan_map(spec3, load_preset("dubins"), turning_radius=1.0)
    with pytest.raises(PlanningError, match="straight segments"):
        plan(planner_world(_spec()), (0, 0), (6, 6), radius=0.3, config=load_preset("dubins"))


def test_default_planner_fingerprint_unchanged_by_the_new_keys() -> None:
    fp = planner_fingerprint(PlannerConfig())
    assert fp is not None and "state_space" not in fp and "turning_radius" not in fp
    fp2 = planner_fingerprint(PlannerConfig(state_space="dubins", turning_radius=1.0))
    assert fp2 is not None and fp2["state_space"] == "dubins"
