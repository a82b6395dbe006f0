"""A disturbance held at the controller's α = 0.3 (the bound the thesis picks α to cover):
the robot stays out of the avoidance region and still arrives.

Two mechanisms are tested here: the goal tolerance widened to the law's ultimate radius
(a push held at the bound parks the robot short of the goal by it), and, in
``test_safety_properties.py``, the guard's relaxed rate between two pieces.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from navstack.errors import ConfigError
from navstack.robots.unicycle.assumptions import check_unicycle
from navstack.robots.unicycle.laws import make_law, ultimate_radius
from navstack.robots.unicycle.scenario import RunSpec, goal_tolerance, run_unicycle
from navstack.sim.faults import FaultConfig
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world.mapfile import load_map

MAPS = Path(__file__).resolve().parents[3] / "maps"


@pytest.mark.parametrize("law", ["saturation", "sensor_noise"])
def test_ultimate_radius_balances_the_law_at_the_bound(law: str) -> None:
    tracking = make_law(law)
    assert ultimate_radius(tracking, 0.0) == 0.0
    radii = [ultimate_radius(tracking, b) for b in (0.03, 0.1, 0.2, 0.3)]
    assert radii == sorted(radii) and radii[0] > 0.0
    for b, e in zip((0.03, 0.1, 0.2, 0.3), radii, strict=True):
        v = tracking.command((e, 0.0, 0.0), 0.0, 0.0)[0]
        assert v == pytest.approx(b, abs=1e-6)  # the law's own command balances the push
    assert ultimate_radius(tracking, 5.0) == math.inf  # beyond what the law can command
    with pytest.raises(ConfigError, match="forward_bound must be a finite number >= 0"):
        ultimate_radius(tracking, -0.1)


def test_goal_tolerance_is_widened_only_where_the_law_cannot_meet_it() -> None:
    assert goal_tolerance(RunSpec()) == SimConfig().goal_tolerance  # δ̄ = 0.03: 3.6 mm
    wide = goal_tolerance(RunSpec(law="saturation", disturbance_bound=0.3))
    assert wide == pytest.approx(1.25 * 0.16794, abs=1e-4)
    loose = RunSpec(disturbance_bound=0.3, sim=SimConfig(goal_tolerance=0.5))
    assert goal_tolerance(loose) == 0.5


def test_held_push_at_alpha_arrives_instead_of_parking_short() -> None:
    """The obstacle field, the saturation law alone, every component held at ±0.3 (seed 1:
    forward −0.3, turn +0.3): the robot balanced the push 0.169 m from the goal and stalled
    there with the 0.1 m tolerance; with the law's ultimate radius it arrives, and it stays
    out of the avoidance region."""
    spec = load_map(MAPS / "obstacle_field.yaml")
    run = RunSpec(
        law="saturation",
        seed=1,
        disturbance_bound=0.3,
        sensor_noise=0.035,
        faults=FaultConfig(disturbance_hold=True),
        sim=SimConfig(duration=200.0),
    )
    assert check_unicycle(spec, run) == []  # held at its stated bound: inside the claim
    res = run_unicycle(spec, run)
    assert res.status is ExitStatus.REACHED_GOAL
    assert float(res.clearance.min()) - spec.robot_radius > 0.0
    goal = (res.state[-1, 0] - spec.goal[0], res.state[-1, 1] - spec.goal[1])
    assert 0.1 < math.hypot(*goal) <= goal_tolerance(run)  # inside the widened tolerance only


def test_the_run_header_says_when_the_tolerance_is_widened() -> None:
    from navstack.robots.registry import get_robot

    kind = get_robot("unicycle")
    spec = load_map(MAPS / "obstacle_field.yaml")
    assert "goal tolerance" not in kind.header(spec, RunSpec())
    text = kind.header(spec, RunSpec(law="saturation", disturbance_bound=0.3))
    assert "goal tolerance 0.21 m: 1.25 x the saturation law's ultimate radius" in text
