"""Occupancy-grid maps: a ROS ``map_server`` YAML and its image, turned into boxes.

A ``map_server`` map is a YAML file naming an image (PGM or PNG, read with Pillow) and saying
how its pixels become occupancy::

    image: office.pgm            # relative to the YAML file
    resolution: 0.05             # m per cell
    origin: [-10.0, -10.0, 0.0]  # pose (x m, y m, yaw rad) of the lower-left pixel
    negate: 0                    # 1: white is occupied
    occupied_thresh: 0.65
    free_thresh: 0.25
    mode: trinary                # trinary | scale | raw

Interpretation (as ``map_server`` does): a pixel's value ``x`` (the mean of its colour channels,
0-255) gives ``p = (255 - x) / 255`` (``x / 255`` with ``negate: 1``); in ``trinary`` and
``scale`` mode a cell is occupied when ``p > occupied_thresh``, free when
``p < free_thresh`` and unknown in between (``scale`` also makes a fully transparent pixel
unknown, and its graded in-between values, which ``map_server`` keeps as probabilities, count
as unknown too); in ``raw`` mode the value is the occupancy in percent (255: unknown), compared with
the thresholds times 100. Unknown cells are obstacles unless the caller says otherwise: a robot
that plans through unexplored space has not been told it is free.

The occupied cells become axis-aligned boxes in the grid's frame (rotated by the origin's yaw):
each image row is cut into runs of occupied cells, and a run continues the box above it when it
spans the same columns. The union of the boxes is exactly the union of the occupied cells, so
distances to the FCL geometry are exact to the grid's resolution.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from navstack.errors import MapError
from navstack.world.shapes import Box

MODES = ("trinary", "scale", "raw")
"""The ``mode`` values of a ``map_server`` YAML."""

MAX_CELLS = 25_000_000
"""Largest grid, cells (5,000 x 5,000): refused before the image is decoded."""

_KEYS_REQUIRED = ("image", "resolution", "origin")
_KEYS_OPTIONAL = ("negate", "occupied_thresh", "free_thresh", "mode")


@dataclass(frozen=True, kw_only=True)
class OccupancyGrid:
    """Occupied cells of a grid and where the grid lies.

    Attributes
    ----------
    occupied : ndarray of bool, shape (rows, cols)
        True where a cell is an obstacle; row 0 is the top of the image (largest y).
    resolution : float
        Cell side, m.
    origin : tuple of float
        ``(x, y, yaw)``: pose of the lower-left corner of the lower-left cell, m and rad.
    source : str
        The YAML file (or ``"<memory>"``).
    """

    occupied: NDArray[np.bool_]
    resolution: float
    origin: tuple[float, float, float]
    source: str = "<memory>"

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        rows, cols = self.occupied.shape
        return int(rows), int(cols)

    def corners(self) -> NDArray[np.float64]:
        """The grid's four corners in the world frame, shape (4, 2), m."""
        rows, cols = self.shape
        w, h = cols * self.resolution, rows * self.resolution
        local = np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])
        return _to_world(local, self.origin)

    def bounds(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Axis-aligned bounds of the whole grid, ((x_lo, y_lo), (x_hi, y_hi)), m."""
        c = self.corners()
        lo, hi = c.min(axis=0), c.max(axis=0)
        return (float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1]))


def _to_world(
    points: NDArray[np.float64], origin: tuple[float, float, float]
) -> NDArray[np.float64]:
    x0, y0, yaw = origin
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    return np.asarray(points @ rot.T + np.array([x0, y0]), dtype=np.float64)


def is_grid_document(data: object) -> bool:
    """Whether parsed YAML looks like a ``map_server`` map (has ``image`` and ``resolution``
    and no navstack ``dimension``)."""
    return (
        isinstance(data, dict)
        and "image" in data
        and "resolution" in data
        and "dimension" not in data
    )


def _fail(source: str, key: str, message: str) -> MapError:
    return MapError(source, key, message)


def _number(doc: dict[str, object], key: str, source: str, default: float | None = None) -> float:
    value = doc.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(source, key, f"expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise _fail(source, key, f"expected a finite number, got {value!r}")
    return v


def parse_grid_document(data: object, source: str) -> tuple[Path, dict[str, float | str]]:
    """Check a ``map_server`` YAML document; return its image path and settings.

    Parameters
    ----------
    data : object
        The parsed YAML.
    source : str
        The YAML file (relative image paths are taken from its folder).

    Returns
    -------
    image : Path
        The image file.
    settings : dict
        ``resolution`` (m), ``x``, ``y`` (m), ``yaw`` (rad), ``negate`` (0 or 1),
        ``occupied_thresh``, ``free_thresh`` and ``mode``.

    Raises
    ------
    MapError
        A missing or unknown key, or a value out of range; the message names the key.
    """
    if not isinstance(data, dict):
        raise _fail(source, "", "an occupancy-grid map must be a YAML mapping")
    for key in _KEYS_REQUIRED:
        if key not in data:
            raise _fail(source, key, "missing (a map_server map needs image, resolution, origin)")
    unknown = sorted(set(data) - set(_KEYS_REQUIRED) - set(_KEYS_OPTIONAL))
    if unknown:
        known = ", ".join(_KEYS_REQUIRED + _KEYS_OPTIONAL)
        raise _fail(source, str(unknown[0]), f"unknown key (a map_server map has {known})")
    image = data["image"]
    if not isinstance(image, str) or not image.strip():
        raise _fail(source, "image", f"expected an image file name, got {image!r}")
    resolution = _number(data, "resolution", source)
    if resolution <= 0.0:
        raise _fail(source, "resolution", f"must be > 0 m per cell, got {resolution:g}")
    origin = data["origin"]
    if (
        not isinstance(origin, list)
        or len(origin) != 3
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in origin)
        or not all(math.isfinite(float(v)) for v in origin)
    ):
        raise _fail(source, "origin", f"expected [x, y, yaw] (3 finite numbers), got {origin!r}")
    negate = data.get("negate", 0)
    if negate not in (0, 1) or isinstance(negate, bool):
        raise _fail(source, "negate", f"expected 0 or 1, got {negate!r}")
    occ = _number(data, "occupied_thresh", source, 0.65)
    free = _number(data, "free_thresh", source, 0.25)
    if not 0.0 <= free < occ <= 1.0:
        raise _fail(
            source,
            "free_thresh",
            f"need 0 <= free_thresh < occupied_thresh <= 1, got {free:g} and {occ:g}",
        )
    mode = data.get("mode", "trinary")
    if mode not in MODES:
        raise _fail(source, "mode", f"expected one of {', '.join(MODES)}, got {mode!r}")
    path = Path(image)
    if not path.is_absolute():
        path = Path(os.path.dirname(source) or ".") / path
    settings: dict[str, float | str] = {
        "resolution": resolution,
        "x": float(origin[0]),
        "y": float(origin[1]),
        "yaw": float(origin[2]),
        "negate": float(negate),
        "occupied_thresh": occ,
        "free_thresh": free,
        "mode": str(mode),
    }
    return path, settings


def _read_image(path: Path, source: str) -> tuple[NDArray[np.float64], NDArray[np.bool_] | None]:
    """Grey values 0-255 (mean of the colour channels), shape (rows, cols), and where the image
    is fully transparent (None without alpha)."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as img:
            cols, rows = img.size
            if rows * cols > MAX_CELLS:
                raise _fail(
                    source,
                    "image",
                    f"{path.name} has {rows} x {cols} cells: at most {MAX_CELLS:,} per grid",
                )
            if img.mode in ("I;16", "I;16B", "I"):
                grey = np.asarray(img, dtype=np.float64) * (255.0 / 65535.0)
                return grey, None
            has_alpha = img.mode in ("LA", "RGBA", "PA") or "transparency" in img.info
            rgba = np.asarray(img.convert("RGBA"), dtype=np.float64)
    except FileNotFoundError:
        raise _fail(source, "image", f"{path}: file not found") from None
    except UnidentifiedImageError:
        raise _fail(source, "image", f"{path}: not an image Pillow can read") from None
    except (OSError, ValueError) as exc:
        raise _fail(source, "image", f"{path}: cannot read the image: {exc}") from None
    grey = rgba[:, :, :3].mean(axis=2)
    transparent = rgba[:, :, 3] == 0.0 if has_alpha else None
    return grey, transparent


def occupancy_from_pixels(
    grey: NDArray[np.float64],
    transparent: NDArray[np.bool_] | None,
    settings: dict[str, float | str],
    *,
    unknown_occupied: bool = True,
) -> NDArray[np.bool_]:
    """Obstacle cells of an image under ``map_server``'s rules (see the module docstring).

    Parameters
    ----------
    grey : ndarray, shape (rows, cols)
        Pixel values, 0-255.
    transparent : ndarray of bool or None
        Fully transparent pixels (``scale`` mode makes them unknown).
    settings : dict
        From :func:`parse_grid_document`.
    unknown_occupied : bool
        Whether unknown cells are obstacles (default True).

    Returns
    -------
    ndarray of bool, shape (rows, cols)
    """
    occ_t, free_t = float(settings["occupied_thresh"]), float(settings["free_thresh"])
    mode = settings["mode"]
    if mode == "raw":
        value = grey
        unknown = (value == 255.0) | ((value <= occ_t * 100.0) & (value >= free_t * 100.0))
        occupied = (value > occ_t * 100.0) & (value != 255.0)
    else:
        p = grey / 255.0 if settings["negate"] == 1.0 else (255.0 - grey) / 255.0
        occupied = p > occ_t
        unknown = ~occupied & (p >= free_t)
        if mode == "scale" and transparent is not None:
            unknown |= transparent
            occupied &= ~transparent
    return np.asarray(occupied | unknown if unknown_occupied else occupied, dtype=np.bool_)


def grid_from_document(
    data: object, source: str, *, unknown_occupied: bool = True
) -> OccupancyGrid:
    """The grid of a parsed ``map_server`` YAML document and its image.

    Parameters
    ----------
    data : object
        The parsed YAML.
    source : str
        The YAML file (the image is found relative to it).
    unknown_occupied : bool
        Whether unknown cells are obstacles (default True).

    Returns
    -------
    OccupancyGrid

    Raises
    ------
    MapError
        A bad setting or an unreadable image; one line naming the key.
    """
    image, settings = parse_grid_document(data, source)
    grey, transparent = _read_image(image, source)
    occupied = occupancy_from_pixels(grey, transparent, settings, unknown_occupied=unknown_occupied)
    origin = (float(settings["x"]), float(settings["y"]), float(settings["yaw"]))
    return OccupancyGrid(
        occupied=occupied, resolution=float(settings["resolution"]), origin=origin, source=source
    )


def grid_rectangles(occupied: NDArray[np.bool_]) -> list[tuple[int, int, int, int]]:
    """Cover the occupied cells exactly with rectangles: ``(row0, row1, col0, col1)``, half-open,
    image rows (row 0 at the top).

    Each row is cut into runs of occupied cells; a run that spans the same columns as a run of
    the row above extends that rectangle down, otherwise it starts a new one.
    """
    rows = occupied.shape[0]
    out: list[tuple[int, int, int, int]] = []
    open_: dict[tuple[int, int], int] = {}  # (col0, col1) -> first row
    for r in range(rows + 1):
        runs: set[tuple[int, int]] = set()
        if r < rows:
            line = np.concatenate(([0], occupied[r].astype(np.int8), [0]))
            d = np.diff(line)
            starts = np.flatnonzero(d == 1)
            ends = np.flatnonzero(d == -1)
            runs = {(int(a), int(b)) for a, b in zip(starts, ends, strict=True)}
        for key in [k for k in open_ if k not in runs]:
            out.append((open_.pop(key), r, key[0], key[1]))
        for key in runs:
            open_.setdefault(key, r)
    return out


def grid_boxes(grid: OccupancyGrid, prefix: str = "grid") -> list[Box]:
    """The occupied cells as 2-D boxes in the world frame (ids ``f"{prefix}-{i}"``).

    Returns
    -------
    list of Box
        One box per rectangle of :func:`grid_rectangles`, rotated by the origin's yaw.
    """
    rows = grid.shape[0]
    res = grid.resolution
    yaw = grid.origin[2]
    rects = grid_rectangles(grid.occupied)
    if not rects:
        return []
    a = np.array(rects, dtype=np.float64)
    # image rows run downward; the grid frame's y runs upward from the bottom row
    y_lo = (rows - a[:, 1]) * res
    y_hi = (rows - a[:, 0]) * res
    x_lo, x_hi = a[:, 2] * res, a[:, 3] * res
    centres = _to_world(np.column_stack([(x_lo + x_hi) / 2, (y_lo + y_hi) / 2]), grid.origin)
    sizes = np.column_stack([x_hi - x_lo, y_hi - y_lo])
    return [
        Box(
            id=f"{prefix}-{i}",
            center=(float(c[0]), float(c[1])),
            size=(float(s[0]), float(s[1])),
            yaw=yaw,
        )
        for i, (c, s) in enumerate(zip(centres, sizes, strict=True))
    ]
