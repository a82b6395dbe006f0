"""Reliability round 2: duplicate keys, numeric guards at the library's entry points,
non-finite clearances, output paths, the results store, worker caps, signals, printed names
and size limits. Each test fails on the code before these guards (see the comments)."""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from dataclasses import replace
from pathlib import Path

import pytest

from navstack.errors import ConfigError, MapError, NavstackError
from navstack.experiments.backends import MAX_WORKERS, cpu_count, resolve_workers
from navstack.experiments.report import is_violation, summarize
from navstack.experiments.spec import MAX_TRIALS, load_spec
from navstack.experiments.store import ResultStore, open_existing
from navstack.outpaths import check_file, check_folder, path_arg
from navstack.planning import plan
from navstack.planning.ompl_planner import PlanningError
from navstack.planning.presets import load_preset
from navstack.reproduce.spec import load_experiment
from navstack.text import printable
from navstack.world import Box, Circle, World
from navstack.world.mapfile import MAX_OBSTACLES, load_map, parse_map
from navstack.yamlsafe import DuplicateKeyError, load_yaml

ROOT = Path(__file__).resolve().parents[1]
HOSTILE = ROOT / "tests" / "data" / "hostile"
TINY_MAP = HOSTILE / "maps" / "tiny.yaml"
_NAVSTACK = (sys.executable, "-m", "navstack")

# ---------------------------------------------------------------------------------------------
# Duplicate keys (before: the last value won silently)
# ---------------------------------------------------------------------------------------------


def test_the_shared_loader_names_the_key_and_both_lines() -> None:
    with pytest.raises(DuplicateKeyError) as info:
        load_yaml("a: 1\nb:\n  c: 2\n  c: 3\n")
    assert "duplicate key 'c' on lines 3 and 4" in str(info.value)
    with pytest.raises(DuplicateKeyError):
        load_yaml("{x: 1, x: 1}")  # even the same value
    with pytest.raises(DuplicateKeyError):
        load_yaml("a: 1\nb: 2\na: 1\n", fast=False)  # the pure-Python loader too
    # merge keys and equal keys in different mappings are fine
    assert load_yaml("base: &b {x: 1}\nother:\n  <<: *b\n  y: 2\n") == {
        "base": {"x": 1},
        "other": {"x": 1, "y": 2},
    }
    assert load_yaml("- {id: a}\n- {id: a}\n") == [{"id": "a"}, {"id": "a"}]


@pytest.mark.parametrize(
    ("loader", "name", "key", "lines"),
    [
        (load_map, "maps/dup_top_key.yaml", "robot_radius", (4, 9)),
        (load_preset, "presets/dup_key.yaml", "time_budget", (5, 10)),
        (load_spec, "specs/dup_key.yaml", "master_seed", (4, 13)),
        (load_experiment, "experiments/dup_key.yaml", "title", (2, 10)),
    ],
)
def test_every_loader_refuses_duplicate_keys(
    loader: object, name: str, key: str, lines: tuple[int, int]
) -> None:
    path = HOSTILE / name
    arg = str(path) if loader is load_preset else path
    with pytest.raises(NavstackError) as info:
        loader(arg)  # type: ignore[operator]
    text = str(info.value)
    assert str(path) in text and f"duplicate key {key!r}" in text, text
    assert f"lines {lines[0]} and {lines[1]}" in text and "\n" not in text


# ---------------------------------------------------------------------------------------------
# Library entry points validate before FCL / OMPL (before: a segfault inside FCL)
# ---------------------------------------------------------------------------------------------

_FCL_CRASH = """
import math
from navstack.world import Box, Circle, World
from navstack.errors import NavstackError
for bad in ({bad}):
    try:
        World([Circle(id="a", center=(0.0, 0.0), radius=1.0), bad], dim=2)
    except NavstackError as err:
        print("refused:", err)
"""


def test_non_finite_or_absurd_obstacles_never_reach_fcl() -> None:
    bad = (
        'Circle(id="n", center=(math.nan, 0.0), radius=1.0), '
        'Circle(id="h", center=(1e300, 0.0), radius=1.0), '
        'Box(id="b", center=(3.0, 3.0), size=(1e300, 1.0)), '
        'Circle(id="r", center=(3.0, 0.0), radius=math.inf), '
        'Circle(id="z", center=(3.0, 0.0), radius=0.0)'
    )
    proc = subprocess.run(
        [sys.executable, "-c", _FCL_CRASH.format(bad=bad)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr[-500:]}"
    assert proc.stdout.count("refused:") == 5, proc.stdout
    assert "obstacle 'n'.center[0]" in proc.stdout


def test_world_from_map_checks_the_map_numbers() -> None:
    spec = load_map(TINY_MAP)
    for changes, field in (
        ({"goal": (1e308, 6.0)}, "goal[0]"),
        ({"start": (math.nan, 0.0)}, "start.position[0]"),
        ({"robot_radius": math.nan}, "robot_radius"),
        ({"obstacles": (Circle(id="x", center=(3.0, math.inf), radius=1.0),)}, "center[1]"),
        ({"bounds_high": (8.0, math.nan)}, "bounds.high[1]"),
    ):
        with pytest.raises(MapError) as info:
            World.from_map(replace(spec, **changes), include_unplanned=True)  # type: ignore[arg-type]
        assert field in str(info.value) and str(TINY_MAP) in str(info.value)


def test_the_planner_refuses_non_finite_or_absurd_endpoints() -> None:
    spec = load_map(TINY_MAP)
    world = World.from_map(spec)
    for goal in ((1e308, 6.0), (math.nan, 6.0), (6.0, -math.inf)):
        with pytest.raises(PlanningError, match="not a finite position"):
            plan(world, spec.start, goal, radius=spec.robot_radius)
    with pytest.raises(PlanningError, match="radius"):
        plan(world, spec.start, spec.goal, radius=math.nan)


# ---------------------------------------------------------------------------------------------
# A non-finite clearance is never counted as safe (before: NaN < 0 is False, NULL skipped)
# ---------------------------------------------------------------------------------------------


def _row(index: int, clearance: float) -> dict[str, object]:
    return {
        "trial_index": index,
        "spec_hash": "h",
        "spec_name": "s",
        "cell": 0,
        "kind": "unicycle_scenario",
        "scenario": "m",
        "law": "saturation",
        "planner": "none",
        "master_seed": 1,
        "assumptions": "",
        "within_assumptions": 1,
        "status": "reached_goal",
        "params": {},
        "metrics": {"status": "reached_goal", "min_clearance_minus_r": clearance},
    }


def test_a_nan_clearance_stored_in_sqlite_is_a_violation(tmp_path: Path) -> None:
    with ResultStore(tmp_path / "r.sqlite") as store:
        store.write([_row(0, 0.2), _row(1, math.nan), _row(2, math.inf)])
        rows = store.rows()
    assert rows[1]["min_clearance_minus_r"] is None  # SQLite keeps NaN as NULL
    assert [is_violation(r) for r in rows] == [False, True, True]
    (group,) = summarize(rows)
    assert group.violations == 2
    assert group.worst_clearance_minus_r == -math.inf and group.worst_trial == 1
    # a trial that executed nothing has no clearance at all: not a violation
    nothing = {**_row(3, 0.0), "metrics": json.dumps({"status": "planner_failed"})}
    nothing.pop("min_clearance_minus_r", None)
    assert not is_violation({**nothing, "status": "planner_failed"})


# ---------------------------------------------------------------------------------------------
# Output paths (before: a traceback after the work)
# ---------------------------------------------------------------------------------------------


def test_output_paths_are_checked(tmp_path: Path) -> None:
    afile = tmp_path / "a.txt"
    afile.write_text("x")
    for bad, message in (
        ("", "empty path"),
        (afile, "exists and is not a folder"),
        (afile / "sub", "is a file, so no folder can be created under it"),
        ("/proc/navstack-test", "cannot write in /proc"),
        (tmp_path / ("x" * 300), "too long"),
    ):
        with pytest.raises(ConfigError, match=message):
            check_folder(bad, "--out")
    check_folder(tmp_path / "new" / "deeper", "--out")  # creatable: fine, nothing created
    assert not (tmp_path / "new").exists()
    with pytest.raises(ConfigError, match="is a folder, expected a file"):
        check_file(tmp_path, "--db")
    with pytest.raises(ConfigError, match="is a file, so no folder"):
        check_file(afile / "x.sqlite", "--db")
    check_file(tmp_path / "r.sqlite", "--db")
    with pytest.raises(Exception, match="empty string"):
        path_arg("")


# ---------------------------------------------------------------------------------------------
# The results store
# ---------------------------------------------------------------------------------------------


def test_a_corrupted_database_is_one_line(tmp_path: Path) -> None:
    for name, message in (
        ("corrupted", "corrupted"),
        ("truncated", "results database"),
        ("not_a_db", "not a usable results database"),
        ("foreign", "not a results database"),
    ):
        src = HOSTILE / "db" / f"{name}.sqlite"
        for opener in (open_existing, ResultStore):
            path = tmp_path / f"{name}.sqlite"
            path.write_bytes(src.read_bytes())
            with pytest.raises(NavstackError, match=message) as info:
                opener(path).close()
            assert "\n" not in str(info.value)


def test_a_second_batch_on_the_same_database_is_refused(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    with ResultStore(db, lock=True):
        with pytest.raises(NavstackError, match="in use by another navstack montecarlo run"):
            ResultStore(db, lock=True)
        with open_existing(db) as reader:  # a report still reads it
            assert reader.count() == 0
    with ResultStore(db, lock=True):  # released on close
        pass


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes read-only files")
def test_a_read_only_database_is_one_line(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    ResultStore(db).close()
    db.chmod(0o444)
    with pytest.raises(NavstackError, match="read-only"):
        ResultStore(db)
    open_existing(db).close()


def test_seeds_must_fit_sqlite(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    text = (HOSTILE / "specs" / "tiny.yaml").read_text().replace("../maps/", f"{HOSTILE}/maps/")
    spec.write_text(text.replace("master_seed: 1", f"master_seed: {2**70}"))
    with pytest.raises(ConfigError, match=f"master_seed: expected a whole number <= {2**63 - 1}"):
        load_spec(spec)
    spec.write_text(text.replace("trials: 2", f"trials: {MAX_TRIALS + 1}"))
    with pytest.raises(ConfigError, match=r"<= 1000000"):
        load_spec(spec)
    with ResultStore(tmp_path / "r.sqlite") as store:
        with pytest.raises(NavstackError, match="master_seed"):
            store.write([{**_row(0, 0.1), "master_seed": 2**70}])
        assert store.count() == 0


# ---------------------------------------------------------------------------------------------
# Workers and signals
# ---------------------------------------------------------------------------------------------


def test_workers_are_capped_at_the_cpu_count() -> None:
    cpus = cpu_count()
    n, note = resolve_workers(100_000)
    assert n == cpus and "--oversubscribe" in note
    assert resolve_workers(None) == (cpus, "")
    assert resolve_workers(0) == (0, "")
    assert resolve_workers(cpus + 1, oversubscribe=True) == (cpus + 1, "")
    with pytest.raises(NavstackError, match=f"at most {MAX_WORKERS}"):
        resolve_workers(100_000, oversubscribe=True)


def _children(pid: int) -> set[int]:
    out: set[int] = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        with open(task / "children") as fh:
            out |= {int(c) for c in fh.read().split()}
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "State:\tZ" not in state


@pytest.mark.slow  # waits on real worker processes: run with -m slow
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_and_sighup_stop_the_workers_and_keep_what_finished(
    signum: int, tmp_path: Path
) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text(
        textwrap.dedent(
            f"""\
            name: signals
            kind: unicycle_mission
            master_seed: 3
            trials: 400
            batch_size: 1
            scenarios: [{TINY_MAP}]
            laws: [saturation]
            planners: [none]
            params: {{duration: 3.0, extend_duration: false}}
            """
        )
    )
    db = tmp_path / "r.sqlite"
    proc = subprocess.Popen(
        [*_NAVSTACK, "montecarlo", str(spec), "--db", str(db), "--workers", "2", "--no-progress"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    try:
        deadline = time.monotonic() + 60
        stored = 0
        while time.monotonic() < deadline and stored == 0:
            time.sleep(0.5)
            if db.exists():
                with sqlite3.connect(db) as con, contextlib.suppress(sqlite3.OperationalError):
                    stored = con.execute("SELECT count(*) FROM trials").fetchone()[0]
        workers = _children(proc.pid)
        assert stored > 0 and len(workers) >= 2, (stored, workers)
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.2)
    assert not any(_alive(p) for p in workers), "orphaned workers"
    with sqlite3.connect(db) as con:
        kept = con.execute("SELECT count(*) FROM trials").fetchone()[0]
    assert kept >= stored


# ---------------------------------------------------------------------------------------------
# Printed names and size limits
# ---------------------------------------------------------------------------------------------


def test_printable_escapes_control_characters_and_cuts() -> None:
    assert printable("a\x1b[31mb\nc\x00") == "a\\x1b[31mb\\nc\\x00"
    assert printable("x" * 100, 10) == "xxxxxxx..."
    assert printable("\u202eevil") == "\\u202eevil"  # a bidirectional override
    t0 = time.perf_counter()
    assert len(printable("\x1b" * 10_000_000)) == 80
    assert time.perf_counter() - t0 < 1.0


def _map_doc(n: int) -> dict[str, object]:
    return {
        "name": "many",
        "dimension": 2,
        "bounds": {"low": [0, 0], "high": [10, 10]},
        "robot_radius": 0.1,
        "start": {"position": [0.5, 0.5]},
        "goal": [9.5, 9.5],
        "obstacles": [{"type": "circle", "center": [5, 5], "radius": 0.01}] * n,
    }


def test_a_map_of_100k_obstacles_is_refused_in_one_line_at_once(tmp_path: Path) -> None:
    with pytest.raises(MapError, match=f"at most {MAX_OBSTACLES} per map"):
        parse_map(_map_doc(MAX_OBSTACLES + 1))
    path = tmp_path / "big.yaml"
    line = "  - {type: circle, center: [5, 5], radius: 0.01}\n"
    path.write_text(TINY_MAP.read_text() + line * 100_000)
    t0 = time.perf_counter()
    with pytest.raises(MapError, match="MiB per map"):
        load_map(path)
    assert time.perf_counter() - t0 < 1.0


def test_names_and_ids_must_be_printable_and_short() -> None:
    doc = _map_doc(1)
    for name, message in (
        ("\x1b[31mred", "printable characters only"),
        ("n" * 300, "at most 200 characters"),
    ):
        with pytest.raises(MapError, match=message) as info:
            parse_map({**doc, "name": name})
        assert "\x1b" not in str(info.value) and len(str(info.value)) < 300
    obstacles = [{"id": "a\rb", "type": "circle", "center": [5, 5], "radius": 0.1}]
    with pytest.raises(MapError, match=r"obstacles\[0\]\.id"):
        parse_map({**doc, "obstacles": obstacles})


def test_the_world_refuses_boxes_with_absurd_sizes_too() -> None:
    with pytest.raises(MapError, match="size"):
        World([Box(id="b", center=(0.0, 0.0), size=(math.nan, 1.0))], dim=2)
