"""Planning on the Bug Trap: navstack's OMPL adapter against bare OMPL + FCL, RRT* vs optimum.

Measured in one process and one run (these machines are noisy, so the ratios mean the most):

1. RRT planning cost, median over ``--seeds`` seeds (default 30; best of 3 solves each), of
   ``navstack.mission.plan_map`` (which calls ``navstack.planning.plan``; no simplification)
   and of a bare OMPL + FCL solve written directly against the two libraries with the same
   settings (RRT, goal bias 0.05, range 5 m, the same exact sphere / capsule checks of radius
   r + margin, the same seeds). The bare baseline is not C++ alone: its state validity
   checker and motion validator are Python callbacks too (as OMPL's Python bindings require
   for an FCL check), so the ratio measures navstack's adapter, not the cost of Python
   callbacks. Measured in CPU time (``time.process_time``) over the whole call, set-up (FCL
   objects, OMPL objects) included on both sides, and for navstack with ``plan()``'s copy of
   the planner's search tree into numpy (``ompl_planner._tree``: ``PlannerData`` read vertex
   by vertex), which happens after the solve and is outside ``PlanResult.planning_time``; the
   copy is also timed on its own (its wrapper's CPU, summed over the call's plans). The solve
   alone (wall time, ``planning_time`` against the bare solve) is printed as well. Target:
   the whole-call ratio navstack / bare <= 1.2.
2. RRT* path length after a 1 s budget (``--rrtstar-seeds`` seeds, margin 0 so the planner's
   free space is the obstacles grown by r) against the true shortest path on the same map,
   computed as a visibility graph over the obstacles grown by r (rounded corners approximated
   by polygons inside and outside the true arcs, which bracket the optimum). Target: within 3 %.

Usage::

    python benchmarks/planning.py [--seeds 30] [--rrtstar-seeds 5] [--map maps/bug_trap.yaml]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path
from typing import Any

import fcl
import numpy as np
import shapely
from cpu_timing import timed
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from navstack.mission import plan_map
from navstack.planning import PlannerConfig, ompl_planner
from navstack.world.mapfile import load_map
from navstack.world.shapes import Box, Circle
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[1]
RANGE = 5.0


def _bare_manager(spec: MapSpec) -> Any:
    objs = []
    for o in spec.obstacles:
        if isinstance(o, Box):
            rot = o.rotation()
            g = fcl.Box(o.size[0], o.size[1], 10.0)
            tf = fcl.Transform(rot if rot.shape == (3, 3) else _embed(rot), [*o.center, 0.0])
        elif isinstance(o, Circle):
            g = fcl.Cylinder(o.radius, 10.0)
            tf = fcl.Transform(np.array([*o.center, 0.0]))
        else:
            raise SystemExit("the bare solver here handles boxes and circles only")
        objs.append(fcl.CollisionObject(g, tf))
    mgr = fcl.DynamicAABBTreeCollisionManager()
    mgr.registerObjects(objs)
    mgr.setup()
    return mgr, objs


def _embed(rot2: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.eye(3)
    out[:2, :2] = rot2
    return out


def bare_rrt(spec: MapSpec, seed: int, radius: float) -> tuple[float, float, bool]:
    """RRT written directly against OMPL and FCL (validity checks as Python callbacks, as in
    navstack); returns (solve wall time s, CPU of the whole call with its set-up s, exact)."""
    c0 = time.process_time()
    mgr, _objs = _bare_manager(spec)

    def free(obj: Any) -> bool:
        cd = fcl.CollisionData(fcl.CollisionRequest(), fcl.CollisionResult())
        mgr.collide(obj, cd, fcl.defaultCollisionCallback)
        return not cd.result.is_collision

    def state_ok(s: Any) -> bool:
        return free(
            fcl.CollisionObject(fcl.Sphere(radius), fcl.Transform(np.array([s[0], s[1], 0.0])))
        )

    class MV(ob.MotionValidator):  # type: ignore[misc]
        def checkMotion(self, a: Any, b: Any) -> bool:
            dx, dy = b[0] - a[0], b[1] - a[1]
            n = math.hypot(dx, dy)
            if n < 1e-12:
                return state_ok(b)
            ux, uy = dx / n, dy / n  # Rodrigues: z onto (ux, uy, 0)
            rot = np.array(
                [[1 - ux * ux, -ux * uy, ux], [-ux * uy, 1 - uy * uy, uy], [-ux, -uy, 0]]
            )
            mid = np.array([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, 0.0])
            cap = fcl.CollisionObject(fcl.Capsule(radius, n), fcl.Transform(rot, mid))
            return free(cap)

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed % (2**31 - 1) + 1)
    ou.setLogLevel(ou.LOG_WARN)
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    for i in range(2):
        bounds.setLow(i, spec.bounds_low[i])
        bounds.setHigh(i, spec.bounds_high[i])
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(lambda s: bool(state_ok(s)))
    si.setMotionValidator(MV(si))
    start, goal = space.allocState(), space.allocState()
    start[0], start[1] = spec.start
    goal[0], goal[1] = spec.goal
    ss.setStartAndGoalStates(start, goal, 0.05)
    pl = og.RRT(si)
    pl.setGoalBias(0.05)
    pl.setRange(RANGE)
    ss.setPlanner(pl)
    ss.setup()
    t0 = time.perf_counter()
    ss.solve(10.0)
    wall = time.perf_counter() - t0
    exact = bool(ss.haveExactSolutionPath())
    return wall, time.process_time() - c0, exact


def shortest_path(spec: MapSpec, r: float, arc_segments: int = 16) -> tuple[float, float]:
    """Bounds on the shortest start-goal path around the obstacles grown by ``r``, m.

    The grown obstacles' rounded corners are replaced by polygons whose vertices lie on the
    true arc (inside it: a lower bound) or whose edges touch it (outside: an upper bound).
    """

    def length(grow: float) -> float:
        shapes = []
        for o in spec.obstacles:
            if isinstance(o, Box):
                base = shapely.Polygon(o.corners_2d())
            elif isinstance(o, Circle):
                base = shapely.Point(o.center)
            else:
                raise SystemExit("the visibility graph here handles boxes and circles only")
            shapes.append(base.buffer(grow, quad_segs=arc_segments))
        blocked = shapely.union_all(shapes)
        inner = blocked.buffer(-1e-7)
        nodes = [spec.start, spec.goal]
        for poly in getattr(blocked, "geoms", [blocked]):
            for ring in [poly.exterior, *poly.interiors]:
                nodes += list(ring.coords)[:-1]
        pts = np.array(nodes)
        n = len(pts)
        i, j = np.triu_indices(n, 1)
        segs = shapely.linestrings(np.stack([pts[i], pts[j]], axis=1))
        ok = ~shapely.intersects(segs, inner)
        w = np.linalg.norm(pts[i] - pts[j], axis=1)
        g = csr_matrix((w[ok], (i[ok], j[ok])), shape=(n, n))
        d = dijkstra(g, directed=False, indices=0)
        return float(d[1])

    lower = length(r)  # vertices on the arc: polygon inside the true region
    upper = length(r / math.cos(math.pi / (4 * arc_segments)))  # edges tangent to the arc
    return lower, upper


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--map", type=Path, default=ROOT / "maps" / "bug_trap.yaml")
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--rrtstar-seeds", type=int, default=5)
    ap.add_argument("--budget", type=float, default=1.0, help="RRT* budget, s (1.0)")
    args = ap.parse_args()
    spec = load_map(args.map)
    margin = 0.25
    cfg = PlannerConfig(algorithm="rrt", range=RANGE, margin=margin, simplify=False)

    ours, bare, ours_cpu, bare_cpu, copy = [], [], [], [], []
    n_copies = 0
    for seed in range(args.seeds):  # interleaved, best of 3 per seed: load spikes hit both alike
        t_ours, t_bare, c_ours, c_bare, c_copy = (math.inf,) * 5
        for _ in range(3):
            spent: dict[str, float] = {}
            calls: dict[str, int] = {}
            with timed(ompl_planner, "_tree", spent, calls):
                c0 = time.process_time()
                res = plan_map(spec, cfg, seed=seed)
                c_ours = min(c_ours, time.process_time() - c0)
            assert res.solved
            c_copy = min(c_copy, spent["_tree"])  # every copy of this plan_map call
            n_copies = max(n_copies, calls["_tree"])
            t_ours = min(t_ours, res.planning_time)
            t, c, exact = bare_rrt(spec, seed, spec.robot_radius + margin)
            assert exact
            t_bare, c_bare = min(t_bare, t), min(c_bare, c)
        ours.append(t_ours)
        bare.append(t_bare)
        ours_cpu.append(c_ours)
        bare_cpu.append(c_bare)
        copy.append(c_copy)
    m_ours, m_bare = statistics.median(ours), statistics.median(bare)
    mc_ours, mc_bare = statistics.median(ours_cpu), statistics.median(bare_cpu)
    m_copy = statistics.median(copy)
    print(f"Bug Trap RRT, {args.seeds} seeds (goal bias 0.05, range {RANGE} m, r + {margin} m;")
    print("  the bare baseline's validity checks are Python callbacks too, as navstack's are):")
    print(
        f"  whole call, CPU: navstack.mission.plan_map median {1000 * mc_ours:7.2f} ms, "
        f"of which plan()'s tree copy {1000 * m_copy:.2f} ms ({100 * m_copy / mc_ours:.0f} %; "
        f"at most {n_copies} plan() call(s) per plan_map)"
    )
    print(f"  whole call, CPU: bare OMPL + FCL          median {1000 * mc_bare:7.2f} ms")
    verdict = "met" if mc_ours <= 1.2 * mc_bare else "NOT met"
    print(f"  ratio {mc_ours / mc_bare:.3f} (target <= 1.2: {verdict})")
    print(
        f"  the solve alone, wall: navstack planning_time median {1000 * m_ours:.2f} ms, bare "
        f"{1000 * m_bare:.2f} ms, ratio {m_ours / m_bare:.3f} (tree copy not included)"
    )

    lower, upper = shortest_path(spec, spec.robot_radius)
    star = PlannerConfig(
        algorithm="rrtstar",
        range=RANGE,
        margin=0.0,
        stop_at_first=False,
        time_budget=args.budget,
        simplify=False,
    )
    print(f"\nRRT* after {args.budget:g} s against the shortest path ({lower:.3f}-{upper:.3f} m):")
    excess = []
    for seed in range(args.rrtstar_seeds):
        res = plan_map(spec, star, seed=seed)
        simplified = plan_map(spec, PlannerConfig(**{**star.__dict__, "simplify": True}), seed=seed)
        e = res.length / lower - 1.0
        excess.append(e)
        print(
            f"  seed {seed}: {res.status.value}, {res.length:.3f} m (+{100 * e:.2f} %), "
            f"{res.vertex_count} vertices; simplified run {simplified.length:.3f} m"
        )
    worst = max(excess)
    verdict = "met" if statistics.median(excess) <= 0.03 else "NOT met"
    print(
        f"  median excess {100 * statistics.median(excess):.2f} %, worst {100 * worst:.2f} % "
        f"(target <= 3 %: {verdict})"
    )


if __name__ == "__main__":
    main()
