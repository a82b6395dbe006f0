"""Each avoidance layer on the project maps, a few seeds each: what it achieves, measured.

Figures at the time of writing (default settings, thesis disturbance, 100 Hz, seeds 0-2;
"clear" is the smallest true clearance less r over the run, "interv." the fraction of ticks
with ζ = 1; the Bug Trap runs RRT (preset ``rrt``) and the waypoint sequencer):

========  ===============  ==============================  ========  ======  =========
layer     map              status                          time, s   clear   interv.
========  ===============  ==============================  ========  ======  =========
shared    fig3_1           reached                         26.9      +0.058  0.18
apf       fig3_1           reached                         27.9      +0.230  0.35
cbf       fig3_1           reached                         26.7      +0.170  0.21
dwa (α=2) fig3_1           stalled before the rock         --        +0.015  0.85
shared    obstacle_field   reached                         55.0      +0.012  0.25
apf       obstacle_field   reached                         51.3      +0.209  0.43
cbf       obstacle_field   reached                         55.1      +0.174  0.30
dwa (α=2) obstacle_field   stalled before r1               --        +0.015  0.94
shared    bug_trap         reached                         108-112   +0.028  0.03
apf       bug_trap         reached                         90-91     +0.149  0.20-0.26
cbf       bug_trap         reached                         110-114   +0.142  0.08
dwa (α=2) bug_trap         stalled (corridor or mouth)     --        +0.015  0.50-0.65
========  ===============  ==============================  ========  ======  =========

Findings kept as tests rather than hidden:

- **DWA with the weights α = 2, β = 0.2, γ = 0.2 (recalled as the paper's, unverified; the
  layer's default is now α = β = γ = 0.2) stalls in front of an obstacle
  that sits on its line to the goal** (Fig 3.1's rock, the obstacle field's r1, the Bug
  Trap's unplanned rocks): standing still facing the goal scores α + β, and no arc round the
  obstacle wins back the heading it gives up. With α = 0.2 the same layer reaches all three
  goals, faster than the shared controller, skimming the avoidance region's edge.
- **APF with an influence distance ρ_0 = 1 m stalls in the Bug Trap's 1 m corridor** between
  the bottom wall and the unplanned rock ``rock-bottom``: the two repulsions and the
  attraction balance there (the default ρ_0 = 0.5 m gets through).
- The CBF filter and APF keep the largest margins; APF is the fastest to the goal on the
  obstacle field and the Bug Trap, the CBF filter on Fig 3.1.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from navstack.mission import plan_map, run_mission
from navstack.planning import load_preset
from navstack.robots.unicycle.kind import suggested_duration
from navstack.robots.unicycle.layer import AvoidanceLayer
from navstack.robots.unicycle.layers import (
    APFConfig,
    DWAConfig,
    DynamicWindowLayer,
    PotentialFieldLayer,
)
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec, run_unicycle, thesis_disturbance
from navstack.sensors import RangeSensor
from navstack.sequencing import SequencerConfig, WaypointSequencer
from navstack.sequencing.navigator import ReplanConfig
from navstack.sim.loop import SimConfig
from navstack.world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

pytestmark = pytest.mark.slow  # a long sweep: run with -m slow (pyproject's markers)

MAPS = Path(__file__).resolve().parents[3] / "maps"


def _map(name: str) -> MapSpec:
    return load_map(MAPS / f"{name}.yaml")


def _mission(layer: str, seed: int) -> SimResult:
    mission = run_mission(  # behind the thesis's plan, handed over waypoint by waypoint
        _map("bug_trap"),
        RunSpec(seed=seed, layer=layer),
        load_preset("rrt"),
        extend_duration=True,
        sequencer=SequencerConfig(follow="waypoints"),
        replan=ReplanConfig(enabled=False),
    )
    assert mission.plan is not None and mission.plan.solved and mission.sim is not None
    return mission.sim


def _simulate(
    spec: MapSpec,
    layer: AvoidanceLayer,
    seed: int,
    source: WaypointSequencer | None = None,
    sim: SimConfig | None = None,
) -> SimResult:
    """What run_unicycle does, for a layer built here rather than by name."""
    return simulate(
        world=World.from_map(spec, include_unplanned=True),
        robot=Unicycle(),
        controller=layer,
        sensor=RangeSensor(),
        start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
        goal=source if source is not None else spec.goal,
        disturbance=thesis_disturbance("saturation"),
        rng=np.random.default_rng(seed),
        config=sim,
    )


def _mission_with(layer: AvoidanceLayer, seed: int) -> SimResult:
    """What run_mission does on the Bug Trap (RRT, sequencer, extended duration)."""
    spec = _map("bug_trap")
    plan = plan_map(spec, load_preset("rrt"), seed=seed)
    assert plan.solved
    sim = SimConfig(duration=max(120.0, suggested_duration(plan)))
    return _simulate(spec, layer, seed, source=WaypointSequencer(plan.path), sim=sim)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fig3_1(seed: int) -> None:
    spec = _map("fig3_1")
    apf = run_unicycle(spec, RunSpec(seed=seed, layer="apf")).metrics()
    assert apf.status == "reached_goal" and apf.time_to_goal < 30.0
    assert apf.min_clearance_minus_r > 0.2  # the repulsion keeps a wide berth
    assert 0.3 < apf.fraction_unsafe < 0.6
    cbf = run_unicycle(spec, RunSpec(seed=seed, layer="cbf")).metrics()
    assert cbf.status == "reached_goal" and cbf.time_to_goal < 30.0
    assert cbf.min_clearance_minus_r > 0.1  # ℓ and the disturbance margin
    assert 0.1 < cbf.fraction_unsafe < 0.4
    dwa = _simulate(spec, _dwa_alpha2(spec), seed)
    m = dwa.metrics()
    # finding: stalls in front of the rock, which sits on the line to the goal
    assert m.status == "stalled" and not m.reached_goal
    assert m.min_clearance_minus_r > 0.0  # but it stopped in time, outside the region
    x, y = dwa.state[-1, :2]
    assert np.hypot(x - 5.0, y - 5.0) < 1.0 + 0.5 + 0.1  # at the rock's region, short of it
    assert x < 5.0 and y < 5.0


@pytest.mark.parametrize("seed", [0, 1])
def test_obstacle_field(seed: int) -> None:
    spec = _map("obstacle_field")
    for layer, margin, max_time in (("apf", 0.15, 54.0), ("cbf", 0.1, 58.0)):
        m = run_unicycle(spec, RunSpec(seed=seed, layer=layer)).metrics()
        assert m.status == "reached_goal", layer
        assert m.time_to_goal < max_time and m.min_clearance_minus_r > margin, layer
    dwa = _simulate(spec, _dwa_alpha2(spec), seed)
    m = dwa.metrics()
    assert m.status == "stalled" and m.min_clearance_minus_r > 0.0
    assert dwa.state[-1, 0] < 3.0  # in front of r1 (centre x = 4, radius 1)


def _dwa_alpha2(spec: MapSpec) -> DynamicWindowLayer:
    """The dynamic window with α = 2, β = γ = 0.2 (the weights recalled as the paper's)."""
    return DynamicWindowLayer(DWAConfig(radius=spec.robot_radius, heading_weight=2.0))


def test_dwa_with_equal_weights_gets_past_the_obstacles_on_the_line() -> None:
    """The default layer (α = β = γ = 0.2) instead of α = 2: every goal is reached."""
    assert DWAConfig(radius=0.5).heading_weight == 0.2
    for name in ("fig3_1", "obstacle_field", "bug_trap"):
        spec = _map(name)
        layer = DynamicWindowLayer(DWAConfig(radius=spec.robot_radius))
        res = _mission_with(layer, 0) if name == "bug_trap" else _simulate(spec, layer, 0)
        m = res.metrics()
        assert m.status == "reached_goal", name
        assert m.min_clearance_minus_r > -1e-3, name  # skims the region's edge at worst
    assert m.time_to_goal < 95.0  # the Bug Trap: faster than the shared controller (~110 s)


def test_apf_with_a_wide_influence_stalls_in_the_bug_trap_corridor() -> None:
    spec = _map("bug_trap")
    res = _mission_with(PotentialFieldLayer(APFConfig(radius=spec.robot_radius, influence=1.0)), 0)
    m = res.metrics()
    assert m.status == "stalled" and m.min_clearance_minus_r > 0.15
    x, y = res.state[-1, :2]
    assert 61.0 < x < 64.0 and 36.0 < y < 37.0  # between the bottom wall and rock-bottom


@pytest.mark.parametrize("seed", [0, 1])
def test_bug_trap_with_rrt(seed: int) -> None:
    cbf = _mission("cbf", seed)
    m = cbf.metrics()
    assert m.status == "reached_goal" and m.min_clearance_minus_r > 0.1
    assert m.fraction_unsafe < 0.15
    m = _mission("apf", seed).metrics()
    assert m.status == "reached_goal" and m.min_clearance_minus_r > 0.1
    assert m.time_to_goal < 100.0
    m = _mission("dwa", seed).metrics()  # the default, equal weights: through the trap
    assert m.status == "reached_goal" and m.min_clearance_minus_r > -1e-3
