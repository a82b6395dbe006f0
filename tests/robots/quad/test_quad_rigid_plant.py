"""The flying quad-rotor: inner loop (section 6.2, Fig 6.5) on the rigid body, via the plant."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.quad.inner import (
    InnerLoopConfig,
    attitude_from_thrust,
    clip_thrust_vector,
)
from navstack.robots.quad.plant import DesiredTranslational, PlantState, RigidBodyPlant
from navstack.robots.quad.rigid import QuadParams, euler_to_rotation

DT = 0.01  # outer-loop tick, s
ZERO = np.zeros(3)
PLANT = RigidBodyPlant()


def _hold(p: tuple[float, float, float], yaw: float = 0.0) -> DesiredTranslational:
    return DesiredTranslational(
        position=np.array(p, dtype=float), velocity=ZERO, acceleration=ZERO, yaw=yaw
    )


def _run(
    state: PlantState,
    desired: DesiredTranslational,
    seconds: float,
    force: np.ndarray | None = None,
) -> tuple[PlantState, list[PlantState]]:
    states = []
    for _ in range(round(seconds / DT)):
        state = PLANT.step(state, desired, DT, force)
        states.append(state)
    return state, states


def _circle(t: float) -> DesiredTranslational:
    """The Fig 6.6 reference: radius 1 m about the origin, 0.5 m high, 0.4 rad/s."""
    w = 0.4
    c, s = math.cos(w * t), math.sin(w * t)
    return DesiredTranslational(
        position=np.array([c, s, 0.5]),
        velocity=w * np.array([-s, c, 0.0]),
        acceleration=-w * w * np.array([c, s, 0.0]),
    )


def test_config_validation_names_the_field() -> None:
    for kwargs, field in (
        ({"max_tilt": 2.0}, "max_tilt"),
        ({"velocity_gain": 0.0}, "velocity_gain"),
        ({"velocity_integral_gain": -1.0}, "velocity_integral_gain"),
        ({"min_thrust_fraction": 1.0}, "min_thrust_fraction"),
    ):
        with pytest.raises(ConfigError, match=field):
            InnerLoopConfig(**kwargs)
    with pytest.raises(ConfigError, match="substeps"):
        RigidBodyPlant(substeps=0)
    with pytest.raises(ConfigError, match="dt"):
        PLANT.step(PLANT.initial(ZERO), _hold((0, 0, 0)), 0.0)


def test_initial_state_is_hover_and_holds_still() -> None:
    s0 = PLANT.initial(np.array([0.5, -1.0, 0.5]), yaw=0.3)
    assert s0.rotor_speeds.tolist() == [PLANT.params.hover_rotor_speed] * 4
    assert s0.euler == pytest.approx((0.0, 0.0, 0.3))
    s, states = _run(s0, _hold((0.5, -1.0, 0.5), yaw=0.3), 10.0)
    assert np.abs(s.position - s0.position).max() < 1e-9
    assert np.abs(s.rotor_speeds - PLANT.params.hover_rotor_speed).max() < 1e-12
    assert not any(x.saturated for x in states)


def test_a_state_built_from_the_contract_fields_alone_steps() -> None:
    hover = PLANT.params.hover_rotor_speed
    s = PlantState(
        position=np.array([0.0, 0.0, 1.0]),
        velocity=np.zeros(3),
        rotation=np.eye(3),
        angular_velocity=np.zeros(3),
        rotor_speeds=np.full(4, hover),
    )
    s, _ = _run(s, _hold((0.0, 0.0, 1.0)), 1.0)
    assert np.abs(s.position - [0.0, 0.0, 1.0]).max() < 1e-9
    assert s.integral.shape == (3,) and s.motor_speeds is None


def test_step_in_position_settles_with_small_overshoot() -> None:
    """1 m step in x (and 0.5 m in z) from hover: overshoot < 2 %, within 2 cm after 2.5 s."""
    s0 = PLANT.initial(np.array([0.0, 0.0, 0.5]))
    goal = np.array([1.0, 0.0, 1.0])
    _, states = _run(s0, _hold((1.0, 0.0, 1.0)), 8.0)
    xs = np.array([s.position for s in states])
    assert xs[:, 0].max() - 1.0 < 0.02
    assert xs[:, 2].max() - 1.0 < 0.02
    err = np.linalg.norm(xs - goal, axis=1)
    assert err[round(2.5 / DT) :].max() < 0.02
    assert err[-1] < 1e-3
    assert max(s.tilt for s in states) < PLANT.inner.max_tilt + 0.05


def test_yaw_step_is_tracked_without_moving() -> None:
    s, states = _run(PLANT.initial(np.array([0.0, 0.0, 1.0])), _hold((0.0, 0.0, 1.0), 1.0), 5.0)
    assert s.euler[2] == pytest.approx(1.0, abs=1e-3)
    assert max(float(np.linalg.norm(x.position - [0.0, 0.0, 1.0])) for x in states) < 0.01


def test_a_half_turn_in_yaw_does_not_stall() -> None:
    """A desired yaw exactly π away: the geometric error sin(π) = 0 would never start turning;
    the rotation-vector error does."""
    s = PLANT.initial(np.array([0.0, 0.0, 1.0]))
    s, _ = _run(s, _hold((0.0, 0.0, 1.0), math.pi), 5.0)
    assert abs(abs(s.euler[2]) - math.pi) < 1e-3
    assert s.tilt < 1e-3


def test_tracks_the_fig_6_6_circle() -> None:
    """From rest at the circle's start: RMS error < 1.5 cm over 20 s, < 2 mm after 5 s."""
    s = PLANT.initial(np.array([1.0, 0.0, 0.5]))
    errs = []
    for k in range(round(20.0 / DT)):
        s = PLANT.step(s, _circle(k * DT), DT)
        errs.append(float(np.linalg.norm(s.position - _circle((k + 1) * DT).position)))
    e = np.array(errs)
    assert math.sqrt(float(np.mean(e**2))) < 0.015
    assert e[round(5.0 / DT) :].max() < 0.002
    assert not s.saturated
    r = s.rotation
    assert np.abs(r.T @ r - np.eye(3)).max() < 1e-12 and abs(np.linalg.det(r) - 1.0) < 1e-12


def test_circle_started_on_the_trajectory_tracks_within_3mm() -> None:
    ref0 = _circle(0.0)
    s = dataclasses.replace(PLANT.initial(ref0.position), velocity=ref0.velocity.copy())
    worst = 0.0
    for k in range(round(10.0 / DT)):
        s = PLANT.step(s, _circle(k * DT), DT)
        worst = max(worst, float(np.linalg.norm(s.position - _circle((k + 1) * DT).position)))
    assert worst < 0.003


def _outer_loop_run(
    command: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
    start: np.ndarray,
    seconds: float,
) -> np.ndarray:
    """Fig 6.5: a double integrator (4.1) driven by ``command(t, p, v)`` is the reference of
    the flying body; returns the distance body-reference after each tick, m."""
    p, v = start.astype(float), np.zeros(3)
    s = PLANT.initial(p)
    errs = []
    for k in range(round(seconds / DT)):
        u = command(k * DT, p, v)
        s = PLANT.step(s, DesiredTranslational(position=p, velocity=v, acceleration=u), DT)
        p, v = p + DT * v + 0.5 * DT * DT * u, v + DT * u
        errs.append(float(np.linalg.norm(s.position - p)))
    return np.array(errs)


def test_follows_a_saturated_outer_loop_like_fig_6_7() -> None:
    """Saturated PD on the translational model from (-1.5, -1.5, 0.5) to (1.5, 1.5, 0.5) with
    the Fig 6.6 limits u_max = (1, 1, 1.5) m/s², v_max = (0.4, 0.4, 0.5) m/s: the body stays
    within 3 cm of the translational state and ends within 1 mm of it."""
    goal, u_max, v_max = np.array([1.5, 1.5, 0.5]), np.array([1, 1, 1.5]), np.array([0.4, 0.4, 0.5])

    def command(t: float, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        u = np.clip(-2.0 * (p - goal) - 3.0 * v, -u_max, u_max)
        v1 = np.clip(v + DT * u, -v_max, v_max)  # the velocity cut-off of section 6.1
        return np.asarray((v1 - v) / DT)

    e = _outer_loop_run(command, np.array([-1.5, -1.5, 0.5]), 20.0)
    assert e.max() < 0.03
    assert e[-1] < 1e-3


def test_follows_bang_bang_acceleration() -> None:
    """Acceleration jumping between ±1 m/s² (x, every 1 s) and ±1.5 m/s² (z, every 0.5 s):
    the body lags the translational model by less than 5 cm."""

    def command(t: float, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.array(
            [1.0 if int(t) % 2 == 0 else -1.0, 0.0, 1.5 if int(2 * t) % 2 == 0 else -1.5]
        )

    e = _outer_loop_run(command, np.zeros(3), 10.0)
    assert e.max() < 0.05


def test_rejects_a_constant_force_disturbance() -> None:
    """1 N sideways and 0.5 N down: peak deviation < 6 cm, < 1 cm after 3 s, ~0 at 10 s."""
    p = (0.0, 0.0, 1.0)
    force = np.array([1.0, 0.0, -0.5])
    s, states = _run(PLANT.initial(np.array(p)), _hold(p), 10.0, force)
    dev = np.array([np.linalg.norm(x.position - p) for x in states])
    assert dev.max() < 0.06
    assert dev[round(3.0 / DT) :].max() < 0.01
    assert dev[-1] < 1e-3
    # the integral carries the disturbance: I ≈ -f/m
    np.testing.assert_allclose(s.integral, -force / PLANT.params.mass, atol=1e-3)
    # without the integral the same disturbance leaves a steady offset
    no_i = RigidBodyPlant(inner=InnerLoopConfig(velocity_integral_gain=0.0))
    s2 = no_i.initial(np.array(p))
    for _ in range(round(10.0 / DT)):
        s2 = no_i.step(s2, _hold(p), DT, force)
    assert np.linalg.norm(s2.position - p) > 0.03


@pytest.mark.parametrize(
    "acc",
    [(30.0, 0.0, 0.0), (20.0, -20.0, 0.0), (0.0, 0.0, 30.0), (0.0, 0.0, -30.0), (15.0, 0.0, 25.0)],
)
def test_infeasible_acceleration_is_clipped_and_the_body_stays_upright(
    acc: tuple[float, float, float],
) -> None:
    s = PLANT.initial(np.array([0.0, 0.0, 50.0]))
    params, cfg = PLANT.params, PLANT.inner
    a = np.array(acc)
    for k in range(round(3.0 / DT)):
        t = k * DT  # the reference runs away with the infeasible acceleration
        desired = DesiredTranslational(
            position=np.array([0.0, 0.0, 50.0]) + 0.5 * a * t * t, velocity=a * t, acceleration=a
        )
        s = PLANT.step(s, desired, DT)
        assert s.saturated
        assert s.tilt < cfg.max_tilt + 0.05  # never near a flip
        assert np.all(s.rotor_speeds >= params.rotor_speed_min)
        assert np.all(s.rotor_speeds <= params.rotor_speed_max)
    # the achieved acceleration is what the clipped thrust vector can give
    f = clip_thrust_vector(params, cfg, params.mass * (a + np.array([0.0, 0.0, params.gravity])))
    assert np.linalg.norm(f) <= params.max_thrust + 1e-9
    assert abs(s.velocity[2] / 3.0 - (f[2] / params.mass - params.gravity)) < 0.5


def test_rotor_saturation_is_visible_in_the_state() -> None:
    """Full climb plus a yaw step: the mixing asks for more than full speed; the state shows
    the clipped speeds at the limit, the unclipped request above it, and the flag."""
    s = PLANT.initial(np.array([0.0, 0.0, 0.0]))
    a = np.array([0.0, 0.0, 30.0])
    seen_request_above = False
    for k in range(50):
        t = k * DT
        desired = DesiredTranslational(
            position=0.5 * a * t * t, velocity=a * t, acceleration=a, yaw=1.5
        )
        s = PLANT.step(s, desired, DT)
        assert s.saturated and s.saturated_fraction > 0.0
        assert s.rotor_speeds.max() == pytest.approx(PLANT.params.rotor_speed_max)
        seen_request_above |= bool(s.requested_rotor_speeds.max() > PLANT.params.rotor_speed_max)
    assert seen_request_above


def test_substeps_compose_like_the_double_integrator() -> None:
    """Two 5 ms ticks fed the propagated reference equal one 10 ms tick (same sub-steps)."""
    plant = RigidBodyPlant(max_substep=0.0025)
    s0 = dataclasses.replace(
        plant.initial(np.array([0.0, 0.0, 1.0])),
        rotation=euler_to_rotation(0.05, -0.03, 0.1),
        velocity=np.array([0.2, 0.0, -0.1]),
    )
    d0 = DesiredTranslational(
        position=np.array([0.3, 0.1, 1.2]),
        velocity=np.array([0.1, 0.0, 0.0]),
        acceleration=np.array([0.2, -0.1, 0.0]),
        yaw=0.2,
    )
    one = plant.step(s0, d0, 0.01)
    h = 0.005
    d1 = dataclasses.replace(
        d0,
        position=d0.position + h * d0.velocity + 0.5 * h * h * d0.acceleration,
        velocity=d0.velocity + h * d0.acceleration,
    )
    two = plant.step(plant.step(s0, d0, h), d1, h)
    assert plant.n_substeps(0.01) == 4 and plant.n_substeps(h) == 2
    np.testing.assert_allclose(two.position, one.position, atol=1e-13)
    np.testing.assert_allclose(two.rotation, one.rotation, atol=1e-12)
    np.testing.assert_allclose(two.integral, one.integral, atol=1e-13)


def test_attitude_from_thrust_and_thrust_clip() -> None:
    r = attitude_from_thrust(np.array([0.0, 0.0, 2.0]), 0.7)
    np.testing.assert_allclose(r, euler_to_rotation(0.0, 0.0, 0.7), atol=1e-15)
    d = np.array([0.3, -0.2, 1.0])
    r = attitude_from_thrust(d, -0.4)
    np.testing.assert_allclose(r[:, 2], d / np.linalg.norm(d))
    assert abs(np.linalg.det(r) - 1.0) < 1e-12
    params, cfg = QuadParams(), InnerLoopConfig()
    f = clip_thrust_vector(params, cfg, np.array([100.0, 0.0, 5.0]))
    assert math.atan2(math.hypot(f[0], f[1]), f[2]) == pytest.approx(cfg.max_tilt)
    f = clip_thrust_vector(params, cfg, np.array([0.0, 0.0, -10.0]))
    assert f[2] == pytest.approx(cfg.min_thrust_fraction * params.weight)
    f = clip_thrust_vector(params, cfg, np.array([10.0, 10.0, 19.0]))
    assert np.linalg.norm(f) == pytest.approx(params.max_thrust)


def _circle_errors(plant: RigidBodyPlant, seconds: float) -> np.ndarray:
    s = plant.initial(np.array([1.0, 0.0, 0.5]))
    errs = []
    for k in range(round(seconds / DT)):
        s = plant.step(s, _circle(k * DT), DT)
        errs.append(float(np.linalg.norm(s.position - _circle((k + 1) * DT).position)))
    return np.array(errs)


def test_propagating_the_reference_within_the_tick_helps() -> None:
    late = slice(round(5.0 / DT), None)
    held = _circle_errors(RigidBodyPlant(propagate_reference=False), 10.0)[late].max()
    propagated = _circle_errors(PLANT, 10.0)[late].max()
    assert propagated < 0.5 * held


def test_integral_absorbs_a_calibration_error() -> None:
    """The body is 15 % heavier, its rotors 10 % weaker and its inertia off by up to 25 % of
    what the inner loop believes: it sags by < 15 cm, then holds within 1 mm; the circle is
    tracked within 3 mm after 10 s."""
    nominal = QuadParams()
    true = dataclasses.replace(
        nominal,
        mass=1.15 * nominal.mass,
        k_force=0.9 * nominal.k_force,
        k_moment=0.8 * nominal.k_moment,
        inertia=(0.012, 0.0075, 0.016),
    )
    plant = RigidBodyPlant(true, controller_params=nominal)
    p = np.array([0.0, 0.0, 1.0])
    s = plant.initial(p)
    dev = []
    for _ in range(round(10.0 / DT)):
        s = plant.step(s, _hold((0.0, 0.0, 1.0)), DT)
        dev.append(float(np.linalg.norm(s.position - p)))
    assert max(dev) < 0.15
    assert dev[-1] < 1e-3
    assert _circle_errors(plant, 15.0)[round(10.0 / DT) :].max() < 0.003


def test_small_step_matches_the_linearised_cascade() -> None:
    """A 1 cm step from hover agrees with the linear model of the documented cascade (PID on
    position, then ``θ'' = k_rate (k_att (a/g - θ) - θ')`` and ``x'' = g θ``, controller
    sampled at the same 2 ms) to 0.5 % of the step."""
    c, g, step = PLANT.inner, PLANT.params.gravity, 0.01
    s = PLANT.initial(np.array([0.0, 0.0, 1.0]))
    desired = _hold((step, 0.0, 1.0))
    e, e_dot, integral, th, th_dot = step, 0.0, 0.0, 0.0, 0.0
    h, worst = 1e-4, 0.0
    for _ in range(round(5.0 / DT)):
        for _ in range(5):  # 2 ms control periods
            v_err = c.position_gain * e + e_dot
            a_cmd = c.velocity_gain * v_err + integral
            integral += 0.002 * c.velocity_integral_gain * v_err
            alpha = c.rate_gain * (c.attitude_gain * (a_cmd / g - th) - th_dot)
            for _ in range(20):
                e, e_dot = e + h * e_dot, e_dot - h * g * th
                th, th_dot = th + h * th_dot, th_dot + h * alpha
        s = PLANT.step(s, desired, DT)
        worst = max(worst, abs((step - s.position[0]) - e))
    assert worst < 0.005 * step


def test_inner_loop_tolerates_a_30ms_rotor_lag() -> None:
    """The default gains are designed for instantaneous rotors; with a 30 ms motor lag the
    1 m step still overshoots < 2 % and the circle is tracked within 1 mm after 5 s."""
    plant = RigidBodyPlant(QuadParams(rotor_time_constant=0.03))
    s = plant.initial(np.array([0.0, 0.0, 0.5]))
    assert s.motor_speeds is not None
    xs = []
    for _ in range(round(6.0 / DT)):
        s = plant.step(s, _hold((1.0, 0.0, 0.5)), DT)
        xs.append(s.position[0])
    assert max(xs) - 1.0 < 0.02
    assert abs(xs[-1] - 1.0) < 2e-3
    assert s.motor_speeds is not None
    np.testing.assert_allclose(s.motor_speeds, s.rotor_speeds, atol=1e-3)  # caught up
    assert _circle_errors(plant, 10.0)[round(5.0 / DT) :].max() < 1e-3
