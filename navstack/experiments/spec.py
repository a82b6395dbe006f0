"""Monte Carlo specs: the YAML file of ``navstack montecarlo SPEC``.

A spec names a trial kind, the scenarios (map files), laws and planners to combine, how
many trials each combination gets and what varies per trial::

    name: bug_trap_1000
    description: Bug Trap, random unplanned obstacles, disturbance within δ̄ = 0.03
    kind: unicycle_mission        # a name in navstack.experiments.kinds.unicycle.TRIAL_KINDS
    master_seed: 2020
    trials: 1000                  # per combination of scenario x law x planner
    batch_size: 25                # trials per task sent to a worker
    scenarios: [maps/bug_trap.yaml]
    laws: [saturation]
    planners: [rrt]               # presets in planners/; "none": the controller alone
    layers: [shared, cbf]         # optional: avoidance layers by name (default [shared])
    params:                       # the kind's parameters, fixed or drawn per trial
      disturbance_bound: {uniform: [0, 0.03]}
      unplanned: {placement: random, count: 5, radius: {uniform: [0.5, 0.8]}}
    overrides:                    # optional: parameters of single trials, by index
      17: {sensor_noise: 0.01}

Trial ``i`` belongs to combination ``i mod C`` (C combinations, in the order scenarios x
laws x planners x layers), so a batch cut short still covers every combination. The layers of
a combination share their seeds: trial ``i`` is seeded as trial ``k B + b`` of the spec
without the layer axis (``B`` combinations, ``b`` the combination's index among them, ``k =
i // C``), so the same trial of two layers differs only in the layer (and a spec with one
layer is seeded exactly as before). Scenario paths are
read relative to the spec's folder, then the current folder, then the repository root.

The spec hash identifies the results: it covers the name, the kind, the master seed, every
combination's parameters and the contents of its map and planner preset (not the paths), and
the overrides. A combination's layer enters its parameters (``params["layer"]``) only when it
is not ``shared``, so specs without ``layers:`` keep their hashes. ``trials`` and
``batch_size`` are left out: raising ``trials`` extends a batch
already run (trial ``i``'s seeds depend on the master seed and ``i`` only).

Errors are one line, ``file: field: message``, with a did-you-mean for unknown keys and names.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from navstack.experiments import params as P
from navstack.experiments.kinds import TRIAL_KINDS, get_kind
from navstack.experiments.kinds.base import NO_PLANNER
from navstack.experiments.params import Where
from navstack.planning.presets import PRESET_DIR
from navstack.registry import unknown_name_message
from navstack.yamlsafe import DuplicateKeyError, load_yaml

REPO_ROOT = PRESET_DIR.parent
"""The repository root (scenario paths are also looked up from here)."""

MAX_TRIALS = 1_000_000
"""Most trials one spec may hold (``trials`` x combinations): a batch keeps its pending trial
list and its tasks in memory (about 1 kB per trial)."""

MAX_SEED = 2**63 - 1
"""Largest master seed: SQLite's INTEGER is a signed 64-bit number (``SeedSequence`` takes
any whole number >= 0)."""

MAX_NAME_LENGTH = 100
"""Longest spec name, characters (it names the default database file)."""

DEFAULT_LAYER = "shared"
"""The avoidance layer of a spec without ``layers:`` (the thesis's shared controller)."""

SPEC_KEYS = (
    "name",
    "description",
    "kind",
    "master_seed",
    "trials",
    "batch_size",
    "scenarios",
    "laws",
    "planners",
    "layers",
    "params",
    "overrides",
)


@dataclass(frozen=True, kw_only=True)
class Cell:
    """One combination of scenario, law and planner.

    Attributes
    ----------
    index : int
        Position among the spec's combinations.
    kind : str
        Trial kind name.
    scenario, law, planner : str
        Labels (the map's name, the law, the planner preset or ``"none"``).
    layer : str
        Avoidance layer name (``"shared"``: the thesis's shared controller).
    seed_cell, seed_cells, layers : int
        The combination's index without the layer axis, the number of such combinations and
        the number of layers (see :meth:`seed_index`).
    params : mapping
        The kind's checked parameters (JSON-ready, defaults filled in).
    context : object
        What the kind's ``prepare`` returned (e.g. the loaded map).
    """

    index: int
    kind: str
    scenario: str
    law: str
    planner: str
    params: Mapping[str, Any]
    context: Any
    layer: str = DEFAULT_LAYER
    seed_cell: int = -1
    seed_cells: int = 0
    layers: int = 1

    def seed_index(self, index: int) -> int:
        """The index trial ``index`` is seeded with: that of the same trial of the spec without
        the layer axis, so every layer of a combination gets the same seeds."""
        if self.seed_cells <= 0:
            return index
        return (index // (self.seed_cells * self.layers)) * self.seed_cells + self.seed_cell


@dataclass(frozen=True, kw_only=True)
class MonteCarloSpec:
    """A loaded and checked Monte Carlo spec (see the module docstring).

    Attributes
    ----------
    name, description, kind : str
        As in the file.
    master_seed : int
        Master seed of every trial's ``SeedSequence``.
    trials : int
        Trials per combination.
    batch_size : int
        Trials per task.
    cells : tuple of Cell
        The combinations.
    overrides : mapping of int to mapping
        Parameters of single trials, by index (checked when the trial runs).
    source : str
        The spec file.
    spec_hash : str
        16 hex digits identifying the results (see the module docstring).
    document : dict
        The spec as JSON-ready data (stored with the results).
    """

    name: str
    description: str
    kind: str
    master_seed: int
    trials: int
    batch_size: int
    cells: tuple[Cell, ...]
    overrides: Mapping[int, Mapping[str, Any]] = field(default_factory=dict)
    source: str = "<memory>"
    spec_hash: str = ""
    document: Mapping[str, Any] = field(default_factory=dict)

    @property
    def total(self) -> int:
        """Number of trials in the batch."""
        return self.trials * len(self.cells)

    def cell_of(self, index: int) -> Cell:
        """The combination trial ``index`` belongs to."""
        return self.cells[index % len(self.cells)]


def _resolve(path: str, base: Path, where: Where) -> str:
    p = Path(path)
    candidates = [p] if p.is_absolute() else [base / p, Path.cwd() / p, REPO_ROOT / p]
    for c in candidates:
        if c.is_file():
            return str(c.resolve())
    where.fail(f"no such map file {path!r}")


_UNHASHED = (("follow", "waypoints"), ("replan", False), ("slide", False))
"""Parameters left out of the spec hash at these values: the one plan followed waypoint by
waypoint and the quad-rotor's avoidance without its slide, the behaviour before path
following, replanning and the slide existed. A committed spec that sets them keeps the hash
(and the trials) of its committed report."""


def _hashed(params: dict[str, Any]) -> dict[str, Any]:
    """``params`` without the :data:`_UNHASHED` entries, and without how a plan is followed
    when there is no plan (``use_planner: false``)."""
    unplanned = params.get("use_planner") is False
    return {
        k: v
        for k, v in params.items()
        if (k, v) not in _UNHASHED and not (unplanned and k in ("follow", "replan"))
    }


def parse_spec(data: object, source: str = "<memory>", base: Path | None = None) -> MonteCarloSpec:
    """A :class:`MonteCarloSpec` from loaded YAML ``data``.

    Parameters
    ----------
    data : object
        The loaded YAML document.
    source : str
        File name for error messages.
    base : Path, optional
        Folder relative scenario paths are read from first (default: the current folder).

    Raises
    ------
    ConfigError, UnknownNameError
        One line naming the file, the field and the problem.
    """
    top = Where(source)
    doc = P.mapping(data, top)
    P.check_keys(doc, SPEC_KEYS, top)
    for key in ("name", "kind", "scenarios", "laws", "planners"):
        if key not in doc:
            top.fail(f"missing key {key!r}")
    name = doc["name"]
    if not isinstance(name, str) or not name.replace("_", "").replace("-", "").isalnum():
        top.key("name").fail(f"expected a name of letters, digits, '-' and '_', got {name!r:.60}")
    if len(name) > MAX_NAME_LENGTH or not name.isascii():
        top.key("name").fail(
            f"expected at most {MAX_NAME_LENGTH} ASCII letters, digits, '-' and '_', got "
            f"{len(name)} characters"
        )
    description = doc.get("description", "")
    if not isinstance(description, str):
        top.key("description").fail("expected a string")
    kind_name = doc["kind"]
    if not isinstance(kind_name, str) or kind_name not in TRIAL_KINDS:
        top.key("kind").fail(
            unknown_name_message("trial kind", str(kind_name), TRIAL_KINDS.names())
        )
    kind = get_kind(kind_name)
    master = P.whole(doc.get("master_seed", 0), top.key("master_seed"), maximum=MAX_SEED)
    trials = P.whole(doc.get("trials", 100), top.key("trials"), minimum=1, maximum=MAX_TRIALS)
    batch = P.whole(doc.get("batch_size", 20), top.key("batch_size"), minimum=1, maximum=MAX_TRIALS)
    scenarios = P.names(doc["scenarios"], top.key("scenarios"))
    laws = P.names(doc["laws"], top.key("laws"))
    planners = P.names(doc["planners"], top.key("planners"))
    layers = P.names(doc.get("layers", [DEFAULT_LAYER]), top.key("layers"))
    params = kind.check(
        P.mapping(doc.get("params", {}) or {}, top.key("params")), top.key("params")
    )
    if params.get("use_planner") is False:
        planners = (NO_PLANNER,)
    overrides = _overrides(doc.get("overrides", {}) or {}, kind.params, top.key("overrides"))

    combinations = len(scenarios) * len(laws) * len(planners) * len(layers)
    if trials * combinations > MAX_TRIALS:
        top.key("trials").fail(
            f"{trials} trials x {combinations} combination(s) = {trials * combinations}: at "
            f"most {MAX_TRIALS} trials per spec (split it into several specs)"
        )
    base = base or Path.cwd()
    cells: list[Cell] = []
    prints: list[object] = []
    for s_i, scenario in enumerate(scenarios):
        path = _resolve(scenario, base, top.key("scenarios").index(s_i))
        for law, planner, layer in itertools.product(laws, planners, layers):
            cell_params = dict(params)
            if planner == NO_PLANNER:
                cell_params["use_planner"] = False
            if layer != DEFAULT_LAYER:  # specs without layers: keep their hashes
                cell_params["layer"] = layer
            context = kind.prepare(path, law, planner, cell_params, top)
            label = getattr(getattr(context, "map", None), "name", Path(scenario).stem)
            cells.append(
                Cell(
                    index=len(cells),
                    kind=kind_name,
                    scenario=str(label),
                    law=law,
                    planner=planner,
                    params=cell_params,
                    context=context,
                    layer=layer,
                    seed_cell=len(cells) // len(layers),
                    seed_cells=len(scenarios) * len(laws) * len(planners),
                    layers=len(layers),
                )
            )
            prints.append([label, law, planner, _hashed(cell_params), kind.fingerprint(context)])
    document = {
        "name": name,
        "description": description,
        "kind": kind_name,
        "master_seed": master,
        "trials": trials,
        "batch_size": batch,
        "scenarios": list(scenarios),
        "laws": list(laws),
        "planners": list(planners),
        "layers": list(layers),
        "params": params,
        "overrides": {str(k): dict(v) for k, v in overrides.items()},
        "cells": prints,
    }
    identity = {
        "name": name,
        "kind": kind_name,
        "master_seed": master,
        "cells": prints,
        "overrides": document["overrides"],
    }
    text = json.dumps(identity, sort_keys=True, default=str)
    return MonteCarloSpec(
        name=name,
        description=description,
        kind=kind_name,
        master_seed=master,
        trials=trials,
        batch_size=batch,
        cells=tuple(cells),
        overrides=overrides,
        source=source,
        spec_hash=hashlib.sha256(text.encode()).hexdigest()[:16],
        document=document,
    )


def _overrides(
    value: object, allowed: Mapping[str, str], where: Where
) -> dict[int, Mapping[str, Any]]:
    if not isinstance(value, Mapping):
        where.fail(f"expected a mapping of trial index to parameters, got {value!r}")
    out: dict[int, Mapping[str, Any]] = {}
    for key, params in value.items():
        if isinstance(key, bool) or not isinstance(key, int) or key < 0:
            where.fail(f"expected trial indices (whole numbers >= 0) as keys, got {key!r}")
        entry = P.mapping(params, where.key(key))
        P.check_keys(entry, allowed, where.key(key))
        out[key] = dict(entry)
    return out


def load_spec(path: str | Path) -> MonteCarloSpec:
    """Load and check the Monte Carlo spec file ``path``.

    Raises
    ------
    ConfigError, UnknownNameError
        One line naming the file, the field and the problem.
    """
    p = Path(path)
    where = Where(str(path))
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        where.fail(f"cannot read the spec: {getattr(err, 'strerror', None) or err}")
    try:
        data = load_yaml(text)
    except DuplicateKeyError as err:
        where.fail(str(err))
    except (yaml.YAMLError, ValueError, RecursionError) as err:
        mark = getattr(err, "problem_mark", None)
        line = f"line {mark.line + 1}: " if mark is not None else ""
        problem = getattr(err, "problem", None) or type(err).__name__
        where.fail(f"{line}not valid YAML ({problem})")
    return parse_spec(data, str(path), p.parent)
