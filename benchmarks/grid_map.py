"""Occupancy grids at SLAM scale: load and plan times for a 2,000 x 2,000-cell grid.

Builds a 100 m x 100 m floor at 5 cm per cell (2,000 x 2,000 cells) by tiling the bundled
office plan (``maps/grids/office.pgm``) 5 x 6 with 1 m openings cut through the tiles' shared
walls, writes it as a ``map_server`` PGM + YAML in a temporary folder, and times, in CPU
seconds, in one run:

- decoding the image and turning occupied and unknown cells into boxes;
- validating the map and building the FCL world (:func:`~navstack.world.mapfile.load_grid_map`
  does both);
- planning with the ``rrt`` preset from a room of the first tile to another room of it, and to
  a room of the next tile
  (:func:`~navstack.mission.plan_map`).

Target (issue 18): report what is measured; none is set.

Usage::

    python benchmarks/grid_map.py [--seed 0]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

from navstack.mission import plan_map
from navstack.planning import load_preset
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_grid_map

ROOT = Path(__file__).resolve().parents[1]
CELLS = 2000
RES = 0.05
GOALS = ((16.0, 4.5), (36.0, 4.5))
"""From the start (1.5, 4.5): a room of the same tile (two doors away), and one in the next
tile (four doors and an opening away)."""


def big_floor() -> np.ndarray:
    """The tiled floor, shape (2000, 2000), uint8 (254 free, 0 occupied, 205 unknown)."""
    tile = np.asarray(Image.open(ROOT / "maps" / "grids" / "office.pgm"))
    rows, cols = tile.shape
    big = np.tile(tile, (CELLS // rows + 1, CELLS // cols + 1))[:CELLS, :CELLS].copy()
    gap = round(1.0 / RES)
    for k in range(1, CELLS // cols + 1):  # openings through the walls between tiles
        x = k * cols
        for r0 in range(0, CELLS, rows):
            big[r0 + 100 : r0 + 100 + gap, max(x - 20, 0) : x + 20] = 254
    for k in range(1, CELLS // rows + 1):
        y = k * rows
        for c0 in range(0, CELLS, cols):
            big[max(y - 20, 0) : y + 20, c0 + 80 : c0 + 80 + gap] = 254
    return big


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--seed", type=int, default=0, help="planner seed")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        Image.fromarray(big_floor()).save(Path(tmp) / "floor.pgm")
        yaml = Path(tmp) / "floor.yaml"
        yaml.write_text(
            "image: floor.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
        )
        t0 = time.process_time()
        spec = load_grid_map(yaml, start=(1.5, 4.5), goal=GOALS[0])
        t_load = time.process_time() - t0
        t0 = time.process_time()
        World.from_map(spec)
        t_world = time.process_time() - t0
        print(f"grid {CELLS} x {CELLS} cells at {RES} m: {len(spec.obstacles)} boxes")
        print(f"  load (decode, cells -> boxes, validate): {t_load:.2f} CPU-s")
        print(f"  FCL world: {t_world:.2f} CPU-s")
        for goal in GOALS:
            query = load_grid_map(yaml, start=(1.5, 4.5), goal=goal)
            t0 = time.process_time()
            res = plan_map(query, load_preset("rrt"), seed=args.seed)
            t_plan = time.process_time() - t0
            print(
                f"  plan to {goal} (rrt, seed {args.seed}): {res.status.value}, {t_plan:.2f} "
                f"CPU-s, margin {res.margin:g} m, path {res.length:.1f} m"
            )
    print("target: none set (issue 18 asks for the figures); reported above")


if __name__ == "__main__":
    main()
