"""Experiment specs: one YAML file per thesis figure, loaded into :class:`ExperimentSpec`.

Format (paths relative to the spec file)::

    name: fig3_1                      # optional, default: the file stem
    figure: "3.1"                     # the thesis figure(s) it reproduces
    title: One obstacle, the two laws
    kind: unicycle                    # unicycle | teleop | quad
    map: ../maps/fig3_1.yaml
    defaults: {planner: none, seed: 0}                  # settings shared by every run
    runs:                             # at least one; each a label plus its own settings
      - {label: sensor_noise, law: sensor_noise}
      - {label: saturation, law: saturation}
    claims:                           # the package's guarantees: a false one fails the run
      - {run: all, metric: status, op: "==", value: reached_goal}
      - {run: all, metric: min_clearance_minus_r, op: ">=", value: 0.0}
    thesis:                           # the thesis's stated results: reported, never fail it
      - {quote: "the saturation controller reaching the goal faster", run: saturation,
         metric: time_to_goal, op: "<", than: sensor_noise,
         reason: why it is not reproduced (shown when it is not), condition: target_speed}
    sweeps:                           # where a not-reproduced thesis result does hold
      - {setting: target_speed, from: 0.0, to: 0.8, step: 0.02, runs: [sensor_noise, saturation]}

Claims of three kinds, kept apart in the report and the summary line:

- **guarantees** (``claims``): what the package promises; one that is false fails the run
  (exit code 8).
- **thesis results** (``thesis``): a comparison or observation the thesis states for the
  figure, with its ``quote``; the outcome is "holds" or "not reproduced" with the ``reason``.
  A not-reproduced thesis result does not fail the run.
- **conditions**: a thesis result with ``condition: SETTING`` is also evaluated at every value
  of the spec's sweep of that setting (``sweeps``: each one setting varied over a range, the
  listed runs re-run at each value); the report says from which value on it holds.

A claim compares a run's metric with a number or name (``value``) or with the same metric of
another run (``than``; with ``op: "=="`` and ``rel_tol`` the two may differ by that fraction
of the second).

Every problem is a :class:`~navstack.errors.ConfigError` with one line naming the file, the
field and what was expected (with a "did you mean" for unknown keys).
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from navstack.errors import ConfigError
from navstack.yamlsafe import DuplicateKeyError, load_yaml

KIND_SETTINGS: dict[str, tuple[str, ...]] = {
    "unicycle": (
        "law",
        "planner",
        "seed",
        "planner_seed",
        "disturbance",
        "sensor_noise",
        "sensor_range",
        "feedforward",
        "guard",
        "duration",
        "dt",
        "acceptance_radius",
        "follow",
        "target_speed",
    ),
    "teleop": ("law", "seed", "script", "duration"),
    "quad": ("scenario", "plant", "seed", "duration", "preset", "planner", "follow", "slide"),
}
"""Settings each experiment kind accepts (in ``defaults`` and in every run)."""

OPS = (">=", "<=", ">", "<", "==", "!=")
_TOP = (
    "name",
    "figure",
    "title",
    "kind",
    "map",
    "defaults",
    "runs",
    "claims",
    "thesis",
    "sweeps",
    "notes",
)
_CLAIM = ("run", "metric", "op", "value", "than", "rel_tol", "why")
_THESIS = (*_CLAIM, "quote", "reason", "condition")
_SWEEP = ("setting", "from", "to", "step", "runs", "why")
MAX_SWEEP_VALUES = 201
"""Most values one sweep may take (each re-runs every listed run)."""

GUARANTEE = "guarantee"
THESIS = "thesis"

Scalar = float | int | str | bool | None


@dataclass(frozen=True, kw_only=True)
class RunDef:
    """One run of an experiment: a label and its settings (defaults merged in)."""

    label: str
    settings: dict[str, Scalar]


@dataclass(frozen=True, kw_only=True)
class Claim:
    """A statement turned into a check on one metric: a guarantee or a thesis result.

    Attributes
    ----------
    run : str
        The run's label, or ``"all"`` (the claim must hold for every run).
    metric : str
        A key of the run's metrics (``status``, ``min_clearance_minus_r``, ...).
    op : str
        One of ``>=, <=, >, <, ==, !=``.
    value : float or str
        The bound (a number) or the expected value (a status name); unused with ``than``.
    why : str
        What is claimed, in words.
    kind : {"guarantee", "thesis"}
        A guarantee of the package (false fails the run) or a result the thesis states
        (reported as holds / not reproduced, never failing the run).
    than : str or None
        Compare with the same metric of this run instead of ``value``.
    quote : str
        The thesis's words (thesis results).
    reason : str
        Why the package does not reproduce it, shown when it does not hold (thesis results).
    condition : str or None
        The swept setting whose sweep evaluates it at every swept value (thesis results).
    rel_tol : float or None
        With ``than`` and ``==``: the largest allowed ``|a - b| / |b|``.
    """

    run: str
    metric: str
    op: str
    value: float | str = 0.0
    why: str = ""
    kind: str = GUARANTEE
    than: str | None = None
    quote: str = ""
    reason: str = ""
    condition: str | None = None
    rel_tol: float | None = None


@dataclass(frozen=True, kw_only=True)
class SweepDef:
    """One setting varied over a range, the listed runs re-run at every value.

    Attributes
    ----------
    setting : str
        A setting of the experiment's kind (e.g. ``target_speed``).
    values : tuple of float
        The values, ascending.
    runs : tuple of str
        Labels of the runs re-run at each value (their other settings unchanged).
    why : str
        What the sweep looks for.
    """

    setting: str
    values: tuple[float, ...]
    runs: tuple[str, ...]
    why: str = ""


@dataclass(frozen=True, kw_only=True)
class ExperimentSpec:
    """A validated experiment spec.

    Attributes
    ----------
    name, figure, title : str
        Identity; ``figure`` names the thesis figure(s).
    kind : str
        ``unicycle``, ``teleop`` or ``quad``.
    map : Path or None
        Map file (``None`` for a quad scenario, which names its own map).
    runs : tuple of RunDef
        The runs, in order.
    claims : tuple of Claim
        The package's guarantees.
    thesis : tuple of Claim
        The thesis's stated results (``kind == "thesis"``).
    sweeps : tuple of SweepDef
        The sweeps that evaluate the thesis results with a ``condition`` (one per setting).
    notes : str
        Free text for the report.
    source : Path
        The spec file.
    """

    name: str
    figure: str
    title: str
    kind: str
    map: Path | None
    runs: tuple[RunDef, ...]
    claims: tuple[Claim, ...]
    notes: str
    source: Path
    thesis: tuple[Claim, ...] = ()
    sweeps: tuple[SweepDef, ...] = ()


def _short(text: str, limit: int = 60) -> str:
    """``text`` cut to ``limit`` characters for a one-line message."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _fail(source: Path | str, where: str, message: str) -> ConfigError:
    return ConfigError(f"{source}: {where}: {message}" if where else f"{source}: {message}")


def _keys(data: dict[str, Any], allowed: tuple[str, ...], source: Path, where: str) -> None:
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=2, cutoff=0.6)
            hint = f" (did you mean {' or '.join(map(repr, close))}?)" if close else ""
            raise _fail(
                source, where, f"unknown key {key!r}{hint}; allowed: {', '.join(sorted(allowed))}"
            )


def _mapping(value: object, source: Path, where: str) -> dict[str, Any]:
    if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
        raise _fail(source, where, "expected a mapping of names to values")
    return value


def _finite_number(value: object) -> bool:
    """Whether ``value`` is an int or float that is finite as a float (no bool)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    if isinstance(value, int):
        return value.bit_length() <= 1000  # larger ints overflow a float
    return math.isfinite(value)


def _scalar(value: object, source: Path, where: str) -> Scalar:
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int | float) and _finite_number(value):
        return value
    raise _fail(source, where, f"expected a number, a name or true/false, got {value!r}")


def _settings(
    data: dict[str, Any], kind: str, source: Path, where: str, skip: tuple[str, ...] = ()
) -> dict[str, Scalar]:
    allowed = KIND_SETTINGS[kind]
    _keys(data, allowed + skip, source, where)
    return {k: _scalar(v, source, f"{where}.{k}") for k, v in data.items() if k not in skip}


def parse_experiment(data: object, source: Path) -> ExperimentSpec:
    """An :class:`ExperimentSpec` from a loaded YAML document (see the module docstring)."""
    top = _mapping(data, source, "")
    _keys(top, _TOP, source, "")
    for key in ("kind", "runs"):
        if key not in top:
            raise _fail(source, "", f"missing key {key!r}")
    kind = top["kind"]
    if not isinstance(kind, str) or kind not in KIND_SETTINGS:
        close = difflib.get_close_matches(str(kind), list(KIND_SETTINGS), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise _fail(
            source, "kind", f"unknown kind {kind!r}{hint}; known: {', '.join(KIND_SETTINGS)}"
        )
    map_path: Path | None = None
    if "map" in top:
        if not isinstance(top["map"], str):
            raise _fail(source, "map", "expected a file path")
        try:
            map_path = (source.parent / top["map"]).resolve()
            found = map_path.is_file()
        except (OSError, ValueError):  # a NUL byte, a name too long for the file system
            found = False
        if not found:
            raise _fail(source, "map", f"no such file {_short(repr(top['map']))}")
    elif kind != "quad":
        raise _fail(source, "", "missing key 'map'")
    defaults = _settings(
        _mapping(top.get("defaults", {}), source, "defaults"), kind, source, "defaults"
    )
    runs_data = top["runs"]
    if not isinstance(runs_data, list) or not runs_data:
        raise _fail(source, "runs", "expected a list of at least one run")
    runs: list[RunDef] = []
    for i, item in enumerate(runs_data):
        where = f"runs[{i}]"
        run = _mapping(item, source, where)
        label = run.get("label")
        if not isinstance(label, str) or not label.strip():
            raise _fail(source, f"{where}.label", "expected a non-empty name")
        if any(r.label == label for r in runs):
            raise _fail(source, f"{where}.label", f"label {label!r} is used twice")
        own = _settings(run, kind, source, where, skip=("label",))
        runs.append(RunDef(label=label, settings={**defaults, **own}))
    labels = [r.label for r in runs]
    claims = _claims(top.get("claims", []), GUARANTEE, labels, source, "claims")
    thesis = _claims(top.get("thesis", []), THESIS, labels, source, "thesis")
    sweeps_data = top.get("sweeps", []) or []
    if not isinstance(sweeps_data, list):
        raise _fail(source, "sweeps", "expected a list of sweeps")
    sweeps: list[SweepDef] = []
    for i, item in enumerate(sweeps_data):
        sw = _sweep(item, kind, labels, source, f"sweeps[{i}]")
        if any(o.setting == sw.setting for o in sweeps):
            raise _fail(source, f"sweeps[{i}].setting", f"{sw.setting!r} is swept twice")
        sweeps.append(sw)
    by_setting = {sw.setting: sw for sw in sweeps}
    for i, c in enumerate(thesis):
        if c.condition is None:
            continue
        if c.condition not in by_setting:
            known = ", ".join(by_setting) or "none"
            raise _fail(
                source, f"thesis[{i}].condition", f"no sweep of {c.condition!r}; sweeps: {known}"
            )
        used = [c.run] + ([c.than] if c.than else [])
        if not set(used) <= set(by_setting[c.condition].runs):
            raise _fail(
                source,
                f"thesis[{i}].condition",
                f"the {c.condition} sweep does not re-run {', '.join(used)}",
            )
    return ExperimentSpec(
        name=str(top.get("name", source.stem)),
        figure=str(top.get("figure", "")),
        title=str(top.get("title", source.stem)),
        kind=kind,
        map=map_path,
        runs=tuple(runs),
        claims=claims,
        notes=str(top.get("notes", "")),
        source=source,
        thesis=thesis,
        sweeps=tuple(sweeps),
    )


def _claims(
    data: object, kind: str, labels: list[str], source: Path, field: str
) -> tuple[Claim, ...]:
    """The claims of list ``field`` (guarantees or thesis results)."""
    items = data or []
    if not isinstance(items, list):
        raise _fail(source, field, "expected a list of claims")
    allowed = _THESIS if kind == THESIS else _CLAIM
    out: list[Claim] = []
    for i, item in enumerate(items):
        where = f"{field}[{i}]"
        c = _mapping(item, source, where)
        _keys(c, allowed, source, where)
        need = ("run", "metric", "op") + (() if "than" in c else ("value",))
        need += ("quote",) if kind == THESIS else ()
        for key in need:
            if key not in c:
                raise _fail(source, where, f"missing key {key!r}")
        for key in ("run", "than"):
            if key in c and c[key] != "all" and c[key] not in labels:
                raise _fail(
                    source,
                    f"{where}.{key}",
                    f"no run labelled {c[key]!r}; runs: {', '.join(labels)}",
                )
        if c.get("than") == "all" or ("than" in c and c["run"] == "all"):
            raise _fail(source, f"{where}.than", "compares one run with another, not 'all'")
        if "than" in c and "value" in c:
            raise _fail(source, where, "give 'value' or 'than', not both")
        if c["op"] not in OPS:
            raise _fail(source, f"{where}.op", f"expected one of {' '.join(OPS)}, got {c['op']!r}")
        value = c.get("value", 0.0)
        if not (isinstance(value, str) or _finite_number(value)):
            raise _fail(source, f"{where}.value", f"expected a number or a name, got {value!r}")
        if isinstance(value, str) and c["op"] not in ("==", "!="):
            raise _fail(source, f"{where}.op", "a name can only be compared with == or !=")
        condition = c.get("condition")
        if condition is not None and not (isinstance(condition, str) and condition):
            raise _fail(
                source, f"{where}.condition", f"expected a swept setting's name, got {condition!r}"
            )
        rel_tol = c.get("rel_tol")
        if rel_tol is not None:
            if not (_finite_number(rel_tol) and rel_tol >= 0):
                raise _fail(source, f"{where}.rel_tol", f"expected a number >= 0, got {rel_tol!r}")
            if "than" not in c or c["op"] != "==":
                raise _fail(source, f"{where}.rel_tol", "needs 'than' and op '=='")
        out.append(
            Claim(
                run=str(c["run"]),
                metric=str(c["metric"]),
                op=str(c["op"]),
                value=value if isinstance(value, str) else float(value),
                why=" ".join(str(c.get("why", "")).split()),
                kind=kind,
                than=str(c["than"]) if "than" in c else None,
                quote=" ".join(str(c.get("quote", "")).split()),
                reason=" ".join(str(c.get("reason", "")).split()),
                condition=condition,
                rel_tol=None if rel_tol is None else float(rel_tol),
            )
        )
    return tuple(out)


def _sweep(data: object, kind: str, labels: list[str], source: Path, where: str) -> SweepDef:
    """One sweep: ``setting`` from ``from`` to ``to`` (inclusive) by ``step``."""
    d = _mapping(data, source, where)
    _keys(d, _SWEEP, source, where)
    for key in ("setting", "from", "to", "step", "runs"):
        if key not in d:
            raise _fail(source, where, f"missing key {key!r}")
    setting = d["setting"]
    if setting not in KIND_SETTINGS[kind]:
        raise _fail(
            source,
            f"{where}.setting",
            f"{kind} runs have no setting {_short(repr(setting))}; "
            f"known: {', '.join(KIND_SETTINGS[kind])}",
        )
    for key in ("from", "to", "step"):
        if not _finite_number(d[key]):
            raise _fail(source, f"{where}.{key}", f"expected a number, got {_short(repr(d[key]))}")
    lo, hi, step = float(d["from"]), float(d["to"]), float(d["step"])
    if step <= 0 or hi < lo:
        raise _fail(
            source, where, f"expected from <= to and step > 0, got {lo:g}, {hi:g}, {step:g}"
        )
    n = math.floor((hi - lo) / step + 1e-9) + 1
    if n > MAX_SWEEP_VALUES:
        raise _fail(source, where, f"{n} values; at most {MAX_SWEEP_VALUES}")
    runs = d["runs"]
    if not isinstance(runs, list) or not runs or not all(isinstance(r, str) for r in runs):
        raise _fail(source, f"{where}.runs", "expected a list of run labels")
    for r in runs:
        if r not in labels:
            raise _fail(
                source, f"{where}.runs", f"no run labelled {r!r}; runs: {', '.join(labels)}"
            )
    values = tuple(round(lo + i * step, 12) for i in range(n))
    why = " ".join(str(d.get("why", "")).split())
    return SweepDef(setting=setting, values=values, runs=tuple(runs), why=why)


def load_experiment(path: Path) -> ExperimentSpec:
    """Load and validate an experiment spec file.

    Raises
    ------
    ConfigError
        One line naming the file, the field and what was expected.
    """
    try:
        data = load_yaml(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError(f"{path}: cannot read the spec: {err.__class__.__name__}") from None
    except DuplicateKeyError as err:
        raise ConfigError(f"{path}: {err}") from None
    except Exception as err:  # PyYAML also raises RecursionError, ValueError... on bad input
        first = str(err).strip().splitlines()[0] if str(err).strip() else "invalid YAML"
        raise ConfigError(f"{path}: not valid YAML: {_short(first, 200)}") from None
    return parse_experiment(data, path)
