"""Fig 6.1's obstacle slice: the geometry (sphere and rotated box), the component figure's
gid-tagged bands, and V's rises in avoidance by cause against their one-tick bound."""

from __future__ import annotations

import numpy as np
import pytest

from navstack.reproduce.derived import avoidance_rise_analysis
from navstack.robots.quad.figures import quad_position_figure
from navstack.robots.quad.scenario import run_quad, scenario
from navstack.robots.quad.slices import box_slice, sphere_slice
from navstack.world.shapes import Box, Sphere


def _inside_box(box: Box, pts: np.ndarray) -> np.ndarray:
    q = (pts - np.asarray(box.center)) @ box.rotation()
    return np.all(np.abs(q) <= 0.5 * np.asarray(box.size) + 1e-12, axis=1)


def test_sphere_slice_ends_lie_on_the_grown_sphere_and_a_miss_is_nan() -> None:
    s = Sphere(id="s", center=(10.0, 10.0, 9.0), radius=3.0)
    rng = np.random.default_rng(4)
    p = rng.uniform(5.0, 15.0, size=(200, 3))
    for axis in range(3):
        for grow in (0.0, 0.2):
            lo, hi = sphere_slice(s, p, axis, grow=grow)
            cut = np.isfinite(lo)
            assert cut.any() and (~cut).any()
            for ends in (lo, hi):
                q = p.copy()
                q[:, axis] = ends
                d = np.linalg.norm(q[cut] - np.asarray(s.center), axis=1)
                np.testing.assert_allclose(d, 3.0 + grow, atol=1e-9)
            # a miss: the line's distance from the centre exceeds the radius
            others = [k for k in range(3) if k != axis]
            off = np.linalg.norm(p[~cut][:, others] - np.asarray(s.center)[others], axis=1)
            assert np.all(off > 3.0 + grow) and np.all(np.isnan(hi[~cut]))
    with pytest.raises(ValueError, match="axis must be 0, 1 or 2"):
        sphere_slice(s, p, 3)
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        sphere_slice(s, p[:, :2], 0)


def test_box_slice_matches_dense_sampling_of_a_rotated_box() -> None:
    box = Box(id="b", center=(1.0, -0.5, 0.8), size=(1.2, 0.3, 0.9), yaw=1.3, pitch=0.2, roll=-0.4)
    rng = np.random.default_rng(7)
    p = rng.uniform(-0.5, 2.5, size=(60, 3)) + np.array([0.0, -1.5, -0.5])
    s = np.linspace(-3.0, 3.0, 60_001)
    hits = 0
    for axis in range(3):
        lo, hi = box_slice(box, p, axis)
        for i in range(p.shape[0]):
            line = np.repeat(p[i : i + 1], s.size, axis=0)
            line[:, axis] += s
            inside = _inside_box(box, line)
            if not inside.any():
                assert np.isnan(lo[i]) and np.isnan(hi[i])
                continue
            hits += 1
            got = line[inside, axis]
            assert lo[i] == pytest.approx(got.min(), abs=2e-4)
            assert hi[i] == pytest.approx(got.max(), abs=2e-4)
    assert hits >= 10


def test_fig6_1_component_view_draws_the_slice_and_the_robot_stays_out() -> None:
    spec, run = scenario("fig6_1")
    res = run_quad(spec, run)
    fig = quad_position_figure({"translational": res}, spec=spec)
    by_gid = {a.get_gid(): a for a in fig.axes[0].get_children() if a.get_gid()}
    drawn = [k for k, axis in enumerate("xyz") if f"slice:sphere:{axis}" in by_gid]
    assert drawn  # the robot's lines through the sphere cut it while it passes
    for k in drawn:
        paths = by_gid[f"slice:sphere:{'xyz'[k]}"].get_paths()
        band = np.concatenate([path.vertices for path in paths])
        lo, hi = sphere_slice(spec.obstacles[0], res.position, k)  # type: ignore[arg-type]
        assert band[:, 1].max() == pytest.approx(np.nanmax(hi))
        assert band[:, 1].min() == pytest.approx(np.nanmin(lo))
    checked = 0
    for axis in "xyz":
        lo_line = by_gid.get(f"slice-region:sphere:{axis}:lo")
        hi_line = by_gid.get(f"slice-region:sphere:{axis}:hi")
        if lo_line is None:
            continue
        pos = by_gid[f"position:{axis}"].get_ydata()
        rlo, rhi = np.asarray(lo_line.get_ydata()), np.asarray(hi_line.get_ydata())
        m = np.isfinite(rlo)
        # outside the avoidance region <=> the component is outside the region's slice
        assert np.all((pos[m] <= rlo[m] + 1e-3) | (pos[m] >= rhi[m] - 1e-3))
        checked += int(m.sum())
    assert checked > 50
    plain = quad_position_figure({"translational": res})
    assert not [a for a in plain.axes[0].get_children() if str(a.get_gid()).startswith("slice")]


def test_avoidance_rises_are_split_by_cause_and_checked_against_their_bound() -> None:
    dt = 0.01
    n = 4
    zeta = np.ones(n, dtype=np.int8)
    gi = np.zeros(n, dtype=np.int32)
    v = np.tile([1.0, 0.0, 0.0], (n, 1))
    p_n = np.zeros((n, 3))
    # tick 0 -> 1: receding (eps . eps_nu > 0), V rises by 0.01
    # tick 1 -> 2: closing, p_n held, V rises by 0.001
    # tick 2 -> 3: p_n re-chosen 1 m away (farther than dt |v|): V rises by 0.5
    err = np.zeros((n, 6))
    err[0] = [1.0, 0, 0, 0.1, 0, 0]
    err[1] = [1.0, 0, 0, -0.1, 0, 0]
    err[2] = [1.0, 0, 0, -0.1, 0, 0]
    err[3] = [1.0, 0, 0, -0.1, 0, 0]
    p_n[3] = [1.0, 0.0, 0.0]
    lyap = np.array([1.0, 1.01, 1.011, 1.511])
    got = avoidance_rise_analysis(lyap, zeta, gi, err, v, p_n, dt)
    assert got["lyapunov_rising_ticks_avoidance_receding"] == 1
    assert got["lyapunov_rising_ticks_avoidance_closing"] == 1
    assert got["lyapunov_rising_ticks_avoidance_rechosen"] == 1
    assert got["lyapunov_rise_max_avoidance_closing"] == pytest.approx(0.001)
    # bounds: 1 * 0.01 + 0.5 * 1e-4 for the first two (|dv| = 0); the re-chosen one 1.01 ...
    b = 0.01 + 0.5e-4
    assert got["lyapunov_rise_bound_ratio_avoidance"] == pytest.approx(0.01 / b)
    # a rise the robot's motion cannot explain exceeds 1
    lyap[1] = 1.5
    lyap[2], lyap[3] = 1.5, 1.5
    assert (
        avoidance_rise_analysis(lyap, zeta, gi, err, v, p_n, dt)[
            "lyapunov_rise_bound_ratio_avoidance"
        ]
        > 1.0
    )
    # in tracking nothing is counted
    none = avoidance_rise_analysis(lyap, np.zeros(n, dtype=np.int8), gi, err, v, p_n, dt)
    assert none["lyapunov_rise_bound_ratio_avoidance"] == 0.0
