"""Scalar functions the compiled controllers need, bit for bit as CPython computes them.

numba has no ``math.remainder``, and its ``math.hypot`` is the C library's, which differs from
CPython's in the last bit for about 0.6 % of arguments. The closed loop's results are compared
bit for bit with the interpreted code they replaced, so these two are written out here:

- :func:`hypot2` is CPython's ``math.hypot`` for two finite arguments (its ``vector_norm``:
  lossless scaling by a power of two, Dekker's exact products, a compensated sum, one
  differential correction step). ``tests/kernels/test_scalar.py`` checks it against
  ``math.hypot`` on random, tiny, huge and subnormal arguments.
- :func:`wrap_angle` is ``math.remainder(a, 2π)`` mapped to (-π, π]: ``fmod`` is exact, and
  the one correction by 2π is exact too (Sterbenz), so the result is the exact remainder.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import kernel

TWO_PI = 2.0 * math.pi
"""2π as a float, rad."""

_SPLIT = 134217729.0  # 2**27 + 1, Dekker's splitting constant
_DBL_MIN = 2.2250738585072014e-308
_TINY = 2.0**-1024


@kernel
def _dl_mul(x: float, y: float) -> tuple[float, float]:
    """``x * y`` as an unevaluated sum ``hi + lo`` (Dekker (5.12)-(5.13))."""
    t = x * _SPLIT
    xh = t - (t - x)
    xl = x - xh
    t = y * _SPLIT
    yh = t - (t - y)
    yl = y - yh
    p = xh * yh
    q = xh * yl + xl * yh
    z = p + q
    zz = p - z + q + xl * yl
    return z, zz


@kernel
def _norm2(a: float, b: float, mx: float) -> float:
    """CPython's ``vector_norm`` for two finite values, ``0 < mx = max(|a|, |b|)``."""
    _, e = math.frexp(mx)
    scale = math.ldexp(1.0, -e)
    csum = 1.0
    frac1 = 0.0
    frac2 = 0.0
    for x in (a * scale, b * scale):
        hi, lo = _dl_mul(x, x)
        s = csum + hi
        z = s - csum
        frac2 += hi - z
        csum = s
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _dl_mul(-h, h)
    s = csum + hi
    z = s - csum
    frac2 += hi - z
    csum = s
    frac1 += lo
    x = csum - 1.0 + (frac1 + frac2)
    h += x / (2.0 * h)
    return h / scale


@kernel
def hypot2(a: float, b: float) -> float:
    """``sqrt(a² + b²)`` exactly as CPython's ``math.hypot(a, b)`` computes it.

    Parameters
    ----------
    a, b : float
        The two legs (any units).

    Returns
    -------
    float
        The length, in the units of ``a`` and ``b``; ``inf`` if either is infinite, NaN if
        either is NaN and neither infinite.
    """
    a = abs(a)
    b = abs(b)
    if math.isinf(a) or math.isinf(b):
        return math.inf
    if math.isnan(a) or math.isnan(b):
        return math.nan
    mx = a if a > b else b
    if mx == 0.0:
        return mx
    if mx < _TINY:  # frexp exponent below -1023: scale up first, as CPython does
        return _DBL_MIN * _norm2(a / _DBL_MIN, b / _DBL_MIN, mx / _DBL_MIN)
    return _norm2(a, b, mx)


@kernel
def norm3(a: float, b: float, c: float) -> float:
    """``sqrt(a² + b² + c²)`` exactly as CPython's ``math.hypot(a, b, c)`` (and so
    ``math.dist`` in 3-D) computes it (finite arguments; any units)."""
    a, b, c = abs(a), abs(b), abs(c)
    mx = max(a, b, c)
    if mx == 0.0:
        return mx
    if mx < _TINY:
        return _DBL_MIN * norm3(a / _DBL_MIN, b / _DBL_MIN, c / _DBL_MIN)
    _, e = math.frexp(mx)
    scale = math.ldexp(1.0, -e)
    csum = 1.0
    frac1 = 0.0
    frac2 = 0.0
    for x in (a * scale, b * scale, c * scale):
        hi, lo = _dl_mul(x, x)
        s = csum + hi
        z = s - csum
        frac2 += hi - z
        csum = s
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _dl_mul(-h, h)
    s = csum + hi
    z = s - csum
    frac2 += hi - z
    csum = s
    frac1 += lo
    x = csum - 1.0 + (frac1 + frac2)
    h += x / (2.0 * h)
    return h / scale


@kernel
def dist_rows(a: NDArray[np.float64], b: NDArray[np.float64], dim: int) -> float:
    """``math.dist(a[:dim], b[:dim])`` bit for bit, for ``dim`` 1, 2 or 3, m."""
    if dim == 1:
        return float(abs(a[0] - b[0]))
    if dim == 2:
        return hypot2(a[0] - b[0], a[1] - b[1])
    return norm3(a[0] - b[0], a[1] - b[1], a[2] - b[2])


@kernel
def wrap_angle(a: float) -> float:
    """``a`` wrapped to (-π, π], rad: ``math.remainder(a, 2π)`` with -π mapped to π.

    Parameters
    ----------
    a : float
        An angle, rad (finite; NaN for a non-finite one).

    Returns
    -------
    float
        The same direction in (-π, π], rad.
    """
    w = np.fmod(a, TWO_PI)  # exact, sign of a, |w| < 2π
    half = 0.5 * TWO_PI
    if w > half:
        w -= TWO_PI  # exact (Sterbenz: π < w < 2π)
    elif w < -half:
        w += TWO_PI
    return half if w == -half else w
