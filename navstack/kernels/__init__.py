"""Compiled kernels (numba ``njit``, cached on disk) for the hot paths of the closed loop.

Contract
--------
- Every function here is compiled with :func:`navstack.kernels.jit.kernel` (``njit``,
  cached) and works on plain floats and preallocated numpy arrays: no Python objects, no
  allocation in the batch paths.
- A kernel is the only implementation of what it computes that the loop runs: a Python caller
  calls the same compiled function (numba-compiled functions are callable from Python).
- FCL stays the world of record: every kernel is tested against FCL (``fcl.distance``) and
  against the analytic :func:`navstack.world.fcl_world.signed_distance` (``tests/kernels``).

Modules
-------
- :mod:`navstack.kernels.pieces`: the piece table's layout (kind codes, parameter columns).
- :mod:`navstack.kernels.distance`: exact signed distance and nearest surface point per convex
  piece kind.
- :mod:`navstack.kernels.batch`: the distances of a list of candidate pieces of a piece table
  into preallocated outputs.
"""
