"""The compiled flight core: one outer tick equals its parts, packing round-trips, and the
public Python API runs the compiled functions (one source of truth)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from navstack.robots.quad import flight
from navstack.robots.quad.inner import InnerLoopConfig, inner_loop, pack_gains
from navstack.robots.quad.plant import DesiredTranslational, RigidBodyPlant
from navstack.robots.quad.rigid import (
    QuadParams,
    RigidState,
    euler_to_rotation,
    pack_params,
    pack_state,
    rigid_step,
    rigid_step_lagged,
    unpack_state,
)


def _state(rng: np.random.Generator) -> RigidState:
    return RigidState(
        rng.uniform(-1, 1, 3),
        rng.uniform(-0.5, 0.5, 3),
        euler_to_rotation(*rng.uniform(-0.3, 0.3, 3)),
        rng.uniform(-0.5, 0.5, 3),
    )


def test_packing_round_trips_and_names_every_field() -> None:
    rng = np.random.default_rng(0)
    s = _state(rng)
    back = unpack_state(pack_state(s))
    for a, b in zip(s, back, strict=True):
        np.testing.assert_array_equal(a, b)
    p = QuadParams(rotor_time_constant=0.02)
    packed = pack_params(p)
    assert packed[flight.MASS] == p.mass
    assert tuple(packed[flight.IXX : flight.IZZ + 1]) == p.inertia
    assert packed[flight.TAU] == 0.02
    cfg = InnerLoopConfig(max_rate=4.0)
    assert pack_gains(cfg)[flight.MAX_RATE] == 4.0
    assert set(flight.GAIN_FIELDS) == set(InnerLoopConfig.__dataclass_fields__)


@pytest.mark.parametrize("tau", [0.0, 0.03])
def test_one_tick_is_its_substeps(tau: float) -> None:
    """RigidBodyPlant.step (one compiled call) = n x (inner loop, then an RK4 step) through
    the public functions, to rounding."""
    rng = np.random.default_rng(1)
    params = QuadParams(rotor_time_constant=tau)
    plant = RigidBodyPlant(params)
    state = plant.initial(np.array([0.0, 0.0, 1.0]), yaw=0.3)
    desired = DesiredTranslational(
        position=np.array([0.4, -0.2, 1.3]),
        velocity=np.array([0.2, 0.1, 0.0]),
        acceleration=np.array([0.1, 0.0, -0.2]),
        yaw=0.5,
    )
    force = rng.uniform(-1, 1, 3)
    dt = 0.01
    out = plant.step(state, desired, dt, force_disturbance=force)
    n = plant.n_substeps(dt)
    h = dt / n
    rigid, integral = state.rigid, state.integral
    motors = state.rotor_speeds
    for i in range(n):
        t = i * h
        io = inner_loop(
            params,
            plant.inner,
            rigid,
            desired.position + t * desired.velocity + 0.5 * t * t * desired.acceleration,
            desired.velocity + t * desired.acceleration,
            desired.acceleration,
            desired.yaw,
            integral,
            h,
        )
        integral = io.integral
        if tau > 0.0:
            rigid, motors = rigid_step_lagged(params, rigid, motors, io.rotor_speeds, h, force)
        else:
            rigid = rigid_step(params, rigid, io.rotor_speeds, h, force)
    np.testing.assert_allclose(out.position, rigid.position, atol=1e-12)
    np.testing.assert_allclose(out.rotation, rigid.rotation, atol=1e-12)
    np.testing.assert_allclose(out.angular_velocity, rigid.angular_velocity, atol=1e-12)
    np.testing.assert_allclose(out.integral, integral, atol=1e-12)
    np.testing.assert_allclose(out.rotor_speeds, io.rotor_speeds, atol=1e-12)
    if tau > 0.0:
        assert out.motor_speeds is not None
        np.testing.assert_allclose(out.motor_speeds, motors, atol=1e-12)
    else:
        assert out.motor_speeds is None


def test_the_python_api_runs_the_compiled_core() -> None:
    """The rigid body and inner-loop functions are wrappers of flight's kernels: no second
    copy of a law to drift."""
    from navstack.robots.quad import inner, rigid

    assert rigid.so3_log is flight.so3_log
    assert rigid.orthonormalize is flight.orthonormalize
    assert rigid.cross is flight.cross
    src_rigid = Path(rigid.__file__).read_text(encoding="utf-8")
    src_inner = Path(inner.__file__).read_text(encoding="utf-8")
    for law in ("flight.rk4(", "flight.allocate(", "flight.wrench(", "flight.derivative("):
        assert law in src_rigid, law
    assert "flight.inner_loop(" in src_inner
    assert "np.linalg.norm" not in src_inner  # the cascade's arithmetic lives in flight


def test_near_pi_rotation_log_is_exact() -> None:
    """so3_log's near-π branch (axis from the symmetric part) recovers the rotation."""
    axis = np.array([0.3, -0.5, 0.81])
    axis /= np.linalg.norm(axis)
    from navstack.robots.quad.rigid import so3_exp

    for angle in (np.pi - 1e-6, np.pi - 5e-5, np.pi):
        w = flight.so3_log(so3_exp(angle * axis))
        np.testing.assert_allclose(so3_exp(w), so3_exp(angle * axis), atol=1e-9)
