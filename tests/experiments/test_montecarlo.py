"""Monte Carlo engine: seeding, equivalence across back ends, resume after a kill, error rows,
Ctrl-C, bad specs, random placement."""

from __future__ import annotations

import argparse
import math
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from navstack.errors import ConfigError, NavstackError
from navstack.experiments import command
from navstack.experiments.backends import Backend, DaskBackend, ProcessPoolBackend
from navstack.experiments.kinds import get_kind
from navstack.experiments.runner import run_spec
from navstack.experiments.seeding import trial_seeds
from navstack.experiments.spec import load_spec, parse_spec
from navstack.experiments.store import TIMING_COLUMNS, ResultStore
from navstack.world.fcl_world import World

ROOT = Path(__file__).resolve().parents[2]
BUG_TRAP = str(ROOT / "maps" / "bug_trap.yaml")


def _spec_doc(**extra: Any) -> dict[str, Any]:
    doc: dict[str, Any] = {
        "name": "tiny",
        "kind": "unicycle_mission",
        "master_seed": 11,
        "trials": 3,
        "batch_size": 2,
        "scenarios": [BUG_TRAP],
        "laws": ["saturation"],
        "planners": ["rrt", "none"],
        "params": {
            "duration": 4.0,
            "extend_duration": False,
            "disturbance_bound": {"uniform": [0.0, 0.03]},
            "unplanned": {"placement": "random", "count": 4, "radius": {"uniform": [0.5, 0.8]}},
        },
    }
    doc.update(extra)
    return doc


def _write(tmp_path: Path, doc: dict[str, Any], name: str = "spec.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def _comparable(db: Path) -> list[dict[str, Any]]:
    with ResultStore(db) as store:
        rows = store.rows()
    drop = TIMING_COLUMNS | {"metrics"}
    return [{k: v for k, v in r.items() if k not in drop} for r in rows]


def test_seeds_derive_from_master_and_index_only() -> None:
    a, b = trial_seeds(5, 3), trial_seeds(5, 3)
    assert a == b
    words = np.random.SeedSequence(5, spawn_key=(3,)).generate_state(3, dtype=np.uint32)
    assert (a.sample, a.sim, a.planner) == tuple(int(w) for w in words)
    seen = {
        (s.sample, s.sim, s.planner) for s in (trial_seeds(m, i) for m in (0, 1) for i in range(50))
    }
    assert len(seen) == 100


def test_same_results_with_1_or_2_workers_and_on_dask(tmp_path: Path) -> None:
    spec = parse_spec(_spec_doc(), "tiny.yaml")
    assert spec.total == 6
    dbs = [tmp_path / f"{n}.sqlite" for n in ("one", "two", "dask")]
    with ProcessPoolBackend(1) as b:
        assert run_spec(spec, dbs[0], b).ran == 6
    with ProcessPoolBackend(2) as b:
        run_spec(spec, dbs[1], b)
    with DaskBackend("local", 2) as b:
        run_spec(spec, dbs[2], b)
    one, two, dask = (_comparable(d) for d in dbs)
    assert len(one) == 6 and one == two == dask
    assert {r["status"] for r in one} - {"timeout", "reached_goal", "stalled"} == set()
    assert len({r["seed_sim"] for r in one}) == 6
    # every metric of MissionResult.metrics() has a column; plan metrics only with a planner
    planned = [r for r in one if r["planner"] == "rrt"]
    assert all(r["plan_status"] == "exact" and r["min_clearance_minus_r"] > 0 for r in planned)
    assert all(r["plan_status"] is None for r in one if r["planner"] == "none")


def _wait_rows(db: Path, at_least: int, timeout: float = 60.0) -> int:
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if db.exists():
            try:
                con = sqlite3.connect(db, timeout=1.0)
                n = int(con.execute("SELECT count(*) FROM trials").fetchone()[0])
                con.close()
                if n >= at_least:
                    return n
            except sqlite3.OperationalError:
                pass
        time.sleep(0.05)
    raise AssertionError(f"{db} did not reach {at_least} rows")


def _default_sigint() -> None:
    """In the child: SIGINT raises KeyboardInterrupt again. A parallel test runner's worker
    may ignore SIGINT, and an ignored signal stays ignored across exec."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(spec: Path, db: Path, *extra: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [
            *(sys.executable, "-m", "navstack.experiments", "montecarlo", str(spec)),
            *("--db", str(db), "--no-progress", *extra),
        ],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=_default_sigint,
    )


def test_resume_after_sigkill_loses_and_doubles_nothing(tmp_path: Path) -> None:
    doc = _spec_doc(trials=40, batch_size=2, planners=["none"])
    doc["params"]["duration"] = 8.0
    path = _write(tmp_path, doc)
    db = tmp_path / "killed.sqlite"
    proc = _start(path, db, "--workers", "1")
    try:
        _wait_rows(db, 6)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    with ResultStore(db) as store:
        partial = store.count()
    assert 6 <= partial < 40
    spec = load_spec(path)
    summary = run_spec(spec, db, Backend())
    assert summary.skipped == partial and summary.ran == 40 - partial
    ref = tmp_path / "ref.sqlite"
    run_spec(spec, ref, Backend())
    rows = _comparable(db)
    assert [r["trial_index"] for r in rows] == list(range(40))
    assert rows == _comparable(ref)


def test_ctrl_c_stops_cleanly_and_the_rerun_completes(tmp_path: Path) -> None:
    doc = _spec_doc(trials=40, batch_size=2, planners=["none"])
    doc["params"]["duration"] = 8.0
    path = _write(tmp_path, doc)
    db = tmp_path / "interrupted.sqlite"
    proc = _start(path, db, "--workers", "1")
    _wait_rows(db, 4)
    os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == command.EXIT_INTERRUPTED, err.decode()
    assert "resume" in err.decode()
    with ResultStore(db) as store:
        stored = store.count()
    assert 4 <= stored < 40
    assert run_spec(load_spec(path), db, Backend()).ran == 40 - stored


def _cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="navstack")
    sub = parser.add_subparsers(dest="verb", required=True)
    command.add_parser(sub)
    return command.run(parser.parse_args(argv))


def test_a_trial_that_raises_is_recorded_and_the_batch_goes_on(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    doc = _spec_doc(trials=4, planners=["none"])
    doc["overrides"] = {
        1: {"disturbance_bound": -0.5},
        2: {"unplanned": {"placement": "random", "count": 3, "radius": 30.0, "attempts": 5}},
    }
    path = _write(tmp_path, doc)
    db = tmp_path / "errors.sqlite"
    assert _cli(["montecarlo", str(path), "--db", str(db), "--workers", "0"]) == command.EXIT_ERRORS
    assert "2 error(s)" in capsys.readouterr().out
    with ResultStore(db) as store:
        rows = {r["trial_index"]: r for r in store.rows()}
    assert sorted(rows) == [0, 1, 2, 3]
    assert rows[1]["status"] == "error" and "disturbance_bound" in rows[1]["error"]
    assert rows[2]["status"] == "error" and "could not place" in rows[2]["error"]
    assert "\n" not in rows[1]["error"]
    assert all(rows[i]["status"] != "error" and rows[i]["error"] is None for i in (0, 3))
    # a second run has nothing left to do, and reports success only if nothing raised
    assert _cli(["montecarlo", str(path), "--db", str(db), "--workers", "0"]) == 0


def test_raising_trials_extends_the_batch(tmp_path: Path) -> None:
    db = tmp_path / "grow.sqlite"
    small = parse_spec(_spec_doc(trials=1, planners=["none"]), "grow.yaml")
    big = parse_spec(_spec_doc(trials=2, planners=["none"]), "grow.yaml")
    assert small.spec_hash == big.spec_hash
    run_spec(small, db, Backend())
    assert run_spec(big, db, Backend()).ran == 1
    other = parse_spec(_spec_doc(trials=2, master_seed=12, planners=["none"]), "grow.yaml")
    assert other.spec_hash != big.spec_hash


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"trails": 5}, "bad.yaml: trails: unknown key 'trails' (did you mean 'trials'?)"),
        ({"laws": ["saturaton"]}, "bad.yaml: laws: unknown law 'saturaton' (did you mean"),
        ({"planners": ["rrtstr"]}, "bad.yaml: planners: unknown planner 'rrtstr' (did you mean"),
        ({"kind": "unicycle"}, "bad.yaml: kind: unknown trial kind 'unicycle' (did you mean"),
        ({"trials": 0}, "bad.yaml: trials: expected a whole number >= 1, got 0"),
        ({"scenarios": ["maps/nope.yaml"]}, "bad.yaml: scenarios[0]: no such map file"),
        (
            {"params": {"disturbance_bund": 0.01}},
            "bad.yaml: params.disturbance_bund: unknown key 'disturbance_bund' (did you mean "
            "'disturbance_bound'?)",
        ),
        (
            {"params": {"sensor_noise": {"uniform": [0.02, 0.01]}}},
            "bad.yaml: params.sensor_noise.uniform: expected [lo, hi] with lo <= hi",
        ),
        ({"params": {"start": "randm"}}, "bad.yaml: params.start: expected map or random"),
        ({"overrides": {3: {"dt2": 1}}}, "bad.yaml: overrides.3.dt2: unknown key 'dt2'"),
    ],
)
def test_bad_specs_fail_with_one_line(
    tmp_path: Path, change: dict[str, Any], expected: str
) -> None:
    path = _write(tmp_path, _spec_doc(**change), "bad.yaml")
    with pytest.raises(NavstackError) as info:
        load_spec(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(tmp_path / "bad.yaml")[: -len("bad.yaml")])
    assert message.replace(str(tmp_path) + os.sep, "").startswith(expected), message


def test_yaml_syntax_error_is_one_line(tmp_path: Path) -> None:
    p = tmp_path / "broken.yaml"
    p.write_text("name: x\nlaws: [a, b\n")
    with pytest.raises(ConfigError, match=r"broken.yaml: line \d+: not valid YAML"):
        load_spec(p)


def test_random_placement_start_and_goal_are_valid() -> None:
    doc = _spec_doc(planners=["none"])
    doc["params"].update(
        start="random",
        goal="random",
        unplanned={"placement": "random", "count": 8, "radius": {"uniform": [0.4, 1.2]}},
    )
    spec = parse_spec(doc, "random.yaml")
    cell = spec.cells[0]
    kind = get_kind(cell.kind)
    m = cell.context.map
    static = World.from_map(m)
    r, margin, gap = m.robot_radius, 0.5, 0.1
    for i in range(40):
        p = kind.sample(cell.params, cell.context, trial_seeds(3, i).sample_rng())
        start, goal = p["start"], p["goal"]
        assert math.dist(start, goal) >= 10.0
        for q in (start, goal):
            assert static.is_valid(q, r + 1.0)
        obs = p["unplanned"]
        assert len(obs) == 8
        for k, o in enumerate(obs):
            c, rad = o["center"], o["radius"]
            assert all(
                lo + rad <= x <= hi - rad
                for x, lo, hi in zip(c, m.bounds_low, m.bounds_high, strict=True)
            )
            cl = static.clearance(c)
            assert cl is None or cl.distance > rad + gap
            assert math.dist(c, start) > rad + r + margin and math.dist(c, goal) > rad + r + margin
            for o2 in obs[:k]:
                assert math.dist(c, o2["center"]) > rad + o2["radius"] + gap
        assert -math.pi <= p["start_heading"] < math.pi
    again = kind.sample(cell.params, cell.context, trial_seeds(3, 7).sample_rng())
    assert again == kind.sample(cell.params, cell.context, trial_seeds(3, 7).sample_rng())


def test_disturbance_above_alpha_is_flagged() -> None:
    doc = _spec_doc(trials=2, planners=["none"])
    doc["params"]["disturbance_bound"] = 0.05
    spec = parse_spec(doc, "strong.yaml")
    cell = spec.cells[0]
    kind = get_kind(cell.kind)
    p = kind.sample(cell.params, cell.context, trial_seeds(0, 0).sample_rng())
    assert kind.assumptions(p) == "disturbance bound 0.05 > δ̄ = 0.03 (0.167 α)"
    p["disturbance_bound"] = 0.03
    assert kind.assumptions(p) == ""


def test_progress_line_shows_rate_eta_and_errors() -> None:
    import io

    from navstack.experiments.progress import Progress, format_duration

    assert (format_duration(5), format_duration(125), format_duration(3725)) == (
        "5s",
        "2m05s",
        "1h02m",
    )
    stream = io.StringIO()
    bar = Progress(10, stream, period=0.0)
    bar.t0 -= 6.0  # as if the first 5 trials took 6 s
    bar.update(5, errors=1)
    line = stream.getvalue()
    assert "5/10 trials (50%)" in line and "errors 1" in line
    rate = float(line.split(", ")[1].split()[0])
    assert 40.0 <= rate <= 50.0  # 5 trials in about 6 s
    assert "ETA 6s" in line or "ETA 5s" in line or "ETA 7s" in line


def test_joining_a_running_dask_scheduler_gives_the_same_rows(tmp_path: Path) -> None:
    from distributed import LocalCluster

    spec = parse_spec(_spec_doc(trials=2, planners=["none"]), "join.yaml")
    run_spec(spec, tmp_path / "local.sqlite", Backend())
    with LocalCluster(
        n_workers=1, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        with DaskBackend(address) as backend:
            assert backend.workers == 1
            run_spec(spec, tmp_path / "joined.sqlite", backend)
    assert _comparable(tmp_path / "joined.sqlite") == _comparable(tmp_path / "local.sqlite")


def test_bad_back_end_options_are_one_line_errors() -> None:
    from navstack.experiments.backends import make_backend

    with pytest.raises(
        NavstackError, match=r"--dask expects 'local' or tcp://HOST:PORT, got 'lokal'"
    ):
        make_backend(1, "lokal")
    with pytest.raises(
        NavstackError, match=r"cannot reach the Dask scheduler tcp://127\.0\.0\.1:9"
    ):
        DaskBackend("tcp://127.0.0.1:9", connect_timeout=2.0)


def test_a_random_field_is_drawn_per_trial_planned_and_reproducible() -> None:
    """The ``field`` parameter: circles drawn from the trial's generator, added to the static
    (planned) obstacles, every gap as asked; the same trial draws the same field; a spec
    without it draws what it drew before."""
    doc = _spec_doc(planners=["none"], scenarios=[str(ROOT / "maps/liveness/field_40.yaml")])
    doc["params"].update(
        unplanned="none", field={"count": 40, "radius": {"uniform": [0.3, 1.0]}, "gap": 0.6}
    )
    spec = parse_spec(doc, "field.yaml")
    cell = spec.cells[0]
    kind = get_kind(cell.kind)
    p = kind.sample(cell.params, cell.context, trial_seeds(3, 0).sample_rng())
    field = p["field"]
    assert len(field) == 40
    for k, (x, y, rad) in enumerate(field):
        assert 0.3 <= rad <= 1.0
        for q in (p["start"], p["goal"]):
            assert math.dist((x, y), q) >= rad + 0.25 + 1.0
        for x2, y2, r2 in field[:k]:
            assert math.dist((x, y), (x2, y2)) - rad - r2 >= 0.6
    assert p == kind.sample(cell.params, cell.context, trial_seeds(3, 0).sample_rng())
    assert (
        p["field"]
        != kind.sample(cell.params, cell.context, trial_seeds(3, 1).sample_rng())["field"]
    )
    plain = dict(doc["params"])
    del plain["field"]
    spec2 = parse_spec({**doc, "params": plain}, "plain.yaml")
    q = kind.sample(spec2.cells[0].params, spec2.cells[0].context, trial_seeds(3, 0).sample_rng())
    assert "field" not in q
    with pytest.raises(ConfigError, match="a field needs a count"):
        parse_spec({**doc, "params": {**doc["params"], "field": {"gap": 0.6}}}, "bad.yaml")
