"""quadprog's Goldfarb-Idnani QP solver, called from compiled code.

``quadprog.solve_qp`` is a thin Cython wrapper round the C routine ``qpgen2_`` in quadprog's
own shared object: it copies ``G`` and ``C`` into column-major buffers, ``a`` and ``b`` into
fresh vectors, allocates zeroed outputs and a zeroed work array, calls ``qpgen2_`` once and
turns its return code into a ``ValueError`` (1: constraints inconsistent, 2: ``G`` not positive
definite). :func:`qp_solve` does the same steps in a kernel, so that the quad-rotor's compiled
tick can solve its QP without the interpreter; the solver's arithmetic is the same machine
code, so the solution is the one ``quadprog.solve_qp`` returns, bit for bit
(``tests/kernels/test_kernel_qp.py`` compares them on thousands of random problems,
infeasible ones included).

The symbol is linked by name: the shared object is loaded into LLVM's symbol table when this
module is imported (:func:`llvmlite.binding.load_library_permanently`), so a kernel that calls
it can be cached on disk like any other (the cache holds the name, not an address).
``qpgen2_``'s C signature (quadprog 0.1.11 and later)::

    int qpgen2_(double *G, double *a, int n, double *x, double *lagr, double *obj,
                double *C, double *b, int q, int meq, int *iact, int *nact, int *iter,
                double *work, int factorized)
"""

from __future__ import annotations

import ctypes
from typing import Any

import llvmlite.binding as llvm  # type: ignore[import-untyped]
import numba
import numpy as np
import quadprog
from numba import types as numba_types
from numba.extending import intrinsic
from numpy.typing import NDArray

from navstack.kernels.jit import kernel

types: Any = numba_types  # numba's type constructors are untyped

llvm.load_library_permanently(quadprog.__file__)

_DP = types.CPointer(types.float64)
_IP = types.CPointer(types.int32)
_I = types.int32
_qpgen2: Any = types.ExternalFunction(
    "qpgen2_", types.int32(_DP, _DP, _I, _DP, _DP, _DP, _DP, _DP, _I, _I, _IP, _IP, _IP, _DP, _I)
)

QP_OK, QP_INCONSISTENT, QP_NOT_POSITIVE_DEFINITE = 0, 1, 2
"""Return codes of ``qpgen2_`` (and of :func:`qp_solve`)."""


def _data_pointer(typingctx: Any, arr: Any) -> Any:
    """The data pointer of a contiguous array (for the C call)."""
    sig = types.CPointer(arr.dtype)(arr)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return context.make_array(arr)(context, builder, args[0]).data

    return sig, codegen


_data: Any = intrinsic(_data_pointer)

if numba.config.DISABLE_JIT:  # type: ignore[attr-defined]
    # kernels run as Python: the same symbol through ctypes, arrays passed as pointers
    _lib = ctypes.CDLL(quadprog.__file__)
    _c_qpgen2 = _lib.qpgen2_
    _c_qpgen2.restype = ctypes.c_int
    _c_qpgen2.argtypes = [
        ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p,
        ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int,
        ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int,
    ]  # fmt: skip

    def _data(arr: Any) -> Any:
        return arr

    def _qpgen2(*args: Any) -> int:
        conv = [a.ctypes.data if isinstance(a, np.ndarray) else int(a) for a in args]
        return int(_c_qpgen2(*conv))


@kernel
def qp_solve(
    g: NDArray[np.float64],
    a: NDArray[np.float64],
    c: NDArray[np.float64],
    b: NDArray[np.float64],
    meq: int,
) -> tuple[NDArray[np.float64], float, int]:
    """Minimise ``½ xᵀ G x - aᵀ x`` subject to ``Cᵀ x >= b`` (the first ``meq`` rows as
    equalities): ``quadprog.solve_qp(G, a, C, b, meq)`` without the interpreter.

    Parameters
    ----------
    g : ndarray, shape (n, n)
        Symmetric positive definite matrix (not modified).
    a : ndarray, shape (n,)
        Linear term.
    c : ndarray, shape (n, m)
        Constraint matrix, one constraint per column.
    b : ndarray, shape (m,)
        Constraint bounds.
    meq : int
        Number of leading equality constraints.

    Returns
    -------
    x : ndarray, shape (n,)
        The solution (garbage unless the code is 0).
    value : float
        The objective at ``x``.
    code : int
        :data:`QP_OK`, :data:`QP_INCONSISTENT` (``solve_qp`` raises "constraints are
        inconsistent, no solution") or :data:`QP_NOT_POSITIVE_DEFINITE`.
    """
    n = g.shape[0]
    m = c.shape[1]
    gf = np.empty(n * n)  # column-major copies, as np.array(..., order="F")
    for j in range(n):
        for i in range(n):
            gf[i + j * n] = g[i, j]
    cf = np.empty(max(n * m, 1))
    for j in range(m):
        for i in range(n):
            cf[i + j * n] = c[i, j]
    av = a.copy()
    bv = b.copy() if m > 0 else np.zeros(1)
    sol = np.zeros(n)
    lagr = np.zeros(max(m, 1))
    obj = np.zeros(1)
    iact = np.zeros(max(m, 1), dtype=np.int32)
    nact = np.zeros(1, dtype=np.int32)
    iters = np.zeros(2, dtype=np.int32)
    r = min(n, m)
    work = np.zeros(2 * n + 2 * m + r * (r + 5) // 2)
    code = _qpgen2(
        _data(gf),
        _data(av),
        np.int32(n),
        _data(sol),
        _data(lagr),
        _data(obj),
        _data(cf),
        _data(bv),
        np.int32(m),
        np.int32(meq),
        _data(iact),
        _data(nact),
        _data(iters),
        _data(work),
        np.int32(0),
    )
    return sol, obj[0], int(code)


def solve_qp(
    g: NDArray[np.float64],
    a: NDArray[np.float64],
    c: NDArray[np.float64],
    b: NDArray[np.float64],
    meq: int = 0,
) -> NDArray[np.float64]:
    """:func:`qp_solve` with ``quadprog.solve_qp``'s errors: the solution, shape (n,).

    Raises
    ------
    ValueError
        "constraints are inconsistent, no solution" or "matrix G is not positive definite",
        as ``quadprog.solve_qp``.
    """
    x, _, code = qp_solve(
        np.asarray(g, dtype=np.float64),
        np.asarray(a, dtype=np.float64),
        np.asarray(c, dtype=np.float64),
        np.asarray(b, dtype=np.float64),
        int(meq),
    )
    if code == QP_INCONSISTENT:
        raise ValueError("constraints are inconsistent, no solution")
    if code == QP_NOT_POSITIVE_DEFINITE:
        raise ValueError("matrix G is not positive definite")
    return x
