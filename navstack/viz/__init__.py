"""Figures drawn from results only: compute first, then plot.

Contract: every function takes finished data (a :class:`~navstack.world.MapSpec`,
:class:`~navstack.sim.SimResult` objects keyed by label) and returns a new
:class:`matplotlib.figure.Figure`, built without pyplot; nothing here chooses a backend, saves
a file or opens a window (the caller saves with ``fig.savefig``). Nothing in the core imports
this package. Each robot's own figures are in its package (``robots/<robot>/figures.py``),
built with the artists here; the 2-D plan figures are in :mod:`navstack.viz.planning`.
"""

from navstack.viz.map_artist import draw_map

__all__ = ["draw_map"]
