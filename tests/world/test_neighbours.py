"""The neighbour list behind ``World.within`` against the uncached FCL query (``broad_phase``):
the same pieces in range, the same values, on random walks through static and moving worlds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.world import Box, Circle, Obstacle, Polygon, Sphere, World
from navstack.world.motion import ConstantVelocity, Motion, Waypoints
from navstack.world.neighbours import NeighbourList

SIDE = {2: 20.0, 3: 10.0}
"""Side of the square (cube) the obstacles are scattered over, m."""


def _world(rng: np.random.Generator, dim: int, n: int, moving: bool) -> World:
    obs: list[Obstacle] = []
    for k in range(n):
        c = rng.uniform(0.0, SIDE[dim], dim)
        u = int(rng.integers(3))
        if dim == 2 and u == 0:
            obs.append(Circle(id=f"o{k}", center=tuple(c), radius=float(rng.uniform(0.2, 1.5))))
        elif dim == 2 and u == 1:
            size = tuple(float(x) for x in rng.uniform(0.2, 3.0, 2))
            obs.append(Box(id=f"o{k}", center=tuple(c), size=size, yaw=float(rng.uniform(-3, 3))))
        elif dim == 2:
            verts = ((0.0, 0.0), (2.0, 0.0), (2.0, 0.6), (0.6, 0.6), (0.6, 2.0), (0.0, 2.0))
            obs.append(Polygon(id=f"o{k}", vertices=tuple((x + c[0], y + c[1]) for x, y in verts)))
        elif u == 0:
            obs.append(Sphere(id=f"o{k}", center=tuple(c), radius=float(rng.uniform(0.2, 1.5))))
        else:
            size = tuple(float(x) for x in rng.uniform(0.2, 3.0, 3))
            ang = rng.uniform(-3.0, 3.0, 3)
            obs.append(
                Box(id=f"o{k}", center=tuple(c), size=size, yaw=ang[0], pitch=ang[1], roll=ang[2])
            )
    motions: dict[str, Motion] = {}
    if moving:
        for ob in obs[::2]:
            if rng.uniform() < 0.5:
                v = tuple(float(x) for x in rng.uniform(-1.5, 1.5, dim))
                motions[ob.id] = ConstantVelocity(velocity=v)
            else:
                anchor = np.asarray(ob.center if not isinstance(ob, Polygon) else ob.vertices[0])
                pts = [tuple(float(x) for x in anchor)]
                for _ in range(3):
                    pts.append(
                        tuple(float(x) for x in np.asarray(pts[-1]) + rng.uniform(-4, 4, dim))
                    )
                motions[ob.id] = Waypoints(times=(0.0, 3.0, 5.0, 9.0), points=tuple(pts))
    return World(obs, dim=dim, motions=motions)


def _walk(world: World, rng: np.random.Generator, steps: int) -> tuple[int, int]:
    """Walk at random, comparing ``within`` with ``broad_phase`` at every step; returns the
    number of comparisons with something in range and the refreshes."""
    dim = world.dim
    p = rng.uniform(0.0, SIDE[dim], dim)
    t = 0.0
    ranges = (1.0, 2.0, 3.0, 3.5)
    r = 3.0
    hits = 0
    for _ in range(steps):
        u = rng.uniform()
        step = 1.5 if u < 0.01 else (0.3 if u < 0.05 else 0.02)  # mostly small, a few jumps
        p = np.clip(p + rng.normal(0.0, step, dim), -2.0, SIDE[dim] + 2.0)
        t += float(rng.choice((0.0, 0.01, 0.05, 0.3), p=(0.05, 0.8, 0.1, 0.05)))
        if rng.uniform() < 0.02:
            r = float(rng.choice(ranges))
        world.set_time(t)
        q = tuple(float(x) for x in p)
        got = world.within(q, r)
        ref = world.broad_phase(q, r)
        assert [c.distance for c in got] == sorted(c.distance for c in got)
        assert {(c.obstacle_id, c.piece) for c in got} == {(c.obstacle_id, c.piece) for c in ref}
        by_key = {(c.obstacle_id, c.piece): c for c in ref}
        for c in got:
            c_ref = by_key[(c.obstacle_id, c.piece)]
            assert c.distance == pytest.approx(c_ref.distance, abs=1e-9)
            np.testing.assert_allclose(c.point, c_ref.point, atol=1e-9)
        hits += bool(ref)
    return hits, world.neighbours.refreshes


@pytest.mark.parametrize(("dim", "moving"), [(2, False), (2, True), (3, False), (3, True)])
def test_within_finds_the_same_pieces_as_the_uncached_fcl_query(dim: int, moving: bool) -> None:
    rng = np.random.default_rng(40 + 2 * dim + moving)
    steps = 0
    for _ in range(3):
        world = _world(rng, dim, 25, moving)
        hits, refreshes = _walk(world, rng, 700)
        steps += 700
        assert hits >= 200  # the walks spend most of their time near obstacles
        assert refreshes < 700 / 3  # and the list is really reused
    assert steps == 2100


def _counting(n: int) -> tuple[NeighbourList, list[tuple[tuple[float, ...], float]]]:
    calls: list[tuple[tuple[float, ...], float]] = []

    def broad(p: object, radius: float) -> list[int]:
        calls.append((tuple(p), radius))  # type: ignore[arg-type]
        return list(range(n))

    return NeighbourList(broad, n, max_speed=0.5, skin=0.5), calls


def test_refresh_only_when_the_skin_may_be_used_up() -> None:
    nl, calls = _counting(3)
    nl.candidates((0.0, 0.0), 3.0, 0.0)
    assert calls == [((0.0, 0.0), 3.5)]
    nl.candidates((0.3, 0.0), 3.0, 0.0)  # moved 0.3 <= 0.5: reused
    nl.candidates((0.3, 0.0), 3.0, 0.3)  # 0.3 + 0.5 * 0.3 = 0.45: reused
    nl.candidates((0.0, 0.0), 2.0, 0.9)  # a smaller range buys skin back: 2 + 0.45 <= 3.5
    assert len(calls) == 1
    nl.candidates((0.3, 0.0), 3.0, 0.5)  # 0.3 + 0.25 > 0.5: the obstacles may have come in
    assert len(calls) == 2 and calls[-1] == ((0.3, 0.0), 3.5)
    nl.candidates((0.3, 0.0), 3.4, 0.5)  # a larger range the skin still covers: reused
    assert len(calls) == 2
    nl.candidates((0.3, 0.0), 3.6, 0.5)  # a larger range than the skin covers
    assert len(calls) == 3 and calls[-1][1] == pytest.approx(4.1)
    nl.candidates((0.3, 0.5), 3.6, 0.5)  # moved the whole skin (the slack is kept): refresh
    assert len(calls) == 4
    idx, n = nl.candidates((0.3, 0.5), 3.6, 0.5)
    assert n == 3 and idx[:n].tolist() == [0, 1, 2] and nl.refreshes == 4


def test_skin_must_be_positive() -> None:
    with pytest.raises(ValueError, match="skin"):
        NeighbourList(lambda p, r: [], 1, 0.0, skin=0.0)
    with pytest.raises(ValueError, match="skin"):
        NeighbourList(lambda p, r: [], 1, 0.0, skin=math.nan)


def test_a_static_world_reuses_the_list_until_the_robot_moves_half_a_metre() -> None:
    world = World([Circle(id="c", center=(0.0, 0.0), radius=1.0)], dim=2)
    for k in range(100):  # 0.49 m in 100 steps
        world.set_time(0.01 * k)
        assert len(world.within((3.0 + 0.0049 * k, 0.0), 3.0)) == 1
    assert world.neighbours.refreshes == 1
    assert world.within((3.6, 0.0), 3.0)[0].distance == pytest.approx(2.6)
    assert world.neighbours.refreshes == 2


@pytest.mark.parametrize("moving", [False, True])
def test_clearance_distance_follows_moving_pieces_bit_for_bit(moving: bool) -> None:
    """The clearance's nearest list (``World.clearance_distance``) on a walk through a 3-D
    world, its obstacles moving or not: the smallest compiled piece distance where every
    piece stands now, bit for bit, FCL's to 1e-9 m, with the list reused."""
    rng = np.random.default_rng(7 + moving)
    world = _world(rng, 3, 25, moving)
    p = rng.uniform(0.0, SIDE[3], 3)
    t = 0.0
    for _ in range(600):
        p = np.clip(p + rng.normal(0.0, 0.02, 3), -2.0, SIDE[3] + 2.0)
        t += 0.01
        world.set_time(t)
        d = world.clearance_distance(p)
        assert d == world.nearest_distance(p)
        ref = world.clearance(tuple(float(x) for x in p))
        assert ref is not None and d == pytest.approx(ref.distance, abs=1e-9)
    assert world.nearest_list.refreshes < 600 / 3
