"""Experiment specs: one YAML file per thesis figure, loaded into :class:`ExperimentSpec`.

Format (paths relative to the spec file)::

    name: fig3_5                      # optional, default: the file stem
    figure: "3.5/3.6"                 # the thesis figure(s) it reproduces
    title: Bug Trap, RRT + shared control
    kind: unicycle                    # unicycle | teleop | quad
    map: ../maps/bug_trap.yaml
    defaults: {law: saturation, planner: rrt, seed: 0}   # settings shared by every run
    runs:                             # at least one; each a label plus its own settings
      - {label: rrt + shared control}
      - {label: controller alone, planner: none}
    claims:                           # what the figure shows, checked as numbers
      - {run: rrt + shared control, metric: status, op: "==", value: reached_goal}
      - {run: all, metric: min_clearance_minus_r, op: ">=", value: 0.0}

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
    ),
    "teleop": ("law", "seed", "script", "duration"),
    "quad": ("scenario", "plant", "seed", "duration", "preset", "planner", "follow", "slide"),
}
"""Settings each experiment kind accepts (in ``defaults`` and in every run)."""

OPS = (">=", "<=", ">", "<", "==", "!=")
_TOP = ("name", "figure", "title", "kind", "map", "defaults", "runs", "claims", "notes")
_CLAIM = ("run", "metric", "op", "value", "why")

Scalar = float | int | str | bool | None


@dataclass(frozen=True, kw_only=True)
class RunDef:
    """One run of an experiment: a label and its settings (defaults merged in)."""

    label: str
    settings: dict[str, Scalar]


@dataclass(frozen=True, kw_only=True)
class Claim:
    """A statement of the thesis turned into a check on one metric.

    Attributes
    ----------
    run : str
        The run's label, or ``"all"`` (the claim must hold for every run).
    metric : str
        A key of the run's metrics (``status``, ``min_clearance_minus_r``, ...).
    op : str
        One of ``>=, <=, >, <, ==, !=``.
    value : float or str
        The bound (a number) or the expected value (a status name).
    why : str
        What the thesis says, in words.
    """

    run: str
    metric: str
    op: str
    value: float | str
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
        What is checked.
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
    claims: list[Claim] = []
    claims_data = top.get("claims", []) or []
    if not isinstance(claims_data, list):
        raise _fail(source, "claims", "expected a list of claims")
    for i, item in enumerate(claims_data):
        where = f"claims[{i}]"
        c = _mapping(item, source, where)
        _keys(c, _CLAIM, source, where)
        for key in ("run", "metric", "op", "value"):
            if key not in c:
                raise _fail(source, where, f"missing key {key!r}")
        if c["run"] != "all" and c["run"] not in labels:
            raise _fail(
                source, f"{where}.run", f"no run labelled {c['run']!r}; runs: {', '.join(labels)}"
            )
        if c["op"] not in OPS:
            raise _fail(source, f"{where}.op", f"expected one of {' '.join(OPS)}, got {c['op']!r}")
        value = c["value"]
        if not (isinstance(value, str) or _finite_number(value)):
            raise _fail(source, f"{where}.value", f"expected a number or a name, got {value!r}")
        if isinstance(value, str) and c["op"] not in ("==", "!="):
            raise _fail(source, f"{where}.op", "a name can only be compared with == or !=")
        claims.append(
            Claim(
                run=str(c["run"]),
                metric=str(c["metric"]),
                op=str(c["op"]),
                value=value if isinstance(value, str) else float(value),
                why=str(c.get("why", "")),
            )
        )
    return ExperimentSpec(
        name=str(top.get("name", source.stem)),
        figure=str(top.get("figure", "")),
        title=str(top.get("title", source.stem)),
        kind=kind,
        map=map_path,
        runs=tuple(runs),
        claims=tuple(claims),
        notes=str(top.get("notes", "")),
        source=source,
    )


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
