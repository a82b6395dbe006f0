"""Quad-rotor rigid body (4.2)-(4.13): rotation, rotor mixing, hover balance, integrator."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.quad.rigid import (
    QuadParams,
    RigidState,
    allocate_rotor_speeds,
    clip_rotor_speeds,
    cross,
    euler_to_rotation,
    forces_and_moments,
    hat,
    inverse_mixing_matrix,
    mixing_matrix,
    orthonormalize,
    rigid_derivative,
    rigid_step,
    rigid_step_lagged,
    rot_x,
    rot_y,
    rot_z,
    rotation_to_euler,
    rotor_drag_signs,
    rotor_positions,
    rotor_response,
    so3_exp,
    so3_log,
    vee,
)

P = QuadParams()


def _rest(position: tuple[float, float, float] = (0.0, 0.0, 1.0)) -> RigidState:
    return RigidState(np.array(position, dtype=float), np.zeros(3), np.eye(3), np.zeros(3))


def _is_rotation(r: np.ndarray, tol: float) -> bool:
    return bool(np.abs(r.T @ r - np.eye(3)).max() < tol and abs(np.linalg.det(r) - 1.0) < tol)


# ---------------------------------------------------------------------------- parameters


def test_q_drone_defaults() -> None:
    assert (P.mass, P.inertia, P.k_force, P.k_moment) == (
        1.121,
        (0.01, 0.0082, 0.0148),
        5.11,
        0.0487,
    )
    assert P.size == (0.363, 0.403, 0.139)
    assert P.inertia_matrix.tolist() == np.diag([0.01, 0.0082, 0.0148]).tolist()
    assert P.max_thrust == pytest.approx(4 * 5.11)
    # the "+" frame's rotors fit inside the footprint
    assert P.arm_length < min(P.size[:2]) / 2


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"mass": 0.0}, "mass"),
        ({"inertia": (0.01, -1.0, 0.01)}, "inertia[1]"),
        ({"k_force": float("nan")}, "k_force"),
        ({"rotor_speed_min": 1.0}, "rotor_speed_min"),
        ({"k_force": 2.0}, "k_force"),  # 4 rotors cannot lift m g
        ({"arm_length": -0.1}, "arm_length"),
        ({"rotor_time_constant": -0.01}, "rotor_time_constant"),
    ],
)
def test_bad_params_name_the_field(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(ConfigError, match=field.replace("[", r"\[").replace("]", r"\]")) as err:
        QuadParams(**kwargs)  # type: ignore[arg-type]
    assert "\n" not in str(err.value)


# ---------------------------------------------------------------------------- rotations


def test_rotation_orthonormal_det1_for_random_euler_angles() -> None:
    rng = np.random.default_rng(4)
    for roll, pitch, yaw in rng.uniform(-math.pi, math.pi, size=(200, 3)):
        r = euler_to_rotation(roll, pitch, yaw)
        assert _is_rotation(r, 1e-12)
        np.testing.assert_allclose(r, rot_z(yaw) @ rot_y(pitch) @ rot_x(roll), atol=1e-14)


def test_euler_round_trip() -> None:
    rng = np.random.default_rng(5)
    for _ in range(200):
        angles = (
            rng.uniform(-math.pi, math.pi),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-math.pi, math.pi),
        )
        back = rotation_to_euler(euler_to_rotation(*angles))
        np.testing.assert_allclose(back, angles, atol=1e-10)


def test_third_column_matches_thesis_4_13_and_printed_4_2_is_not_a_rotation() -> None:
    phi, theta, psi = 0.3, -0.2, 1.1
    r = euler_to_rotation(phi, theta, psi)
    s, c = math.sin, math.cos
    # (4.13) with z up: the thrust direction R e_z
    expected = [
        s(phi) * s(psi) + c(phi) * c(psi) * s(theta),
        c(phi) * s(theta) * s(psi) - c(psi) * s(phi),
        c(phi) * c(theta),
    ]
    np.testing.assert_allclose(r[:, 2], expected, atol=1e-15)
    printed = np.array(  # (4.2) exactly as printed in the thesis
        [
            [c(theta) * s(psi), s(phi) * s(theta) * c(psi), r[0, 2]],
            [c(theta) * c(psi), s(phi) * s(theta) * s(psi) + c(theta) * c(psi), r[1, 2]],
            [-s(theta), s(phi) * c(theta), c(phi) * c(theta)],
        ]
    )
    assert not _is_rotation(printed, 1e-3)
    printed_4_11 = printed.copy()
    printed_4_11[1, 0] = c(theta) * s(psi)  # (4.11) fixes entry (2,1) only
    assert not _is_rotation(printed_4_11, 1e-3)


def test_hat_vee_exp() -> None:
    rng = np.random.default_rng(6)
    for _ in range(50):
        w, v = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(hat(w) @ v, np.cross(w, v), atol=1e-14)
        np.testing.assert_allclose(cross(w, v), np.cross(w, v), atol=1e-14)
        np.testing.assert_allclose(vee(hat(w)), w)
        r = so3_exp(w)
        assert _is_rotation(r, 1e-12)
        np.testing.assert_allclose(r @ w, w, atol=1e-12)  # the axis is fixed
    np.testing.assert_allclose(so3_exp(np.array([0.0, 0.0, 0.7])), rot_z(0.7), atol=1e-15)
    np.testing.assert_allclose(so3_exp(np.array([1e-10, 0.0, 0.0])), rot_x(1e-10), atol=1e-15)


def test_so3_log_inverts_exp_up_to_pi() -> None:
    rng = np.random.default_rng(11)
    axes = rng.normal(size=(300, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    angles = np.concatenate(
        [rng.uniform(0.0, math.pi, 280), [0.0, 1e-9, 1e-5], math.pi - np.logspace(-12, -2, 17)]
    )
    for n, a in zip(axes, angles, strict=True):
        w = so3_log(so3_exp(a * n))
        np.testing.assert_allclose(so3_exp(w), so3_exp(a * n), atol=1e-9)
        assert float(np.linalg.norm(w)) == pytest.approx(a, abs=1e-7)
    w = so3_log(rot_z(math.pi))
    np.testing.assert_allclose(np.abs(w), [0.0, 0.0, math.pi], atol=1e-12)


def test_orthonormalize_is_quadratic() -> None:
    r = euler_to_rotation(0.4, -0.3, 2.0)
    for eps in (1e-3, 1e-5):
        bad = r + eps * np.random.default_rng(7).normal(size=(3, 3))
        err_before = np.abs(bad.T @ bad - np.eye(3)).max()
        fixed = orthonormalize(bad)
        err_after = np.abs(fixed.T @ fixed - np.eye(3)).max()
        assert err_after < 10 * err_before**2 + 1e-15


# ---------------------------------------------------------------------------- rotors


def test_hover_needs_exactly_mg_with_zero_moment() -> None:
    w = np.full(4, P.hover_rotor_speed)
    thrust, moment = forces_and_moments(P, w)
    assert thrust == pytest.approx(P.mass * P.gravity, rel=1e-14)
    assert moment.tolist() == [0.0, 0.0, 0.0]
    # K_F is the thrust of one rotor at full normalised speed
    thrust_full, _ = forces_and_moments(P, np.ones(4))
    assert thrust_full == pytest.approx(4 * P.k_force)
    assert 0.7 < P.hover_rotor_speed < 0.75


def test_hover_speeds_hold_the_body_still_for_10s() -> None:
    s = _rest((0.3, -0.2, 1.0))
    w = np.full(4, P.hover_rotor_speed)
    for _ in range(5000):  # 10 s at 2 ms
        s = rigid_step(P, s, w, 0.002)
    assert np.abs(s.position - [0.3, -0.2, 1.0]).max() < 1e-9
    assert np.abs(s.rotation - np.eye(3)).max() < 1e-12
    assert np.abs(s.angular_velocity).max() < 1e-12


# Expected signs of (M_x, M_y, M_z) when one rotor speeds up, for the documented "+" layout:
# rotor 1 at -y, 2 at +x, 3 at +y, 4 at -x; rotors 1, 3 yaw the body +z, rotors 2, 4 yaw it -z.
SIGNS = {0: (-1, 0, 1), 1: (0, -1, -1), 2: (1, 0, 1), 3: (0, 1, -1)}


@pytest.mark.parametrize("rotor", [0, 1, 2, 3])
def test_single_rotor_change_gives_expected_moment_signs(rotor: int) -> None:
    base = np.full(4, P.hover_rotor_speed)
    up = base.copy()
    up[rotor] += 0.05
    t0, m0 = forces_and_moments(P, base)
    t1, m1 = forces_and_moments(P, up)
    assert t1 > t0
    assert tuple(int(v) for v in np.sign(np.round(m1 - m0, 12))) == SIGNS[rotor]


def test_mixing_matches_geometry_brute_force() -> None:
    rng = np.random.default_rng(8)
    pos, signs = rotor_positions(P), rotor_drag_signs()
    for w in rng.uniform(0.0, 1.0, size=(50, 4)):
        forces = [np.array([0.0, 0.0, P.k_force * wk * wk]) for wk in w]
        moment = sum(np.cross(p, f) for p, f in zip(pos, forces, strict=True))
        moment = moment + np.array([0.0, 0.0, float(np.sum(signs * P.k_moment * w * w))])
        thrust, m = forces_and_moments(P, w)
        assert thrust == pytest.approx(sum(f[2] for f in forces))
        np.testing.assert_allclose(m, moment, atol=1e-14)


def test_mixing_matrix_inverts_the_wrench_map() -> None:
    a, inv = mixing_matrix(P), inverse_mixing_matrix(P)
    np.testing.assert_allclose(a @ inv, np.eye(4), atol=1e-13)
    np.testing.assert_allclose(inv, np.linalg.inv(a), atol=1e-10)
    rng = np.random.default_rng(9)
    for w in rng.uniform(0.2, 0.95, size=(50, 4)):
        thrust, moment = forces_and_moments(P, w)
        alloc = allocate_rotor_speeds(P, thrust, moment)
        assert not alloc.saturated
        np.testing.assert_allclose(alloc.rotor_speeds, w, atol=1e-12)


def test_allocation_gives_up_yaw_then_thrust_but_keeps_roll_pitch() -> None:
    # Too much thrust plus a roll moment: thrust is reduced, the roll moment survives.
    alloc = allocate_rotor_speeds(P, 30.0, np.array([0.2, 0.0, 0.0]))
    assert alloc.saturated
    assert alloc.rotor_speeds.max() <= P.rotor_speed_max
    assert alloc.requested.max() > P.rotor_speed_max
    thrust, moment = forces_and_moments(P, alloc.rotor_speeds)
    assert thrust < 30.0
    assert moment[0] == pytest.approx(0.2)
    # At full thrust a yaw demand cannot be met at all; roll/pitch still are.
    alloc = allocate_rotor_speeds(P, P.max_thrust - 1.0, np.array([0.0, -0.1, 0.05]))
    _, moment = forces_and_moments(P, alloc.rotor_speeds)
    assert moment[1] == pytest.approx(-0.1)
    assert 0.0 <= moment[2] < 0.05
    # Near zero thrust the collective is raised so the moments stay available.
    alloc = allocate_rotor_speeds(P, 0.0, np.array([0.1, 0.1, 0.0]))
    assert alloc.rotor_speeds.min() >= P.rotor_speed_min
    _, moment = forces_and_moments(P, alloc.rotor_speeds)
    np.testing.assert_allclose(moment[:2], [0.1, 0.1], atol=1e-12)


def test_allocation_properties_on_random_wrenches() -> None:
    rng = np.random.default_rng(10)
    lo, hi = P.rotor_speed_min, P.rotor_speed_max
    for _ in range(500):
        thrust = rng.uniform(-5.0, 30.0)
        moment = rng.normal(scale=[0.3, 0.3, 0.05])
        alloc = allocate_rotor_speeds(P, thrust, moment)
        assert np.all(alloc.rotor_speeds >= lo) and np.all(alloc.rotor_speeds <= hi)
        t, m = forces_and_moments(P, alloc.rotor_speeds)
        d_rp = inverse_mixing_matrix(P)[:, 1:3] @ moment[:2]
        if d_rp.max() - d_rp.min() <= hi**2 - lo**2:  # roll/pitch alone fit: they are kept
            np.testing.assert_allclose(m[:2], moment[:2], atol=1e-12)
        if not alloc.saturated:
            assert t == pytest.approx(thrust)
            np.testing.assert_allclose(m, moment, atol=1e-12)
        else:  # yaw is never amplified or reversed
            assert -1e-9 <= m[2] / moment[2] <= 1.0 + 1e-9


def test_clip_rotor_speeds() -> None:
    clipped = clip_rotor_speeds(P, np.array([-0.5, 0.5, 1.5, 1.0]))
    assert clipped.tolist() == [0.0, 0.5, 1.0, 1.0]
    # rigid_step clips too: speeds above the limit give at most full thrust
    s = rigid_step(P, _rest(), np.full(4, 3.0), 0.01)
    s_full = rigid_step(P, _rest(), np.ones(4), 0.01)
    np.testing.assert_array_equal(s.velocity, s_full.velocity)


# ---------------------------------------------------------------------------- integrator


def test_free_fall_matches_g_t2_over_2() -> None:
    s = RigidState(np.array([0.0, 0.0, 100.0]), np.array([1.0, -0.5, 2.0]), np.eye(3), np.zeros(3))
    dt, n = 0.002, 1500
    for _ in range(n):
        s = rigid_step(P, s, np.zeros(4), dt)
    t = n * dt
    np.testing.assert_allclose(
        s.position, [t, -0.5 * t, 100.0 + 2.0 * t - 0.5 * P.gravity * t * t], atol=1e-9
    )
    np.testing.assert_allclose(s.velocity, [1.0, -0.5, 2.0 - P.gravity * t], atol=1e-9)


def test_pure_yaw_moment_spins_about_z_only() -> None:
    mz = 0.01
    w2 = inverse_mixing_matrix(P) @ np.array([P.mass * P.gravity, 0.0, 0.0, mz])
    w = np.sqrt(w2)
    thrust, moment = forces_and_moments(P, w)
    assert thrust == pytest.approx(P.mass * P.gravity)
    np.testing.assert_allclose(moment, [0.0, 0.0, mz], atol=1e-15)
    s, dt, n = _rest(), 0.002, 1000
    for _ in range(n):
        s = rigid_step(P, s, w, dt)
    t = n * dt
    alpha = mz / P.inertia[2]
    np.testing.assert_allclose(s.angular_velocity, [0.0, 0.0, alpha * t], atol=1e-12)
    np.testing.assert_allclose(s.rotation, rot_z(0.5 * alpha * t * t), atol=1e-9)
    np.testing.assert_allclose(s.position, [0.0, 0.0, 1.0], atol=1e-9)


def test_long_torque_free_tumble_keeps_rotation_energy_and_momentum() -> None:
    j = np.asarray(P.inertia)
    w0 = np.array([2.0, -1.0, 3.0])  # about no principal axis: a genuine tumble
    s = RigidState(np.zeros(3), np.zeros(3), euler_to_rotation(0.2, 0.1, -0.4), w0)
    energy0 = 0.5 * float(w0 @ (j * w0))
    momentum0 = s.rotation @ (j * w0)
    f = np.array([0.0, 0.0, P.mass * P.gravity])  # cancel gravity: stay in place
    for _ in range(20000):  # 40 s at 2 ms, rotors off
        s = rigid_step(P, s, np.zeros(4), 0.002, f)
    assert _is_rotation(s.rotation, 1e-12)
    w = s.angular_velocity
    assert 0.5 * float(w @ (j * w)) == pytest.approx(energy0, rel=1e-10)
    np.testing.assert_allclose(s.rotation @ (j * w), momentum0, rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(s.position, 0.0, atol=1e-9)


def test_derivative_is_4_7_and_4_12() -> None:
    r = euler_to_rotation(0.1, 0.2, 0.3)
    w = np.array([0.5, -0.2, 0.1])
    s = RigidState(np.zeros(3), np.array([1.0, 2.0, 3.0]), r, w)
    moment, force = np.array([0.01, 0.02, -0.01]), np.array([0.5, 0.0, -0.2])
    d = rigid_derivative(P, s, 12.0, moment, force)
    j = P.inertia_matrix
    np.testing.assert_allclose(d.position, s.velocity)
    np.testing.assert_allclose(
        P.mass * d.velocity, -P.mass * P.gravity * np.eye(3)[2] + r @ [0, 0, 12.0] + force
    )
    np.testing.assert_allclose(j @ d.angular_velocity + np.cross(w, j @ w), moment, atol=1e-15)
    np.testing.assert_allclose(d.rotation, r @ hat(w))


def test_rotor_lag_is_an_exact_first_order_response() -> None:
    lagged = QuadParams(rotor_time_constant=0.03)
    w0, cmd = np.full(4, 0.5), np.array([1.0, 0.2, 1.4, 0.5])  # 1.4 is clipped to 1.0
    for t in (0.0, 0.01, 0.03, 0.2):
        expected = np.array([1.0, 0.2, 1.0, 0.5]) + (w0 - [1.0, 0.2, 1.0, 0.5]) * math.exp(
            -t / 0.03
        )
        np.testing.assert_allclose(rotor_response(lagged, w0, cmd, t), expected, atol=1e-15)
    # stepping in pieces composes (the lag is integrated exactly)
    s, w = _rest(), w0
    for _ in range(10):
        s, w = rigid_step_lagged(lagged, s, w, cmd, 0.002)
    np.testing.assert_allclose(w, rotor_response(lagged, w0, cmd, 0.02), atol=1e-14)
    # without lag it is rigid_step with the command
    s1, w1 = rigid_step_lagged(P, _rest(), w0, cmd, 0.002)
    s2 = rigid_step(P, _rest(), cmd, 0.002)
    np.testing.assert_array_equal(w1, clip_rotor_speeds(P, cmd))
    for a, b in zip(s1, s2, strict=True):
        np.testing.assert_array_equal(a, b)


def test_lagged_rotors_give_less_climb_at_first() -> None:
    """Full throttle from hover: the lagged body climbs less in 50 ms than the ideal one, and
    the same once the rotors have caught up (velocity gain over a later interval)."""
    lagged = QuadParams(rotor_time_constant=0.03)
    hover = np.full(4, P.hover_rotor_speed)
    ideal, lag, w = _rest(), _rest(), hover
    for _ in range(25):
        ideal = rigid_step(P, ideal, np.ones(4), 0.002)
        lag, w = rigid_step_lagged(lagged, lag, w, np.ones(4), 0.002)
    assert lag.velocity[2] < ideal.velocity[2]
    v_ideal, v_lag = ideal.velocity[2], lag.velocity[2]
    for _ in range(500):  # rotors settle: ~33 time constants
        ideal = rigid_step(P, ideal, np.ones(4), 0.002)
        lag, w = rigid_step_lagged(lagged, lag, w, np.ones(4), 0.002)
    gain_ideal, gain_lag = ideal.velocity[2] - v_ideal, lag.velocity[2] - v_lag
    assert gain_lag < gain_ideal
    assert gain_lag == pytest.approx(gain_ideal, rel=0.05)
