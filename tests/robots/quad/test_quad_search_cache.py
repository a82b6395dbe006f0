"""The tick's memo of the worst-point searches gives what the uncached search gives, bit for bit."""

from __future__ import annotations

import numpy as np

from navstack.robots.quad.geometry import make_region
from navstack.robots.quad.search_cache import cached_search, new_cache
from navstack.robots.quad.search_kernel import closest_point, shifted_params
from navstack.world.shapes import Box, Sphere

U_MAX = np.array([1.0, 1.0, 1.5])
A_MAX = float(np.linalg.norm([0.1, 0.1, 0.2]))
SEARCHES = ((False, 2, 5e-5), (True, 1, 1e-2), (True, 2, 5e-5))


def _regions() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    obs = [
        Sphere(id="s", center=(0.0, 0.0, 1.0), radius=0.4),
        Box(id="b", center=(2.0, 0.5, 1.0), size=(0.6, 1.2, 0.8), yaw=0.7, pitch=0.2),
        Box(id="w", center=(-1.5, 1.0, 1.0), size=(0.2, 2.0, 2.0), yaw=-0.3),
    ]
    regions = [make_region(ob, 0.25) for ob in obs]
    params = [r.params for r in regions] + [
        shifted_params(regions[1].params, np.array([0.3, -0.2, 0.1]))
    ]
    samples = [np.asarray(r.samples, dtype=np.float64).reshape(-1, 3) for r in regions]
    samples.append(samples[1])
    counts = np.array([len(s) for s in samples], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts[:-1])]).astype(np.int64)
    return np.stack(params), np.concatenate(samples), starts, counts


def _same(
    a: tuple[np.ndarray, float, float, float], b: tuple[np.ndarray, float, float, float]
) -> bool:
    return (
        a[0].tobytes() == b[0].tobytes()
        and np.array([a[1], a[2], a[3]]).tobytes() == np.array([b[1], b[2], b[3]]).tobytes()
    )


def test_cached_search_equals_closest_point_bit_for_bit() -> None:
    params, samples, starts, counts = _regions()
    rng = np.random.default_rng(3)
    cache = new_cache(params, counts)
    states = [(rng.uniform(-3, 4, 3), rng.uniform(-0.5, 0.5, 3)) for _ in range(40)]
    for k in range(400):
        q, w = states[int(rng.integers(0, len(states)))]  # states come back: memo hits
        c = int(rng.integers(0, params.shape[0]))
        refine, starts_n, tol = SEARCHES[int(rng.integers(0, len(SEARCHES)))]
        smp = samples[starts[c] : starts[c] + counts[c]]
        want = closest_point(params[c], smp, q, w, U_MAX, A_MAX, refine, starts_n, tol)
        got = cached_search(cache, c, params[c], smp, q, w, U_MAX, A_MAX, refine, starts_n, tol)
        assert _same(want, got), (k, c, refine)


def test_a_zero_of_the_other_sign_is_another_state() -> None:
    params, samples, starts, counts = _regions()
    cache = new_cache(params, counts)
    smp = samples[starts[1] : starts[1] + counts[1]]
    q = np.array([2.0, -1.5, 1.0])
    w = np.array([0.0, 0.3, 0.0])
    first = cached_search(cache, 1, params[1], smp, q, w, U_MAX, A_MAX, True, 1, 1e-2)
    w_neg = np.array([-0.0, 0.3, 0.0])
    # the slot is overwritten (not reused) for -0.0, and still equals the uncached search
    got = cached_search(cache, 1, params[1], smp, q, w_neg, U_MAX, A_MAX, True, 1, 1e-2)
    want = closest_point(params[1], smp, q, w_neg, U_MAX, A_MAX, True, 1, 1e-2)
    assert _same(got, want)
    assert cache[0][1, 4] == 0.0 and np.signbit(cache[0][1, 4])  # C_KEY + 3: w[0] stored as -0.0
    assert _same(first, closest_point(params[1], smp, q, w, U_MAX, A_MAX, True, 1, 1e-2))
