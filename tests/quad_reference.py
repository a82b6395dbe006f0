"""Reference runs of the quad-rotor shared controller, recorded before its tick was compiled.

:data:`CASES` names a set of seeded quad runs (the thesis scenarios on both plants, the slide
on and off, the literal switch, the thesis's avoidance law, a moving target, fields of
spheres between walls with the map's bounds). :func:`digest` reduces a run to its status, its
tick count, its metrics and one SHA-256 per recorded column (the column's float64 bytes), so
``tests/data/quad_reference.json`` can hold what the interpreted controller produced and the
compiled one can be compared with it bit for bit
(``tests/robots/quad/test_quad_reference.py``). Run this module as a script to (re)write that
file from the code it is run with.

The ``clearance`` column (and the minimum clearance metrics) was re-recorded when the loop's
recorded clearance became the compiled distance of the nearest piece
(``World.clearance_distance``) instead of FCL's value: every other column, status and tick
count stayed the same bit for bit; the clearances moved at 8,678 of the 22,806 ticks, by at
most 1.8e-15 m.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from navstack.robots.quad.laws import QuadAvoidanceConfig
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QuadRunSpec, run_quad, scenario
from navstack.robots.quad.shared import QuadSwitchConfig
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "data" / "quad_reference.json"


def _scenario(name: str, **over: Any) -> Callable[[], QuadResult]:
    def run() -> QuadResult:
        spec, spec_run = scenario(name, **over)
        return run_quad(spec, spec_run)

    return run


def _field(name: str, seed: int, slide: bool, kind: str = "shared") -> Callable[[], QuadResult]:
    def run() -> QuadResult:
        spec = load_map(ROOT / "tests" / "regressions" / f"{name}.yaml")
        spec_run = QuadRunSpec(
            preset="qdrone",
            seed=seed,
            duration=40.0,
            avoidance=QuadAvoidanceConfig(kind=kind, slide=slide),  # type: ignore[arg-type]
        )
        return run_quad(spec, spec_run)

    return run


NO_SLIDE = QuadAvoidanceConfig(slide=False)
THESIS = QuadAvoidanceConfig(kind="thesis")

CASES: dict[str, Callable[[], QuadResult]] = {
    "fig6_1": _scenario("fig6_1"),
    "fig6_1_seed3": _scenario("fig6_1", seed=3),
    "fig6_1_literal": _scenario("fig6_1", switch=QuadSwitchConfig(kind="literal")),
    "fig6_3_seed1": _scenario("fig6_3", seed=1),
    "fig6_3_no_slide": _scenario("fig6_3", seed=1, avoidance=NO_SLIDE),
    "fig6_3_thesis": _scenario("fig6_3", avoidance=THESIS),
    "fig6_7_translational": _scenario("fig6_7", plant="translational"),
    "fig6_7_rigid": _scenario("fig6_7"),
    "fig6_6_rigid": _scenario("fig6_6", duration=12.0),
    "fig6_6_translational": _scenario("fig6_6", plant="translational", duration=12.0),
    "field_406_slide": _field("quad_field_406", 994650892, slide=True),
    "field_406_no_slide": _field("quad_field_406", 994650892, slide=False),
    "field_826_slide": _field("quad_field_826", 3386468312, slide=True),
    "field_826_thesis": _field("quad_field_826", 3386468312, slide=False, kind="thesis"),
}
"""Reference runs by name."""


def digest(res: QuadResult) -> dict[str, Any]:
    """A run's status, ticks, metrics and one SHA-256 per column (module docstring)."""
    cols = {}
    for name, col in res.to_columns().items():
        arr = np.ascontiguousarray(np.asarray(col, dtype=np.float64))
        cols[name] = hashlib.sha256(arr.tobytes()).hexdigest()
    metrics = {
        k: float(v) if isinstance(v, (int, float, np.floating)) else str(v)
        for k, v in dataclasses.asdict(res.metrics()).items()
    }
    return {
        "status": str(res.status.value),
        "ticks": int(res.ticks),
        "metrics": metrics,
        "columns": cols,
    }


def record(names: list[str], out: Path | None = None) -> dict[str, Any]:
    """Run the named cases and return their digests (and the columns, as ``.npz`` files in
    ``out`` when given)."""
    data: dict[str, Any] = {}
    for name in names:
        t0 = time.process_time()
        res = CASES[name]()
        cpu = time.process_time() - t0
        data[name] = digest(res)
        print(f"{name}: {data[name]['status']}, {res.ticks} ticks, {cpu:.1f} CPU-s", flush=True)
        if out is not None:
            np.savez(out / f"{name}.npz", **res.to_columns())
    return data


if __name__ == "__main__":
    npz = Path(sys.argv[1]) if len(sys.argv) > 1 else None
    result = record(list(CASES), npz)
    REFERENCE.parent.mkdir(parents=True, exist_ok=True)
    REFERENCE.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
