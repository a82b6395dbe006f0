"""The batch kernels: every candidate filled, the in-range ones sorted, moved pieces offset."""

from __future__ import annotations

import numpy as np
import pytest

from navstack.kernels.batch import (
    distances,
    first_per_group,
    nearest_two,
    piece_distance,
    within_range,
)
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


def test_first_per_group_keeps_each_groups_first_row_in_order() -> None:
    rows = np.array([4, 1, 3, 0, 2, 5], dtype=np.int64)
    values = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    group = np.array([0, 1, 1, 2, 0, 2], dtype=np.int64)  # group of each row
    out_g = np.full(6, -1, dtype=np.int64)
    out_v = np.full(6, np.nan)
    k = first_per_group(rows, values, 6, group, out_g, out_v)
    # rows 4 (group 0), 1 (group 1), 3 (group 2), then 0, 2 and 5 of groups already seen
    assert k == 3
    assert out_g[:3].tolist() == [0, 1, 2]
    assert out_v[:3].tolist() == [0.1, 0.2, 0.3]
    assert first_per_group(rows, values, 0, group, out_g, out_v) == 0


def test_nearest_two_is_the_smallest_and_second_smallest_piece_distance() -> None:
    w = _world_2d()
    tb = w._table
    rng = np.random.default_rng(9)
    n = w.num_pieces
    for _ in range(300):
        q = np.array([*rng.uniform(-8.0, 8.0, 2), 0.0])
        idx = rng.permutation(n).astype(np.int64)
        k = int(rng.integers(0, n + 1))
        row, d1, d2 = nearest_two(q, idx, k, tb.kind, tb.param, tb.ring, tb.verts, tb.offset)
        ds = sorted(
            (piece_distance(q, int(i), tb.kind, tb.param, tb.ring, tb.verts, tb.offset)[0], i)
            for i in idx[:k]
        )
        if k == 0:
            assert (row, d1, d2) == (-1, np.inf, np.inf)
            continue
        assert d1 == ds[0][0]
        assert piece_distance(q, row, tb.kind, tb.param, tb.ring, tb.verts, tb.offset)[0] == d1
        assert d2 == (ds[1][0] if k > 1 else np.inf)
