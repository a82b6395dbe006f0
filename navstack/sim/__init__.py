"""Simulation: the one closed loop every robot runs in, and how a run ends.

Contract: the loop (sense, goal, control, record, check exit, integrate) draws every random
number from the ``numpy.random.Generator`` it is given, so a run is reproduced by its seed. It
writes no files and draws nothing.
"""

from navstack.sim.status import ExitStatus, unsafe_intervals

__all__ = ["ExitStatus", "unsafe_intervals"]
