"""Checking and drawing the parameters of a Monte Carlo spec.

Every check raises :class:`~navstack.errors.ConfigError` with one line, ``file: field:
message``. A numeric parameter is either fixed (a number) or drawn per trial::

    disturbance_bound: 0.03                  # fixed
    disturbance_bound: {uniform: [0, 0.03]}  # uniform on [lo, hi]
    sensor_noise: {choice: [0, 0.005, 0.01]} # one of the values, equally likely
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping
from typing import Any, NoReturn

import numpy as np

from navstack.errors import ConfigError


class Where:
    """Where a value sits in a spec file, for one-line error messages.

    Parameters
    ----------
    source : str
        The spec file.
    field : str
        Dotted path of the field, e.g. ``"params.unplanned.count"``.
    """

    def __init__(self, source: str, field: str = "") -> None:
        self.source = source
        self.field = field

    def key(self, name: object) -> Where:
        """The field ``name`` inside this one."""
        return Where(self.source, f"{self.field}.{name}" if self.field else str(name))

    def index(self, i: int) -> Where:
        """Item ``i`` of this list field."""
        return Where(self.source, f"{self.field}[{i}]")

    def fail(self, message: str) -> NoReturn:
        """Raise a :class:`ConfigError` ``source: field: message``."""
        where = f"{self.source}: {self.field}" if self.field else self.source
        raise ConfigError(f"{where}: {message}")


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for a close match among ``known``, else an empty string."""
    close = difflib.get_close_matches(name, list(known), n=2, cutoff=0.6)
    return f" (did you mean {' or '.join(map(repr, close))}?)" if close else ""


def check_keys(data: Mapping[str, Any], allowed: Iterable[str], where: Where) -> None:
    """Fail on the first key of ``data`` not in ``allowed``, with a did-you-mean."""
    allowed = sorted(allowed)
    for key in data:
        if key not in allowed:
            where.key(key).fail(
                f"unknown key {key!r}{did_you_mean(str(key), allowed)}; "
                f"allowed: {', '.join(allowed)}"
            )


def mapping(value: object, where: Where) -> Mapping[str, Any]:
    """``value`` as a mapping with string keys, or fail."""
    if not isinstance(value, Mapping) or not all(isinstance(k, str) for k in value):
        where.fail(f"expected a mapping, got {_show(value)}")
    return value


def number(value: object, where: Where, *, minimum: float | None = None) -> float:
    """``value`` as a finite float (``>= minimum`` if given), or fail."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        where.fail(f"expected a finite number, got {_show(value)}")
    try:
        x = float(value)  # an int beyond the float range overflows here
    except OverflowError:
        where.fail(f"expected a finite number, got an integer of {len(str(value))} digits")
    if not math.isfinite(x):
        where.fail(f"expected a finite number, got {_show(value)}")
    if minimum is not None and x < minimum:
        where.fail(f"expected a number >= {minimum:g}, got {x:g}")
    return x


def whole(value: object, where: Where, *, minimum: int = 0, maximum: int | None = None) -> int:
    """``value`` as an int ``>= minimum`` (and ``<= maximum`` if given), or fail."""
    if isinstance(value, bool) or not isinstance(value, int):
        where.fail(f"expected a whole number, got {_show(value)}")
    if value < minimum:
        where.fail(f"expected a whole number >= {minimum}, got {_show(value)}")
    if maximum is not None and value > maximum:
        where.fail(f"expected a whole number <= {maximum}, got {_show(value)}")
    return value


def flag(value: object, where: Where) -> bool:
    """``value`` as a bool, or fail."""
    if not isinstance(value, bool):
        where.fail(f"expected true or false, got {_show(value)}")
    return value


def names(value: object, where: Where) -> tuple[str, ...]:
    """A name or a non-empty list of names."""
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or not items or not all(isinstance(v, str) for v in items):
        where.fail(f"expected a name or a list of names, got {_show(value)}")
    if len(set(items)) != len(items):
        where.fail("names must not repeat")
    return tuple(items)


def check_number_param(
    value: object, where: Where, *, minimum: float | None = None, maximum: float | None = None
) -> object:
    """Check a fixed-or-drawn numeric parameter (see the module docstring); return it as is."""
    if isinstance(value, Mapping):
        check_keys(value, ("uniform", "choice"), where)
        if len(value) != 1:
            where.fail("expected one of uniform: [lo, hi] or choice: [values]")
        ((kind, arg),) = value.items()
        if not isinstance(arg, list) or not arg:
            where.key(kind).fail(f"expected a list, got {_show(arg)}")
        vals = [number(v, where.key(kind).index(i)) for i, v in enumerate(arg)]
        if kind == "uniform" and (len(vals) != 2 or vals[0] > vals[1]):
            where.key(kind).fail(f"expected [lo, hi] with lo <= hi, got {arg}")
    else:
        vals = [number(value, where)]
    for v in vals:
        if minimum is not None and v < minimum:
            where.fail(f"expected values >= {minimum:g}, got {v:g}")
        if maximum is not None and v > maximum:
            where.fail(f"expected values <= {maximum:g}, got {v:g}")
    return value


def draw_number(value: object, rng: np.random.Generator) -> float:
    """One draw of a parameter checked by :func:`check_number_param`.

    A fixed value consumes no randomness, so fixing one parameter does not change the draws
    of the others.
    """
    if isinstance(value, Mapping):
        ((kind, arg),) = value.items()
        if kind == "uniform":
            lo, hi = float(arg[0]), float(arg[1])
            return lo if lo == hi else float(rng.uniform(lo, hi))
        return float(arg[int(rng.integers(len(arg)))])
    return float(value)  # type: ignore[arg-type]


def number_range(value: object) -> tuple[float, float]:
    """Smallest and largest value a checked parameter can take."""
    if isinstance(value, Mapping):
        ((_, arg),) = value.items()
        return float(min(arg)), float(max(arg))
    v = float(value)  # type: ignore[arg-type]
    return v, v


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
