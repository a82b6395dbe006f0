"""Figures drawn from results only: compute first, then plot.

Contract: every function takes finished data (a :class:`~navstack.world.MapSpec`,
:class:`~navstack.sim.SimResult` objects keyed by label) and returns a new
:class:`matplotlib.figure.Figure`, built without pyplot; nothing here chooses a backend, saves
a file or opens a window (the caller saves with ``fig.savefig``). Nothing in the core imports
this package. Each robot's own figures are in its package (``robots/<robot>/figures.py``),
built with the artists here.
"""

from navstack.viz.map_artist import draw_map
from navstack.viz.planning import components_figure, plan_figure

__all__ = [
    "components_figure",
    "draw_map",
    "plan_figure",
]
