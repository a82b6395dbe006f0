"""Fuzzed loaders: anything but a valid file ends in the loader's one-line error.

Four loaders (maps, planner presets, experiment specs, key scripts) are fed raw bytes and
near-valid documents: the repository's own files with keys dropped, values swapped for other
types, NaN, infinities, huge, negative and zero numbers, deep nesting, unicode, duplicated
items (ids), degenerate polygons, zero-size boxes, far-away obstacles and radii larger than
the map. The property: a :class:`~navstack.errors.NavstackError` with a message on one line,
or a valid result. Valid maps go further, into FCL (world, clearance, sensing), OMPL (a
short plan) and a short closed-loop run, in a worker process so that a crash in C++ is
reported with its input instead of killing pytest.

CI runs a deterministic handful; ``NAVSTACK_HYPOTHESIS_EXAMPLES`` sets the number of
examples per test (see ``tests/robots/unicycle/test_safety_properties.py``).
"""

from __future__ import annotations

import copy
import json
import math
import os
import re
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from navstack.errors import NavstackError
from navstack.planning.presets import load_preset, parse_preset
from navstack.reproduce.spec import load_experiment, parse_experiment
from navstack.teleop.keys import load_key_script, parse_key_script
from navstack.world.mapfile import load_map, parse_map

pytestmark = pytest.mark.slow  # a long sweep: run with -m slow (pyproject's markers)

ROOT = Path(__file__).resolve().parents[2]
_ENV = os.environ.get("NAVSTACK_HYPOTHESIS_EXAMPLES")
EXAMPLES = int(_ENV) if _ENV else 150

FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=_ENV is None,
    database=None,
    suppress_health_check=list(HealthCheck),
)

MAP_FILES = [
    *sorted((ROOT / "maps").glob("*.yaml")),
    ROOT / "tests" / "data" / "maps" / "shapes_2d.yaml",
    ROOT / "tests" / "data" / "maps" / "three_d.yaml",
]
PRESET_FILES = sorted((ROOT / "planners").glob("*.yaml"))
SPEC_FILES = sorted((ROOT / "experiments").glob("*.yaml"))
KEY_FILES = sorted((ROOT / "experiments").glob("*.keys"))


def _load(path: Path) -> Any:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def one_line_error(err: BaseException) -> None:
    """Fail unless ``err`` is a NavstackError whose message is one line."""
    assert isinstance(err, NavstackError), f"{type(err).__name__}: {err}"
    text = str(err)
    assert text and "\n" not in text and "\r" not in text, repr(text)


# ---------------------------------------------------------------------------------------------
# Mutations of valid documents
# ---------------------------------------------------------------------------------------------

_BAD_NUMBERS = [
    math.nan,
    math.inf,
    -math.inf,
    0,
    0.0,
    -1,
    -1e-12,
    1e-300,
    1e300,
    -1e300,
    1e15,
    10**400,
    -(10**30),
    2**63,
]

_leaf = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from(_BAD_NUMBERS),
    st.integers(),
    st.floats(),
    st.text(max_size=12),
    st.sampled_from(["circle", "box", "polygon", "sphere", "rrt", "unicycle", "end", "ÿ\u2028é"]),
)
junk = st.recursive(
    _leaf,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, (*prefix, i))


def _get(doc: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        doc = doc[p]
    return doc


def _nest(depth: int) -> Any:
    value: Any = 1.0
    for _ in range(depth):
        value = [value]
    return value


@st.composite
def mutated(draw: st.DrawFn, docs: list[Any]) -> Any:
    """One of ``docs`` with one to three random edits."""
    doc = copy.deepcopy(draw(st.sampled_from(docs)))
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(doc))
        path = draw(st.sampled_from(paths))
        op = draw(
            st.sampled_from(["drop", "junk", "number", "scale", "wrap", "dup", "nest", "str"])
        )
        if not path:
            if op == "junk":
                doc = draw(junk)
            continue
        parent, key = _get(doc, path[:-1]), path[-1]
        value = parent[key]
        if op == "drop":
            del parent[key]
        elif op == "junk":
            parent[key] = draw(junk)
        elif op == "number":
            parent[key] = draw(st.sampled_from(_BAD_NUMBERS))
        elif op == "scale" and isinstance(value, int | float) and not isinstance(value, bool):
            parent[key] = value * draw(st.sampled_from([0, -1, 1e-9, 1e6, 1e12, 1e300]))
        elif op == "wrap":
            parent[key] = [value]
        elif op == "dup" and isinstance(parent, list):
            parent.insert(int(key), copy.deepcopy(value))
        elif op == "nest":
            parent[key] = _nest(draw(st.integers(2, 300)))
        elif op == "str":
            parent[key] = str(value)
    return doc


# ---------------------------------------------------------------------------------------------
# Maps
# ---------------------------------------------------------------------------------------------

_SPECIAL_OBSTACLES: list[dict[str, Any]] = [
    {"type": "polygon", "vertices": [[1, 1], [2, 2], [3, 3]]},  # collinear
    {"type": "polygon", "vertices": [[1, 1], [2, 1], [2, 1 + 1e-12]]},  # sliver
    {"type": "polygon", "vertices": [[1, 1], [1e-9 + 1, 1], [1, 1 + 1e-9]]},  # tiny
    {"type": "polygon", "vertices": [[0, 0], [2, 2], [2, 0], [0, 2]]},  # bow tie
    {"type": "polygon", "vertices": [[1, 1], [1, 1], [2, 1], [2, 2]]},  # repeated vertex
    {"type": "polygon", "vertices": [[0, 0], [1e300, 0], [0, 1e300]]},  # overflowing area
    {"type": "polygon", "vertices": [[0, 0], [1e-300, 0], [0, 1e-300]]},  # underflowing area
    {"type": "box", "center": [3, 3], "size": [0, 1]},
    {"type": "box", "center": [3, 3], "size": [1e-300, 1e-300]},
    {"type": "box", "center": [3, 3], "size": [1e300, 1e300]},
    {"type": "box", "center": [1e15, 1e15], "size": [1, 1]},
    {"type": "box", "center": [1e300, -1e300], "size": [1, 1], "yaw_deg": 1e300},
    {"type": "circle", "center": [1e12, 0], "radius": 1},
    {"type": "circle", "center": [3, 3], "radius": 1e-300},
    {"type": "circle", "center": [3, 3], "radius": 1e300},
    {"type": "circle", "center": [-1e300, 3], "radius": 1e300},
    {"type": "sphere", "center": [3, 3, 3], "radius": 1e300},
]


_SPECIAL_MOTIONS: list[Any] = [
    {"velocity": [1e6, -1e6]},
    {"velocity": [0.0, 0.0]},
    {"velocity": [1e-300, 1]},
    {"velocity": [0.5]},
    {"velocity": [1, 2, 3, 4]},
    {"velocity": [math.nan, 0]},
    {"waypoints": [[0, "C"], [1, 5, 5]]},
    {"waypoints": [[0, "C"], [0, 5, 5]]},  # time repeats
    {"waypoints": [[0, "C"], [2, 5, 5], [1, 6, 6]]},  # time goes back
    {"waypoints": [[1, "C"], [2, 5, 5]]},  # first time not 0
    {"waypoints": [[0, 9, 9], [2, 5, 5]]},  # first point not the centre
    {"waypoints": [[0, "C"]]},
    {"waypoints": []},
    {"waypoints": [[]]},
    {"waypoints": [[0, "C"], [1e6, 1e6, -1e6]]},
    {"waypoints": [[0, "C"], [1e-300, 1e6, 1e6]]},
    {"waypoints": [[0, "C"], [1, 5, 5, 5, 5]]},
    {"waypoints": [[0, "C"]] + [[i + 1, 1.0, 1.0] for i in range(10_001)]},  # too many
    {"velocity": [1, 1], "waypoints": [[0, "C"], [1, 2, 2]]},
    {"speed": 1},
    [1, 2],
    None,
]


def _moving_obstacle(doc: Any, motion: Any, planned: bool) -> dict[str, Any]:
    """A circle (sphere in 3-D) near the bounds' corner with ``motion`` ("C": its centre)."""
    dim = doc.get("dimension", 2) if isinstance(doc, dict) else 2
    dim = dim if dim in (2, 3) else 2
    low = doc.get("bounds", {}).get("low", [0.0] * dim) if isinstance(doc, dict) else [0] * dim
    centre = [float(x) + 0.3 for x in low] if isinstance(low, list) else [0.0] * dim
    centre = [*centre, 0.0, 0.0, 0.0][:dim]
    motion = copy.deepcopy(motion)
    if isinstance(motion, dict) and isinstance(motion.get("waypoints"), list):
        for row in motion["waypoints"]:
            if len(row) >= 2 and row[1] == "C":
                row[1:2] = centre
            elif dim == 3 and len(row) == 3:
                row.append(0.5)
    elif isinstance(motion, dict) and motion.get("velocity") and len(motion["velocity"]) == 2:
        motion["velocity"] = motion["velocity"] + [0.0] * (dim - 2)
    kind = "sphere" if dim == 3 else "circle"
    ob = {"id": "mover", "type": kind, "center": centre, "radius": 0.05, "motion": motion}
    ob["id"] = "mover-planned" if planned else "mover"
    return ob


MAP_DOCS = [_load(p) for p in MAP_FILES]
"""The parsed :data:`MAP_FILES`, read once (every example deep-copies the one it edits)."""


@st.composite
def map_documents(draw: st.DrawFn) -> Any:
    """Near-valid map documents: mutated files, special obstacles, absurd radii and bounds,
    special motions on unplanned (and planned) obstacles."""
    docs = MAP_DOCS
    choice = draw(st.integers(0, 4))
    if choice == 4:
        doc = copy.deepcopy(draw(st.sampled_from(docs)))
        planned = draw(st.integers(0, 5)) == 0
        ob = _moving_obstacle(doc, draw(st.sampled_from(_SPECIAL_MOTIONS)), planned)
        doc.setdefault("obstacles" if planned else "unplanned", []).append(ob)
        return doc
    if choice == 0:
        return draw(mutated(docs))
    doc = copy.deepcopy(draw(st.sampled_from(docs)))
    if choice == 1:
        extra = copy.deepcopy(draw(st.sampled_from(_SPECIAL_OBSTACLES)))
        doc.setdefault("obstacles", []).append(extra)
        if draw(st.booleans()):
            doc["obstacles"] = [*doc["obstacles"], *doc["obstacles"]]  # duplicate ids
    elif choice == 2:
        doc["robot_radius"] = draw(st.sampled_from([1e3, 1e9, 1e300, 50.0, 1e-300]))
    else:
        dim = doc["dimension"]
        lo = draw(st.sampled_from([-1e300, -1e15, 0.0, -1e-300]))
        hi = draw(st.sampled_from([1e300, 1e15, 0.0, 1e-300, 1.0]))
        doc["bounds"] = {"low": [lo] * dim, "high": [hi] * dim}
    return doc


_WORKER = r"""
import json, sys
from navstack.errors import NavstackError
from navstack.mission import plan_map
from navstack.planning import PlannerConfig
from navstack.robots.unicycle.scenario import RunSpec, run_unicycle
from navstack.sensors import RangeSensor
from navstack.sim.loop import SimConfig
from navstack.world import World
from navstack.world.mapfile import parse_map

cfg = PlannerConfig(time_budget=0.05)
run = RunSpec(sim=SimConfig(duration=0.1))
def run_preset(doc):
    from dataclasses import replace
    from navstack.planning.presets import parse_preset
    from navstack.world.mapfile import load_map
    config = parse_preset(doc)
    config = replace(config, time_budget=min(config.time_budget, 0.05), iterations=None)
    plan_map(load_map("maps/fig3_1.yaml"), config)


for line in sys.stdin:
    doc = json.loads(line)
    try:
        if isinstance(doc, dict) and "__preset__" in doc:
            run_preset(doc["__preset__"])
            print("ok", flush=True)
            continue
        spec = parse_map(doc)
        world = World.from_map(spec, include_unplanned=True)
        world.clearance(spec.start)
        world.within(spec.goal, 3.0)
        world.segment_valid(spec.start, spec.goal, spec.robot_radius)
        RangeSensor().sense(world, spec.start)
        for t in (1.0, 1e3, 1e6, 1e12):  # moving obstacles far away, then stopped
            world.set_time(t)
            world.clearance(spec.start)
            RangeSensor().sense(world, spec.start)
        world.set_time(0.0)
        plan_map(spec, cfg)
        if spec.dim == 2:
            run_unicycle(spec, run)
        out = "ok"
    except NavstackError as err:
        out = "error" if "\n" not in str(err) else "multiline " + repr(str(err))
    except Exception as err:
        out = "exception " + type(err).__name__ + ": " + str(err)[:200]
    print(out, flush=True)
"""


class _Worker:
    """A process that builds worlds, plans and runs for the maps sent to it."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen[str] | None = None

    def _start(self) -> subprocess.Popen[str]:
        if self.proc is None or self.proc.poll() is not None:
            self.proc = subprocess.Popen(
                [sys.executable, "-c", _WORKER],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
                cwd=ROOT,
            )
        return self.proc

    def check(self, doc: Any) -> str:
        proc = self._start()
        assert proc.stdin is not None and proc.stdout is not None
        proc.stdin.write(json.dumps(doc, allow_nan=True) + "\n")
        proc.stdin.flush()
        line = proc.stdout.readline()
        if not line:
            code = proc.wait()
            self.proc = None
            return f"crash (exit code {code})"
        return line.strip()

    def close(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            self.proc.wait(timeout=30)


@pytest.fixture(scope="module")
def worker() -> Iterator[_Worker]:
    w = _Worker()
    yield w
    w.close()


_DUMPER: Any = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
"""LibYAML's safe dumper where PyYAML has it: the same documents as ``yaml.safe_dump`` for
the maps here, written about ten times faster (a map with 10,002 waypoints: 0.7 s in Python)."""


def _check_map_doc(doc: Any, tmp: Path) -> bool:
    """parse_map and load_map on ``doc``; True when it is a valid map."""
    try:
        parse_map(doc)
        valid = True
    except Exception as err:  # the property: only the one-line error
        one_line_error(err)
        valid = False
    try:
        text = yaml.dump(doc, Dumper=_DUMPER, allow_unicode=True)
    except (yaml.YAMLError, RecursionError):
        return valid
    path = tmp / "map.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        load_map(path)
        assert valid, "load_map accepted what parse_map rejected"
    except Exception as err:
        one_line_error(err)
    return valid


def test_map_loader_special_motions(worker: _Worker, tmp_path: Path) -> None:
    """Every special motion on a 2-D and a 3-D map: a one-line error or a valid map that
    builds, moves and plans; on a planned obstacle always an error."""
    docs = [_load(ROOT / "maps" / "moving_field.yaml"), _load(ROOT / "maps" / "quad_moving.yaml")]
    valid_count = 0
    for base in docs:
        for motion in _SPECIAL_MOTIONS:
            for planned in (False, True):
                doc = copy.deepcopy(base)
                ob = _moving_obstacle(doc, motion, planned)
                doc["obstacles" if planned else "unplanned"].append(ob)
                valid = _check_map_doc(doc, tmp_path)
                assert not (planned and valid), f"a planned obstacle moved: {motion!r}"
                if valid:
                    valid_count += 1
                    outcome = worker.check(json.loads(json.dumps(doc, default=str)))
                    assert outcome in ("ok", "error"), f"{outcome} for {motion!r}"
    assert valid_count >= 6  # the valid ones: zero and tiny velocities, good waypoints


@FUZZ
@given(doc=map_documents())
def test_map_loader_near_valid(doc: Any, worker: _Worker) -> None:
    with tempfile.TemporaryDirectory() as d:
        valid = _check_map_doc(doc, Path(d))
    if valid:
        json_doc = json.loads(json.dumps(doc, default=str))
        outcome = worker.check(json_doc)
        assert outcome in ("ok", "error"), f"{outcome} for {json_doc!r}"


_YAMLISH = st.sampled_from(
    [
        b"",
        b"\xef\xbb\xbf",
        b"---\n",
        b"...",
        b"- ",
        b": ",
        b"{",
        b"[",
        b"&a ",
        b"*a",
        b"!!",
        b"\t",
        b"\x00",
        b"\xff",
        b"#",
        b"'",
        b'"',
        b"\n",
        b"dimension: 2\n",
        b"obstacles:\n",
        b"- {type: ",
    ]
)


@st.composite
def raw_bytes(draw: st.DrawFn, seeds: list[Path]) -> bytes:
    """Random bytes, YAML punctuation, or a valid file with a slice replaced."""
    kind = draw(st.integers(0, 2))
    if kind == 0:
        return draw(st.binary(max_size=200))
    if kind == 1:
        return b"".join(draw(st.lists(_YAMLISH | st.binary(max_size=4), max_size=30)))
    data = draw(st.sampled_from(seeds)).read_bytes()
    i = draw(st.integers(0, len(data)))
    j = draw(st.integers(i, min(len(data), i + 20)))
    return data[:i] + draw(st.binary(max_size=8) | _YAMLISH) + data[j:]


@FUZZ
@given(data=raw_bytes(MAP_FILES))
def test_map_loader_raw_bytes(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "map.yaml"
        path.write_bytes(data)
        try:
            load_map(path)
        except Exception as err:
            one_line_error(err)


def test_map_loader_deep_nesting_and_bombs(tmp_path: Path) -> None:
    texts = [
        "[" * 100_000 + "]" * 100_000,
        "{a: " * 5_000 + "1" + "}" * 5_000,
        "a: &a [1, 1, 1, 1]\nb: &b [*a, *a, *a, *a]\nc: &c [*b, *b, *b, *b]\nobstacles: [*c, *c]\n",
        "dimension: 2\nrobot_radius: " + "9" * 5000 + "\n",
        "!!python/object/apply:os.system ['true']\n",
    ]
    for text in texts:
        path = tmp_path / "bomb.yaml"
        path.write_text(text)
        with pytest.raises(NavstackError) as info:
            load_map(path)
        one_line_error(info.value)


# ---------------------------------------------------------------------------------------------
# Planner presets, experiment specs, key scripts
# ---------------------------------------------------------------------------------------------


@FUZZ
@given(doc=mutated([_load(p) for p in PRESET_FILES]))
def test_preset_loader_near_valid(doc: Any, worker: _Worker) -> None:
    try:
        parse_preset(doc)
    except Exception as err:
        one_line_error(err)
    else:  # a valid preset goes on into OMPL (a short plan, in the worker process)
        outcome = worker.check({"__preset__": json.loads(json.dumps(doc, default=str))})
        assert outcome in ("ok", "error"), f"{outcome} for {doc!r}"
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "p.yaml"
        try:
            path.write_text(yaml.safe_dump(doc, allow_unicode=True), encoding="utf-8")
        except (yaml.YAMLError, RecursionError):
            return
        try:
            load_preset(str(path))
        except Exception as err:
            one_line_error(err)


@FUZZ
@given(data=raw_bytes(PRESET_FILES))
def test_preset_loader_raw_bytes(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "p.yaml"
        path.write_bytes(data)
        try:
            load_preset(str(path))
        except Exception as err:
            one_line_error(err)


def _spec_docs() -> list[Any]:
    return [_load(p) for p in SPEC_FILES]


@FUZZ
@given(doc=mutated(_spec_docs()))
def test_experiment_loader_near_valid(doc: Any) -> None:
    source = SPEC_FILES[0]  # map paths resolve against the real experiments folder
    try:
        parse_experiment(doc, source)
    except Exception as err:
        one_line_error(err)


@FUZZ
@given(data=raw_bytes(SPEC_FILES))
def test_experiment_loader_raw_bytes(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "e.yaml"
        path.write_bytes(data)
        try:
            load_experiment(path)
        except Exception as err:
            one_line_error(err)


def test_experiment_loader_odd_map_paths() -> None:
    source = SPEC_FILES[0]
    base = _load(source)
    for bad in ["a\x00b", "x" * 5000, "/" * 3, ".", "", {"a": 1}, ["x"]]:
        doc = {**base, "map": bad}
        with pytest.raises(NavstackError) as info:
            parse_experiment(doc, source)
        one_line_error(info.value)
    for kind in [["unicycle"], {"a": 1}, None, 3]:
        with pytest.raises(NavstackError) as info:
            parse_experiment({**base, "kind": kind}, source)
        one_line_error(info.value)


_KEY_TOKENS = st.sampled_from(
    [
        "0",
        "0.5",
        "1e3",
        "-1",
        "nan",
        "inf",
        "1e999",
        "1_0",
        "0x10",
        "up",
        "down",
        "left",
        "right",
        "end",
        "END",
        "Up",
        "jump",
        "#",
        " ",
        "\t",
        "\n",
        "\r\n",
        "\x0b",
        "\x1c",
        "\u2028",
        "\x85",
        "\x00",
        "é",
        "9" * 400,
    ]
)


@st.composite
def key_texts(draw: st.DrawFn) -> str:
    if draw(st.booleans()):
        return draw(st.text(max_size=80))
    base = draw(st.sampled_from(KEY_FILES)).read_text(encoding="utf-8")
    tokens = draw(st.lists(_KEY_TOKENS, max_size=12))
    i = draw(st.integers(0, len(base)))
    return base[:i] + "".join(tokens) + base[i + draw(st.integers(0, 10)) :]


@FUZZ
@given(text=key_texts())
def test_key_script_loader(text: str) -> None:
    try:
        parse_key_script(text)
    except Exception as err:
        one_line_error(err)
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "k.keys"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        try:
            load_key_script(path)
        except Exception as err:
            one_line_error(err)


@FUZZ
@given(data=st.binary(max_size=200))
def test_key_script_raw_bytes(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "k.keys"
        path.write_bytes(data)
        try:
            load_key_script(path)
        except Exception as err:
            one_line_error(err)


# ---------------------------------------------------------------------------------------------
# Monte Carlo specs
# ---------------------------------------------------------------------------------------------

MC_DIR = ROOT / "experiments" / "montecarlo"
MC_SPEC_FILES = sorted(MC_DIR.glob("*.yaml"))


def _check_valid_mc_spec(spec: Any, tmp: Path) -> None:
    """A spec the loader accepted goes on into seeding and the results store (where a master
    seed of 2**70 used to raise OverflowError after the first trial)."""
    from navstack.experiments.runner import make_tasks
    from navstack.experiments.seeding import trial_seeds
    from navstack.experiments.store import ResultStore

    assert 1 <= spec.total <= 1_000_000
    for index in (0, spec.total - 1):
        seeds = trial_seeds(spec.master_seed, index)
        assert all(0 <= s < 2**32 for s in (seeds.sample, seeds.sim, seeds.planner))
    assert len(make_tasks(spec, list(range(min(spec.total, 3))))) >= 1
    with ResultStore(tmp / "r.sqlite", lock=True) as store:
        store.register_spec(
            spec_hash=spec.spec_hash,
            name=spec.name,
            kind=spec.kind,
            source=spec.source,
            document=dict(spec.document),
            total=spec.total,
        )
        row = {
            "spec_hash": spec.spec_hash,
            "spec_name": spec.name,
            "trial_index": spec.total - 1,
            "master_seed": spec.master_seed,
            "status": "error",
        }
        store.write([row])
        assert store.count() == 1


@FUZZ
@given(doc=mutated([_load(p) for p in MC_SPEC_FILES]))
def test_montecarlo_spec_loader_near_valid(doc: Any) -> None:
    from navstack.experiments.spec import load_spec, parse_spec

    with tempfile.TemporaryDirectory() as d:
        try:
            spec = parse_spec(doc, "<fuzz>", MC_DIR)
        except Exception as err:
            one_line_error(err)
        else:
            _check_valid_mc_spec(spec, Path(d))
        path = Path(d) / "s.yaml"
        try:
            path.write_text(yaml.safe_dump(doc, allow_unicode=True), encoding="utf-8")
        except (yaml.YAMLError, RecursionError):
            return
        try:
            load_spec(path)
        except Exception as err:
            one_line_error(err)


@FUZZ
@given(data=raw_bytes(MC_SPEC_FILES))
def test_montecarlo_spec_loader_raw_bytes(data: bytes) -> None:
    from navstack.experiments.spec import load_spec

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "s.yaml"
        path.write_bytes(data)
        try:
            load_spec(path)
        except Exception as err:
            one_line_error(err)


def test_montecarlo_spec_loader_bombs_and_huge_numbers(tmp_path: Path) -> None:
    from navstack.experiments.spec import load_spec

    base = (MC_DIR / "smoke.yaml").read_text(encoding="utf-8")
    texts = [
        "[" * 100_000 + "]" * 100_000,
        "a: &a [1, 1, 1, 1]\nb: &b [*a, *a, *a, *a]\nc: &c [*b, *b, *b, *b]\nlaws: [*c, *c]\n",
        "!!python/object/apply:os.system ['true']\n",
        base.replace("master_seed: 7", f"master_seed: {2**64}"),
        base.replace("master_seed: 7", "master_seed: " + "9" * 5000),
        base.replace("trials: 5", "trials: 1000000000"),
        base.replace("batch_size: 4", f"batch_size: {2**70}"),
    ]
    for text in texts:
        path = tmp_path / "s.yaml"
        path.write_text(text)
        with pytest.raises(NavstackError) as info:
            load_spec(path)
        one_line_error(info.value)


# ---------------------------------------------------------------------------------------------
# Duplicate keys, in every YAML loader
# ---------------------------------------------------------------------------------------------

_KEY_LINE = re.compile(r"^(\s*)([A-Za-z_][A-Za-z0-9_]*):(\s|$)")


def _loaders() -> list[tuple[Path, Any]]:
    from navstack.experiments.spec import load_spec

    return [
        *((p, load_map) for p in MAP_FILES),
        *((p, lambda path: load_preset(str(path))) for p in PRESET_FILES),
        *((p, load_experiment) for p in SPEC_FILES),
        *((p, load_spec) for p in MC_SPEC_FILES),
    ]


def _block_key_lines(lines: list[str]) -> list[int]:
    """Lines holding a block mapping key (not inside a flow collection spanning lines)."""
    out, depth = [], 0
    for i, line in enumerate(lines):
        code = line.split(" #")[0]
        if depth == 0 and _KEY_LINE.match(line):
            out.append(i)
        depth += code.count("{") + code.count("[") - code.count("}") - code.count("]")
    return out


@FUZZ
@given(data=st.data())
def test_a_repeated_key_line_is_refused_by_every_loader(data: st.DataObject) -> None:
    source, loader = data.draw(st.sampled_from(_loaders()))
    text = source.read_text(encoding="utf-8").replace("../maps/", f"{ROOT}/maps/")
    lines = text.splitlines(keepends=True)
    i = data.draw(st.sampled_from(_block_key_lines(lines)))
    key = _KEY_LINE.match(lines[i]).group(2)  # type: ignore[union-attr]
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / source.name
        path.write_text("".join([*lines[: i + 1], lines[i], *lines[i + 1 :]]), encoding="utf-8")
        with pytest.raises(NavstackError) as info:
            loader(path)
    one_line_error(info.value)
    assert f"duplicate key {key!r} on lines {i + 1} and {i + 2}" in str(info.value)
