"""Alternative avoidance layers on hand-made cases: registry, APF, DWA, CBF-QP filter."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from navstack.errors import ConfigError, UnknownNameError
from navstack.robots.unicycle.guard import GuardConfig
from navstack.robots.unicycle.laws import SaturationLaw
from navstack.robots.unicycle.layers import (
    APFConfig,
    CBFConfig,
    CBFLayer,
    DWAConfig,
    DynamicWindowLayer,
    PotentialFieldLayer,
    cbf_filter,
)
from navstack.robots.unicycle.layers.dwa import DWAMemory, arc_points
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Disturbance, Unicycle, UnicycleCommand, UnicycleState
from navstack.robots.unicycle.scenario import LAYERS, RunSpec, build_controller
from navstack.robots.unicycle.shared import SharedController, SharedControllerConfig
from navstack.sensors import Detection, RangeSensor
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world import Box, Circle, World
from navstack.world.mapfile import load_map

MAPS = Path(__file__).resolve().parents[3] / "maps"


def _run(world: World, layer: object, start: UnicycleState, goal: tuple[float, float], **kw: float):  # type: ignore[no-untyped-def]
    return simulate(
        world=world,
        robot=Unicycle(),
        controller=layer,  # type: ignore[arg-type]
        sensor=RangeSensor(),
        start=start,
        goal=goal,
        disturbance=Disturbance(forward=0.03, angular=0.03),
        rng=np.random.default_rng(0),
        config=SimConfig(**kw),
    )


# --- registry and RunSpec ---------------------------------------------------------------------


def test_registry_names_and_did_you_mean() -> None:
    assert {"apf", "cbf", "dwa", "shared"} <= set(LAYERS.names())  # a new layer may join
    assert RunSpec().layer == "shared"
    with pytest.raises(UnknownNameError, match="did you mean 'dwa'"):
        RunSpec(layer="dwaa")


def test_default_build_is_the_unchanged_shared_controller() -> None:
    spec = load_map(MAPS / "fig3_1.yaml")
    ctl = build_controller(spec, RunSpec())
    assert isinstance(ctl, SharedController)
    dist = GuardConfig(forward_bound=0.03, angular_bound=0.03)
    assert ctl.config == SharedControllerConfig(radius=0.5, guard=dist)
    cbf = build_controller(spec, RunSpec(layer="cbf", sensor_noise=0.02))
    assert isinstance(cbf, CBFLayer)  # margin δ̄_1 + δ̄_2 + ℓ δ̄_3 + γ η for the run's bounds
    assert cbf.config.margin == pytest.approx(0.03 + 0.0 + 0.1 * 0.03 + 1.0 * 0.02)
    assert cbf.law.name == "saturation"
    types = {"apf": PotentialFieldLayer, "dwa": DynamicWindowLayer, "cbf": CBFLayer}
    for name, cls in types.items():
        layer = build_controller(spec, RunSpec(layer=name))
        assert isinstance(layer, cls) and layer.config.radius == 0.5


def test_configs_name_the_bad_field() -> None:
    with pytest.raises(ConfigError, match="apf influence"):
        APFConfig(radius=0.5, influence=0.0)
    with pytest.raises(ConfigError, match="dwa v_samples"):
        DWAConfig(radius=0.5, v_samples=1)
    with pytest.raises(ConfigError, match="dwa obstacle_model"):
        DWAConfig(radius=0.5, obstacle_model="cloud")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="cbf margin"):
        CBFConfig(radius=0.5, margin=-0.1)
    with pytest.raises(ConfigError, match="cbf lookahead"):
        CBFConfig(radius=0.5, lookahead=math.nan)


# --- artificial potential field -----------------------------------------------------------------


def test_apf_force_is_khatibs_by_hand() -> None:
    cfg = APFConfig(radius=0.5)  # k_att 0.5, cap 0.8, η 0.02, ρ_0 0.5
    apf = PotentialFieldLayer(cfg)
    # goal 1 m ahead (quadratic well: 0.5 m/s), obstacle point 0.75 m to the left: ρ = 0.25
    f, rep, top = apf.force((0.0, 0.0), (1.0, 0.0), [Detection((0.0, 0.75), 0.75, "o", 0)])
    mag = 0.02 * (1 / 0.25 - 1 / 0.5) / 0.25**2  # 0.64 m/s, pushing to -y
    assert rep == pytest.approx((0.0, -mag))
    assert f == pytest.approx((0.5, -mag)) and top == "o"
    # far goal: the cone caps the attraction at 0.8 m/s; an obstacle beyond ρ_0 does nothing
    f, rep, top = apf.force((0.0, 0.0), (0.0, 10.0), [Detection((3.0, 0.0), 3.0, "o", 0)])
    assert f == pytest.approx((0.0, 0.8)) and rep == (0.0, 0.0) and top is None


def test_apf_command_turns_first_and_reports_intervention() -> None:
    apf = PotentialFieldLayer(APFConfig(radius=0.5))
    s = UnicycleState(0.0, 0.0, 0.0)
    cmd, _, info = apf.step(s, (0.0, -5.0), [], 0.01, ())
    assert cmd.v == pytest.approx(0.0, abs=1e-12)  # facing 90° away from the field: turn only
    assert cmd.omega == pytest.approx(-math.pi)  # k_heading (π/2) clipped at the robot's limit
    assert info.zeta == 0 and info.mode == "tracking"
    near = Detection((0.6, 0.6), math.hypot(0.6, 0.6), "o", 0)  # ρ = 0.35 m < ρ_0
    _, _, info = apf.step(s, (5.0, 0.0), [near], 0.01, ())
    assert info.zeta == 1 and info.mode == "avoidance" and info.obstacle_id == "o"


def test_apf_local_minimum_ends_as_stalled() -> None:
    """Goal behind a cup open toward the robot: attraction and repulsion cancel inside it."""
    cup = World(
        [
            Box(id="back", center=(4.0, 0.0), size=(0.4, 4.0)),
            Box(id="top", center=(3.0, 1.8), size=(2.4, 0.4)),
            Box(id="bottom", center=(3.0, -1.8), size=(2.4, 0.4)),
        ],
        dim=2,
    )
    res = _run(
        cup,
        PotentialFieldLayer(APFConfig(radius=0.35)),
        UnicycleState(0, 0, 0),
        (7.0, 0.0),
        duration=120.0,
    )
    assert res.status is ExitStatus.STALLED
    assert res.t[-1] < 60.0  # detected after the 30 s stall window, not run to the limit
    x, y = res.state[-1, 0], res.state[-1, 1]
    assert 1.8 < x < 3.8 and abs(y) < 1.6  # sitting in the pocket, short of the back wall
    assert np.all(res.clearance > 0.0)


# --- dynamic window -----------------------------------------------------------------------------


def test_dwa_window_respects_acceleration_limits() -> None:
    dwa = DynamicWindowLayer(DWAConfig(radius=0.5))  # a_v 0.5, a_ω π/2, Δ 0.25 s
    v, w = dwa.window(DWAMemory(0.5, 0.0))
    assert v.min() == pytest.approx(0.375) and v.max() == pytest.approx(0.625)
    assert w.min() == pytest.approx(-math.pi / 8) and w.max() == pytest.approx(math.pi / 8)
    v, _ = dwa.window(DWAMemory(0.0, 0.0))
    assert v.min() == 0.0  # never backwards


def test_arc_points_match_the_robot_model() -> None:
    s = UnicycleState(1.0, -2.0, 0.7)
    xy = arc_points(s, np.array([0.6, 0.6]), np.array([0.9, 0.0]), np.array([1.3]))
    robot = Unicycle()
    for i, w in enumerate((0.9, 0.0)):
        e = robot.step(s, UnicycleCommand(0.6, w), 1.3)
        assert xy[i, 0] == pytest.approx((e.x, e.y), abs=1e-12)


def _random_scene(rng: np.random.Generator) -> tuple[World, UnicycleState, list[Detection]]:
    obs = [
        Circle(id=f"c{i}", center=tuple(rng.uniform(-3, 3, 2)), radius=float(rng.uniform(0.2, 1)))
        for i in range(6)
    ]
    world = World(obs, dim=2)
    while True:
        p = tuple(float(x) for x in rng.uniform(-2.5, 2.5, 2))
        c = world.clearance(p)
        if c is not None and c.distance > 0.45:
            break
    state = UnicycleState(p[0], p[1], float(rng.uniform(-math.pi, math.pi)))
    dets = list(RangeSensor().sense(world, p).detections)
    return world, state, dets


@pytest.mark.parametrize("model", ["point", "half_plane"])
def test_dwa_never_picks_an_arc_it_cannot_stop_on_before_an_obstacle(model: str) -> None:
    """Random scenes: the chosen arc, driven for one interval and braked along, stays out.

    With ``"half_plane"`` the check is against the true geometry (FCL); with ``"point"`` (the
    paper's model) against the detected points the layer was given.
    """
    rng = np.random.default_rng(7)
    r = 0.4
    cfg = DWAConfig(radius=r, obstacle_model=model)  # type: ignore[arg-type]
    dwa = DynamicWindowLayer(cfg)
    checked = 0
    for _ in range(60):
        world, state, dets = _random_scene(rng)
        mem = DWAMemory(float(rng.uniform(0, 0.8)), float(rng.uniform(-1, 1)))
        cmd, _, info = dwa.step(state, (10.0, 0.0), dets, 0.01, mem)
        if info.mode == "blocked":
            continue
        checked += 1
        stop = cmd.v * cfg.interval + cmd.v**2 / (2 * cfg.accel)
        t = np.linspace(0.0, stop / cmd.v if cmd.v > 0 else 0.0, 200)
        xy = arc_points(state, np.array([cmd.v]), np.array([cmd.omega]), t)[0]
        if model == "half_plane":
            d = min(world.clearance(tuple(q)).distance for q in xy)  # type: ignore[union-attr]
            d0 = world.clearance((state.x, state.y)).distance  # type: ignore[union-attr]
        else:
            pts = np.array([det.point for det in dets])
            d = float(np.min(np.linalg.norm(xy[:, None, :] - pts[None], axis=2)))
            d0 = min(det.distance for det in dets)
        # the rollout is sampled every horizon/steps: allow the sag of an arc between samples
        assert d >= min(r, d0) - 2e-3, (state, cmd)
    assert checked >= 30


def test_dwa_stops_in_front_of_a_wall_across_the_goal() -> None:
    """Goal behind a wall: DWA brakes in time (admissible velocities only) and then stalls."""
    wall = World([Box(id="wall", center=(5.0, 0.0), size=(0.4, 6.0))], dim=2)
    dwa = DynamicWindowLayer(DWAConfig(radius=0.5))
    res = _run(wall, dwa, UnicycleState(0, 0, 0), (8.0, 0.0), duration=60.0)
    assert res.command[:, 0].max() > 0.7  # it did get up to speed first
    assert res.metrics().min_clearance_minus_r > -0.02  # stopped at r (creep: δ_1 at rest)
    assert res.status in (ExitStatus.STALLED, ExitStatus.AVOIDANCE_VIOLATION)
    assert res.t[-1] < 60.0


def test_dwa_blocked_fallback_brakes_along_the_arc() -> None:
    dwa = DynamicWindowLayer(DWAConfig(radius=0.5))
    # moving at 0.6 m/s straight at a point 0.55 m ahead: nothing in the window can stop
    det = [Detection((0.55, 0.0), 0.55, "o", 0)]
    cmd, mem, info = dwa.step(UnicycleState(0, 0, 0), (5.0, 0.0), det, 0.01, DWAMemory(0.6, 0.2))
    assert info.mode == "blocked" and info.zeta == 1
    assert cmd.v == pytest.approx(0.595) and cmd.omega == pytest.approx(0.2 * 0.595 / 0.6)
    assert mem.hold == 0.0


# --- CBF-QP safety filter -----------------------------------------------------------------------


def _cbf(**kw: float) -> CBFConfig:
    return CBFConfig(radius=0.5, **kw)


def test_cbf_leaves_a_safe_command_untouched() -> None:
    cfg = _cbf(margin=0.036)
    s = UnicycleState(0.0, 0.0, 0.3)
    nominal = UnicycleCommand(0.6, 0.4)
    for det in (
        Detection((-1.0, 0.0), 1.0, "behind", 0),  # behind the robot
        Detection((2.5, 0.0), 2.5, "far", 0),  # ahead but far: h large
    ):
        res = cbf_filter(s, nominal, [det], cfg)
        assert res.feasible and res.command == nominal  # bit for bit
    layer = CBFLayer(SaturationLaw(), cfg)
    cmd, _, info = layer.step(s, (5.0, 0.0), [Detection((-1.0, 0.0), 1.0, "b", 0)], 0.01, ())
    assert cmd == layer.nominal(s, (5.0, 0.0)) and info.zeta == 0 and info.mode == "tracking"


def test_cbf_modifies_an_unsafe_command_just_enough() -> None:
    """One obstacle: the QP solution is the W-metric projection onto the constraint line."""
    cfg = _cbf(margin=0.036)
    ell = cfg.lookahead
    s = UnicycleState(0.0, 0.0, 0.4)
    det = [Detection((1.0, 0.1), math.hypot(1.0, 0.1), "o", 0)]
    nominal = UnicycleCommand(0.6, 0.0)
    res = cbf_filter(s, nominal, det, cfg)
    a, b = res.rows[0], res.bounds[0]
    un = np.array([nominal.v, nominal.omega])
    assert a @ un < b  # the nominal breaks the barrier condition
    winv = np.array([1.0, 1.0 / ell**2])
    expected = un + winv * a * (b - a @ un) / (a @ (winv * a))  # analytic projection
    got = np.array(res.command)
    assert res.feasible
    assert got == pytest.approx(expected, abs=1e-9)
    assert a @ got == pytest.approx(b, abs=1e-9)  # the active constraint is tight
    assert abs(got[0]) < cfg.v_limit and abs(got[1]) < cfg.omega_limit  # box rows inactive
    layer = CBFLayer(SaturationLaw(), cfg)
    _, _, info = layer.step(s, (5.0, 0.5), det, 0.01, ())
    assert info.zeta == 1 and info.mode == "avoidance" and info.obstacle_id == "o"


def test_cbf_infeasible_qp_gives_the_braking_fallback() -> None:
    """Walls 0.5 m ahead and 0.5 m behind (= r): both rows ask for ḣ > 0 along ±heading."""
    cfg = _cbf()
    s = UnicycleState(0.0, 0.0, 0.2)
    dets = [Detection((0.5, 0.0), 0.5, "front", 0), Detection((-0.5, 0.0), 0.5, "back", 0)]
    res = cbf_filter(s, UnicycleCommand(0.6, 0.0), dets, cfg)
    assert not res.feasible
    assert res.command.v == 0.0 and abs(res.command.omega) == cfg.omega_limit
    i = int(np.argmin(res.barriers))
    assert res.rows[i] @ np.array(res.command) > 0.0  # the turn increases the smallest barrier
    layer = CBFLayer(SaturationLaw(), cfg)
    cmd, _, info = layer.step(s, (5.0, 0.0), dets, 0.01, ())
    assert info.mode == "blocked" and info.zeta == 1 and cmd.v == 0.0
    assert cmd != layer.nominal(s, (5.0, 0.0))  # never the unfiltered command


def test_cbf_barrier_is_the_half_plane_of_the_look_ahead_point() -> None:
    cfg = _cbf()
    s = UnicycleState(0.0, 0.0, math.pi / 2)  # heading +y, wall point 0.9 m to the right (+x)
    res = cbf_filter(s, UnicycleCommand(0.0, 0.0), [Detection((0.9, 0.0), 0.9, "w", 0)], cfg)
    # n = (-1, 0); p_l = (0, 0.1): h = n·(p_l - p_o) - (r + ℓ) = 0.9 - 0.6
    assert res.barriers[0] == pytest.approx(0.3)
    # ḣ = n·J u: moving along +y does not change it; turning left (ω > 0) moves p_l to -x: grows
    assert res.rows[0] == pytest.approx((0.0, 0.1))
