"""The batch kernels: every candidate filled, the in-range ones sorted, moved pieces offset."""

from __future__ import annotations

import numpy as np
import pytest

from navstack.kernels.batch import distances, piece_distance, within_range
from navstack.world import Box, Circle, Polygon, Sphere, World, signed_distance
from navstack.world.fcl_world import translated
from navstack.world.motion import ConstantVelocity

L_SHAPE = ((0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 1.0), (1.0, 4.0), (0.0, 4.0))


def _world_2d() -> World:
    obs = [
        Circle(id="c", center=(5.0, 5.0), radius=1.0),
        Box(id="b", center=(-3.0, 2.0), size=(2.0, 1.0), yaw=0.4),
        Polygon(id="L", vertices=L_SHAPE),
        Circle(id="m", center=(0.0, -4.0), radius=0.5),
    ]
    return World(obs, dim=2, motions={"m": ConstantVelocity(velocity=(0.3, 0.2))})


def test_distances_fill_every_candidate_like_piece_distance() -> None:
    w = _world_2d()
    tb = w._table
    rng = np.random.default_rng(5)
    n = w.num_pieces
    out_d, out_pt = np.full(n, np.nan), np.full((n, 3), np.nan)
    for _ in range(500):
        q = np.array([*rng.uniform(-8.0, 8.0, 2), 0.0])
        idx = rng.permutation(n).astype(np.int64)
        k = int(rng.integers(1, n + 1))
        distances(q, idx, k, tb.kind, tb.param, tb.ring, tb.verts, tb.offset, out_d, out_pt)
        for j in range(k):
            d, x, y, z = piece_distance(
                q, int(idx[j]), tb.kind, tb.param, tb.ring, tb.verts, tb.offset
            )
            assert (out_d[j], *out_pt[j]) == (d, x, y, z)


def test_within_range_keeps_the_pieces_in_range_nearest_first() -> None:
    w = _world_2d()
    tb = w._table
    rng = np.random.default_rng(6)
    n = w.num_pieces
    idx = np.arange(n, dtype=np.int64)
    all_d, all_pt = np.zeros(n), np.zeros((n, 3))
    out_d, out_pt, out_row = np.zeros(n), np.zeros((n, 3)), np.zeros(n, dtype=np.int64)
    seen = set()
    for _ in range(500):
        q = np.array([*rng.uniform(-8.0, 8.0, 2), 0.0])
        radius = float(rng.uniform(0.0, 6.0))
        distances(q, idx, n, tb.kind, tb.param, tb.ring, tb.verts, tb.offset, all_d, all_pt)
        m = within_range(
            q, radius, idx, n, tb.kind, tb.param, tb.ring, tb.verts, tb.offset,
            out_d, out_pt, out_row,
        )  # fmt: skip
        expect = sorted((i for i in range(n) if all_d[i] <= radius), key=lambda i: all_d[i])
        assert out_row[:m].tolist() == expect
        np.testing.assert_array_equal(out_d[:m], all_d[expect])
        np.testing.assert_array_equal(out_pt[:m], all_pt[expect])
        seen.add(m)
    assert len(seen) >= 3  # empty, partial and fuller answers were all exercised


def test_moving_piece_is_its_map_piece_translated_by_the_offset() -> None:
    w = _world_2d()
    rng = np.random.default_rng(7)
    row = next(i for i, pc in enumerate(w._pieces) if pc.obstacle.id == "m")
    tb = w._table
    for t in (0.0, 3.0, 17.5):
        w.set_time(t)
        off = w.offset("m")
        np.testing.assert_array_equal(tb.offset[row, :2], off)
        moved = translated(w._pieces[row].obstacle, off)
        for _ in range(100):
            q = np.array([*rng.uniform(-4.0, 8.0, 2), 0.0])
            d, x, y, _ = piece_distance(q, row, tb.kind, tb.param, tb.ring, tb.verts, tb.offset)
            d_ref, pt_ref = signed_distance(moved, q[:2])
            assert d == pytest.approx(d_ref, abs=1e-9)
            np.testing.assert_allclose((x, y), pt_ref, atol=1e-9)


def test_three_d_nearest_points_lie_on_the_surface() -> None:
    w = World(
        [
            Sphere(id="s", center=(1.0, 2.0, 3.0), radius=0.7),
            Box(
                id="B", center=(-2.0, 0.0, 1.0), size=(1.0, 2.0, 0.5), yaw=0.3, pitch=0.2, roll=-0.4
            ),
        ],
        dim=3,
    )
    tb = w._table
    rng = np.random.default_rng(8)
    for _ in range(300):
        q = rng.uniform(-5.0, 5.0, 3)
        for row in range(2):
            d, x, y, z = piece_distance(q, row, tb.kind, tb.param, tb.ring, tb.verts, tb.offset)
            # the nearest point is on the surface: its own signed distance is 0
            d_on, _ = signed_distance(w._pieces[row].obstacle, (x, y, z))
            assert abs(d_on) <= 1e-9
            assert abs(d) == pytest.approx(float(np.linalg.norm(q - (x, y, z))), abs=1e-9)


def test_unknown_kind_gives_nan() -> None:
    w = _world_2d()
    tb = w._table
    kind = tb.kind.copy()
    kind[0] = 99
    d, *_ = piece_distance(np.zeros(3), 0, kind, tb.param, tb.ring, tb.verts, tb.offset)
    assert np.isnan(d)
