"""The README headline numbers are the committed reports' numbers.

Each check names a sentence fragment quoted in a README, the report file it comes from, the
table row (cells that must match) and the column, and how the cell is written in the README.
The test fails when a README fragment is missing or differs from what the report's cell
gives, so a re-run study whose report changes makes the README's stale sentence fail here.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from navstack.experiments.report import _pct
from navstack.experiments.stats import wilson_interval

ROOT = Path(__file__).resolve().parents[1]
REPORTS = ROOT / "experiments" / "montecarlo" / "reports"
README = "README.md"
MC_README = "experiments/montecarlo/README.md"

Row = dict[str, str]


def tables(path: Path) -> list[Row]:
    """Every row of every Markdown table in ``path``, as header -> cell."""
    rows: list[Row] = []
    header: list[str] | None = None
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
        elif not all(set(c) <= {"-", ":"} for c in cells):
            rows.append(dict(zip(header, cells, strict=False)))
    return rows


def matches(text: str, want: str) -> bool:
    """A cell is ``want``, or starts with it and a space (``moving_field ⚠ outside ...``), or
    with it when ``want`` ends in a comma or a colon (a fault label ``dropout=5,`` of several
    switches, an assumptions cell ``⚠ OUTSIDE: ...``)."""
    return (
        text == want
        or text.startswith(want + " ")
        or (want.endswith(",") and text.startswith(want))
    )


def cell(report: str, row: Row, column: str) -> str:
    """The one cell of ``column`` in the row of ``report`` whose cells match ``row``."""
    found = [
        r
        for r in tables(REPORTS / report)
        if all(matches(r.get(k, ""), v) for k, v in row.items()) and column in r
    ]
    assert len(found) == 1, f"{report}: {len(found)} rows match {row} with a {column!r} column"
    return found[0][column]


def number(text: str) -> float:
    """The first number in a cell (``+0.0305``, ``99.0 % [...]``, ``756 [550, 1086]``)."""
    m = re.search(r"[-+−]?\d+(?:\.\d+)?", text)
    assert m, f"no number in {text!r}"
    return float(m.group().replace("−", "-"))


def cm(text: str) -> str:
    """A clearance cell in m as the README writes it in cm: ``+3.05 cm``."""
    return f"{100 * number(text):+.2f} cm".replace("-", "−")


def mm(text: str) -> str:
    """A clearance cell in m as the README writes it in mm: ``−8.5 mm``."""
    return f"{1000 * number(text):+.1f} mm".replace("-", "−")


def same(text: str) -> str:
    """The cell as it is."""
    return text


def percent(text: str) -> str:
    """The rate of a cell, ``98.8 %``."""
    return f"{number(text):.1f} %"


def none_of(trials: str) -> str:
    """The Wilson 95 % upper bound of 0 violations in ``trials`` as the reports write it,
    ``14.9 %``, ``0.99 %``."""
    return f"{_pct(wilson_interval(0, int(trials))[1])} %"


def upper(text: str) -> str:
    """The Wilson upper bound of a ``0.0 % [0.0, 7.1]`` cell, ``7.1 %``."""
    m = re.search(r"\[[\d.]+, ([\d.]+)\]", text)
    assert m, f"no interval in {text!r}"
    return f"{m.group(1)} %"


def mm2(text: str) -> str:
    """A clearance cell in m as the README writes it in mm with two decimals: ``−0.13 mm``."""
    return f"{1000 * number(text):+.2f} mm".replace("-", "−")


def last(text: str) -> str:
    """The last of ``0 / 1 / 3 / 34``: the trials that met three or more."""
    return text.split(" / ")[-1]


@dataclass(frozen=True)
class Check:
    """A README fragment ``quote.format(write(cells))``, the cells of ``column`` in the rows
    of ``report`` that match each of ``rows``."""

    readme: str
    quote: str
    report: str
    rows: tuple[Row, ...]
    column: str
    write: Callable[[list[str]], str]


def one(f: Callable[[str], str]) -> Callable[[list[str]], str]:
    """``f`` of the only cell."""
    return lambda cells: f(cells[0])


def span(f: Callable[[float], str]) -> Callable[[list[str]], str]:
    """``lo-hi`` of the cells' numbers, each written by ``f``."""
    return lambda cells: "-".join(f(x) for x in (min(map(number, cells)), max(map(number, cells))))


def iqr(c: str) -> str:
    """``0 [0, 0]`` as ``0 times (IQR 0-0``."""
    m = re.fullmatch(r"(\S+) \[(\S+), (\S+)\]", c)
    assert m, c
    return f"{m.group(1)} times (IQR {m.group(2)}-{m.group(3)}"


def ratio(cells: list[str]) -> str:
    """Shared over each other layer, per scenario (cells: shared, other, other per scenario),
    as ``lo-hi`` with 2 significant digits."""
    values = [number(c) for c in cells]
    out = []
    for i in range(0, len(values), 3):
        shared, *others = values[i : i + 3]
        out += [shared / o for o in others]
    return f"{min(out):.2g}-{max(out):.2g}"


BT = "bug_trap/report.md"
COMPARE = "compare/report.md"
QF = "quad_field/report.md"
HELD_U = "faults_held_unicycle/report.md"
HELD_Q = "faults_held_quad/report.md"
HOLD_U = "faults_dropout_hold_unicycle/report.md"
HOLD_Q = "faults_dropout_hold_quad/report.md"
FQ = "faults_quad/report.md"
WORST = "worst clearance − r (m)"
MEDIAN = "median clearance − r (m)"
SUCCESS = "success (Wilson 95 %)"
RATE = "violation rate (Wilson 95 %)"
FWORST = "worst min clearance − r (m)"
TICK = "compute per tick (µs)"
BT_ROW = ({"spec": "bug_trap_1000"},)
STRESS = "bug_trap_stress/report.md"
HA_BT = "held_alpha_bug_trap/report.md"
HA_BTR = "held_alpha_bug_trap_replan/report.md"
HA_BTR_ROW = ({"spec": "held_alpha_bug_trap_replan", "scenario": "bug_trap"},)
QFN = "quad_field_navigation/report.md"
HA_F = "held_alpha_field/report.md"
STRESS_IN = ({"spec": "bug_trap_stress", "assumptions": "within"},)
STRESS_OUT = ({"spec": "bug_trap_stress", "assumptions": "⚠ OUTSIDE:"},)
QTL = "quad_field_thesis_law/report.md"
QTL_ROWS = (
    {"spec": "quad_field_thesis_law", "planner": "none"},
    {"spec": "quad_field_thesis_law", "planner": "rrt"},
)
QFS = "quad_field_stress/report.md"
QFS_IN = ({"spec": "quad_field_stress", "assumptions": "within"},)
QFS_MET = ({"group": "fig6_7 / chapter5 / rrt"},)
MET = "trials meeting 0 / 1 / 2 / ≥ 3"
LAWS = "bug_trap_laws/report.md"
LAWS_IN = (
    {"spec": "bug_trap_laws", "planner": "rrt", "assumptions": "within"},
    {"spec": "bug_trap_laws", "planner": "none", "assumptions": "within"},
)
QUAD_CELLS = (
    ("compare_quad", "fig6_3"),
    ("compare_quad", "fig6_7"),
    ("compare_quad_field", "fig6_7"),
)


def layer(spec: str, scenario: str, name: str) -> tuple[Row, ...]:
    return ({"spec": spec, "scenario": scenario, "layer": name},)


def fault(label: str, **more: str) -> tuple[Row, ...]:
    return ({"fault": label, **more},)


CHECKS = (
    # the Bug Trap headline
    Check(README, "**{} avoidance-region violations**", BT, BT_ROW, "violations", one(same)),
    Check(README, "r = {}) and", BT, BT_ROW, WORST, one(cm)),
    Check(README, "**{} reached the goal**", BT, BT_ROW, SUCCESS, one(same)),
    Check(README, "the median trial switches {})", BT, BT_ROW, "switches, median [IQR]", one(iqr)),
    # the stress study
    Check(
        README,
        "383 of the {} trials within the assumptions met",
        STRESS,
        STRESS_IN,
        "trials",
        one(same),
    ),
    Check(
        README,
        "all four and switched {} times at the median",
        STRESS,
        STRESS_IN,
        "switches, median [IQR]",
        one(lambda c: c.split()[0]),
    ),
    Check(
        README,
        "with **0 violations** (Wilson 95 % upper bound {})",
        STRESS,
        STRESS_IN,
        "trials",
        one(none_of),
    ),
    Check(README, "δ̄ = 0.03,\n{} of 216 entered", STRESS, STRESS_OUT, "violations", one(same)),
    # the quad field on the navigation defaults
    Check(
        README,
        "had **0 violations**\n(worst +2.9 mm) and success {} /",
        QFN,
        ({"planner": "none"},),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "(worst {}) and success 100.0 % / 100.0 %",
        QFN,
        ({"planner": "none"},),
        WORST,
        one(mm),
    ),
    Check(
        README,
        "(worst +2.9 mm) and success 100.0 % / {}",
        QFN,
        ({"planner": "rrt"},),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "the same 1,000 trials had **{} violations**",
        QFN,
        ({"planner": "none"},),
        "violations",
        one(same),
    ),
    # held at the controller's alpha with the guard told alpha
    Check(
        README,
        "0 violations in {} trials held at ±0.3",
        HA_BT,
        ({"fault": "disturbance_hold"},),
        "trials",
        one(same),
    ),
    Check(
        README,
        "and 32 drawn per tick, worst {})",
        HA_BT,
        ({"fault": "disturbance_hold"},),
        FWORST,
        one(lambda c: f"{number(c):+.4f} m"),
    ),
    Check(
        README,
        "the navigation default, all {} trials of",
        HA_BTR,
        HA_BTR_ROW,
        "trials",
        one(same),
    ),
    Check(
        README,
        "reach the goal with 0 violations (worst\n{})",
        HA_BTR,
        HA_BTR_ROW,
        WORST,
        one(lambda c: f"{number(c):+.4f} m"),
    ),
    Check(
        README,
        "0 violations in {} trials on\nthe obstacle field",
        HA_F,
        ({"combination": "obstacle_field / saturation / none"},),
        "trials",
        one(same),
    ),
    Check(
        README,
        "a forward-speed guard cannot counter abeam: {} of 150",
        HA_F,
        ({"combination": "obstacle_field / sensor_noise / none"},),
        "violations",
        one(same),
    ),
    Check(
        README,
        "(worst {}) and 1 reached",
        STRESS,
        STRESS_OUT,
        WORST,
        one(lambda c: f"{number(c):+.4f} m".replace("-", "−")),
    ),
    Check(MC_README, "**0 violations in\n  {} trials**", STRESS, STRESS_IN, "trials", one(same)),
    Check(
        MC_README,
        "105 of 216 entered the avoidance region ({},",
        STRESS,
        ({"fault": "disturbance=10,"},),
        RATE,
        one(same),
    ),
    Check(
        MC_README,
        "worst min clearance − r {}, 383 at the",
        STRESS,
        STRESS_IN,
        WORST,
        one(lambda c: f"{number(c):+.4f} m"),
    ),
    # the comparison headline
    Check(
        README,
        "at least {} of trials on every static",
        COMPARE,
        layer("compare_forest", "forest", "shared"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "(the dynamic window {} on the obstacle field",
        COMPARE,
        layer("compare_unicycle", "obstacle_field", "dwa"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "the potential field {} and the CBF filter",
        COMPARE,
        layer("compare_forest", "forest", "apf"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "the CBF filter {} in the random forest",
        COMPARE,
        layer("compare_forest", "forest", "cbf"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "goal in {} (the potential field",
        COMPARE,
        layer("compare_moving", "moving_field", "shared"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "(the potential field {}, the CBF filter",
        COMPARE,
        layer("compare_moving", "moving_field", "apf"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "the CBF filter {}), the velocity-aware",
        COMPARE,
        layer("compare_moving", "moving_field", "cbf"),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "on the Bug Trap, {} against",
        COMPARE,
        layer("compare_planned", "bug_trap", "dwa"),
        MEDIAN,
        one(lambda c: f"{100 * number(c):+.1f} cm"),
    ),
    Check(
        README,
        "against {});",
        COMPARE,
        layer("compare_planned", "bug_trap", "shared"),
        MEDIAN,
        one(lambda c: f"{100 * number(c):+.1f} cm"),
    ),
    Check(
        README,
        "the shared controller entered in {} (−9 cm)",
        COMPARE,
        layer("compare_moving", "moving_field", "shared"),
        "violations",
        one(same),
    ),
    Check(
        README,
        "ignores velocities, in {};",
        COMPARE,
        layer("compare_moving", "moving_field", "dwa"),
        "violations",
        one(same),
    ),
    Check(
        README,
        "its potential field in {} of the random field",
        COMPARE,
        layer("compare_quad_field", "fig6_7", "apf"),
        SUCCESS,
        one(lambda c: f"{number(c):.0f} %"),
    ),
    Check(
        README,
        "(medians {} µs against",
        COMPARE,
        tuple(layer(a, b, "shared")[0] for a, b in QUAD_CELLS),
        TICK,
        span(lambda x: f"{x:.0f}"),
    ),
    Check(
        README,
        "against {} µs,",
        COMPARE,
        tuple(layer(a, b, n)[0] for a, b in QUAD_CELLS for n in ("apf", "cbf")),
        TICK,
        span(lambda x: f"{x:.0f}"),
    ),
    Check(
        README,
        "shared controller cost {} times the other quad layers",
        COMPARE,
        tuple(layer(a, b, n)[0] for a, b in QUAD_CELLS for n in ("shared", "apf", "cbf")),
        TICK,
        ratio,
    ),
    # the quad-rotor field
    Check(
        README,
        "success {} / ",
        QF,
        ({"spec": "quad_field_1000", "planner": "none"},),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "/ {} (direct / RRT)",
        QF,
        ({"spec": "quad_field_1000", "planner": "rrt"},),
        SUCCESS,
        one(percent),
    ),
    Check(
        README,
        "**0 violations** (worst {}), success",
        QF,
        ({"spec": "quad_field_1000", "planner": "none"},),
        WORST,
        one(lambda c: f"{100 * number(c):+.1f} cm"),
    ),
    # faults: the held disturbance, the held readings, the actuators
    Check(
        README,
        "(unicycle δ̄ = 0.03: 0 of {}, upper bound",
        HELD_U,
        fault("disturbance_hold"),
        "trials",
        one(same),
    ),
    Check(README, "0 of 50, upper bound {},", HELD_U, fault("disturbance_hold"), RATE, one(upper)),
    Check(
        README,
        "the guard is told δ̄: {} of 75 trials",
        HELD_U,
        fault("disturbance=10,"),
        "violations",
        one(same),
    ),
    Check(
        README,
        "the guard is told δ̄: 1 of {} trials (",
        HELD_U,
        fault("disturbance=10,"),
        "trials",
        one(same),
    ),
    Check(README, "of 75 trials ({},", HELD_U, fault("disturbance=10,"), RATE, one(same)),
    Check(
        README, "[0.2, 7.2], {}) on the obstacle", HELD_U, fault("disturbance=10,"), FWORST, one(mm)
    ),
    Check(
        README,
        "0 of 50, upper bound 7.1 %, {} at the goal",
        HELD_U,
        fault("disturbance_hold"),
        SUCCESS,
        one(lambda c: "all" if c.startswith("100.0 %") else c),
    ),
    Check(
        README, "quad-rotor α_i: 0 of {})", HELD_Q, fault("disturbance_hold"), "trials", one(same)
    ),
    Check(
        README,
        "unicycle, 53-70 trials a size, Wilson 95 % upper bounds {} %;",
        HOLD_U,
        tuple(fault(f"dropout={k},")[0] for k in (5, 10, 20)),
        RATE,
        lambda cells: span(lambda x: f"{x:.1f}")([upper(c) for c in cells]),
    ),
    Check(
        README,
        "the unicycle, {} trials a size",
        HOLD_U,
        tuple(fault(f"dropout={k},")[0] for k in (5, 10, 20)),
        "trials",
        span(lambda x: f"{x:.0f}"),
    ),
    Check(
        README,
        "quad-rotor, {} trials a size",
        HOLD_Q,
        tuple(fault(f"dropout={k},")[0] for k in (2, 5, 10, 30)),
        "trials",
        span(lambda x: f"{x:.0f}"),
    ),
    Check(
        README,
        "trials a size, upper bounds {} %)",
        HOLD_Q,
        tuple(fault(f"dropout={k},")[0] for k in (2, 5, 10, 30)),
        RATE,
        lambda cells: span(lambda x: f"{x:.1f}")([upper(c) for c in cells]),
    ),
    Check(
        README,
        "entered once in 42 trials, by {};",
        FQ,
        fault("accel", size="0.75"),
        FWORST,
        one(lambda c: mm(c).lstrip("−")),
    ),
    # the Monte Carlo README
    Check(
        MC_README,
        "40 ticks 10.5 % [4.9, 21.1] ({},",
        HOLD_U,
        fault("dropout=40,"),
        FWORST,
        one(lambda c: f"{number(c):+.3f} m".replace("-", "−")),
    ),
    Check(
        MC_README,
        "worst +0.026 m, {} at the goal;",
        HOLD_U,
        fault("dropout=20,"),
        SUCCESS,
        one(lambda c: "all" if c.startswith("100.0 %") else c),
    ),
    Check(MC_README, "(1 of {},", HELD_U, fault("disturbance=10,"), "trials", one(same)),
    Check(
        MC_README,
        "0 of 50 (Wilson upper bound 7.1 %, worst {}), all at the goal",
        HELD_U,
        fault("disturbance_hold"),
        FWORST,
        one(lambda c: f"{number(c):+.3f} m"),
    ),
    Check(
        MC_README,
        "`faults_unicycle`), 40 ticks {} (",
        HOLD_U,
        fault("dropout=40,"),
        RATE,
        one(same),
    ),
    Check(
        MC_README,
        "against {} blind in `faults_quad`",
        FQ,
        tuple(fault("dropout", size=str(k))[0] for k in (2, 5, 10, 30)),
        RATE,
        lambda cells: span(lambda x: f"{x:.2g}")(cells) + " %",
    ),
    Check(
        MC_README,
        "10 δ̄ (1 α, the bound the laws are designed for) {}",
        HELD_U,
        fault("disturbance=10,"),
        RATE,
        one(same),
    ),
    Check(MC_README, "0.75: 1 of 42 ({})", FQ, fault("accel", size="0.75"), FWORST, one(mm)),
    # the thesis-law run, the stress studies and bug_trap_laws re-run
    Check(
        README,
        "had {} violations in 1,000 trials, worst",
        QTL,
        QTL_ROWS,
        "violations",
        lambda cells: str(sum(int(c) for c in cells)),
    ),
    Check(
        MC_README,
        "**{} violations in 1,000 trials**",
        QTL,
        QTL_ROWS,
        "violations",
        lambda cells: str(sum(int(c) for c in cells)),
    ),
    Check(
        MC_README,
        "`avoidance: thesis` ({} trials, 448 CPU-s,",
        QTL,
        QTL_ROWS,
        "trials",
        lambda cells: f"{sum(int(c) for c in cells):,}",
    ),
    Check(README, "**0 violations in {} trials** (Wilson", QFS, QFS_MET, "trials", one(same)),
    Check(README, "{} of\nthe 352 trials that ran met all three", QFS, QFS_MET, MET, one(last)),
    Check(README, "(Wilson 95 % upper bound {}; worst", QFS, QFS_MET, "trials", one(none_of)),
    Check(README, "; worst {}, inside the 1 mm", QFS, QFS_IN, WORST, one(mm2)),
    Check(
        MC_README,
        "**0 violations in 352 trials** (Wilson\n  95 % upper bound {})",
        QFS,
        QFS_MET,
        "trials",
        one(none_of),
    ),
    Check(
        MC_README,
        "worst min clearance − r {} (trial 28:",
        QFS,
        QFS_IN,
        WORST,
        one(lambda c: f"{number(c):+.5f} m".replace("-", "−")),
    ),
    Check(
        MC_README,
        "each tick within ±α_i: {} of 168 at the goal",
        QFS,
        fault("none"),
        SUCCESS,
        one(lambda c: str(round(number(c) * 168 / 100))),
    ),
    Check(
        MC_README,
        "**0 violations in {} trials** (Wilson 95 % upper bound 3.9 %)",
        LAWS,
        LAWS_IN,
        "trials",
        lambda cells: str(sum(int(c) for c in cells)),
    ),
    Check(
        MC_README,
        "upper bound 3.9 %), worst {}; with RRT",
        LAWS,
        LAWS_IN,
        WORST,
        lambda cells: f"{min(map(number, cells)):+.4f} m",
    ),
    Check(
        MC_README, "with RRT all 42 reached the goal ({}),", LAWS, LAWS_IN[:1], SUCCESS, one(same)
    ),
)


def _flat(text: str) -> str:
    return " ".join(text.split())


@pytest.mark.parametrize("check", CHECKS, ids=lambda c: f"{c.readme}:{c.quote[:40]}")
def test_a_readme_number_is_its_reports(check: Check) -> None:
    cells = [cell(check.report, row, check.column) for row in check.rows]
    quote = _flat(check.quote.format(check.write(cells)))
    text = _flat((ROOT / check.readme).read_text(encoding="utf-8"))
    assert quote in text, f"{check.readme} does not say {quote!r} ({check.report})"


def test_the_table_reader_finds_rows_and_refuses_ambiguity() -> None:
    rows = tables(REPORTS / BT)
    assert any(r.get("spec") == "bug_trap_1000" and "violations" in r for r in rows)
    with pytest.raises(AssertionError, match="rows match"):
        cell(COMPARE, {"layer": "shared"}, SUCCESS)  # one per scenario: ambiguous
    assert cm("0.03054") == "+3.05 cm" and mm("-0.0085") == "−8.5 mm"
    assert upper("0.0 % [0.0, 7.1]") == "7.1 %" and iqr("0 [0, 1]") == "0 times (IQR 0-1"


def test_a_changed_report_cell_fails_its_check(tmp_path: Path) -> None:
    check = CHECKS[1]  # the Bug Trap's worst clearance
    cells = [cell(check.report, row, check.column) for row in check.rows]
    moved = check.quote.format(check.write([str(number(cells[0]) - 0.01)]))
    assert _flat(moved) not in _flat((ROOT / check.readme).read_text(encoding="utf-8"))


def test_the_readme_quad_tick_costs_are_the_benchmarks() -> None:
    """The Speed paragraph's quad-rotor tick costs are ``benchmarks/results/quad_tick.txt``'s
    (rounded to whole microseconds)."""
    result = (ROOT / "benchmarks" / "results" / "quad_tick.txt").read_text(encoding="utf-8")
    costs = [
        round(float(x)) for x in re.findall(r"^\s+([0-9.]+) us CPU per tick", result, re.MULTILINE)
    ]
    assert len(costs) == 3, "quad_tick.txt should hold the ticks at 1, 10 and 100 obstacles"
    text = " ".join((ROOT / README).read_text(encoding="utf-8").split())
    quoted = "{} / {} / {} µs per closed-loop tick at 1 / 10 / 100 obstacles".format(*costs)
    assert quoted in text, f"README should say {quoted!r}"
