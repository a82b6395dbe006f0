"""Fault injection on the quad-rotor: dropout, latency, noise, held command, scaled and held
disturbance, scaled u_max, bit-for-bit without faults, and the spec's checks."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from navstack.errors import ConfigError, NavstackError
from navstack.experiments.kinds import get_kind
from navstack.experiments.seeding import trial_seeds
from navstack.experiments.spec import parse_spec
from navstack.robots.quad.faults import FaultyQuadSensor
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QuadRunSpec, run_quad, scenario
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.sim.faults import FaultConfig, fault_rng
from navstack.world.fcl_world import World

ROOT = Path(__file__).resolve().parents[3]


def _fig6_1(**kw: Any) -> tuple[Any, QuadRunSpec]:
    spec, run = scenario("fig6_1")
    return spec, replace(run, seed=2, duration=8.0, **kw)


def _same(a: QuadResult, b: QuadResult) -> bool:
    return all(
        np.array_equal(getattr(a, k), getattr(b, k))
        for k in ("position", "velocity", "command", "zeta", "clearance")
    )


def test_no_fault_reproduces_the_unfaulted_flight_bit_for_bit() -> None:
    spec, run = _fig6_1()
    base = run_quad(spec, run)
    for f in (FaultConfig(), FaultConfig(accel=1.0, disturbance=1.0)):
        assert _same(base, run_quad(spec, replace(run, faults=f)))
    assert not _same(base, run_quad(spec, replace(run, faults=FaultConfig(period=4))))


def test_dropout_and_latency_of_the_quad_sensor() -> None:
    spec, _ = scenario("fig6_3")
    world = World.from_map(spec, include_unplanned=True)
    plain = QuadObstacleSensor(world, spec.robot_radius)
    blind = FaultyQuadSensor(plain, FaultConfig(dropout=3, dropout_rate=1.0), fault_rng(0))
    got = [len(blind.sense((-7.0, -4.0, 8.0), 2.0)) for _ in range(8)]
    assert got == [1, 0, 0, 0, 1, 0, 0, 0]
    late = FaultyQuadSensor(plain, FaultConfig(latency=2), fault_rng(0))
    path = [(-12.0 + 1.5 * i, -4.0, 5.0) for i in range(8)]
    for i, p in enumerate(path):
        now = late.sense(p, 3.0)
        then = plain.sense(path[max(0, i - 2)], 3.0)
        assert [(c.region.obstacle_id, c.clearance) for c in now] == [
            (c.region.obstacle_id, c.clearance) for c in then
        ]
        assert all(np.array_equal(c.origin, path[max(0, i - 2)]) for c in now)


def test_the_held_quad_command_is_constant_for_m_ticks() -> None:
    spec, run = _fig6_1(faults=FaultConfig(period=6))
    res = run_quad(spec, run)
    u = res.command
    for k in range(1, len(u)):
        if k % 6:
            assert np.array_equal(u[k], u[k - 1])
    assert any(not np.array_equal(u[k], u[k - 1]) for k in range(6, len(u), 6))


def _realised_accel(res: QuadResult, dt: float, vmax: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-tick accelerations of the translational plant and the commands, on the ticks where
    no axis rides its velocity cut-off."""
    a = np.diff(res.velocity, axis=0) / dt
    u = res.command[:-1]
    free = np.all(np.abs(res.velocity[1:]) < vmax - 1e-6, axis=1) & np.all(
        np.abs(res.velocity[:-1]) < vmax - 1e-6, axis=1
    )
    return a[free], u[free]


def test_scaled_disturbance_exceeds_alpha_and_scaled_u_max_is_delivered() -> None:
    spec, run = _fig6_1(faults=FaultConfig(disturbance=5.0))
    res = run_quad(spec, run)
    vmax = np.asarray(run.model.v_max)
    alpha = np.asarray(run.model.alpha)
    u_max = np.asarray(run.model.u_max)
    a, u = _realised_accel(res, run.dt, vmax)
    delta = np.clip(u, -u_max, u_max) - a  # p̈ = u - δ (4.1)
    assert np.all(np.abs(delta) <= 5.0 * alpha + 1e-9)
    assert np.all(np.abs(delta).max(axis=0) > alpha)  # past α on every axis
    spec, run = _fig6_1(faults=FaultConfig(accel=0.5), disturbance="none")
    res = run_quad(spec, run)
    a, u = _realised_accel(res, run.dt, vmax)
    assert np.allclose(a, np.clip(u, -0.5 * u_max, 0.5 * u_max), atol=1e-9)
    assert np.any(np.abs(u) > 0.5 * u_max + 0.1)  # the controller asked for more


def test_a_held_quad_disturbance_is_constant_at_alpha() -> None:
    spec, run = _fig6_1(faults=FaultConfig(disturbance_hold=True, disturbance=2.0))
    res = run_quad(spec, run)
    vmax = np.asarray(run.model.v_max)
    alpha = np.asarray(run.model.alpha)
    u_max = np.asarray(run.model.u_max)
    a, u = _realised_accel(res, run.dt, vmax)
    delta = np.clip(u, -u_max, u_max) - a  # p̈ = u - δ (4.1)
    assert np.allclose(np.abs(delta), 2.0 * alpha, atol=1e-6)  # at ± 2 α on every axis
    assert np.allclose(delta, delta[0], atol=1e-6)  # the same vector every tick


def test_quad_noise_displaces_each_sensed_obstacle_within_its_bound() -> None:
    spec, run = _fig6_1(faults=FaultConfig(noise=4.0))
    world = World.from_map(spec, include_unplanned=True)
    inner = QuadObstacleSensor(world, spec.robot_radius)
    sensor = FaultyQuadSensor(inner, run.faults, fault_rng(run.seed))
    bound = 4.0 * 0.1 * spec.robot_radius
    p = np.asarray(spec.start, dtype=float)
    exact = {c.region.obstacle_id: c for c in inner.sense(p, 50.0)}
    shifts = []
    for _ in range(200):
        for c in sensor.sense(p, 50.0):
            e = exact[c.region.obstacle_id]
            q = np.asarray(spec.goal, dtype=float)
            d_noisy, _ = c.region.signed_distance(q)
            d_true, _ = e.region.signed_distance(q)
            assert abs(d_noisy - d_true) <= bound + 1e-9  # a displacement within the ball
            assert c.clearance <= e.clearance  # the skipping bound stays a lower bound
            shifts.append(e.clearance - c.clearance)
    assert max(shifts) > 0.8 * bound and min(shifts) < 0.2 * bound  # fills the ball
    # a run under it is outside the assumptions, and differs from the exact one
    from navstack.robots.quad.assumptions import check_quad

    assert check_quad(spec, run) == ["fault noise: bound 4 x 0.1 r"]
    assert not np.array_equal(run_quad(spec, run).position, run_quad(*_fig6_1()).position)


def test_quad_run_spec_rejects_the_faults_it_cannot_have() -> None:
    with pytest.raises(ConfigError, match="fault accel: scaling u_max needs the translational"):
        QuadRunSpec(plant="rigid", faults=FaultConfig(accel=0.5))


def _doc(faults: object) -> dict[str, Any]:
    return {
        "name": "qfaulty",
        "kind": "quad_mission",
        "master_seed": 2,
        "trials": 2,
        "scenarios": [str(ROOT / "maps" / "fig6_3.yaml")],
        "laws": ["chapter5"],
        "planners": ["none"],
        "params": {"faults": faults},
    }


def test_quad_spec_faults_parse_flag_and_reject_accel_on_the_rigid_body() -> None:
    spec = parse_spec(_doc({"choice": [{}, {"accel": 0.5}, {"period": 10}]}), "q.yaml")
    cell, kind = spec.cells[0], get_kind("quad_mission")
    seen = {}
    for i in range(12):
        p = kind.sample(cell.params, cell.context, trial_seeds(2, i).sample_rng())
        seen[p["fault"]] = kind.assumptions(p)
    assert seen["none"] == ""
    assert seen["accel=0.5"] == "fault accel: 0.5 x the acceleration the proof needs"
    assert seen["period=10"] == "fault period: control period 10 x 0.01 s"
    doc = _doc({"accel": 0.5})
    doc["params"]["plant"] = "rigid"
    with pytest.raises(NavstackError) as info:
        parse_spec(doc, "q.yaml")
    assert str(info.value).startswith("q.yaml: params.faults: fault accel: scaling u_max")
