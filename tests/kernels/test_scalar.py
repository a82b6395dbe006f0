"""The scalar kernels equal CPython's math bit for bit (the compiled tick reproduces the
interpreted one only if they do)."""

from __future__ import annotations

import math

import numpy as np

from navstack.kernels.scalar import hypot2, wrap_angle


def test_hypot2_is_cpython_hypot_bit_for_bit() -> None:
    rng = np.random.default_rng(7)
    exps = rng.integers(-40, 40, size=(20_000, 2))
    exps[::10] = rng.integers(-1075, 1023, size=exps[::10].shape)  # tiny, huge, subnormal
    legs = rng.standard_normal((20_000, 2)) * np.exp2(exps)
    special = [(0.0, 3.0), (3.0, 0.0), (0.0, 0.0), (-0.0, 2.0), (5e-324, 5e-324), (1e308, 1e308)]
    cases = [(float(a), float(b)) for a, b in legs] + special
    bad = [(a, b) for a, b in cases if hypot2(a, b) != math.hypot(a, b)]
    assert not bad
    assert hypot2(math.inf, math.nan) == math.inf and math.isnan(hypot2(math.nan, 1.0))


def test_wrap_angle_is_the_exact_remainder_mapped_to_half_open_interval() -> None:
    def reference(a: float) -> float:
        w = math.remainder(a, 2.0 * math.pi)
        return math.pi if w == -math.pi else w

    rng = np.random.default_rng(8)
    angles = list(rng.uniform(-30.0, 30.0, 20_000)) + list(rng.uniform(-1e6, 1e6, 2_000))
    angles += [math.pi, -math.pi, 3 * math.pi, -3 * math.pi, 2 * math.pi, 0.0, -1e-300]
    angles += [math.nextafter(math.pi, 4.0), math.nextafter(-math.pi, -4.0)]
    bad = [a for a in angles if wrap_angle(float(a)) != reference(float(a))]
    assert not bad
    assert wrap_angle(-math.pi) == math.pi


def test_norm3_and_dist_rows_are_cpython_bit_for_bit() -> None:
    from navstack.kernels.scalar import dist_rows, norm3

    rng = np.random.default_rng(9)
    v = rng.standard_normal((20_000, 3)) * np.exp2(rng.integers(-30, 30, size=(20_000, 3)))
    assert all(norm3(*map(float, row)) == math.hypot(*row) for row in v)
    a, b = rng.standard_normal((2, 5_000, 3))
    for dim in (1, 2, 3):
        got = [dist_rows(x, y, dim) for x, y in zip(a, b, strict=True)]
        want = [math.dist(x[:dim], y[:dim]) for x, y in zip(a, b, strict=True)]
        assert got == want
