"""Occupancy-grid maps (ROS map_server YAML + PGM/PNG): occupancy rules, exact boxes, distances
that match a distance transform, the bundled office end to end, and bad files refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from navstack.cli import main
from navstack.errors import MapError
from navstack.world.fcl_world import World
from navstack.world.grid import (
    OccupancyGrid,
    grid_boxes,
    grid_rectangles,
    occupancy_from_pixels,
    parse_grid_document,
)
from navstack.world.mapfile import load_grid_map, load_map
from navstack.world.overrides import load_with_overrides
from navstack.world.shapes import Box

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "maps" / "grids" / "office.yaml"


def _write_grid(tmp: Path, img: np.ndarray, name: str = "g.pgm", **keys: object) -> Path:
    Image.fromarray(img).save(tmp / name)
    doc = {"image": name, "resolution": 0.1, "origin": [0.0, 0.0, 0.0], **keys}
    lines = [f"{k}: {v if not isinstance(v, str) else repr(v)}" for k, v in doc.items()]
    path = tmp / "grid.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _settings(**kw: object) -> dict[str, float | str]:
    base: dict[str, object] = {"image": "x.pgm", "resolution": 1.0, "origin": [0, 0, 0], **kw}
    return parse_grid_document(base, "<test>")[1]


def test_trinary_scale_and_raw_follow_map_server() -> None:
    grey = np.array([[0.0, 100.0, 205.0, 254.0]])
    tri = occupancy_from_pixels(grey, None, _settings(), unknown_occupied=False)
    assert tri.tolist() == [[True, False, False, False]]  # p = 1, 0.61 (unknown), 0.2, 0
    tri_u = occupancy_from_pixels(grey, None, _settings())
    assert tri_u.tolist() == [[True, True, False, False]]  # p 0.61: unknown -> obstacle
    saver = occupancy_from_pixels(grey, None, _settings(free_thresh=0.196))
    assert saver.tolist() == [[True, True, True, False]]  # map_saver's 205 is unknown
    neg = occupancy_from_pixels(grey, None, _settings(negate=1), unknown_occupied=False)
    assert neg.tolist() == [[False, False, True, True]]
    alpha = np.array([[False, False, False, True]])
    scale = occupancy_from_pixels(grey, alpha, _settings(mode="scale"))
    assert scale.tolist() == [[True, True, False, True]]  # transparent: unknown
    raw = occupancy_from_pixels(
        np.array([[0.0, 30.0, 90.0, 255.0]]), None, _settings(mode="raw"), unknown_occupied=False
    )
    assert raw.tolist() == [[False, False, True, False]]


def test_rectangles_cover_the_occupied_cells_exactly() -> None:
    rng = np.random.default_rng(3)
    for _ in range(30):
        occ = rng.uniform(size=(rng.integers(1, 40), rng.integers(1, 40))) < rng.uniform(0.1, 0.9)
        cover = np.zeros(occ.shape, dtype=int)
        for r0, r1, c0, c1 in grid_rectangles(occ):
            cover[r0:r1, c0:c1] += 1
        assert (cover <= 1).all()  # disjoint
        assert ((cover == 1) == occ).all()  # exact


def test_fcl_distances_match_a_distance_transform_within_one_cell() -> None:
    """From free cell centres, the distance to the FCL boxes equals the grid's Euclidean
    distance transform (centre to centre) to within one cell."""
    rng = np.random.default_rng(7)
    occ = np.zeros((60, 80), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    for _ in range(25):
        r, c = rng.integers(2, 56), rng.integers(2, 76)
        occ[r : r + rng.integers(1, 6), c : c + rng.integers(1, 6)] = True
    res = 0.05
    grid = OccupancyGrid(occupied=occ, resolution=res, origin=(-1.0, 2.0, 0.3))
    from navstack.world.spec import MapSpec

    boxes = grid_boxes(grid)
    (x0, y0), (x1, y1) = grid.bounds()
    spec = MapSpec(
        name="g",
        dim=2,
        bounds_low=(x0, y0),
        bounds_high=(x1, y1),
        robot_radius=0.01,
        start=(0.0, 0.0),
        start_heading=0.0,
        goal=(0.0, 0.0),
        obstacles=tuple(boxes),
    )
    world = World.from_map(spec)
    edt = ndimage.distance_transform_edt(~occ) * res
    free = np.argwhere(~occ)
    c, s = np.cos(0.3), np.sin(0.3)
    worst = 0.0
    for r, col in free[rng.choice(len(free), 400, replace=False)]:
        lx, ly = (col + 0.5) * res, (occ.shape[0] - r - 0.5) * res
        p = (-1.0 + c * lx - s * ly, 2.0 + s * lx + c * ly)
        got = world.clearance(p)
        assert got is not None
        worst = max(worst, abs(got.distance - edt[r, col]))
        assert edt[r, col] - res <= got.distance <= edt[r, col]
    assert worst <= res


def test_the_bundled_office_grid_runs_end_to_end(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "office"
    code = main(
        [
            "run",
            str(OFFICE),
            "--start",
            "1.5,4.5",
            "--goal",
            "18,10",
            "--time-budget",
            "1",
            "--out",
            str(out),
            "--no-figures",
        ]
    )
    text = capsys.readouterr().out
    assert code == 0, text
    assert "reached_goal" in text
    spec = load_with_overrides(OFFICE, start="1.5,4.5", goal="18,10")
    assert spec.robot_radius == 0.25
    assert spec.bounds_low == (0.0, 0.0) and spec.bounds_high == (20.0, 15.0)
    assert len(spec.obstacles) > 10


def test_a_navstack_map_includes_the_grid_as_its_static_layer() -> None:
    spec = load_map(ROOT / "maps" / "office.yaml")
    grid = load_grid_map(OFFICE, start=(1.5, 4.5), goal=(18.0, 10.0))
    assert [o.id for o in spec.obstacles] == [o.id for o in grid.obstacles]
    assert {o.id for o in spec.unplanned} == {"chair", "parcel"}


def test_a_png_with_alpha_in_scale_mode(tmp_path: Path) -> None:
    rgba = np.zeros((10, 12, 4), dtype=np.uint8)
    rgba[..., :3] = 254
    rgba[..., 3] = 255
    rgba[4:6, 3:9, :3] = 0  # a wall
    rgba[0, :, 3] = 0  # an unseen strip
    path = _write_grid(tmp_path, rgba, "g.png", mode="scale")
    spec = load_with_overrides(path, start="0.3,0.2", goal="1.0,0.2", radius=0.05)
    area = sum(o.size[0] * o.size[1] for o in spec.obstacles if isinstance(o, Box))
    assert len(spec.obstacles) == 2
    assert area == pytest.approx((2 * 6 + 12) * 0.1 * 0.1)  # the wall and the unseen strip


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        ({"mode": "trinery"}, r"mode: expected one of trinary, scale, raw, got 'trinery'"),
        ({"resolution": 0}, r"resolution: must be > 0"),
        ({"occupied_thresh": 0.2}, r"free_thresh: need 0 <= free_thresh < occupied_thresh"),
        ({"negate": 2}, r"negate: expected 0 or 1"),
        ({"origin": [0, 0]}, r"origin: expected \[x, y, yaw\]"),
        ({"colour": 1}, r"colour: unknown key"),
        ({"image": "missing.pgm"}, r"image: .*missing.pgm: file not found"),
    ],
)
def test_bad_grid_files_are_refused_in_one_line(
    tmp_path: Path, keys: dict[str, object], message: str
) -> None:
    img = np.full((5, 5), 254, dtype=np.uint8)
    path = _write_grid(tmp_path, img, **{k: v for k, v in keys.items() if k != "image"})
    if "image" in keys:
        path.write_text(path.read_text().replace("'g.pgm'", repr(keys["image"])))
    with pytest.raises(MapError, match=message) as err:
        load_with_overrides(path, start="0.2,0.2", goal="0.3,0.3", radius=0.05)
    assert "\n" not in str(err.value)


def test_a_grid_needs_a_start_and_goal_and_not_an_image_is_refused(tmp_path: Path) -> None:
    with pytest.raises(MapError, match=r"has no start or goal: give --start x,y and --goal x,y"):
        load_with_overrides(OFFICE)
    with pytest.raises(MapError, match=r"has no start or goal"):
        load_map(OFFICE)
    (tmp_path / "g.pgm").write_text("not an image")
    (tmp_path / "grid.yaml").write_text("image: g.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")
    with pytest.raises(MapError, match=r"not an image Pillow can read"):
        load_with_overrides(tmp_path / "grid.yaml", start="0,0", goal="1,1")
    with pytest.raises(MapError, match=r"--start 1.5,4.5,0,1: a 2-D map takes"):
        load_with_overrides(OFFICE, start="1.5,4.5,0,1", goal="18,10")
    with pytest.raises(MapError, match=r"^--goal 0.6,0.6: .*inside"):
        load_with_overrides(OFFICE, start="1.5,4.5", goal="0.6,0.6")
