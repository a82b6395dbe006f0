"""Fault injection on the unicycle: each fault does what it says, no fault changes nothing,
the switches parse with one-line errors, and a faulted Monte Carlo runs end to end."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from navstack.cli import main as cli_main
from navstack.errors import ConfigError, NavstackError
from navstack.experiments.backends import ProcessPoolBackend
from navstack.experiments.fault_report import summarize_faults
from navstack.experiments.kinds import get_kind
from navstack.experiments.report import write_report
from navstack.experiments.runner import run_spec
from navstack.experiments.seeding import trial_seeds
from navstack.experiments.spec import load_spec, parse_spec
from navstack.robots.unicycle.faults import FaultySensor, HeldCommandLayer
from navstack.robots.unicycle.guard import GuardConfig
from navstack.robots.unicycle.laws import make_law
from navstack.robots.unicycle.model import UnicycleState
from navstack.robots.unicycle.scenario import RunSpec, _faulted_parts, run_unicycle
from navstack.robots.unicycle.shared import SharedController, SharedControllerConfig
from navstack.sensors.range_sensor import RangeSensor, RangeSensorConfig
from navstack.sim.faults import (
    THESIS_DISTURBANCE_BOUND,
    DropoutLatency,
    FaultConfig,
    fault_rng,
    faults_from_mapping,
    parse_fault_option,
)
from navstack.sim.loop import SimConfig
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.shapes import Circle
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[3]
FIG3_1 = ROOT / "maps" / "fig3_1.yaml"


def _map() -> MapSpec:
    return load_map(FIG3_1)


def _short(**kw: Any) -> RunSpec:
    return RunSpec(seed=4, sim=SimConfig(duration=12.0), **kw)


def _same(a: Any, b: Any) -> bool:
    return all(
        np.array_equal(getattr(a, k), getattr(b, k))
        for k in ("state", "command", "zeta", "clearance", "v_nominal")
    )


# -- the switches ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"dropout": -1}, "fault dropout must be a whole number >= 0 of ticks, got -1"),
        ({"latency": 1.5}, "fault latency must be a whole number >= 0 of ticks, got 1.5"),
        ({"period": 0}, "fault period must be a whole number >= 1 of ticks, got 0"),
        ({"dropout_rate": 0.0}, "fault dropout_rate must be a probability in (0, 1], got 0.0"),
        ({"noise": -2.0}, "fault noise must be a finite multiple >= 0, got -2.0"),
        ({"disturbance": math.inf}, "fault disturbance must be a finite multiple >= 0, got inf"),
        ({"accel": 1.5}, "fault accel must be a fraction in (0, 1], got 1.5"),
    ],
)
def test_bad_fault_values_are_one_line_errors(kw: dict[str, Any], message: str) -> None:
    with pytest.raises(ConfigError) as info:
        FaultConfig(**kw)
    assert str(info.value) == message


def test_fault_options_parse_and_name_what_is_wrong() -> None:
    assert parse_fault_option("dropout=5") == ("dropout", 5)
    assert parse_fault_option("noise=2.5") == ("noise", 2.5)
    assert parse_fault_option("disturbance_hold=true") == ("disturbance_hold", True)
    assert parse_fault_option("dropout_hold=0") == ("dropout_hold", False)
    assert parse_fault_option("dropout_hold=1.0") == ("dropout_hold", True)
    with pytest.raises(ConfigError, match="expected true or false, got '2'"):
        parse_fault_option("dropout_hold=2")
    with pytest.raises(ConfigError, match="expected true or false"):
        parse_fault_option("disturbance_hold=yes please")
    with pytest.raises(ConfigError, match="did you mean 'latency'"):
        parse_fault_option("latncy=2")
    with pytest.raises(ConfigError, match="expected NAME=VALUE"):
        parse_fault_option("dropout")
    with pytest.raises(ConfigError, match="fault period: expected a number, got 'x'"):
        parse_fault_option("period=x")
    f = faults_from_mapping({"dropout": 4.0, "latency": 2})
    assert (f.dropout, f.latency, f.active) == (4, 2, ("dropout", "latency"))
    assert f.label == "dropout=4,latency=2"
    assert FaultConfig().active == () and FaultConfig().label == "none"
    assert FaultConfig(dropout_rate=0.5).as_dict() == {}  # a rate without dropouts is off


# -- each fault on a hand-made case ---------------------------------------------------------


def test_a_dropout_of_k_ticks_gives_k_empty_readings() -> None:
    # rate 1: every delivered reading starts a dropout: 1 delivered, 3 lost, 1 delivered, ...
    pattern = DropoutLatency(FaultConfig(dropout=3, dropout_rate=1.0), fault_rng(0))
    got = [pattern.deliver(i) for i in range(12)]
    assert got == [0, None, None, None, 4, None, None, None, 8, None, None, None]
    # at a lower rate every dropout is exactly k readings long
    world = World.from_map(_map())
    faults = FaultConfig(dropout=7, dropout_rate=0.1)
    sensor = FaultySensor(RangeSensor(RangeSensorConfig(range=8.0)), faults, fault_rng(3))
    empty = []
    for _ in range(3000):
        reading = sensor.sense(world, (1.0, 1.0))
        assert reading.exact  # the metrics always see the truth
        empty.append(not reading.detections)
    runs = [len(s) for s in "".join("x" if e else "." for e in empty).split(".") if s]
    assert runs and set(runs[:-1]) == {7}
    # a dropout starts with probability p per delivered reading: k p / (1 + k p) of ticks lost
    assert abs(np.mean(empty) - 0.7 / 1.7) < 0.05


def test_dropout_hold_reuses_the_last_delivered_reading() -> None:
    pattern = DropoutLatency(
        FaultConfig(dropout=3, dropout_rate=1.0, dropout_hold=True), fault_rng(0)
    )
    got = [pattern.deliver(i) for i in range(9)]
    assert got == [0, 0, 0, 0, 4, 4, 4, 4, 8]
    assert faults_from_mapping({"dropout": 3, "dropout_hold": 1}).dropout_hold is True
    with pytest.raises(ConfigError, match="dropout_hold"):
        FaultConfig(dropout=3, dropout_hold="yes")  # type: ignore[arg-type]


def test_a_held_dropout_keeps_the_robot_out_where_a_blind_one_lets_it_in() -> None:
    spec = replace(
        _map(), obstacles=(Circle(id="rock", center=(5.0, 5.0), radius=1.0),), unplanned=()
    )
    blind = FaultConfig(dropout=10, dropout_rate=0.5)
    held = replace(blind, dropout_hold=True)
    assert run_unicycle(spec, RunSpec(seed=1, faults=blind)).metrics().min_clearance_minus_r < 0
    run = run_unicycle(spec, RunSpec(seed=1, faults=held))
    assert run.metrics().min_clearance_minus_r >= -1e-3  # measured +0.013 m


def test_latency_k_returns_the_reading_of_k_ticks_ago() -> None:
    world = World.from_map(_map())
    plain = RangeSensor(RangeSensorConfig(range=4.0))
    late = FaultySensor(plain, FaultConfig(latency=3), fault_rng(0))
    path = [(1.0 + 0.2 * i, 1.0 + 0.2 * i) for i in range(15)]
    for i, p in enumerate(path):
        got = late.sense(world, p)
        then = plain.sense(world, path[max(0, i - 3)])  # before the run: the start reading
        assert got.detections == then.detections
        assert got.exact == plain.sense(world, p).exact
    assert got.detections != plain.sense(world, path[-1]).detections


def test_the_held_command_is_constant_for_m_ticks_and_recomputed_with_m_dt() -> None:
    cfg = SharedControllerConfig(radius=0.5, guard=GuardConfig())
    inner = SharedController(make_law("saturation"), cfg)
    held = HeldCommandLayer(SharedController(make_law("saturation"), cfg), 4)
    ref_mem = inner.initial_memory()
    mem = held.initial_memory()
    world = World.from_map(_map())
    sensor = RangeSensor(RangeSensorConfig(range=3.0))
    cmds = []
    for k in range(12):
        state = UnicycleState(3.0 + 0.1 * k, 3.2 + 0.05 * k, 0.7 + 0.02 * k)
        dets = sensor.sense(world, (state.x, state.y)).detections
        cmd, mem, _ = held.step(state, (10.0, 10.0), dets, 0.01, mem)
        cmds.append(cmd)
        if k % 4 == 0:  # the inner controller, run on the update ticks only, with 4 dt
            want, ref_mem, _ = inner.step(state, (10.0, 10.0), dets, 0.04, ref_mem)
            assert cmd == want
        else:
            assert cmd == cmds[-2]
    assert len({cmds[0], cmds[4], cmds[8]}) == 3


def test_period_fault_holds_the_recorded_command_in_a_run() -> None:
    res = run_unicycle(_map(), _short(faults=FaultConfig(period=5)))
    cmd = res.command
    for k in range(len(cmd)):
        if k % 5:
            assert np.array_equal(cmd[k], cmd[k - 1])
    assert any(not np.array_equal(cmd[k], cmd[k - 1]) for k in range(5, len(cmd), 5))


def test_accel_fault_limits_the_delivered_speed_change() -> None:
    run = _short(faults=FaultConfig(accel=0.01))
    res = run_unicycle(_map(), run)
    a_v = 0.01 * 2 * run.robot.v_limit / run.sim.dt  # 3 m/s²
    a_w = 0.01 * 2 * run.robot.omega_limit / run.sim.dt
    dv = np.abs(np.diff(np.vstack([[0.0, 0.0], res.command]), axis=0))
    assert dv[:, 0].max() <= a_v * run.sim.dt + 1e-12
    assert dv[:, 1].max() <= a_w * run.sim.dt + 1e-12
    assert dv[:, 0].max() > 0.99 * a_v * run.sim.dt  # the limit binds (start from rest)


def test_scaled_disturbance_and_noise_exceed_what_the_controller_assumes() -> None:
    spec = _map()
    run = _short(sensor_noise=0.05, faults=FaultConfig(disturbance=4.0, noise=3.0))
    controller, sensor, dist = _faulted_parts(spec, run)
    assert dist.bounds == (4.0 * THESIS_DISTURBANCE_BOUND, 0.0, 4.0 * THESIS_DISTURBANCE_BOUND)
    assert dist.forward > THESIS_DISTURBANCE_BOUND
    assert sensor.config.noise_bound == pytest.approx(3.0 * 0.1 * spec.robot_radius)
    guard = controller.config.guard  # type: ignore[attr-defined]
    assert (guard.forward_bound, guard.noise_bound) == (0.03, 0.05)  # what it assumes
    # the drawn disturbance really reaches past α: the simulation's own draws, scaled
    deltas = dist.sample(np.random.default_rng(0), 2000)
    assert THESIS_DISTURBANCE_BOUND < np.abs(deltas[:, 0]).max() <= 4.0 * THESIS_DISTURBANCE_BOUND


def test_a_held_disturbance_stays_at_its_bound_for_the_whole_run() -> None:
    spec = _map()
    run = _short(faults=FaultConfig(disturbance_hold=True, disturbance=3.0))
    _, _, dist = _faulted_parts(spec, run)
    deltas = dist.sample(np.random.default_rng(5), 500)
    bound = np.array(
        [3.0 * THESIS_DISTURBANCE_BOUND, 0.0, 3.0 * THESIS_DISTURBANCE_BOUND]
    )  # saturation law: no slip
    assert np.array_equal(np.abs(deltas), np.tile(bound, (500, 1)))  # at ± the bound, held
    assert np.all(deltas == deltas[0])
    again = dist.sample(np.random.default_rng(5), 500)
    assert np.array_equal(deltas, again)  # the signs come from the run's generator
    signs = {tuple(np.sign(dist.sample(np.random.default_rng(s), 1)[0])) for s in range(40)}
    assert len(signs) == 4  # both signs of both non-zero components occur
    # a run with it differs from the per-tick draws at the same bound
    fresh = run_unicycle(spec, _short(faults=FaultConfig(disturbance=3.0)))
    assert not _same(fresh, run_unicycle(spec, run))


def test_a_held_disturbance_within_its_bound_is_inside_the_assumptions() -> None:
    from navstack.robots.unicycle.assumptions import check_unicycle

    spec = _map()
    alone = FaultConfig(disturbance_hold=True)
    assert alone.active == ("disturbance_hold",) and not alone.outside_assumptions
    assert check_unicycle(spec, _short(faults=alone)) == []
    scaled = FaultConfig(disturbance_hold=True, disturbance=2.0)
    assert scaled.outside_assumptions
    assert check_unicycle(spec, _short(faults=scaled)) == [
        "fault disturbance: bound 2 x the stated bound"
    ]
    assert faults_from_mapping({"disturbance_hold": 1}).disturbance_hold is True
    with pytest.raises(ConfigError, match=r"^fault disturbance_hold must be true or false, got 2$"):
        faults_from_mapping({"disturbance_hold": 2})


def test_no_fault_reproduces_the_unfaulted_run_bit_for_bit() -> None:
    spec = _map()
    base = run_unicycle(spec, _short())
    for f in (
        FaultConfig(),
        FaultConfig(dropout_rate=0.3),  # a rate alone injects nothing
        FaultConfig(accel=1.0),  # exactly what the proof needs
        FaultConfig(disturbance=1.0),  # exactly α, the default bound
    ):
        assert _same(base, run_unicycle(spec, _short(faults=f))), f
    # and a real fault does change the run
    assert not _same(base, run_unicycle(spec, _short(faults=FaultConfig(latency=20))))


def test_a_long_dropout_lets_the_robot_into_the_avoidance_region() -> None:
    spec = replace(
        _map(), obstacles=(Circle(id="rock", center=(5.0, 5.0), radius=1.0),), unplanned=()
    )
    blind = run_unicycle(spec, RunSpec(seed=1, faults=FaultConfig(dropout=80, dropout_rate=0.5)))
    assert blind.metrics().min_clearance_minus_r < 0.0


# -- switches in the CLI and the Monte Carlo spec ------------------------------------------


def test_cli_fault_option(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["run", str(FIG3_1), "--no-plan", "--duration", "2", "--fault", "period=3"]
    assert cli_main(argv) == 3  # the timeout's exit code: 2 s is too short to arrive
    assert "faults: period=3" in capsys.readouterr().out
    assert cli_main(["run", str(FIG3_1), "--no-plan", "--fault", "dropuot=3"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "did you mean 'dropout'" in err


def _doc(faults: object, **extra: Any) -> dict[str, Any]:
    doc: dict[str, Any] = {
        "name": "faulty",
        "kind": "unicycle_mission",
        "master_seed": 5,
        "trials": 6,
        "batch_size": 3,
        "scenarios": [str(FIG3_1)],
        "laws": ["saturation"],
        "planners": ["none"],
        "params": {"duration": 25.0, "faults": faults},
    }
    doc.update(extra)
    return doc


@pytest.mark.parametrize(
    ("faults", "expected"),
    [
        ({"dropuot": 5}, "bad.yaml: params.faults.dropuot: unknown key 'dropuot'"),
        ({"period": 0}, "bad.yaml: params.faults: fault period must be a whole number >= 1"),
        ({"latency": {"choice": [2, 2.5]}}, "bad.yaml: params.faults: fault latency must be"),
        ({"choice": []}, "bad.yaml: params.faults.choice: expected a non-empty list"),
        ({"choice": [{}, {"accel": 2}]}, "bad.yaml: params.faults.choice[1]: fault accel must"),
        ({"noise": "big"}, "bad.yaml: params.faults.noise: expected a finite number"),
        ([1], "bad.yaml: params.faults: expected a mapping"),
        ({"dropout_hold": "yes"}, "bad.yaml: params.faults.dropout_hold: expected a finite"),
    ],
)
def test_bad_fault_params_fail_with_one_line(tmp_path: Path, faults: object, expected: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_doc(faults)))
    with pytest.raises(NavstackError) as info:
        load_spec(path)
    message = str(info.value).replace(str(tmp_path) + "/", "")
    assert "\n" not in message and message.startswith(expected), message


def test_a_spec_holds_dropouts_with_a_boolean_switch() -> None:
    spec = parse_spec(_doc({"choice": [{"dropout": 5, "dropout_hold": True}, {"dropout": 5}]}))
    cell, kind = spec.cells[0], get_kind("unicycle_mission")
    labels = {
        kind.sample(cell.params, cell.context, trial_seeds(5, i).sample_rng())["fault"]
        for i in range(20)
    }
    assert labels == {"dropout=5", "dropout=5,dropout_hold=1"}


def test_faults_are_drawn_last_and_flag_the_trial_outside_the_assumptions() -> None:
    spec = parse_spec(_doc({"choice": [{}, {"dropout": 5}, {"latency": {"choice": [2, 4]}}]}))
    plain = parse_spec(_doc({}))
    cell, kind = spec.cells[0], get_kind("unicycle_mission")
    seen = set()
    for i in range(30):
        p = kind.sample(cell.params, cell.context, trial_seeds(5, i).sample_rng())
        q = kind.sample(
            plain.cells[0].params, plain.cells[0].context, trial_seeds(5, i).sample_rng()
        )
        assert {k: v for k, v in p.items() if k not in ("faults", "fault")} == {
            k: v for k, v in q.items() if k not in ("faults", "fault")
        }
        seen.add(p["fault"])
        reason = kind.assumptions(p)
        if p["fault"] == "none":
            assert reason == ""
        else:
            assert reason.startswith("fault ") and p["fault"].split("=")[0] in reason
    assert seen == {"none", "dropout=5", "latency=2", "latency=4"}


def test_a_faulted_monte_carlo_runs_end_to_end(tmp_path: Path) -> None:
    spec = parse_spec(_doc({"choice": [{}, {"dropout": 40, "dropout_rate": 0.2}]}), "f.yaml")
    db = tmp_path / "f.sqlite"
    with ProcessPoolBackend(1) as b:
        assert run_spec(spec, db, b).ran == 6
    from navstack.experiments.report import load_rows
    from navstack.experiments.store import open_existing

    with open_existing(db) as store:
        rows, _ = load_rows(store)
    stats = summarize_faults(rows)
    assert {s.label for s in stats} <= {"none", "dropout=40,dropout_rate=0.2"}
    assert sum(s.n for s in stats) == 6
    for s in stats:
        group = [r for r in rows if (r["param_fault"] or "none") == s.label]
        assert s.worst_clearance_minus_r == min(r["min_clearance_minus_r"] for r in group)
        assert bool(s.label != "none") == all(not r["within_assumptions"] for r in group)
    written = write_report(db, tmp_path / "rep")
    assert (tmp_path / "rep" / "faults.png") in written
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "Fault injection: per fault and size" in text and "violation rate (Wilson 95 %)" in text


def test_check_unicycle_names_the_injected_fault() -> None:
    from navstack.robots.unicycle.assumptions import check_unicycle

    spec = _map()
    assert check_unicycle(spec, _short()) == []
    got = check_unicycle(spec, _short(faults=FaultConfig(latency=2, period=3)))
    assert got == [
        "fault latency: detections 2 tick(s) old",
        "fault period: control period 3 x 0.01 s",
    ]


def test_fault_summary_and_figure_on_hand_made_rows() -> None:
    from navstack.experiments.stats import wilson_interval
    from navstack.viz.faults import fault_figure

    def row(i: int, faults: dict[str, float], status: str, clearance: float) -> dict[str, Any]:
        return {
            "spec_name": "s",
            "scenario": "m",
            "law": "saturation",
            "planner": "none",
            "trial_index": i,
            "status": status,
            "min_clearance_minus_r": clearance,
            "params": {"faults": faults},
        }

    rows = [row(0, {}, "reached_goal", 0.04), row(1, {"dropout": 20}, "collision", -0.3)]
    rows += [
        row(2, {"dropout": 5}, "reached_goal", 0.01),
        row(3, {"dropout": 5}, "stalled", -0.002),
    ]
    rows += [
        row(4, {"dropout": 20}, "avoidance_violation", -0.1),
        row(5, {"period": 4}, "error", 0),
    ]
    rows[-1]["min_clearance_minus_r"] = None
    stats = summarize_faults(rows)
    assert [(s.fault, s.size) for s in stats] == [
        ("none", 0.0),
        ("dropout", 5.0),
        ("dropout", 20.0),
        ("period", 4.0),
    ]
    d5, d20, period = stats[1], stats[2], stats[3]
    assert (d5.n, d5.violations, d5.successes, d5.worst_clearance_minus_r) == (2, 1, 1, -0.002)
    assert (d5.violation_low, d5.violation_high) == wilson_interval(1, 2)
    assert (d20.violations, d20.collisions, d20.worst_clearance_minus_r) == (2, 1, -0.3)
    assert (period.n, period.errors) == (0, 1) and math.isnan(period.violation_rate)
    assert summarize_faults([{**rows[0], "params": {"law": "x"}}]) == []  # no faults: no table
    fig = fault_figure(stats)
    gids = {a.get_gid() for ax in fig.axes for a in ax.get_children()}
    assert {"rate:dropout", "worst:dropout", "rate:period", "baseline", "zero"} <= gids


def test_the_controllers_alpha_and_the_disturbance_bound_are_two_numbers() -> None:
    from navstack.experiments.fault_report import size_text
    from navstack.robots.unicycle.laws import SaturationGains, SensorNoiseGains
    from navstack.sim.faults import CONTROLLER_ALPHA

    # section 3.1: α = 0.3 in the laws, chosen "to bound" realised disturbances of ±0.03
    assert CONTROLLER_ALPHA == SaturationGains().alpha == SensorNoiseGains().alpha == 0.3
    assert THESIS_DISTURBANCE_BOUND == 0.03
    assert RunSpec().disturbance_bound == THESIS_DISTURBANCE_BOUND
    # a held-disturbance size of 10 is the controller's own α
    assert size_text("disturbance", 10.0, "saturation") == "10 (0.3 m/s, 1 α)"
    assert size_text("disturbance", 2.0, "sensor_noise") == "2 (0.06 m/s, 0.2 α)"
    assert size_text("disturbance", 2.0, "chapter5") == "2"  # the quad's unit is α_i itself
    assert size_text("none", 0.0, "saturation") == "–"
