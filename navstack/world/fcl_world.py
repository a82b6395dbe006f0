"""Obstacle geometry held in FCL, with the queries planning, sensing and simulation need.

Contract
--------
- A :class:`World` holds a set of obstacles as FCL collision objects in one broad-phase
  manager (``DynamicAABBTreeCollisionManager``). It is built once; its only mutable state is
  the time of its moving obstacles (:meth:`World.set_time`), which translates their FCL
  objects and updates the managers. A world without motions never changes.
- 2-D maps are embedded in 3-D: every 2-D shape is a vertical prism spanning
  ``z in [-SLAB/2, SLAB/2]`` and every query is made at ``z = 0``, so 3-D distance equals
  2-D distance. Circles are FCL cylinders, boxes are FCL boxes, polygons are split into
  convex pieces, each held twice: a triangle-mesh prism with its vertices in world
  coordinates for distances (exact; FCL reports mesh nearest points in the mesh's local frame,
  which is then the world frame) and a solid ``Convex`` prism for collision checks (a mesh is
  only a surface: a ball wholly inside it would not collide).
- Every query returns world coordinates of the map's dimension (shape ``(dim,)``).
- Distances are exact to ~1e-12 m for every supported shape outside obstacles (FCL's
  Box/Cylinder/Sphere/mesh distance paths; no GJK on convex hulls). Inside an obstacle the
  signed distance and the nearest surface point are computed analytically from the shape.
- Sensing (:meth:`World.within`) takes its candidates from a neighbour list
  (:mod:`navstack.world.neighbours`, refreshed by the FCL broad phase) and their exact values
  from the compiled kernels (:mod:`navstack.kernels`) on the world's piece table
  (:mod:`navstack.world.piece_table`), moving pieces at their current offsets.
  :meth:`World.broad_phase` is the same query uncached and in FCL, its reference.
  :meth:`World.clearance_distance` (the clearance the closed loop records) is the compiled
  distance of the nearest piece, from a second neighbour list; :meth:`World.clearance`, its
  reference, and every other query (validity, segments) are FCL's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import fcl
import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Point as ShapelyPoint

from navstack.kernels.batch import distances, nearest_covered, within_range
from navstack.world.checks import check_number, check_point, check_world
from navstack.world.convex import Ring, convex_pieces
from navstack.world.motion import Motion
from navstack.world.neighbours import DEFAULT_SKIN, SLACK, NeighbourList
from navstack.world.piece_table import PieceTable, build_piece_table
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere
from navstack.world.spec import MapSpec

SLAB = 10.0
"""Height of the prisms that stand for 2-D shapes, m (queries are made at mid-height)."""

_QUERY_RADIUS = 1e-3
"""Radius of the small sphere used as a point query, m (added back to every distance)."""

NEAREST_GAP = 1e-9
"""Margin beyond the nearest candidate's distance that :meth:`World.clearance_distance`'s
neighbour list must cover, m (the kernels agree with FCL to ~1e-14 m)."""

NEAREST_SKIN = 2.0
"""Skin of :meth:`World.clearance_distance`'s neighbour list, m (the sensing list's is
:data:`~navstack.world.neighbours.DEFAULT_SKIN`). Its value changes no clearance, only how often
the list is refreshed (each refresh a stop of the quad-rotor's compiled loop: a broad phase and
a kernel call) against how many candidates every query evaluates (tens of nanoseconds each):
the list lasts until the robot has used up the skin, so four times the sensing skin refreshes
about a quarter as often."""


@dataclass(frozen=True, slots=True)
class Clearance:
    """Distance from a query point to one obstacle (or obstacle piece).

    Attributes
    ----------
    distance : float
        Distance from the query point to the obstacle surface, m; negative inside.
    point : tuple of float, shape (dim,)
        Nearest point on the obstacle surface, world frame, m.
    obstacle_id : str
        Id of the obstacle the point belongs to.
    piece : int
        Index of the convex piece within that obstacle (0 for everything but split polygons).
    """

    distance: float
    point: tuple[float, ...]
    obstacle_id: str
    piece: int = 0


@dataclass(frozen=True, slots=True)
class _Piece:
    obstacle: Obstacle
    piece: int
    geom: object  # kept referenced: FCL results name the piece by its geometry's identity
    obj: fcl.CollisionObject  # for distance queries (exact)
    solid: fcl.CollisionObject  # for collision queries (a mesh is only a surface: use Convex)
    ring: Ring | None  # the convex ring of a polygon piece
    base: tuple[float, ...] | None  # FCL translation at t = 0 of a moving piece, else None


def _inside_ring(ring: Ring, p: Sequence[float]) -> bool:
    """Whether ``p`` lies strictly inside a convex counter-clockwise ring."""
    n = len(ring)
    for i in range(n):
        (ax, ay), (bx, by) = ring[i], ring[(i + 1) % n]
        if (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) <= 0.0:
            return False
    return True


def _drop_collinear(ring: Ring) -> Ring:
    """``ring`` without vertices that lie on the line through their neighbours.

    A vertex on a straight edge makes a zero-area triangle in the prism's cap, and FCL's mesh
    distance then reports 0 from everywhere (found by the safety property tests).
    """
    out = list(ring)
    i = 0
    while len(out) > 3 and i < len(out):
        (ax, ay), (bx, by), (cx, cy) = out[i - 1], out[i], out[(i + 1) % len(out)]
        cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
        scale = math.hypot(bx - ax, by - ay) * math.hypot(cx - bx, cy - by)
        if abs(cross) <= 1e-12 * scale:
            del out[i]
            i = max(i - 1, 0)
        else:
            i += 1
    return out


def _rz(yaw: float) -> NDArray[np.float64]:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _prism_mesh(ring: Ring) -> fcl.BVHModel:
    """Triangle-mesh prism of a convex counter-clockwise ring, world coordinates."""
    n = len(ring)
    lo, hi = -SLAB / 2.0, SLAB / 2.0
    verts = np.array([(x, y, lo) for x, y in ring] + [(x, y, hi) for x, y in ring], dtype=float)
    tris: list[tuple[int, int, int]] = []
    for i in range(1, n - 1):
        tris.append((0, i + 1, i))  # bottom, facing -z
        tris.append((n, n + i, n + i + 1))  # top, facing +z
    for i in range(n):
        j = (i + 1) % n
        tris.append((i, j, n + j))
        tris.append((i, n + j, n + i))
    model = fcl.BVHModel()
    model.beginModel(len(verts), len(tris))
    model.addSubModel(verts, np.array(tris, dtype=np.int64))
    model.endModel()
    return model


def _prism_convex(ring: Ring) -> fcl.Convex:
    """Solid convex prism of a convex counter-clockwise ring, world coordinates."""
    n = len(ring)
    lo, hi = -SLAB / 2.0, SLAB / 2.0
    verts = np.array([(x, y, lo) for x, y in ring] + [(x, y, hi) for x, y in ring], dtype=float)
    faces: list[int] = [n, *range(n - 1, -1, -1), n, *range(n, 2 * n)]
    for i in range(n):
        j = (i + 1) % n
        faces += [4, i, j, n + j, n + i]
    return fcl.Convex(verts, n + 2, np.array(faces, dtype=np.int64))


def _fcl_geometries(
    ob: Obstacle, dim: int, rings: list[Ring] | None = None
) -> list[tuple[object, fcl.Transform]]:
    """FCL geometries and placements for one obstacle (one per convex ring of a polygon)."""
    if isinstance(ob, Circle):
        tf = fcl.Transform(np.array([ob.center[0], ob.center[1], 0.0]))
        return [(fcl.Cylinder(ob.radius, SLAB), tf)]
    if isinstance(ob, Sphere):
        return [(fcl.Sphere(ob.radius), fcl.Transform(np.array(ob.center, dtype=float)))]
    if isinstance(ob, Box):
        if dim == 2:
            geom = fcl.Box(ob.size[0], ob.size[1], SLAB)
            tf = fcl.Transform(_rz(ob.yaw), np.array([ob.center[0], ob.center[1], 0.0]))
        else:
            geom = fcl.Box(*ob.size)
            tf = fcl.Transform(ob.rotation(), np.array(ob.center, dtype=float))
        return [(geom, tf)]
    if isinstance(ob, Polygon):
        pieces = rings if rings is not None else convex_pieces(list(ob.vertices))
        return [(_prism_mesh(r), fcl.Transform()) for r in pieces]
    raise TypeError(f"unsupported obstacle type {type(ob).__name__}")


def signed_distance(ob: Obstacle, p: Sequence[float]) -> tuple[float, tuple[float, ...]]:
    """Exact signed distance from ``p`` to an obstacle surface and the nearest surface point.

    Analytic (no FCL); used inside obstacles, where FCL's unsigned query only reports overlap,
    and as the reference in tests.

    Parameters
    ----------
    ob : Obstacle
        The obstacle.
    p : sequence of float, shape (dim,)
        Query point, m.

    Returns
    -------
    distance : float
        Signed distance, m (negative inside).
    point : tuple of float, shape (dim,)
        Nearest point on the surface, m.
    """
    q = np.asarray(p, dtype=float)
    if isinstance(ob, Circle | Sphere):
        c = np.asarray(ob.center, dtype=float)
        v = q - c
        n = float(np.linalg.norm(v))
        u = v / n if n > 0 else np.eye(len(c))[0]
        return n - ob.radius, tuple(float(x) for x in c + ob.radius * u)
    if isinstance(ob, Box):
        dim = len(ob.center)
        rot = ob.rotation()[:dim, :dim] if dim == 3 else _rz(ob.yaw)[:2, :2]
        half = np.asarray(ob.size, dtype=float) / 2.0
        local = rot.T @ (q - np.asarray(ob.center, dtype=float))
        outside = np.maximum(np.abs(local) - half, 0.0)
        if np.any(outside > 0):
            near = np.clip(local, -half, half)
            d = float(np.linalg.norm(outside))
        else:  # inside: push out through the nearest face
            gaps = half - np.abs(local)
            k = int(np.argmin(gaps))
            near = local.copy()
            near[k] = math.copysign(half[k], local[k]) if local[k] != 0 else half[k]
            d = -float(gaps[k])
        world = rot @ near + np.asarray(ob.center, dtype=float)
        return d, tuple(float(x) for x in world)
    if isinstance(ob, Polygon):
        poly = shapely.Polygon(ob.vertices)
        pt = ShapelyPoint(float(q[0]), float(q[1]))
        near_pt = shapely.shortest_line(pt, poly.exterior).coords[1]
        d = float(poly.exterior.distance(pt))
        return (-d if poly.contains(pt) else d), (float(near_pt[0]), float(near_pt[1]))
    raise TypeError(f"unsupported obstacle type {type(ob).__name__}")


class World:
    """Obstacles in an FCL broad-phase manager, with distance and validity queries.

    Parameters
    ----------
    obstacles : sequence of Obstacle
        The obstacles this world holds (ids must be unique).
    dim : int
        2 or 3.
    bounds_low, bounds_high : sequence of float, shape (dim,), optional
        Workspace bounds, m; points outside them are invalid. Unbounded if omitted.
    motions : mapping of str to Motion, optional
        Motion of moving obstacles by id (ids not held are ignored); they start at ``t = 0``
        (:meth:`set_time`). Every query answers for the obstacles where they stand at the
        world's current :attr:`time`.
    source : str, optional
        Where the obstacles came from (a map file), named in error messages.

    Raises
    ------
    MapError
        A coordinate, size, angle or motion number is not finite or beyond ±1e6, or a radius
        or size is not positive (checked before FCL sees it: FCL can crash on such input).

    Examples
    --------
    >>> from navstack.world.shapes import Circle
    >>> w = World([Circle(id="c", center=(0.0, 0.0), radius=1.0)], dim=2)
    >>> round(w.clearance((3.0, 0.0)).distance, 9)
    2.0
    """

    def __init__(
        self,
        obstacles: Sequence[Obstacle],
        dim: int,
        bounds_low: Sequence[float] | None = None,
        bounds_high: Sequence[float] | None = None,
        motions: Mapping[str, Motion] | None = None,
        source: str = "<memory>",
    ) -> None:
        if dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {dim}")
        obstacles = tuple(obstacles)
        check_world(obstacles, dim, (bounds_low, bounds_high), motions, source)
        self.dim = dim
        self.obstacles: tuple[Obstacle, ...] = tuple(obstacles)
        self.bounds_low = tuple(bounds_low) if bounds_low is not None else None
        self.bounds_high = tuple(bounds_high) if bounds_high is not None else None
        held = {o.id for o in self.obstacles}
        self.motions: dict[str, Motion] = {k: m for k, m in (motions or {}).items() if k in held}
        """Motions of the moving obstacles held, by id."""
        self.time = 0.0
        """Time the moving obstacles stand at, s (:meth:`set_time`)."""
        self._offset: dict[str, tuple[float, ...]] = {k: (0.0,) * dim for k in self.motions}
        held_m = set(self.motions)
        self._pieces: list[_Piece] = []
        self._by_geom: dict[int, _Piece] = {}
        for ob in self.obstacles:
            if ob.dim != dim:
                raise ValueError(f"obstacle {ob.id!r} is {ob.dim}-D but the world is {dim}-D")
            rings = (
                [_drop_collinear(r) for r in convex_pieces(list(ob.vertices))]
                if isinstance(ob, Polygon)
                else None
            )
            geoms = _fcl_geometries(ob, dim, rings)
            for k, ((geom, tf), ring) in enumerate(
                zip(geoms, rings if rings is not None else [None], strict=True)
            ):
                obj = fcl.CollisionObject(geom, tf)
                solid = obj if ring is None else fcl.CollisionObject(_prism_convex(ring), tf)
                base = tuple(float(x) for x in tf.getTranslation()) if ob.id in held_m else None
                piece = _Piece(ob, k, geom, obj, solid, ring, base)
                self._pieces.append(piece)
                self._by_geom[id(geom)] = piece
        self._has_polygons = any(p.ring is not None for p in self._pieces)
        self._moving = [p for p in self._pieces if p.base is not None]
        self._moving_rows = [i for i, p in enumerate(self._pieces) if p.base is not None]
        self._table = build_piece_table([(p.obstacle, p.ring) for p in self._pieces], dim)
        n = len(self._pieces)
        self._q = np.zeros(3)
        self._out_d = np.zeros(max(n, 1))
        self._out_pt = np.zeros((max(n, 1), 3))
        self._out_row = np.zeros(max(n, 1), dtype=np.int64)
        self._row: dict[int, int] = {id(p.geom): i for i, p in enumerate(self._pieces)}
        self.piece_rows = np.arange(max(n, 1), dtype=np.int64)
        """Every piece-table row, shape (n,) (an index list for the batch kernels)."""
        self.neighbours = NeighbourList(self._broad, n, self.max_speed, DEFAULT_SKIN)
        """The neighbour list :meth:`within` draws its candidate pieces from."""
        self.nearest_list = NeighbourList(self._broad, n, self.max_speed, NEAREST_SKIN)
        """The neighbour list :meth:`clearance_distance` draws the nearest piece from (its
        range: the clearance FCL measured where it was last refreshed)."""
        self._near_origin = np.zeros(3)
        self._near_seen = -1  # refresh count _near_origin was read at
        # mgr.update() refits every object (~2.5 us at 10 objects, ~22 us at 1000), one
        # update(obj) costs ~2 us: refit the whole tree only when few objects are static
        self._bulk_update = len(self._moving) > 1 and 8 * len(self._moving) >= len(self._pieces)
        self._manager = fcl.DynamicAABBTreeCollisionManager()
        if self._pieces:
            self._manager.registerObjects([p.obj for p in self._pieces])
        self._manager.setup()
        self._solid_manager = fcl.DynamicAABBTreeCollisionManager()
        if self._pieces:
            self._solid_manager.registerObjects([p.solid for p in self._pieces])
        self._solid_manager.setup()
        self._query = fcl.CollisionObject(fcl.Sphere(_QUERY_RADIUS))
        self._dist_req = fcl.DistanceRequest(enable_nearest_points=True)
        self._probes: dict[float, fcl.CollisionObject] = {}
        self._id_req = fcl.DistanceRequest()

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def from_map(cls, spec: MapSpec, *, include_unplanned: bool = False) -> World:
        """The world of a map.

        Parameters
        ----------
        spec : MapSpec
            The map.
        include_unplanned : bool
            False (default): static obstacles only, the planner's world (never moving). True:
            static and unplanned obstacles with the map's motions, the world the robot
            actually moves in (the sensor's).

        Raises
        ------
        MapError
            A number of the map (radius, start, heading, goal, bounds, obstacles, motions) is
            not finite or beyond ±1e6, or a radius or size is not positive.
        """
        source = spec.source if isinstance(spec.source, str) else "<memory>"
        check_number(spec.robot_radius, source, "robot_radius", positive=True)
        check_point(spec.start, spec.dim, source, "start.position")
        check_number(spec.start_heading, source, "start.heading_deg")
        check_point(spec.goal, spec.dim, source, "goal")
        obstacles = spec.all_obstacles if include_unplanned else spec.obstacles
        motions = spec.motion if include_unplanned else None
        return cls(obstacles, spec.dim, spec.bounds_low, spec.bounds_high, motions, source)

    @property
    def obstacle_ids(self) -> tuple[str, ...]:
        """Ids of the obstacles held, in order."""
        return tuple(o.id for o in self.obstacles)

    @property
    def num_pieces(self) -> int:
        """Number of FCL collision objects (convex pieces) held."""
        return len(self._pieces)

    # -- motion -------------------------------------------------------------------------------

    @property
    def has_motion(self) -> bool:
        """Whether any obstacle held moves."""
        return bool(self.motions)

    @property
    def max_speed(self) -> float:
        """Largest speed any obstacle held ever reaches, m/s (0 without motions)."""
        return max((m.max_speed for m in self.motions.values()), default=0.0)

    def set_time(self, t: float) -> None:
        """Put the moving obstacles where they stand at time ``t`` (s).

        Translates their FCL objects (distance and solid) and updates both broad-phase
        managers (``mgr.update(obj)``: without it FCL keeps the old bounding boxes). A no-op
        for a world without motions.
        """
        if not self._moving:
            self.time = t
            return
        self.time = t
        moved = set()
        for oid, motion in self.motions.items():
            off = motion.offset(t)
            if off != self._offset[oid]:  # an obstacle holding still is not touched
                self._offset[oid] = off
                moved.add(oid)
        if not moved:
            return
        table_offset = self._table.offset
        for row, pc in zip(self._moving_rows, self._moving, strict=True):
            if pc.obstacle.id not in moved:
                continue
            off = self._offset[pc.obstacle.id]
            table_offset[row, : self.dim] = off
            b = pc.base
            assert b is not None
            z = b[2] + off[2] if self.dim == 3 else b[2]
            tr = np.array((b[0] + off[0], b[1] + off[1], z))
            pc.obj.setTranslation(tr)
            if pc.solid is not pc.obj:
                pc.solid.setTranslation(tr)
            if not self._bulk_update:
                self._manager.update(pc.obj)
                self._solid_manager.update(pc.solid)
        if self._bulk_update:  # one pass over the tree: cheaper than one update per object
            self._manager.update()
            self._solid_manager.update()

    def offset(self, obstacle_id: str) -> tuple[float, ...]:
        """Displacement of an obstacle from its map position at :attr:`time`, m (dim,)."""
        off = self._offset.get(obstacle_id)
        return off if off is not None else (0.0,) * self.dim

    def velocity(self, obstacle_id: str) -> tuple[float, ...]:
        """Velocity of an obstacle at :attr:`time`, m/s, shape (dim,) (zeros if static)."""
        motion = self.motions.get(obstacle_id)
        if motion is None:
            return (0.0,) * self.dim
        return tuple(float(x) for x in motion.velocity_at(self.time))

    def placed(self, obstacle_id: str) -> Obstacle:
        """The obstacle as it stands at :attr:`time` (a moved copy of a moving one)."""
        ob = next(o for o in self.obstacles if o.id == obstacle_id)
        off = self._offset.get(obstacle_id)
        return ob if off is None else translated(ob, off)

    # -- helpers ------------------------------------------------------------------------------

    def _place(self, obj: fcl.CollisionObject, p: Sequence[float] | NDArray[np.float64]) -> None:
        if self.dim == 2:
            obj.setTranslation(np.array([p[0], p[1], 0.0]))
        else:
            obj.setTranslation(np.array([p[0], p[1], p[2]], dtype=float))

    def _piece_of(self, geom: object) -> _Piece:
        return self._by_geom[id(geom)]

    def _exact(self, piece: _Piece, p: Sequence[float]) -> Clearance:
        """The analytic signed distance to a piece where it stands now."""
        if piece.base is None:
            return Clearance(*signed_distance(piece.obstacle, p), piece.obstacle.id, piece.piece)
        off = self._offset[piece.obstacle.id]
        local = [p[i] - off[i] for i in range(self.dim)]
        sd, pt = signed_distance(piece.obstacle, local)
        moved = tuple(pt[i] + off[i] for i in range(self.dim))
        return Clearance(sd, moved, piece.obstacle.id, piece.piece)

    def _from_moving(
        self, piece: _Piece, d: float, near: NDArray[np.float64], p: Sequence[float]
    ) -> Clearance:
        """:meth:`_from_result` for a moved piece (a mesh reports its local frame: shift it)."""
        off = self._offset[piece.obstacle.id]
        local = [p[i] - off[i] for i in range(self.dim)]
        if d < 0.0 or (piece.ring is not None and _inside_ring(piece.ring, local)):
            return self._exact(piece, p)
        if piece.ring is not None:
            pt = tuple(float(near[i]) + off[i] for i in range(self.dim))
        else:
            pt = tuple(float(near[i]) for i in range(self.dim))
        return Clearance(d + _QUERY_RADIUS, pt, piece.obstacle.id, piece.piece)

    def _from_result(
        self, piece: _Piece, d: float, near: NDArray[np.float64], p: Sequence[float]
    ) -> Clearance:
        if piece.base is not None:
            return self._from_moving(piece, d, near, p)
        if d < 0.0 or (piece.ring is not None and _inside_ring(piece.ring, p)):
            # inside (the query sphere overlaps, or it sits within a polygon piece, whose mesh
            # is only a surface): the exact analytic value
            sd, pt = signed_distance(piece.obstacle, p)
            return Clearance(sd, pt, piece.obstacle.id, piece.piece)
        pt = tuple(float(near[i]) for i in range(self.dim))
        return Clearance(d + _QUERY_RADIUS, pt, piece.obstacle.id, piece.piece)

    # -- queries ------------------------------------------------------------------------------

    def in_bounds(self, p: Sequence[float]) -> bool:
        """Whether ``p`` (shape (dim,), m) lies inside the workspace bounds (closed box)."""
        if self.bounds_low is None or self.bounds_high is None:
            return True
        lo, hi = self.bounds_low, self.bounds_high
        for i in range(self.dim):  # noqa: SIM110 (a loop: 3x cheaper than all() in the planner)
            if not lo[i] <= p[i] <= hi[i]:
                return False
        return True

    def clearance(self, p: Sequence[float]) -> Clearance | None:
        """Nearest obstacle surface to ``p`` through one broad-phase distance query.

        Parameters
        ----------
        p : sequence of float, shape (dim,)
            Query point, m.

        Returns
        -------
        Clearance or None
            Distance (negative inside an obstacle), nearest surface point and obstacle id;
            None if the world holds no obstacle.
        """
        if not self._pieces:
            return None
        self._place(self._query, p)
        data = fcl.DistanceData(self._dist_req, fcl.DistanceResult())
        self._manager.distance(self._query, data, fcl.defaultDistanceCallback)
        res = data.result
        d = float(res.min_distance)
        if d < 0.0 or (self._has_polygons and not self._free(self._query)):
            # inside something: unsigned FCL gives no id (and a mesh no inside); exact values
            return min((self._exact(pc, p) for pc in self._pieces), key=lambda c: c.distance)
        return self._from_result(self._piece_of(res.o1), d, res.nearest_points[0], p)

    def clearance_distance(self, p: Sequence[float] | NDArray[np.float64]) -> float:
        """Signed distance from ``p`` (shape (dim,), m) to the nearest obstacle surface, m, from
        the compiled kernels: :meth:`nearest_distance`'s value bit for bit (``inf`` for an
        empty world; negative inside an obstacle), moving pieces where they stand at
        :attr:`time`.

        In 3-D the nearest piece is drawn from :attr:`nearest_list`
        (:func:`~navstack.kernels.batch.nearest_covered`: the list provably holds it). When it
        does not, the list is refreshed at ``p`` with range ``max(d, 0) + 2 NEAREST_GAP``,
        ``d`` the nearest of its old candidates (no nearer than the nearest piece; with none,
        FCL's broad phase distance); the compiled distances (within 1e-14 m of FCL's,
        ``tests/kernels``) then decide again, and only if the list still cannot show its
        nearest piece is every piece evaluated. The closed loop
        records this value as the clearance, so that its compiled and its Python ticks agree
        bit for bit (:meth:`clearance` is FCL's own answer, the reference).
        """
        if not self._pieces:
            return math.inf
        if self.dim != 3:
            return self.nearest_distance(p)
        q = self._q
        q[0], q[1], q[2] = p[0], p[1], p[2]
        row, d = self._nearest_listed(q)
        if row >= 0:
            return d
        if not math.isfinite(d):  # no candidate to go by: FCL's broad phase says how far
            self._place(self._query, q)
            data = fcl.DistanceData(self._dist_req, fcl.DistanceResult())
            self._manager.distance(self._query, data, fcl.defaultDistanceCallback)
            d = float(data.result.min_distance) + _QUERY_RADIUS
        reach = max(d, 0.0) + 2.0 * NEAREST_GAP
        nbl = self.nearest_list
        nbl.refresh((float(q[0]), float(q[1]), float(q[2])), reach, self.time)
        row, d = self._nearest_listed(q)
        return d if row >= 0 else self.nearest_distance(q)

    def _nearest_listed(self, q: NDArray[np.float64]) -> tuple[int, float]:
        """:func:`~navstack.kernels.batch.nearest_covered` on :attr:`nearest_list` at ``q``
        (shape (3,), m): ``(row, d)``, row -1 when the list cannot show its nearest piece."""
        nbl = self.nearest_list
        o = nbl.origin
        if o is None:
            return -1, math.inf
        origin = self._near_origin
        if nbl.refreshes != self._near_seen:
            origin[0], origin[1], origin[2] = o
            self._near_seen = nbl.refreshes
        tb = self._table
        row, d = nearest_covered(
            q, nbl.indices, nbl.count, origin, nbl.radius,
            nbl.max_speed * abs(self.time - nbl.time), NEAREST_GAP, SLACK,
            tb.kind, tb.param, tb.ring, tb.verts, tb.offset,
        )  # fmt: skip
        return int(row), float(d)

    def nearest_distance(self, p: Sequence[float] | NDArray[np.float64]) -> float:
        """Signed distance from ``p`` (m) to the nearest obstacle surface, m, from the
        compiled kernels over every piece (``inf`` for an empty world).

        The same value as :meth:`clearance`'s distance to ~1e-14 m (the kernels against FCL,
        ``tests/kernels``); the closed loop records it as the clearance of a tick in which
        nothing is in sensor range, so that its compiled and its Python ticks agree bit for bit.
        """
        n = len(self._pieces)
        if n == 0:
            return math.inf
        q = self._q
        q[0] = p[0]
        q[1] = p[1]
        q[2] = p[2] if self.dim == 3 else 0.0
        tb = self._table
        distances(
            q, self.piece_rows, n, tb.kind, tb.param, tb.ring, tb.verts, tb.offset,
            self._out_d, self._out_pt,
        )  # fmt: skip
        return float(self._out_d[:n].min())

    @property
    def piece_table(self) -> PieceTable:
        """The flat piece table the distance kernels read (rows in :meth:`piece_key` order)."""
        return self._table

    def piece_key(self, row: int) -> tuple[str, int]:
        """``(obstacle_id, piece)`` of a piece-table row."""
        pc = self._pieces[row]
        return pc.obstacle.id, pc.piece

    def _free(self, obj: fcl.CollisionObject) -> bool:
        data = fcl.CollisionData(fcl.CollisionRequest(), fcl.CollisionResult())
        self._solid_manager.collide(obj, data, fcl.defaultCollisionCallback)
        return not bool(data.result.is_collision)

    def within(self, p: Sequence[float], distance: float) -> list[Clearance]:
        """Every obstacle piece whose surface is at most ``distance`` from ``p``.

        Candidates: the neighbour list (:attr:`neighbours`), refreshed by the FCL broad
        phase (the manager's AABB tree against a sphere of radius ``distance`` + skin) only
        when the robot or the moving obstacles may have used up its skin; exact values: the
        compiled kernel (:func:`navstack.kernels.batch.within_range`) on the piece table,
        which agrees with FCL's narrow phase to ~1e-14 m outside the pieces and with
        :func:`signed_distance` inside (a polygon piece inside: its polygon's exterior).
        :meth:`broad_phase` is the uncached FCL query it is tested against.

        Parameters
        ----------
        p : sequence of float, shape (dim,)
            Query point, m.
        distance : float
            Range, m (>= 0).

        Returns
        -------
        list of Clearance
            One entry per convex piece in range (a split polygon can give several), sorted by
            distance (ties in the broad phase's order).
        """
        if not self._pieces:
            return []
        m = self.within_rows(p, distance)
        if m == 0:
            return []
        ds = self._out_d[:m].tolist()
        pts = self._out_pt[:m, : self.dim].tolist()
        rows = self._out_row[:m].tolist()
        pieces = self._pieces
        return [
            Clearance(d, tuple(pt), pieces[i].obstacle.id, pieces[i].piece)
            for d, pt, i in zip(ds, pts, rows, strict=True)
        ]

    def within_rows(self, p: Sequence[float], distance: float) -> int:
        """:meth:`within` as arrays: the number ``m`` of pieces in range; their distances (m),
        nearest surface points (m) and piece-table rows are the first ``m`` entries of
        :attr:`found_distances`, :attr:`found_points` and :attr:`found_rows` (buffers the next
        query overwrites).

        Parameters
        ----------
        p : sequence of float, shape (dim,)
            Query point, m.
        distance : float
            Range, m (>= 0).
        """
        if not self._pieces:
            return 0
        idx, n = self.neighbours.candidates(p, distance, self.time)
        q = self._q
        q[0] = p[0]
        q[1] = p[1]
        q[2] = p[2] if self.dim == 3 else 0.0
        tb = self._table
        m = within_range(
            q, distance, idx, n, tb.kind, tb.param, tb.ring, tb.verts, tb.offset,
            self._out_d, self._out_pt, self._out_row,
        )  # fmt: skip
        return int(m)

    @property
    def found_distances(self) -> NDArray[np.float64]:
        """Distance buffer of :meth:`within_rows`, m."""
        return self._out_d

    @property
    def found_points(self) -> NDArray[np.float64]:
        """Nearest-point buffer of :meth:`within_rows`, shape (n, 3), m."""
        return self._out_pt

    @property
    def found_rows(self) -> NDArray[np.int64]:
        """Piece-row buffer of :meth:`within_rows`."""
        return self._out_row

    def broad_phase(self, p: Sequence[float], distance: float) -> list[Clearance]:
        """:meth:`within` without the neighbour list or the kernel: the FCL broad phase (the
        manager's AABB tree against a sphere of radius ``distance``) and one ``fcl.distance``
        per candidate, the reference the cached path is tested against.

        Parameters
        ----------
        p : sequence of float, shape (dim,)
            Query point, m.
        distance : float
            Range, m (>= 0).

        Returns
        -------
        list of Clearance
            As :meth:`within`.
        """
        if not self._pieces:
            return []
        probe = self._probe(p, distance)
        self._place(self._query, p)
        found: list[Clearance] = []
        req = self._dist_req
        query = self._query

        def callback(o1: fcl.CollisionObject, o2: fcl.CollisionObject, _: object) -> bool:
            res = fcl.DistanceResult()
            d = fcl.distance(o1, query, req, res)
            c = self._from_result(self._piece_of(res.o1), float(d), res.nearest_points[0], p)
            if c.distance <= distance:
                found.append(c)
            return False

        data = fcl.CollisionData(fcl.CollisionRequest(), fcl.CollisionResult())
        self._manager.collide(probe, data, callback)
        found.sort(key=lambda c: c.distance)
        return found

    def _probe(self, p: Sequence[float], distance: float) -> fcl.CollisionObject:
        """The broad phase's probe sphere of radius ``distance`` (m), placed at ``p`` (m)."""
        probe = self._probes.get(distance)
        if probe is None:  # one probe per radius, reused: building FCL objects costs microseconds
            probe = fcl.CollisionObject(fcl.Sphere(max(distance, _QUERY_RADIUS)))
            self._probes[distance] = probe
        self._place(probe, p)
        return probe

    def _broad(self, p: Sequence[float], distance: float) -> list[int]:
        """Rows of the pieces whose bounding box meets the ball of ``distance`` (m) about
        ``p`` (m), in the FCL manager's order.

        A collision callback is handed fresh wrappers of FCL's objects, so each candidate is
        named by one cheap ``fcl.distance`` (its result holds the geometry itself).
        """
        if not self._pieces:
            return []
        probe = self._probe(p, distance)
        self._place(self._query, p)
        rows: list[int] = []
        row = self._row
        req = self._id_req
        query = self._query

        def callback(o1: fcl.CollisionObject, o2: fcl.CollisionObject, _: object) -> bool:
            res = fcl.DistanceResult()
            fcl.distance(o1, query, req, res)
            rows.append(row[id(res.o1)])
            return False

        data = fcl.CollisionData(fcl.CollisionRequest(), fcl.CollisionResult())
        self._manager.collide(probe, data, callback)
        return rows

    def is_valid(self, p: Sequence[float], radius: float = 0.0) -> bool:
        """Whether a ball of ``radius`` (m) at ``p`` (m) is in bounds and touches no obstacle."""
        if not self.in_bounds(p):
            return False
        if not self._pieces:
            return True
        probe = fcl.CollisionObject(fcl.Sphere(max(radius, 1e-9)))
        self._place(probe, p)
        return self._free(probe)

    def segment_valid(self, a: Sequence[float], b: Sequence[float], radius: float = 0.0) -> bool:
        """Whether the capsule of ``radius`` around segment ``a``-``b`` is free and in bounds.

        Exact (an FCL capsule swept along the segment), not sampled.

        Parameters
        ----------
        a, b : sequence of float, shape (dim,)
            Segment end points, m.
        radius : float
            Robot radius, m.
        """
        if not (self.in_bounds(a) and self.in_bounds(b)):
            return False  # the bounds are a box, so both ends inside means the segment is
        pa = (float(a[0]), float(a[1]), float(a[2]) if self.dim == 3 else 0.0)
        pb = (float(b[0]), float(b[1]), float(b[2]) if self.dim == 3 else 0.0)
        length = math.dist(pa, pb)
        if length < 1e-12:
            return self.is_valid(a, radius)
        if not self._pieces:
            return True
        rot = _rotation_z_to(
            ((pb[0] - pa[0]) / length, (pb[1] - pa[1]) / length, (pb[2] - pa[2]) / length)
        )
        mid = np.array([(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0, (pa[2] + pb[2]) / 2.0])
        tf = fcl.Transform(rot, mid)
        capsule = fcl.CollisionObject(fcl.Capsule(max(radius, 1e-9), length), tf)
        return self._free(capsule)


def _rotation_z_to(u: Sequence[float]) -> NDArray[np.float64]:
    """A rotation taking the unit z axis onto the unit vector ``u`` (3 floats), shape (3, 3).

    Rodrigues' formula about the axis ``z x u``, in plain floats (numpy's ``cross`` costs
    ~40 us per call, which dominated every segment check of the planner).
    """
    ux, uy, uz = float(u[0]), float(u[1]), float(u[2])
    s2 = ux * ux + uy * uy  # |z x u|^2, with z x u = (-uy, ux, 0)
    if s2 < 1e-24:
        return np.eye(3) if uz > 0 else np.diag([1.0, -1.0, -1.0])
    k = (1.0 - uz) / s2
    return np.array(
        [
            [1.0 - k * ux * ux, -k * ux * uy, ux],
            [-k * ux * uy, 1.0 - k * uy * uy, uy],
            [-ux, -uy, uz],
        ]
    )


def translated(ob: Obstacle, offset: Sequence[float]) -> Obstacle:
    """A copy of ``ob`` moved by ``offset`` (m, shape (dim,)); no rotation."""
    if isinstance(ob, Polygon):
        verts = tuple(tuple(v[i] + offset[i] for i in range(2)) for v in ob.vertices)
        return replace(ob, vertices=verts)
    return replace(ob, center=tuple(ob.center[i] + offset[i] for i in range(len(ob.center))))
