"""Draw ``office.pgm``: a 20 m x 15 m office floor plan at 5 cm per cell, as SLAM's map_saver
would write it (254 free, 0 occupied, 205 unknown). Run ``python maps/grids/office.py`` to
regenerate the image next to this file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

RES = 0.05  # m per cell
W, H = 20.0, 15.0  # m


def _cells(v: float) -> int:
    return round(v / RES)


def draw() -> np.ndarray:
    """The floor plan, image rows top to bottom, shape (300, 400), uint8."""
    img = np.full((_cells(H), _cells(W)), 205, dtype=np.uint8)  # unknown outside the walls

    def rect(x0: float, y0: float, x1: float, y1: float, value: int) -> None:
        # world metres, y up; image rows run down
        r0, r1 = _cells(H - y1), _cells(H - y0)
        img[r0:r1, _cells(x0) : _cells(x1)] = value

    rect(0.5, 0.5, 19.5, 14.5, 254)  # the floor
    t = 0.15  # wall thickness
    for x0, y0, x1, y1 in [
        (0.5, 0.5, 19.5, 0.5 + t),  # outer walls
        (0.5, 14.5 - t, 19.5, 14.5),
        (0.5, 0.5, 0.5 + t, 14.5),
        (19.5 - t, 0.5, 19.5, 14.5),
        (0.5, 6.0, 3.0, 6.0 + t),  # corridor walls (y 6 to 8.5) with 1 m doors
        (4.0, 6.0, 9.0, 6.0 + t),
        (10.0, 6.0, 16.0, 6.0 + t),
        (17.0, 6.0, 19.5, 6.0 + t),
        (0.5, 8.5, 4.0, 8.5 + t),
        (5.0, 8.5, 13.0, 8.5 + t),
        (14.0, 8.5, 19.5, 8.5 + t),
        (6.0, 0.5, 6.0 + t, 6.0),  # rooms below the corridor
        (13.0, 0.5, 13.0 + t, 6.0),
        (7.0, 8.5, 7.0 + t, 14.5),  # rooms above
        (12.0, 8.5, 12.0 + t, 10.5),
        (12.0, 11.5, 12.0 + t, 14.5),
    ]:
        rect(x0, y0, x1, y1, 0)
    for x0, y0, x1, y1 in [
        (2.0, 2.0, 4.0, 3.0),  # desks and cabinets
        (8.0, 1.5, 10.0, 2.5),
        (15.0, 2.0, 17.5, 3.5),
        (9.0, 10.5, 10.5, 12.5),
        (1.5, 12.0, 3.5, 13.5),
        (16.0, 11.0, 18.0, 12.0),
    ]:
        rect(x0, y0, x1, y1, 0)
    rect(17.0, 12.8, 19.35, 14.35, 205)  # a corner SLAM never saw
    return img


if __name__ == "__main__":
    Image.fromarray(draw(), mode="L").save(Path(__file__).with_name("office.pgm"))
