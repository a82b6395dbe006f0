"""The quad-rotor's compiled closed loop: runs ticks in one kernel until Python must act.

:class:`navstack.sim.loop.Simulation` runs every tick the same way: goal, sense and control,
record, exit checks, integrate. For the common quad-rotor run (the chapter-5 shared
controller, the obstacle sensor, the translational plant (4.1), a world without moving
obstacles, a static goal or a path follower, with or without the navigator) :func:`run_ticks`
does exactly that in compiled code, calling the same kernels the Python tick calls (the
follower's :func:`~navstack.sequencing.follower.follow_step`, the navigator's
:func:`~navstack.sequencing.navigator.replan_stall`, the clearance's
:func:`~navstack.kernels.batch.nearest_covered`, the sense-and-control step
:func:`~navstack.robots.quad.tick_kernel.sense_and_control`, the stall rule and (4.1)'s
:func:`~navstack.robots.quad.laws_kernel.integrate`), and writes each tick into the run's
preallocated record.

It stops *before* any tick that needs Python, leaving that tick untouched (every state it
changes is committed only once the tick is complete), and the Python loop then runs that tick
itself:

- a neighbour list must be refreshed (FCL's broad phase): the sensing list, or the list the
  clearance draws its nearest piece from; the driver refreshes it, as the Python tick would
  at that tick, and the compiled ticks go on;
- the sensor sees an unplanned obstacle the navigator has not remembered yet, or the navigator
  has something to do (a memory to check against the plan, a stalled plan to replan);
- the tick would end the run (goal, stall, collision, bounds, time limit), enter the avoidance
  region, or meet a non-finite value: the Python loop owns every exit status.

So the compiled and the Python loop give the same result bit for bit
(``tests/robots/quad/test_quad_fast_loop.py`` runs both). :class:`FastLoop` is the driver
:class:`~navstack.robots.quad.loop.QuadLoop` calls from :meth:`Simulation.run`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.batch import nearest_covered
from navstack.kernels.jit import ieee_kernel
from navstack.kernels.scalar import dist_rows
from navstack.robots.quad import shared_kernel as K
from navstack.robots.quad import tick_kernel as T
from navstack.robots.quad.laws_kernel import integrate
from navstack.robots.quad.shared import QuadSharedController
from navstack.robots.quad.translational import TranslationalModel, TranslationalState
from navstack.sequencing.compiled import GOAL_FOLLOWER, compiled_goal
from navstack.sequencing.follower import PathFollower, follow_progress, follow_step, follow_to_go
from navstack.sequencing.navigator import replan_stall
from navstack.sim.loop import Simulation
from navstack.sim.stall import stall_rule
from navstack.world.fcl_world import NEAREST_GAP
from navstack.world.neighbours import SLACK

if TYPE_CHECKING:
    from navstack.robots.quad.result import QuadResult
    from navstack.robots.quad.sensing import QuadObstacleSensor

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


class FastPart(Protocol):
    """What :class:`FastLoop` reads and writes of the quad-rotor's loop part
    (:class:`~navstack.robots.quad.loop.QuadLoop`, which builds it only for a run it
    implements: the compiled sense-and-control tick and the translational plant)."""

    sensor: QuadObstacleSensor
    controller: Any
    radius: float
    _deltas: Array
    _m_state: TranslationalState
    _mem_row: Array
    _rec: dict[str, Array]
    _zeta: NDArray[np.int8]
    _goal_index: NDArray[np.int32]
    _rows: IntArray
    _clear: Array

    def _neighbour_state(self) -> Array: ...


# float settings (``fs``) layout
F_DT = 0
F_GOAL_TOL = 1
F_VIOLATION_TOL = 2
F_RADIUS = 3
F_STALL_PROGRESS = 4
F_FOLLOW_SPEED = 5
F_FOLLOW_LEASH = 6
F_FOLLOW_WINDOW = 7
F_FOLLOW_DECEL = 8
F_REPLAN_PROGRESS = 9
F_REPLAN_WINDOW = 10
F_STEP = 11  # the sensor's range ladder, m
F_STATIC = 12  # 3 entries: the static goal, m
F_LO = 15  # 3 entries: the map's low corner, m
F_HI = 18  # 3 entries: the map's high corner, m
F_FINAL = 21  # 3 entries: the final goal, m
N_F = 24

# integer settings (``is_``) layout
I_N_MAX = 0
I_STALL_N = 1
I_GOAL_KIND = 2
I_NAV_CHECK = 3
I_INDEX_OFFSET = 4
I_REPORTS_PROGRESS = 5
I_HAS_BOUNDS = 6
I_EXIT_ROWS = 7  # reference rows in avoidance (the look-ahead switch's exit test: steps + 1)
N_I = 8

# mutable state (``st``) layout, floats
S_P = 0  # 3 entries: position, m
S_V = 3  # 3 entries: velocity, m/s
S_DP = 6  # 3 entries: the translational model's one-tick prediction (the desired state), m
S_DV = 9  # 3 entries: its velocity, m/s
S_STALL_BEST = 12
S_MARK_HAS, S_MARK_T, S_MARK_D = 13, 14, 15
S_CENTRE = 16  # 3 entries: the sensing ball's centre when the sensing list needs a refresh, m
S_RANGE = 19  # its range, m
N_S = 20

# mutable state (``si``) layout, integers
J_K, J_STALL_COUNT, J_STALL_INDEX, J_STOP = 0, 1, 2, 3
N_J = 4

STOP_PYTHON, STOP_SENSING, STOP_NEAREST = 0, 1, 2
"""Why :func:`run_ticks` stopped (``si[J_STOP]``): the next tick is the Python loop's, or only
the sensing neighbour list (at ``st[S_CENTRE]``, range ``st[S_RANGE]``) or the clearance's
nearest list (at ``st[S_P]``) needs its broad phase (then the compiled ticks go on)."""


@ieee_kernel
def run_ticks(
    fs: Array,
    is_: IntArray,
    st: Array,
    si: IntArray,
    prm: Array,
    mem: Array,
    u_plant: Array,
    v_plant: Array,
    u_model: Array,
    v_model: Array,
    deltas: Array,
    nb: Array,
    idx: IntArray,
    nl: Array,
    nidx: IntArray,
    kind: IntArray,
    param: Array,
    ring: IntArray,
    verts: Array,
    offset: Array,
    out_d: Array,
    out_pt: Array,
    out_row: IntArray,
    piece_obstacle: IntArray,
    r_params: Array,
    r_samples: Array,
    r_starts: IntArray,
    r_counts: IntArray,
    r_keys: IntArray,
    rows: IntArray,
    clear: Array,
    row_new: NDArray[np.bool_],
    path: Array,
    cum: Array,
    follow: Array,
    ring_buf: Array,
    r_t: Array,
    r_position: Array,
    r_velocity: Array,
    r_desired: Array,
    r_command: Array,
    r_margin: Array,
    r_pn: Array,
    r_lyapunov: Array,
    r_error: Array,
    r_reference: Array,
    r_clearance: Array,
    r_zeta: NDArray[np.int8],
    r_goal_index: NDArray[np.int32],
) -> int:
    """Run ticks from ``si[J_K]`` until one needs Python (module docstring).

    Parameters
    ----------
    fs, is_ : ndarray
        Float and integer settings (layouts ``F_*`` and ``I_*``).
    st, si : ndarray
        The loop's state, updated after each completed tick (layouts ``S_*`` and ``J_*``):
        position and velocity (m, m/s), the desired state, stall measures, navigator mark,
        tick count.
    prm, mem : ndarray
        The controller's settings (``shared_kernel.P_*``) and memory (``M_*``, updated in
        place after each completed tick).
    u_plant, v_plant, u_model, v_model : ndarray, shape (3,)
        Acceleration limits (m/s²) and velocity cut-offs (m/s; inf: none) of the plant's
        translational model and of the controller's (its one-tick prediction, the desired
        state).
    deltas : ndarray, shape (n, 3)
        The run's disturbance realisations δ of (4.1), m/s².
    nb, idx : ndarray
        The sensing neighbour list's state (``tick_kernel.N_*``) and candidate pieces.
    nl, nidx : ndarray
        The same for the clearance's nearest list (``World.nearest_list``).
    kind, param, ring, verts, offset : ndarray
        The world's piece table.
    out_d, out_pt, out_row : ndarray
        The world's buffers of pieces in range (scratch).
    piece_obstacle : ndarray of int64
        Obstacle row of each piece.
    r_params, r_samples, r_starts, r_counts, r_keys : ndarray
        The sensor's region table and the controller's obstacle keys per row.
    rows, clear : ndarray
        Scratch for the candidates' obstacle rows and clearances.
    row_new : ndarray of bool, shape (obstacles,)
        Obstacle rows the navigator has not remembered yet.
    path, cum, follow : ndarray
        The path follower's vertices (n, 3), arc lengths (n,) and state (see
        :func:`~navstack.sequencing.follower.follow_step`; updated in place); unused for a
        static goal.
    ring_buf : ndarray
        The stall rule's ring buffer (updated in place).
    r_t, r_position, r_velocity, r_desired, r_command, r_margin, r_pn, r_lyapunov, r_error,
    r_reference, r_clearance, r_zeta, r_goal_index : ndarray
        The run's record (:class:`~navstack.robots.quad.result.QuadResult`'s columns),
        written at row ``k`` for each completed tick.

    Returns
    -------
    int
        Ticks completed in this call (``si[J_STOP]`` says why it stopped).
    """
    dt = fs[F_DT]
    r = fs[F_RADIUS]
    tol = fs[F_VIOLATION_TOL]
    n_max = is_[I_N_MAX]
    follower = is_[I_GOAL_KIND] == GOAL_FOLLOWER
    along = follower  # a target along a plan's path (the slide's side rule)
    p = np.empty(3)
    v = np.empty(3)
    g = np.empty(3)
    gv = np.zeros(3)
    no_delta = np.zeros(3)
    refs_buf = np.zeros((max(is_[I_EXIT_ROWS], 1), 9))
    memc = np.empty(mem.shape[0])
    out = np.empty(K.O_SIZE)
    centre = np.empty(3)
    fl = follow.copy()
    done = 0
    si[J_STOP] = STOP_PYTHON
    while True:
        k = si[J_K]
        if k + 1 >= n_max:
            break  # the last tick ends the run: Python's
        t = k * dt
        finite = True
        for i in range(3):
            p[i], v[i] = st[S_P + i], st[S_V + i]
            if not (math.isfinite(p[i]) and math.isfinite(v[i])):
                finite = False
        if not finite:
            break
        # the goal source: the navigator's stall test, then the follower (on a copy)
        mark_has, mark_t, mark_d = st[S_MARK_HAS] != 0.0, st[S_MARK_T], st[S_MARK_D]
        if follower:
            if is_[I_NAV_CHECK]:
                to_go0 = follow_to_go(cum, follow, p)
                stalled, mark_has, mark_t, mark_d = replan_stall(
                    t, to_go0, mark_has, mark_t, mark_d,
                    fs[F_REPLAN_PROGRESS], fs[F_REPLAN_WINDOW],
                )  # fmt: skip
                if stalled:
                    break  # a replan: Python's
            fl[:] = follow
            follow_step(
                path, cum, fs[F_FOLLOW_SPEED], fs[F_FOLLOW_LEASH], fs[F_FOLLOW_WINDOW],
                fs[F_FOLLOW_DECEL], fl, t, p,
            )  # fmt: skip
            for i in range(3):
                g[i], gv[i] = fl[2 + i], fl[5 + i]
            index = is_[I_INDEX_OFFSET] + follow_progress(cum, fl[0])
        else:
            for i in range(3):
                g[i] = fs[F_STATIC + i]
            index = -1
        if not is_[I_REPORTS_PROGRESS]:
            index = -1
        if not (math.isfinite(g[0]) and math.isfinite(g[1]) and math.isfinite(g[2])):
            break
        # the clearance (World.clearance_distance): the nearest list must hold the nearest piece
        if nl[T.N_VALID] == 0.0:
            si[J_STOP] = STOP_NEAREST
            return done
        row, clearance = nearest_covered(
            p, nidx, int(nl[T.N_COUNT]), nl[T.N_ORIGIN : T.N_ORIGIN + 3], nl[T.N_RADIUS],
            nl[T.N_SPEED] * abs(t - nl[T.N_TIME]), NEAREST_GAP, SLACK,
            kind, param, ring, verts, offset,
        )  # fmt: skip
        if row < 0:
            si[J_STOP] = STOP_NEAREST
            return done
        # sense and control (QuadLoop._compiled_tick), the memory on a copy
        zeta = int(mem[K.M_ZETA])
        n_ref = is_[I_EXIT_ROWS] if zeta == 1 else 1
        refs = refs_buf[:n_ref]
        for j in range(n_ref):  # a reference the same at every time: one row repeated
            for i in range(3):
                refs[j, i], refs[j, 3 + i], refs[j, 6 + i] = g[i], gv[i], 0.0
        memc[:] = mem
        status, h, kc = T.sense_and_control(
            prm, p, v, t, dt, refs, False, along, memc, fs[F_STEP], nb, idx,
            kind, param, ring, verts, offset, out_d, out_pt, out_row, piece_obstacle,
            r_params, r_samples, r_starts, r_counts, r_keys, rows, clear, centre, out,
        )  # fmt: skip
        if status == T.NEEDS_REFRESH:
            for i in range(3):
                st[S_CENTRE + i] = centre[i]
            st[S_RANGE] = h
            si[J_STOP] = STOP_SENSING
            return done
        if status != T.DONE:
            break  # a non-finite detection: Python's
        fresh = False
        for j in range(kc):
            if row_new[rows[j]]:
                fresh = True
        if fresh:
            break  # the navigator must see it: Python's
        u0, u1, u2 = out[K.O_U], out[K.O_U + 1], out[K.O_U + 2]
        if not (math.isfinite(u0) and math.isfinite(u1) and math.isfinite(u2)):
            break
        # exit checks: any exit, or a violation, is Python's
        if clearance <= 0.0 or clearance < r - tol:
            break
        if is_[I_HAS_BOUNDS]:
            inside = True
            for i in range(3):
                if not (fs[F_LO + i] - tol <= p[i] <= fs[F_HI + i] + tol):
                    inside = False
            if not inside:
                break
        goal_dist = dist_rows(p, fs[F_FINAL : F_FINAL + 3], 3)
        if goal_dist <= fs[F_GOAL_TOL]:
            break
        to_go = follow_to_go(cum, fl, p) if follower else dist_rows(p, g, 3)
        stalled2, s_count, s_best, s_index = stall_rule(
            ring_buf, si[J_STALL_COUNT], st[S_STALL_BEST], si[J_STALL_INDEX], index, to_go,
            is_[I_STALL_N], fs[F_STALL_PROGRESS],
        )  # fmt: skip
        if stalled2:
            break
        # the tick is complete: record, commit, integrate
        u = out[K.O_U : K.O_U + 3].copy()
        r_t[k] = t
        for i in range(3):
            r_position[k, i] = p[i]
            r_velocity[k, i] = v[i]
            r_desired[k, i] = st[S_DP + i]
            r_command[k, i] = u[i]
            r_pn[k, i] = out[K.O_PN + i]
            r_reference[k, i] = g[i]
        r_margin[k] = out[K.O_MARGIN]
        r_lyapunov[k] = out[K.O_V]
        for i in range(6):
            r_error[k, i] = out[K.O_ERROR + i]
        r_clearance[k] = clearance
        r_zeta[k] = int(out[K.O_ZETA])
        r_goal_index[k] = index
        if follower:
            follow[:] = fl
        st[S_MARK_HAS], st[S_MARK_T], st[S_MARK_D] = 1.0 if mark_has else 0.0, mark_t, mark_d
        si[J_STALL_COUNT], st[S_STALL_BEST], si[J_STALL_INDEX] = s_count, s_best, s_index
        mem[:] = memc
        # (4.1) with its cut-off: the plant with this tick's δ, the controller's model without
        pp, vv = integrate(p, v, u, deltas[k], dt, u_plant, v_plant)
        dp, dv = integrate(p, v, u, no_delta, dt, u_model, v_model)
        for i in range(3):
            st[S_P + i], st[S_V + i] = pp[i], vv[i]
            st[S_DP + i], st[S_DV + i] = dp[i], dv[i]
        si[J_K] = k + 1
        done += 1
    return done


class FastLoop:
    """Drives :func:`run_ticks` for one quad-rotor run (built by its loop part).

    Parameters
    ----------
    part : FastPart
        The run's loop part (sensor, controller, record, memory), built with the chapter-5
        controller and the obstacle sensor themselves on a world of pieces without moving
        obstacles (its compiled sense-and-control tick).
    plant : TranslationalModel
        The translational plant's model (4.1) (the rigid body is the Python loop's).
    """

    def __init__(self, part: FastPart, plant: TranslationalModel) -> None:
        self.part = part
        ctl = part.controller
        assert isinstance(ctl, QuadSharedController)
        self.controller = ctl
        sw = ctl.config.switch
        self.exit_rows = sw.exit_steps + 1 if sw.kind == "lookahead" else 1
        names = part.sensor.table.names
        self.names = names
        self.row_new = np.zeros(max(len(names), 1), dtype=np.bool_)
        self._remembered = -1
        self.fs = np.zeros(N_F)
        self.is_ = np.zeros(N_I, dtype=np.int64)
        self.st = np.zeros(N_S)
        self.si = np.zeros(N_J, dtype=np.int64)
        self._nl = np.zeros(T.N_SIZE)
        self.u_plant, self.v_plant = plant.u_max, plant.v_cut
        self.u_model, self.v_model = ctl.model.u_max, ctl.model.v_cut
        self.ticks = 0
        """Ticks run compiled so far."""

    def __call__(self, sim: Simulation[TranslationalState, QuadResult]) -> int:
        """Run compiled ticks from the simulation's next tick; returns how many ran."""
        if sim.status is not None:
            return 0
        goal = compiled_goal(sim.goal_source, 3)
        if goal is None:
            return 0
        kind_code, final, nav, inner = goal
        part = self.part
        world = part.sensor.world
        cfg = sim.config
        fs, is_, st, si = self.fs, self.is_, self.st, self.si
        fs[F_DT], fs[F_STEP] = cfg.dt, part.sensor.step
        fs[F_GOAL_TOL], fs[F_VIOLATION_TOL] = cfg.goal_tolerance, cfg.violation_tolerance
        fs[F_RADIUS], fs[F_STALL_PROGRESS] = part.radius, cfg.stall_progress
        fs[F_FINAL : F_FINAL + 3] = final[:3]
        is_[I_N_MAX], is_[I_STALL_N], is_[I_GOAL_KIND] = sim.max_ticks, sim.stall_n, kind_code
        is_[I_REPORTS_PROGRESS] = int(sim.reports_progress)
        is_[I_EXIT_ROWS] = self.exit_rows
        bounds = sim.bounds
        is_[I_HAS_BOUNDS] = int(bounds is not None)
        if bounds is not None:
            fs[F_LO : F_LO + 3], fs[F_HI : F_HI + 3] = bounds[0][:3], bounds[1][:3]
        if kind_code == GOAL_FOLLOWER:
            assert isinstance(inner, PathFollower)
            fc = inner.config
            fs[F_FOLLOW_SPEED], fs[F_FOLLOW_LEASH] = fc.speed, fc.leash
            fs[F_FOLLOW_WINDOW], fs[F_FOLLOW_DECEL] = fc.window, fc.decel
            path, cum, follow = inner.vertices, inner.cum, inner.state
        else:
            fs[F_STATIC : F_STATIC + 3] = final[:3]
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
                for i, name in enumerate(self.names):
                    self.row_new[i] = bool(name) and nav.would_remember(name)
        else:
            is_[I_NAV_CHECK] = 0
            is_[I_INDEX_OFFSET] = 0
            self.row_new[:] = False
        state = sim.state
        st[S_P : S_P + 3] = state.position
        st[S_V : S_V + 3] = state.velocity
        m_state = part._m_state
        st[S_DP : S_DP + 3] = m_state.position
        st[S_DV : S_DV + 3] = m_state.velocity
        st[S_STALL_BEST] = sim.stall_best
        si[J_K] = sim.k
        si[J_STALL_COUNT], si[J_STALL_INDEX] = sim.stall_count, sim.stall_index
        ctl = self.controller
        sensor = part.sensor
        table = sensor.table
        keys = ctl.table_keys(table)
        tb = world.piece_table
        rec = part._rec
        done = 0
        last = (-1, -1)  # (stop, tick) of the last refresh: a second one there goes to Python
        while True:
            done += int(
                run_ticks(
                    fs, is_, st, si, ctl.params, part._mem_row,
                    self.u_plant, self.v_plant, self.u_model, self.v_model, part._deltas,
                    part._neighbour_state(), world.neighbours.indices,
                    T.neighbour_state(world.nearest_list, self._nl), world.nearest_list.indices,
                    tb.kind, tb.param, tb.ring, tb.verts, tb.offset,
                    world.found_distances, world.found_points, world.found_rows,
                    sensor.piece_obstacle, table.params, table.samples, table.starts,
                    table.counts, keys, part._rows, part._clear, self.row_new,
                    path, cum, follow, sim.stall_ring,
                    rec["t"], rec["position"], rec["velocity"], rec["desired"], rec["command"],
                    rec["margin"], rec["p_n"], rec["lyapunov"], rec["error"], rec["reference"],
                    rec["clearance"], part._zeta, part._goal_index,
                )
            )  # fmt: skip
            stop = int(si[J_STOP])
            k = int(si[J_K])
            if stop == STOP_PYTHON or (stop, k) == last:
                break
            last = (stop, k)
            # the broad phase the Python tick k would run, where and when it would run it
            world.set_time(k * cfg.dt)
            if stop == STOP_SENSING:
                c = st[S_CENTRE : S_CENTRE + 3]
                world.neighbours.refresh(
                    (float(c[0]), float(c[1]), float(c[2])), float(st[S_RANGE]), world.time
                )
            else:
                world.clearance_distance(st[S_P : S_P + 3])
        if done == 0:
            return 0
        self.ticks += done
        sim.k = int(si[J_K])
        sim.state = TranslationalState(st[S_P : S_P + 3].copy(), st[S_V : S_V + 3].copy())
        sim.stall_count, sim.stall_best = int(si[J_STALL_COUNT]), float(st[S_STALL_BEST])
        sim.stall_index = int(si[J_STALL_INDEX])
        if nav is not None:
            nav.mark = (float(st[S_MARK_T]), float(st[S_MARK_D])) if st[S_MARK_HAS] else None
        part._m_state = TranslationalState(st[S_DP : S_DP + 3].copy(), st[S_DV : S_DV + 3].copy())
        world.set_time((sim.k - 1) * cfg.dt)  # the last tick's time, as its sensing set it
        return done


_NO_PATH = np.zeros((1, 3))
_NO_PATH.setflags(write=False)  # read-only, as a follower's vertices: one compiled signature
_NO_CUM = np.zeros(1)
_NO_FOLLOW = np.zeros(8)
