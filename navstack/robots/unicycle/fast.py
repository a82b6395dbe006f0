"""The unicycle's compiled closed loop: runs ticks in one kernel until Python must act.

:class:`navstack.sim.loop.Simulation` runs every tick the same way: goal, sense and control,
record, exit checks, integrate. For the common unicycle run (the shared controller, the range
sensor with or without noise, a static world, a static goal or a path follower, with or without
the navigator)
:func:`run_ticks` does exactly that in compiled code, calling the same kernels the Python tick
calls (the follower's :func:`~navstack.sequencing.follower.follow_step`, the navigator's
:func:`~navstack.sequencing.navigator.replan_stall`, the neighbour list's test, the distance
kernels, :func:`~navstack.robots.unicycle.shared_kernel.shared_step`, the stall rule, SE(2)
integration), and writes each tick into the run's preallocated record.

It stops *before* any tick that needs Python, leaving that tick untouched (every state it
changes is committed only once the tick is complete), and the Python loop then runs that tick
itself:

- the neighbour list must be refreshed (the FCL broad phase);
- the sensor sees an unplanned obstacle the navigator has not remembered yet, or the navigator
  has something to do (a memory to check against the plan, a stalled plan to replan);
- the tick would end the run (goal, stall, collision, bounds, time limit), enter the avoidance
  region, or meet a non-finite value: the Python loop owns every exit status.

So the compiled and the Python loop give the same result bit for bit
(``tests/robots/unicycle/test_fast_loop.py`` runs both). :func:`fast_forward` is the driver the
unicycle's loop part calls from :meth:`Simulation.run`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.batch import distances, within_range
from navstack.kernels.jit import kernel
from navstack.kernels.scalar import hypot2
from navstack.robots.unicycle import shared_kernel as sk
from navstack.robots.unicycle.model import Unicycle, UnicycleState, se2_pose
from navstack.robots.unicycle.shared import ControllerMemory, SharedController
from navstack.sensors.range_sensor import RangeSensor, noisy_points
from navstack.sequencing.compiled import GOAL_FOLLOWER, compiled_goal
from navstack.sequencing.follower import PathFollower, follow_progress, follow_step, follow_to_go
from navstack.sequencing.navigator import replan_stall
from navstack.sim.loop import Simulation
from navstack.sim.stall import stall_rule
from navstack.world.neighbours import SLACK

if TYPE_CHECKING:
    from navstack.robots.unicycle.result import SimResult
    from navstack.world.fcl_world import World


class FastPart(Protocol):
    """What :class:`FastLoop` reads of the unicycle's loop part
    (:class:`~navstack.robots.unicycle.loop.FastPart`)."""

    world: World
    controller: Any
    sensor: Any
    robot: Unicycle
    radius: float
    bounds: tuple[tuple[float, ...], tuple[float, ...]] | None
    memory: Any
    recorder: Any
    deltas: NDArray[np.float64]
    rng: np.random.Generator


# float settings (``fs``) layout
F_DT = 0
F_RANGE = 1
F_GOAL_TOL = 2
F_VIOLATION_TOL = 3
F_RADIUS = 4
F_STALL_PROGRESS = 5
F_V_LIMIT = 6
F_OMEGA_LIMIT = 7
F_NB_RADIUS = 8
F_NB_X = 9
F_NB_Y = 10
F_FOLLOW_SPEED = 11
F_FOLLOW_LEASH = 12
F_FOLLOW_WINDOW = 13
F_FOLLOW_DECEL = 14
F_REPLAN_PROGRESS = 15
F_REPLAN_WINDOW = 16
F_STATIC_GX = 17
F_STATIC_GY = 18
F_LO_X = 19
F_LO_Y = 20
F_HI_X = 21
F_HI_Y = 22
F_FINAL_X = 23
F_FINAL_Y = 24
F_NOISE = 25
F_INV_DIM = 26
N_F = 27

# integer settings (``is_``) layout
I_N_MAX = 0
I_STALL_N = 1
I_GOAL_KIND = 2
I_NAV_CHECK = 3
I_INDEX_OFFSET = 4
I_REPORTS_PROGRESS = 5
I_HAS_BOUNDS = 6
I_N_CAND = 7
N_I = 8

# mutable state (``st``) layout, floats
S_X, S_Y, S_THETA = 0, 1, 2
S_M_THETA_D, S_M_GX, S_M_GY, S_M_TX, S_M_TY, S_M_ESCAPE = 3, 4, 5, 6, 7, 8
S_STALL_BEST = 9
S_MARK_HAS, S_MARK_T, S_MARK_D = 10, 11, 12
N_S = 13

# mutable state (``si``) layout, integers
J_K, J_M_ZETA, J_STALL_COUNT, J_STALL_INDEX, J_N_ACTIVE, J_PRIMARY, J_SIDE = 0, 1, 2, 3, 4, 5, 6
J_STOP = 7
N_J = 8

STOP_PYTHON, STOP_REFRESH = 0, 1
"""Why :func:`run_ticks` stopped (``si[J_STOP]``): the next tick is the Python loop's, or only
the neighbour list needs its broad phase (then the compiled ticks go on)."""


@kernel
def run_ticks(
    fs: NDArray[np.float64],
    is_: NDArray[np.int64],
    st: NDArray[np.float64],
    si: NDArray[np.int64],
    cp: NDArray[np.float64],
    deltas: NDArray[np.float64],
    rng: np.random.Generator,
    cand: NDArray[np.int64],
    kind: NDArray[np.int64],
    param: NDArray[np.float64],
    ring: NDArray[np.int64],
    verts: NDArray[np.float64],
    offset: NDArray[np.float64],
    row_key: NDArray[np.int64],
    row_new: NDArray[np.bool_],
    all_rows: NDArray[np.int64],
    path: NDArray[np.float64],
    cum: NDArray[np.float64],
    follow: NDArray[np.float64],
    sides: NDArray[np.int64],
    active: NDArray[np.int64],
    ring_buf: NDArray[np.float64],
    r_t: NDArray[np.float64],
    r_state: NDArray[np.float64],
    r_command: NDArray[np.float64],
    r_v_nominal: NDArray[np.float64],
    r_zeta: NDArray[np.int8],
    r_mode: NDArray[np.int8],
    r_lyapunov: NDArray[np.float64],
    r_error: NDArray[np.float64],
    r_clearance: NDArray[np.float64],
    r_goal_distance: NDArray[np.float64],
    r_goal: NDArray[np.float64],
    r_goal_index: NDArray[np.int32],
    r_waypoint_distance: NDArray[np.float64],
    r_target: NDArray[np.float64],
) -> int:
    """Run ticks from ``si[J_K]`` until one needs Python (module docstring).

    Parameters
    ----------
    fs, is_ : ndarray
        Float and integer settings (layouts ``F_*`` and ``I_*``).
    st, si : ndarray
        The loop's state, updated after each completed tick (layouts ``S_*`` and ``J_*``):
        pose, controller memory, stall measures, navigator mark, tick count.
    cp : ndarray
        The controller's settings (``shared_kernel.P_*``).
    deltas : ndarray, shape (n, 3)
        The run's disturbance realisations (δ_1 m/s, δ_2 m/s, δ_3 rad/s).
    rng : numpy.random.Generator
        The run's generator (the sensor's noise; numba draws the same numbers as NumPy).
    cand : ndarray of int64
        The neighbour list's candidate rows (``is_[I_N_CAND]`` of them).
    kind, param, ring, verts, offset : ndarray
        The world's piece table.
    row_key : ndarray of int64, shape (rows,)
        The controller's key of each piece row.
    row_new : ndarray of bool, shape (rows,)
        Rows of unplanned obstacles the navigator has not remembered yet.
    all_rows : ndarray of int64, shape (rows,)
        Every row (for the clearance when nothing is in range).
    path, cum, follow : ndarray
        The path follower's vertices (n, 2), arc lengths (n,) and state (see
        :func:`~navstack.sequencing.follower.follow_step`); unused for a static goal.
    sides : ndarray of int64, shape (SIDE_MEMORY, 2)
        The controller's side memory (updated in place).
    active : ndarray of int64, shape (rows,)
        The controller's active keys, the first ``si[J_N_ACTIVE]`` (updated in place).
    ring_buf : ndarray
        The stall rule's ring buffer (updated in place).
    r_t, r_state, r_command, r_v_nominal, r_zeta, r_mode, r_lyapunov, r_error, r_clearance,
    r_goal_distance, r_goal, r_goal_index, r_waypoint_distance, r_target : ndarray
        The run's record (:class:`~navstack.robots.unicycle.result.SimResult`'s columns),
        written at row ``k`` for each completed tick.

    Returns
    -------
    int
        Ticks completed in this call (``si[J_STOP]`` says why it stopped).
    """
    dt = fs[F_DT]
    rng_ = fs[F_RANGE]
    r = fs[F_RADIUS]
    n_max = is_[I_N_MAX]
    n_rows = kind.shape[0]
    q = np.zeros(3)
    out_d = np.empty(max(n_rows, 1))
    out_pt = np.empty((max(n_rows, 1), 3))
    out_row = np.empty(max(n_rows, 1), dtype=np.int64)
    pts = np.empty((n_rows, 2))
    vel = np.zeros((n_rows, 2))
    keys = np.empty(n_rows, dtype=np.int64)
    all_d = np.empty(max(n_rows, 1))
    all_pt = np.empty((max(n_rows, 1), 3))
    out = np.empty(17)
    noisy = np.empty((max(n_rows, 1), 2))
    noisy_d = np.empty(max(n_rows, 1))
    det_d = np.empty(max(n_rows, 1))
    fl = follow.copy()
    here = np.empty(2)
    done = 0
    si[J_STOP] = STOP_PYTHON
    while True:
        k = si[J_K]
        if k + 1 >= n_max:
            break  # the last tick ends the run: Python's
        t = k * dt
        x, y, th = st[S_X], st[S_Y], st[S_THETA]
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(th)):
            break
        here[0], here[1] = x, y
        # the goal source: navigator's stall test, then the follower (on a copy)
        mark_has, mark_t, mark_d = st[S_MARK_HAS] != 0.0, st[S_MARK_T], st[S_MARK_D]
        if is_[I_GOAL_KIND] == GOAL_FOLLOWER:
            if is_[I_NAV_CHECK]:
                to_go0 = follow_to_go(cum, follow, here)
                stalled, mark_has, mark_t, mark_d = replan_stall(
                    t, to_go0, mark_has, mark_t, mark_d,
                    fs[F_REPLAN_PROGRESS], fs[F_REPLAN_WINDOW],
                )  # fmt: skip
                if stalled:
                    break  # a replan: Python's
            fl[:] = follow
            follow_step(
                path, cum, fs[F_FOLLOW_SPEED], fs[F_FOLLOW_LEASH], fs[F_FOLLOW_WINDOW],
                fs[F_FOLLOW_DECEL], fl, t, here,
            )  # fmt: skip
            gx, gy = fl[2], fl[3]
            index = is_[I_INDEX_OFFSET] + follow_progress(cum, fl[0])
        else:
            gx, gy = fs[F_STATIC_GX], fs[F_STATIC_GY]
            index = -1
        if not is_[I_REPORTS_PROGRESS]:
            index = -1
        if not (math.isfinite(gx) and math.isfinite(gy)):
            break
        # the neighbour list: still valid here (else the broad phase, Python's)
        moved = hypot2(x - fs[F_NB_X], y - fs[F_NB_Y])
        if not rng_ + moved + 0.0 <= fs[F_NB_RADIUS] - SLACK:
            si[J_STOP] = STOP_REFRESH
            return done
        q[0], q[1] = x, y
        m = within_range(
            q, rng_, cand, is_[I_N_CAND], kind, param, ring, verts, offset, out_d, out_pt, out_row
        )
        fresh = False
        finite = True
        for j in range(m):
            if row_new[out_row[j]]:
                fresh = True
            if not (
                math.isfinite(out_d[j])
                and math.isfinite(out_pt[j, 0])
                and math.isfinite(out_pt[j, 1])
            ):
                finite = False
            pts[j, 0], pts[j, 1] = out_pt[j, 0], out_pt[j, 1]
            keys[j] = row_key[out_row[j]]
        if fresh or not finite:
            break  # the navigator must see it, or a numeric error: Python's
        if m > 0:
            clearance = out_d[0]
        elif n_rows > 0:  # nothing in range: World.nearest_distance's value
            distances(q, all_rows, n_rows, kind, param, ring, verts, offset, all_d, all_pt)
            clearance = all_d[:n_rows].min()
        else:
            clearance = math.inf
        # exit checks: any exit, or a violation, is Python's
        goal_dist = hypot2(x - fs[F_FINAL_X], y - fs[F_FINAL_Y])
        if clearance <= 0.0 or clearance < r - fs[F_VIOLATION_TOL]:
            break
        tol = fs[F_VIOLATION_TOL]
        if is_[I_HAS_BOUNDS] and not (
            fs[F_LO_X] - tol <= x <= fs[F_HI_X] + tol and fs[F_LO_Y] - tol <= y <= fs[F_HI_Y] + tol
        ):
            break
        if goal_dist <= fs[F_GOAL_TOL]:
            break
        if is_[I_GOAL_KIND] == GOAL_FOLLOWER:
            to_go = follow_to_go(cum, fl, here)
        else:
            to_go = hypot2(x - gx, y - gy)
        stalled2, s_count, s_best, s_index = stall_rule(
            ring_buf, si[J_STALL_COUNT], st[S_STALL_BEST], si[J_STALL_INDEX], index, to_go,
            is_[I_STALL_N], fs[F_STALL_PROGRESS],
        )  # fmt: skip
        if stalled2:
            break
        # sensor noise (RangeSensor.sense): drawn only once the tick is known to complete, so
        # that a tick left to Python has not advanced the generator
        eta = fs[F_NOISE]
        if eta > 0.0 and m > 0:
            noisy_points(rng, out_pt[:m, :2], here, eta, fs[F_INV_DIM], noisy[:m], noisy_d[:m])
            order = np.argsort(noisy_d[:m], kind="mergesort")  # stable, as list.sort
            for j in range(m):
                o = order[j]
                pts[j, 0], pts[j, 1] = noisy[o, 0], noisy[o, 1]
                det_d[j] = noisy_d[o]
                keys[j] = row_key[out_row[o]]
        else:
            det_d[:m] = out_d[:m]
        # the controller (memory on copies)
        new_sides, new_active = sk.shared_step(
            cp, x, y, th, gx, gy, False, 0.0, 0.0, dt,
            pts[:m], det_d[:m], vel[:m], keys[:m],
            si[J_M_ZETA], st[S_M_THETA_D], st[S_M_GX], st[S_M_GY], st[S_M_TX], st[S_M_TY],
            st[S_M_ESCAPE], sides, active[: si[J_N_ACTIVE]], out,
        )  # fmt: skip
        v, w = out[0], out[1]
        if not (math.isfinite(v) and math.isfinite(w)):
            break
        # the tick is complete: record, commit, integrate
        r_t[k] = t
        r_state[k, 0], r_state[k, 1], r_state[k, 2] = x, y, th
        r_command[k, 0], r_command[k, 1] = v, w
        r_v_nominal[k] = out[12]
        r_zeta[k] = int(out[2])
        r_mode[k] = int(out[3])
        r_lyapunov[k] = out[4]
        r_error[k, 0], r_error[k, 1], r_error[k, 2] = out[5], out[6], out[7]
        r_clearance[k] = clearance
        r_goal_distance[k] = goal_dist
        r_goal[k, 0], r_goal[k, 1] = gx, gy
        r_goal_index[k] = index
        r_waypoint_distance[k] = hypot2(x - gx, y - gy)
        r_target[k, 0], r_target[k, 1] = out[8], out[9]
        if is_[I_GOAL_KIND] == GOAL_FOLLOWER:
            follow[:] = fl
        st[S_MARK_HAS], st[S_MARK_T], st[S_MARK_D] = 1.0 if mark_has else 0.0, mark_t, mark_d
        si[J_STALL_COUNT], st[S_STALL_BEST], si[J_STALL_INDEX] = s_count, s_best, s_index
        si[J_M_ZETA] = int(out[2])
        st[S_M_THETA_D], st[S_M_GX], st[S_M_GY] = out[13], gx, gy
        st[S_M_TX], st[S_M_TY], st[S_M_ESCAPE] = out[8], out[9], out[16]
        si[J_PRIMARY], si[J_SIDE] = int(out[14]), int(out[15])
        sides[:, :] = new_sides
        na = new_active.shape[0]
        active[:na] = new_active
        si[J_N_ACTIVE] = na
        vl, wl = fs[F_V_LIMIT], fs[F_OMEGA_LIMIT]
        vc = min(max(v, -vl), vl)
        wc = min(max(w, -wl), wl)
        d0, d1, d2 = deltas[k, 0], deltas[k, 1], deltas[k, 2]
        st[S_X], st[S_Y], st[S_THETA] = se2_pose(x, y, th, vc + d0, d1, wc + d2, dt)
        si[J_K] = k + 1
        done += 1
    return done


class FastLoop:
    """Drives :func:`run_ticks` for one unicycle run (built by the unicycle's loop part).

    Parameters
    ----------
    part : FastPart
        The run's unicycle loop part
        (:class:`~navstack.robots.unicycle.loop.UnicycleLoop`: world, controller, sensor,
        record, memory).
    """

    def __init__(self, part: FastPart) -> None:
        self.part = part
        world = part.world
        n_rows = len(world.piece_table.kind)
        ctl = part.controller
        assert isinstance(ctl, SharedController)
        self.controller = ctl
        self.row_key = np.array(
            [ctl.key_of(*world.piece_key(i)) for i in range(n_rows)], dtype=np.int64
        )
        self.row_new = np.zeros(n_rows, dtype=np.bool_)
        self._remembered = -1
        self.fs = np.zeros(N_F)
        self.is_ = np.zeros(N_I, dtype=np.int64)
        self.st = np.zeros(N_S)
        self.si = np.zeros(N_J, dtype=np.int64)
        self.active = np.empty(n_rows + 1, dtype=np.int64)
        self.ticks = 0
        """Ticks run compiled so far."""

    @staticmethod
    def eligible(part: FastPart) -> bool:
        """Whether a run's parts are what :func:`run_ticks` implements (the unicycle model, the
        shared controller, the range sensor, a static 2-D world; exactly these classes,
        not subclasses, whose overrides the kernel would skip)."""
        return (
            type(part.robot) is Unicycle
            and type(part.controller) is SharedController
            and type(part.sensor) is RangeSensor
            and not part.world.has_motion
            and part.world.dim == 2
        )

    def __call__(self, sim: Simulation[UnicycleState, SimResult]) -> int:
        """Run compiled ticks from the simulation's next tick; returns how many ran."""
        if sim.status is not None:
            return 0
        goal = compiled_goal(sim.goal_source, 2)
        if goal is None:
            return 0
        kind_code, final, nav, inner = goal
        part = self.part
        world = part.world
        nb = world.neighbours
        if nb.origin is None:
            return 0
        cfg = sim.config
        fs, is_, st, si = self.fs, self.is_, self.st, self.si
        fs[F_DT], fs[F_RANGE] = cfg.dt, part.sensor.config.range
        fs[F_NOISE], fs[F_INV_DIM] = part.sensor.config.noise_bound, 1.0 / 2
        fs[F_GOAL_TOL], fs[F_VIOLATION_TOL] = cfg.goal_tolerance, cfg.violation_tolerance
        fs[F_RADIUS], fs[F_STALL_PROGRESS] = part.radius, cfg.stall_progress
        fs[F_V_LIMIT], fs[F_OMEGA_LIMIT] = part.robot.config.v_limit, part.robot.config.omega_limit
        fs[F_NB_RADIUS], fs[F_NB_X], fs[F_NB_Y] = nb.radius, nb.origin[0], nb.origin[1]
        fs[F_FINAL_X], fs[F_FINAL_Y] = final[0], final[1]
        is_[I_N_MAX], is_[I_STALL_N], is_[I_GOAL_KIND] = sim.max_ticks, sim.stall_n, kind_code
        is_[I_REPORTS_PROGRESS] = int(sim.reports_progress)
        is_[I_N_CAND] = nb.count
        bounds = part.bounds
        is_[I_HAS_BOUNDS] = int(sim.bounds is not None)
        if bounds is not None:
            fs[F_LO_X], fs[F_LO_Y], fs[F_HI_X], fs[F_HI_Y] = (*bounds[0][:2], *bounds[1][:2])
        if kind_code == GOAL_FOLLOWER:
            assert isinstance(inner, PathFollower)
            fc = inner.config
            fs[F_FOLLOW_SPEED], fs[F_FOLLOW_LEASH] = fc.speed, fc.leash
            fs[F_FOLLOW_WINDOW], fs[F_FOLLOW_DECEL] = fc.window, fc.decel
            path, cum, follow = inner.vertices, inner.cum, inner.state
        else:
            fs[F_STATIC_GX], fs[F_STATIC_GY] = final[0], final[1]
            path, cum, follow = _NO_PATH, _NO_CUM, _NO_FOLLOW
        if nav is not None:
            rc = nav.config
            is_[I_NAV_CHECK] = int(rc.enabled and len(nav.replans) < rc.max_replans)
            is_[I_INDEX_OFFSET] = nav.index_offset
            fs[F_REPLAN_PROGRESS], fs[F_REPLAN_WINDOW] = rc.stall_progress, rc.stall_window
            mark = nav.mark
            st[S_MARK_HAS] = 1.0 if mark is not None else 0.0
            st[S_MARK_T], st[S_MARK_D] = mark if mark is not None else (0.0, 0.0)
            if len(nav.memory) != self._remembered:
                self._remembered = len(nav.memory)
                for i in range(len(self.row_new)):
                    self.row_new[i] = nav.would_remember(world.piece_key(i)[0])
        else:
            is_[I_NAV_CHECK] = 0
            is_[I_INDEX_OFFSET] = 0
        state = sim.state
        st[S_X], st[S_Y], st[S_THETA] = state.x, state.y, state.theta
        mem = part.memory
        st[S_M_THETA_D], st[S_M_GX], st[S_M_GY] = mem.theta_d, mem.goal[0], mem.goal[1]
        st[S_M_TX], st[S_M_TY], st[S_M_ESCAPE] = mem.target[0], mem.target[1], mem.escape
        st[S_STALL_BEST] = sim.stall_best
        si[J_K], si[J_M_ZETA] = sim.k, mem.zeta
        si[J_STALL_COUNT], si[J_STALL_INDEX] = sim.stall_count, sim.stall_index
        si[J_PRIMARY], si[J_SIDE] = mem.primary, mem.side
        na = len(mem.active)
        self.active[:na] = mem.active
        si[J_N_ACTIVE] = na
        sides = mem.sides.copy()
        tb = world.piece_table
        rec = part.recorder
        done = 0
        while True:
            done += int(
                run_ticks(
                    fs, is_, st, si, self.controller.params, part.deltas, part.rng, nb.indices,
                    tb.kind, tb.param, tb.ring, tb.verts, tb.offset,
                    self.row_key, self.row_new, world.piece_rows, path, cum, follow,
                    sides, self.active, sim.stall_ring,
                    rec.t, rec.state, rec.command, rec.v_nominal, rec.zeta, rec.mode,
                    rec.lyapunov, rec.error, rec.clearance, rec.goal_distance, rec.goal,
                    rec.goal_index, rec.waypoint_distance, rec.target,
                )
            )  # fmt: skip
            if si[J_STOP] != STOP_REFRESH:
                break
            # the broad phase where the next tick stands (what World.within would do), then on
            t = int(si[J_K]) * cfg.dt
            nb.refresh((float(st[S_X]), float(st[S_Y])), fs[F_RANGE], t)
            fs[F_NB_RADIUS], fs[F_NB_X], fs[F_NB_Y] = nb.radius, nb.origin[0], nb.origin[1]
            is_[I_N_CAND] = nb.count
        if done == 0:
            return 0
        self.ticks += done
        sim.k = int(si[J_K])
        sim.state = UnicycleState(float(st[S_X]), float(st[S_Y]), float(st[S_THETA]))
        sim.stall_count, sim.stall_best = int(si[J_STALL_COUNT]), float(st[S_STALL_BEST])
        sim.stall_index = int(si[J_STALL_INDEX])
        if nav is not None:
            nav.mark = (float(st[S_MARK_T]), float(st[S_MARK_D])) if st[S_MARK_HAS] else None
        na = int(si[J_N_ACTIVE])
        part.memory = ControllerMemory(
            int(si[J_M_ZETA]),
            float(st[S_M_THETA_D]),
            (float(st[S_M_GX]), float(st[S_M_GY])),
            (float(st[S_M_TX]), float(st[S_M_TY])),
            int(si[J_PRIMARY]),
            int(si[J_SIDE]),
            float(st[S_M_ESCAPE]),
            sides,
            self.active[:na].copy(),
        )
        world.time = (sim.k - 1) * cfg.dt
        return done


_NO_PATH = np.zeros((1, 2))
_NO_PATH.setflags(write=False)  # read-only, as a follower's vertices: one compiled signature
_NO_CUM = np.zeros(1)
_NO_FOLLOW = np.zeros(6)
