"""The p_n search's exact savings give the unpruned search's bits (property tests).

Pruned coarse margins (the braking-ball bound), the look-ahead's capped coarse search, the
lazy stable order of the refinement's starts and the one-division ratio of ``margin_at`` are
each compared against the plain computation on random regions and states.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.robots.quad import shared_kernel as sk
from navstack.robots.quad.geometry import make_region
from navstack.robots.quad.search_cache import cached_search, new_cache
from navstack.robots.quad.search_kernel import (
    GRID,
    OFFSETS,
    R_CENTER,
    _first_min,
    _max_ratio,
    braking_ball,
    closest_point,
    coarse,
    coarse_at_most,
    margin_at,
    margins,
    margins_pruned,
    normal_at,
    pattern_search,
    project_in_place,
    project_point,
    refine_samples,
    shifted_params,
)
from navstack.world.shapes import Box, Sphere

LIMITS = (
    (np.array([3.0, 3.0, 5.0]), math.hypot(0.1, 0.1, 0.05), 6.0),  # thesis_sim
    (np.array([1.0, 1.0, 1.5]), math.hypot(0.1, 0.1, 0.2), 0.5),  # Q-Drone
)


def _regions(rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray]]:
    """Random sphere and box regions (r = 0.2 m), one box also shifted: (params, samples)."""
    out = []
    for i in range(6):
        c = rng.uniform(-1.0, 1.0, 3)
        if i % 2 == 0:
            ob: Sphere | Box = Sphere(id=f"s{i}", center=tuple(c), radius=rng.uniform(0.3, 1.5))
        else:
            ob = Box(
                id=f"b{i}",
                center=tuple(c),
                size=tuple(rng.uniform(0.3, 2.0, 3)),
                yaw=float(rng.uniform(-math.pi, math.pi)),
                pitch=float(rng.uniform(-0.5, 0.5)),
            )
        reg = make_region(ob, 0.2)
        out.append((reg.params, np.asarray(reg.samples, dtype=np.float64).reshape(-1, 3)))
    params, smp = out[1]
    out.append((shifted_params(params, rng.uniform(-0.5, 0.5, 3)), smp))
    return out


def _state(rng: np.random.Generator, vmax: float) -> tuple[np.ndarray, np.ndarray]:
    """A position 0.5-6 m from the origin and a velocity up to ``vmax``, often toward it."""
    p = rng.normal(size=3)
    p *= rng.uniform(0.5, 6.0) / np.linalg.norm(p)
    v = rng.uniform(-1.0, 1.0, 3) * vmax
    if rng.uniform() < 0.6:
        v = -p / np.linalg.norm(p) * rng.uniform(0.0, vmax) + 0.3 * v
    return p, v


def _bits(*xs: object) -> bytes:
    return b"".join(np.asarray(x, dtype=np.float64).tobytes() for x in xs)


@pytest.mark.parametrize("limits", LIMITS)
def test_pruned_margins_keep_the_first_minimum_and_every_evaluated_bit(limits) -> None:
    u_max, a_max, vmax = limits
    rng = np.random.default_rng(11)
    regions = _regions(rng)
    pruned_rows = 0
    for _ in range(300):
        params, smp = regions[int(rng.integers(0, len(regions)))]
        p, v = _state(rng, vmax)
        pts, _ = coarse(params, smp, p)
        g, d = margins(p, v, pts, u_max, a_max)
        gp, dp = np.empty_like(g), np.empty_like(d)
        any_pruned = margins_pruned(p, v, pts, u_max, a_max, math.inf, gp, dp)
        kept = np.isfinite(gp) | np.isfinite(g) & ~np.isinf(gp)
        assert _bits(gp[kept], dp[kept]) == _bits(g[kept], d[kept])
        k, kp = _first_min(g), _first_min(gp)
        assert k == kp and _bits(g[k], d[k]) == _bits(gp[kp], dp[kp])
        # what the bound claims: every pruned row is above the minimum
        gone = np.isinf(gp) & np.isfinite(g)
        assert bool(any_pruned) == bool(gone.any())
        assert np.all(g[gone] > g[k])
        pruned_rows += int(gone.sum())
    assert pruned_rows > 1000  # the pruned path is exercised


@pytest.mark.parametrize("limits", LIMITS)
def test_capped_coarse_search_is_exact_at_or_below_the_cap(limits) -> None:
    u_max, a_max, vmax = limits
    rng = np.random.default_rng(12)
    regions = _regions(rng)
    below = above = 0
    for _ in range(400):
        params, smp = regions[int(rng.integers(0, len(regions)))]
        p, v = _state(rng, vmax)
        want = closest_point(params, smp, p, v, u_max, a_max, False, 2, 5e-5)
        cap = want[1] + float(rng.choice([-0.3, -1e-9, 0.0, 0.05, 1.0]))
        got = coarse_at_most(params, smp, p, v, u_max, a_max, cap)
        if want[1] <= cap:
            assert _bits(*want) == _bits(*got)
            below += 1
        else:
            assert got[1] > cap
            above += 1
    assert below > 50 and above > 50


def test_memo_with_pruning_equals_the_plain_search_at_high_speed() -> None:
    u_max, a_max, vmax = LIMITS[0]
    rng = np.random.default_rng(13)
    regions = _regions(rng)
    params = np.stack([r[0] for r in regions])
    counts = np.array([len(r[1]) for r in regions], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts[:-1])]).astype(np.int64)
    samples = np.concatenate([r[1] for r in regions])
    cache = new_cache(params, counts)
    states = [_state(rng, vmax) for _ in range(30)]
    for _ in range(500):
        q, w = states[int(rng.integers(0, len(states)))]
        c = int(rng.integers(0, params.shape[0]))
        refine, n_starts, tol = [(False, 2, 5e-5), (True, 1, 1e-2), (True, 2, 5e-5)][
            int(rng.integers(0, 3))
        ]
        smp = samples[starts[c] : starts[c] + counts[c]]
        want = closest_point(params[c], smp, q, w, u_max, a_max, refine, n_starts, tol)
        got = cached_search(cache, c, params[c], smp, q, w, u_max, a_max, refine, n_starts, tol)
        assert _bits(*want) == _bits(*got)


def _reference_starts(g: np.ndarray, pts: np.ndarray, h: float, starts: int) -> list[int]:
    """The refinement's starts from a full stable argsort (NaN last), as before the lazy
    order."""
    order = np.argsort(g, kind="stable")[: min(4 * starts, len(g))]
    chosen = [int(order[0])]
    for k in order[1:]:
        if len(chosen) == starts:
            break
        if all(float(np.sum((pts[k] - pts[c]) ** 2)) > (1.5 * h) * (1.5 * h) for c in chosen):
            chosen.append(int(k))
    return chosen


def test_lazy_order_picks_the_starts_of_a_full_stable_sort() -> None:
    u_max, a_max, vmax = LIMITS[0]
    rng = np.random.default_rng(14)
    regions = _regions(rng)
    for trial in range(60):
        params, smp = regions[trial % len(regions)]
        p, v = _state(rng, vmax)
        pts, h = coarse(params, smp, p)
        g, _ = margins(p, v, pts, u_max, a_max)
        if trial % 3 == 0:  # ties and NaN: the stable order and NaN-last rule count
            g = np.round(g, 1)
            g[rng.integers(0, len(g), 3)] = np.nan
        for n_starts in (1, 2):
            chosen = _reference_starts(g, pts, h, n_starts)
            q, best = pattern_search(
                params, p, v, u_max, a_max, pts[chosen].copy(), g[chosen].copy(), h, 1e-2
            )
            k = _first_min(best)
            got = refine_samples(params, p, v, u_max, a_max, pts, g, h, n_starts, 1e-2)
            assert _bits(got[0], got[1]) == _bits(q[k], best[k])


def test_one_division_ratio_equals_three() -> None:
    rng = np.random.default_rng(15)
    specials = [0.0, -0.0, 1.0, -1.0, 3.0, 5.0, 1e-310, math.inf, -math.inf, math.nan]
    for _ in range(20000):
        if rng.uniform() < 0.3:
            w = [float(rng.choice(specials)) for _ in range(3)]
            u = [float(rng.choice(specials[2:])) for _ in range(3)]
        elif rng.uniform() < 0.5:  # exact ties of the ratios
            t = float(rng.uniform(0.1, 2.0))
            u = [float(x) for x in rng.choice([1.0, 3.0, 5.0, 0.7], 3)]
            w = [t * ui * float(rng.choice([1.0, -1.0])) for ui in u]
        else:
            w = [float(x) for x in rng.normal(size=3)]
            u = [float(x) for x in rng.uniform(0.5, 6.0, 3)]
        want = max(abs(w[0] / u[0]), abs(w[1] / u[1]), abs(w[2] / u[2]))
        got = _max_ratio(w[0], w[1], w[2], u[0], u[1], u[2])
        assert _bits(want) == _bits(got) or (math.isnan(want) and math.isnan(got)), (w, u)


def test_braking_ball_holds_every_low_margin_point() -> None:
    u_max, a_max, vmax = LIMITS[0]
    rng = np.random.default_rng(16)
    inside = 0
    for _ in range(200):
        p, v = _state(rng, vmax)
        kappa, rho = braking_ball(v, u_max, a_max)
        centre = p + 0.5 * kappa * v
        pts = p + rng.normal(size=(400, 3)) * rng.uniform(0.1, 5.0)
        g, _ = margins(p, v, pts, u_max, a_max)
        far = np.linalg.norm(pts - centre, axis=1)
        out = far >= rho
        assert np.all(g[out] >= far[out] - rho - 1e-9)  # g_k >= R - rho outside the ball
        inside += int((~out).sum())
    assert inside > 100  # points inside the ball were drawn too


def test_look_ahead_any_decides_as_the_coarse_minimum() -> None:
    rng = np.random.default_rng(17)
    u_max, a_max, vmax = LIMITS[0]
    regions = _regions(rng)[:6]
    params = np.stack([r[0] for r in regions])
    counts = np.array([len(r[1]) for r in regions], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts[:-1])]).astype(np.int64)
    samples = np.concatenate([r[1] for r in regions])
    prm = np.zeros(sk.P_SIZE)
    prm[sk.P_RADIUS] = 0.2
    prm[sk.P_UMAX : sk.P_UMAX + 3] = u_max
    prm[sk.P_ALPHA_MAX] = a_max
    prm[sk.P_DECEL] = float(np.min(u_max)) - a_max
    n = params.shape[0]
    origin = np.zeros(3)
    decided = 0
    for _ in range(150):
        p, v = _state(rng, vmax)
        clear = np.array([closest_point(params[c], samples[starts[c] : starts[c] + counts[c]],
                                        origin, np.zeros(3), u_max, 0.0, False, 2, 5e-5)[2]
                          for c in range(n)])  # fmt: skip
        threshold = float(rng.choice([0.05, 0.5, 2.0]))
        args = (prm, p, v, params, samples, starts, counts, clear - 1.0, origin,
                np.zeros((n, 3)), np.zeros(n, dtype=np.bool_), threshold)  # fmt: skip
        full = sk.worst_point(*args, sk.COARSE, 0.0, new_cache(params, counts))
        anyw = sk.worst_point(*args, sk.ANY, 0.0, new_cache(params, counts))
        want = full[sk.W_FOUND] != 0.0 and full[sk.W_MARGIN] <= threshold
        got = anyw[sk.W_FOUND] != 0.0 and anyw[sk.W_MARGIN] <= threshold
        assert want == got
        decided += want
    assert 10 < decided < 140


def test_projection_in_place_equals_project_point() -> None:
    rng = np.random.default_rng(18)
    for params, _ in _regions(rng):
        x = rng.normal(size=(300, 3)) * rng.uniform(0.2, 4.0)
        x[:3] = params[R_CENTER : R_CENTER + 3]  # degenerate: the centre itself
        want = np.array([project_point(params, *row) for row in x])
        got = x.copy()
        project_in_place(params, got)
        assert _bits(got) == _bits(want)


def _pattern_reference(
    prm: np.ndarray,
    p: np.ndarray,
    v: np.ndarray,
    u_max: np.ndarray,
    alpha: float,
    q: np.ndarray,
    best: np.ndarray,
    h: float,
    tol: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The pattern search as written before the two passes: one point at a time."""
    q, best = q.copy(), best.copy()
    speed = float(np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
    step, turn = h, 0.0
    while step > tol:
        c, s = math.cos(turn), math.sin(turn)
        turn += 0.7
        for i in range(q.shape[0]):
            n0, n1, n2 = normal_at(prm, q[i, 0], q[i, 1], q[i, 2])
            if abs(n0) < 0.9:
                t = (n1 * 0.0 - n2 * 0.0, n2 * 1.0 - n0 * 0.0, n0 * 0.0 - n1 * 1.0)
            else:
                t = (n1 * 0.0 - n2 * 1.0, n2 * 0.0 - n0 * 0.0, n0 * 1.0 - n1 * 0.0)
            nt = math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2])
            t0, t1, t2 = t[0] / nt, t[1] / nt, t[2] / nt
            s0, s1, s2 = n1 * t2 - n2 * t1, n2 * t0 - n0 * t2, n0 * t1 - n1 * t0
            a = (c * t0 + s * s0, c * t1 + s * s1, c * t2 + s * s2)
            b = (c * s0 - s * t0, c * s1 - s * t1, c * s2 - s * t2)
            cand, gc = [], []
            for e0, f0 in OFFSETS:
                e, f = e0 * step, f0 * step
                y = project_point(
                    prm,
                    q[i, 0] + (e * a[0] + f * b[0]),
                    q[i, 1] + (e * a[1] + f * b[1]),
                    q[i, 2] + (e * a[2] + f * b[2]),
                )
                cand.append(y)
                gc.append(margin_at(p, v, speed, y[0], y[1], y[2], u_max, alpha)[0])
            j = _first_min(np.array(gc))
            q[i] = cand[j]
            best[i] = gc[j]
        step /= GRID // 2
    return q, best


@pytest.mark.parametrize("limits", LIMITS)
def test_two_pass_pattern_search_equals_the_pointwise_one(limits) -> None:
    u_max, a_max, vmax = limits
    rng = np.random.default_rng(19)
    regions = _regions(rng)
    for trial in range(40):
        params, smp = regions[trial % len(regions)]
        p, v = _state(rng, vmax)
        pts, h = coarse(params, smp, p)
        g, _ = margins(p, v, pts, u_max, a_max)
        k = np.argsort(g, kind="stable")[:2]
        args = (params, p, v, u_max, a_max, pts[k].copy(), g[k].copy(), h, 1e-2)
        assert _bits(*pattern_search(*args)) == _bits(*_pattern_reference(*args))
