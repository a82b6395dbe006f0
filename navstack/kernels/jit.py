"""The one decorator for every numba-compiled function of the package.

Kernels are ``numba.njit`` functions over floats and NumPy arrays, compiled on first call and
cached on disk next to their module (``cache=True``), so a new process loads them in
milliseconds instead of compiling them again. They are the one source of truth of the equations
they implement: the package's Python functions for the same law call them (a Python API wraps a
kernel; it never keeps a second copy of the law).

Set the environment variable ``NUMBA_DISABLE_JIT=1`` to run every kernel as plain Python (for
a debugger or a coverage run); results are the same up to the last bits of floating point.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])


def kernel(fn: F) -> F:
    """Compile ``fn`` with numba in nopython mode, cached on disk, keeping its signature for
    type checkers.

    Parameters
    ----------
    fn : callable
        A function numba can compile (floats, ints, bools and NumPy arrays; no Python objects).

    Returns
    -------
    callable
        The compiled dispatcher, typed as ``fn``.
    """
    return cast(F, numba.njit(cache=True, nogil=True)(fn))
