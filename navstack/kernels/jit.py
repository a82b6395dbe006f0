"""The one decorator for every numba-compiled function of the package.

Kernels are ``numba.njit`` functions over floats and NumPy arrays, compiled on first call and
cached on disk next to their module (``cache=True``), so a new process loads them in
milliseconds instead of compiling them again. They are the one source of truth of the equations
they implement: the package's Python functions for the same law call them (a Python API wraps a
kernel; it never keeps a second copy of the law).

Set the environment variable ``NUMBA_DISABLE_JIT=1`` to run every kernel as plain Python (for
a debugger or a coverage run); results are the same up to the last bits of floating point.

The cache is keyed by the package's kernel sources. numba checks only the stamp of the file a
function is defined in, but a kernel is compiled together with the kernels it calls, which may
live in other modules (the unicycle's compiled loop inlines the controller, the laws, the guard
and the follower): after an edit of a callee its callers would load stale code. So the cache
lives in a folder named by a hash of every module that defines a kernel and of the navstack
modules those import from (:func:`source_key`): any edit there starts a fresh cache (the next
first call compiles). The folder is ``NUMBA_CACHE_DIR/<key>`` when that variable is set, else
``navstack/__pycache__/numba/<key>`` when the package folder is writable, else
``~/.cache/navstack/numba/<key>``.
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])

_PACKAGE = Path(__file__).resolve().parents[1]
_IMPORT = re.compile(r"^from (navstack(?:\.\w+)*) import", re.MULTILINE)
_DECORATOR = re.compile(r"^@(?:ieee_)?kernel\b", re.MULTILINE)


def source_key(root: Path = _PACKAGE) -> str:
    """A hash (16 hex digits) of every module under ``root`` (the navstack package folder)
    that defines a kernel (``@kernel`` or ``@ieee_kernel``), and of the navstack modules
    those import from."""
    files: set[Path] = set()
    for path in root.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        if not _DECORATOR.search(text):  # @kernel or @ieee_kernel
            continue
        files.add(path)
        for mod in _IMPORT.findall(text):
            base = root.parent.joinpath(*mod.split("."))
            for cand in (base.with_suffix(".py"), base / "__init__.py"):
                if cand.is_file():
                    files.add(cand)
                    break
    digest = hashlib.sha256()
    for path in sorted(files):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_dir(key: str) -> Path:
    """The folder the kernels' numba cache goes in for sources with hash ``key`` (module
    docstring)."""
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        return Path(env) / key
    pycache = _PACKAGE / "__pycache__"
    if os.access(pycache if pycache.is_dir() else _PACKAGE, os.W_OK):
        return pycache / "numba" / key
    return Path.home() / ".cache" / "navstack" / "numba" / key


numba.config.CACHE_DIR = str(cache_dir(source_key()))  # type: ignore[attr-defined]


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


def ieee_kernel(fn: F) -> F:
    """:func:`kernel` with IEEE division (numba's ``error_model="numpy"``): a division by zero
    gives ``inf`` or NaN as in NumPy instead of raising ``ZeroDivisionError``, so numba drops
    the zero test it puts before every division (the quad-rotor's margin search, which
    divides by the limits and distances of thousands of surface points per tick, runs about
    3x faster). Results are the same bits wherever no divisor is zero.

    Parameters
    ----------
    fn : callable
        A function numba can compile.

    Returns
    -------
    callable
        The compiled dispatcher, typed as ``fn``.
    """
    return cast(F, numba.njit(cache=True, nogil=True, error_model="numpy")(fn))
