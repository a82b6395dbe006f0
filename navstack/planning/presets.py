"""Named planner presets: the YAML files in the repository's ``planners/`` folder.

A preset is a :class:`~navstack.planning.config.PlannerConfig` written as a mapping of its
field names (``params`` as a mapping of OMPL parameter names), plus an optional
``description``. ``load_preset("rrt")`` reads
``planners/rrt.yaml``; a value that names an existing ``.yaml`` file is read from there.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from pathlib import Path
from typing import Any

import yaml

from navstack.errors import ConfigError, UnknownNameError
from navstack.planning.config import PlannerConfig
from navstack.registry import unknown_name_message
from navstack.yamlsafe import DuplicateKeyError, load_yaml

PRESET_DIR = Path(__file__).resolve().parents[2] / "planners"
"""The repository's ``planners/`` folder."""

_FIELDS = {f.name: f for f in dataclasses.fields(PlannerConfig)}
_NULLABLE = {"range", "iterations", "effort", "turning_radius"}


def preset_names(directory: Path = PRESET_DIR) -> list[str]:
    """Names of the presets in ``directory``, sorted."""
    return sorted(p.stem for p in directory.glob("*.yaml"))


def _as_float(value: float) -> float:
    """``float(value)``, or infinity for an int too large for a float."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _value(source: str, key: str, value: Any) -> Any:
    kind = _FIELDS[key].type
    if value is None and key in _NULLABLE:
        return None
    if key in ("algorithm", "state_space"):
        if not isinstance(value, str):
            raise ConfigError(f"{source}: {key}: expected a name, got {value!r}")
        return value
    if key == "params":
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            raise ConfigError(
                f"{source}: params: expected a mapping of OMPL parameter names to values, "
                f"got {value!r}"
            )
        for k, v in value.items():
            if not isinstance(v, bool | int | float) or not math.isfinite(_as_float(v)):
                raise ConfigError(f"{source}: params.{k}: expected a finite number, got {v!r}")
        return tuple(sorted(value.items()))
    if isinstance(value, bool):
        if "bool" in str(kind):
            return value
        raise ConfigError(f"{source}: {key}: expected a number, got {value!r}")
    if "bool" in str(kind):
        raise ConfigError(f"{source}: {key}: expected true or false, got {value!r}")
    if key in ("iterations", "effort"):
        if not isinstance(value, int):
            raise ConfigError(f"{source}: {key}: expected a whole number, got {value!r}")
        return value
    if not isinstance(value, int | float) or not math.isfinite(_as_float(value)):
        raise ConfigError(f"{source}: {key}: expected a finite number, got {value!r}")
    return float(value)


def parse_preset(data: object, source: str = "<memory>") -> PlannerConfig:
    """A :class:`PlannerConfig` from the mapping ``data`` (a loaded preset file).

    Raises
    ------
    ConfigError
        One line naming the file, the key and what was expected.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping of planner settings")
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        if key == "description":
            continue
        if key not in _FIELDS:
            allowed = sorted([*_FIELDS, "description"])
            close = difflib.get_close_matches(str(key), allowed, n=2, cutoff=0.6)
            hint = f" (did you mean {' or '.join(map(repr, close))}?)" if close else ""
            raise ConfigError(f"{source}: unknown key {key!r}{hint}; allowed: {', '.join(allowed)}")
        kwargs[key] = _value(source, key, value)
    try:
        return PlannerConfig(**kwargs)
    except ConfigError as err:
        raise ConfigError(f"{source}: {err}") from None


def load_preset(name: str, directory: Path = PRESET_DIR) -> PlannerConfig:
    """The preset ``name`` from ``directory`` (or the YAML file ``name`` names).

    Raises
    ------
    UnknownNameError
        No such preset; the message lists the known ones and close matches.
    ConfigError
        The preset file is malformed.
    """
    path = Path(name)
    if not (path.suffix in (".yaml", ".yml") and path.is_file()):
        path = directory / f"{name}.yaml"
        if not path.is_file():
            raise UnknownNameError(unknown_name_message("planner", name, preset_names(directory)))
    try:
        data = load_yaml(path.read_text(encoding="utf-8"))
    except DuplicateKeyError as err:
        raise ConfigError(f"{path}: {err}") from None
    except Exception as err:  # OSError, UnicodeDecodeError, YAMLError, RecursionError...
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        first = first if len(first) <= 200 else first[:197] + "..."
        raise ConfigError(f"{path}: cannot read the preset: {first}") from None
    return parse_preset(data, str(path))


def preset_description(name: str, directory: Path = PRESET_DIR) -> str:
    """The ``description`` line of a preset (empty if it has none)."""
    try:
        data = load_yaml((directory / f"{name}.yaml").read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError, yaml.YAMLError):
        return ""
    return str(data.get("description", "")) if isinstance(data, dict) else ""
