"""Fault injection: what the controller's proof assumes, broken one switch at a time.

:class:`FaultConfig` holds the switches (all off by default); each robot's wrappers
(:mod:`navstack.robots.unicycle.faults`, :mod:`navstack.robots.quad.faults`) apply them
without touching the closed loop (:class:`~navstack.sim.loop.Simulation`,
:func:`~navstack.robots.quad.loop.simulate_quad`):

- **dropout** ``k`` (ticks) at ``dropout_rate`` p: at each tick whose reading is delivered, a
  dropout starts with probability p; the next ``k`` readings then carry no detections (the
  metrics still see the true clearance). ``dropout_rate = 1`` gives the periodic pattern one
  reading delivered, ``k`` lost. The draws come from the fault stream of
  :func:`fault_rng`, never from the run's own generator. ``dropout_hold`` is the mitigation
  to compare against: the missed readings are flagged and the last delivered one is re-used.
- **latency** ``k`` (ticks): the controller gets the detections of the reading taken ``k``
  ticks ago (before the run: the one taken at the start, where the robot rests).
- **noise** s: the sensor's closest-point error bound becomes ``s`` times the stated bound
  :data:`STATED_NOISE_FRACTION` ``r`` (unicycle assumption 2, ``η <= 0.1 r``); the controller
  still assumes the run's own ``sensor_noise``. The noise is drawn as usual (the run's
  generator; only its size changes). Quad-rotor (exact sensing assumed): each sensed obstacle
  displaced by up to ``s`` × 0.1 r (:mod:`navstack.robots.quad.faults`).
- **disturbance** s: the realised disturbance bound becomes ``s`` times the stated bound;
  the controller still assumes the run's bound. Unicycle: the stated bound is
  :data:`THESIS_DISTURBANCE_BOUND` δ̄ = 0.03 m/s, rad/s, the realised disturbance of the
  thesis's experiments (section 3.1) and the run's default. It is *not* the controller's α:
  section 3.1 picks α = :data:`CONTROLLER_ALPHA` = 0.3 in the laws (2.19)/(2.25) "to bound"
  disturbances of ±0.03, and the proof's assumption is ``|δ_i| <= α`` of (2.15); so ``s`` =
  10 is the bound the controller is designed for. Quad-rotor: the preset's α_i of (4.1),
  which there is the disturbance bound itself. The draws are the run's own, scaled.
- **disturbance_hold** (true/false, with or without ``disturbance``): the disturbance is
  *held* instead of drawn afresh each tick: every component at ± its (possibly scaled) bound,
  the signs drawn once per run from the run's generator (:class:`HeldDisturbance`; the
  quad-rotor's ``disturbance="constant"``). A fresh draw per tick averages out over a braking
  manoeuvre; a held one does not, so it is the fault that finds where the margin really ends.
- **accel** s: the actuators deliver only a fraction ``s`` of what the proof needs. Unicycle
  (kinematic, (2.1)): the proof assumes any admissible command takes effect within one tick,
  i.e. accelerations up to ``2 v_limit / dt`` and ``2 ω_limit / dt`` (a full reversal in one
  tick); the fault rate-limits the delivered ``(ν, ω)`` to ``s`` times those
  (:class:`RateLimitedLayer`). Quad-rotor: the plant's ``u_max`` becomes ``s u_max`` while
  the controller brakes with the full ``u_max`` (its braking distance (5.2) assumes
  ``||U_n,max||``; below ``s min u_i,max = α_max`` even braking fails).
- **period** m: the controller recomputes every ``m`` physics ticks and holds its command
  (and diagnostics) in between (:class:`HeldCommandLayer`); it is told the true period
  ``m dt``, so the fault is a slower loop, not a mis-scaled one (unicycle assumption 4:
  ``m dt <= 0.05 s``). Physics and metrics stay at ``dt``.

The wrappers keep per-run state (a dropout in progress, the latency queue): build new ones
for every run (:func:`~navstack.robots.unicycle.scenario.run_unicycle` and
:func:`~navstack.robots.quad.scenario.run_quad` do).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from navstack.errors import ConfigError
from navstack.registry import unknown_name_message

__all__ = [
    "CONTROLLER_ALPHA",
    "FAULT_NAMES",
    "STATED_NOISE_FRACTION",
    "THESIS_DISTURBANCE_BOUND",
    "DropoutLatency",
    "FaultConfig",
    "fault_rng",
    "parse_fault_option",
]

STATED_NOISE_FRACTION = 0.1
"""The stated sensor-noise bound as a fraction of r (unicycle assumption 2,
:class:`~navstack.robots.unicycle.assumptions.UnicycleAssumptions` ``noise_fraction``)."""

THESIS_DISTURBANCE_BOUND = 0.03
"""δ̄, the realised disturbance bound of the thesis's unicycle experiments (section 3.1,
"disturbances of ±0.03"), m/s and rad/s: the unicycle runs' default and the unit of its
disturbance fault. Not the controller's α (:data:`CONTROLLER_ALPHA`)."""

CONTROLLER_ALPHA = 0.3
"""α of the unicycle laws (2.19)/(2.25) as section 3.1 sets it (``SaturationGains.alpha``,
``SensorNoiseGains.alpha``), m/s and rad/s: the bound the controller is designed for and the
proof assumes (``|δ_i| <= α`` of (2.15)), ten times :data:`THESIS_DISTURBANCE_BOUND`."""

FAULT_STREAM = 0xFA17
"""Second word of the fault generator's seed (:func:`fault_rng`)."""

_WHOLE = ("dropout", "latency", "period")
_FLAGS = ("dropout_hold", "disturbance_hold")


@dataclass(frozen=True, kw_only=True)
class FaultConfig:
    """The fault switches of one run (module docstring); the defaults inject nothing.

    Attributes
    ----------
    dropout : int
        Length of each dropout, ticks (0: off).
    dropout_rate : float
        Probability per delivered reading that a dropout starts, in (0, 1].
    dropout_hold : bool
        A mitigation, not a fault: the missed readings are flagged and the stack re-uses the
        last delivered one (stale by up to ``dropout`` ticks) instead of seeing no obstacle.
    latency : int
        Detections delivered this many ticks late (0: off).
    noise : float or None
        Sensor noise bound as a multiple of ``0.1 r`` (None: the run's own).
    disturbance : float or None
        Realised disturbance bound as a multiple of the stated bound (unicycle: δ̄ = 0.03;
        quad-rotor: the preset's α_i) (None: the run's own).
    disturbance_hold : bool
        The realised disturbance held at ± its bound for the whole run (signs drawn once)
        instead of a fresh uniform draw each tick.
    accel : float or None
        Actuator capability as a fraction of what the proof needs, in (0, 1] (None: full).
    period : int
        Control period as a multiple of the physics tick (1: off).
    """

    dropout: int = 0
    dropout_rate: float = 0.02
    dropout_hold: bool = False
    latency: int = 0
    noise: float | None = None
    disturbance: float | None = None
    disturbance_hold: bool = False
    accel: float | None = None
    period: int = 1

    def __post_init__(self) -> None:
        for n in _WHOLE:
            v = getattr(self, n)
            low = 1 if n == "period" else 0
            if isinstance(v, bool) or not isinstance(v, int) or v < low:
                raise ConfigError(f"fault {n} must be a whole number >= {low} of ticks, got {v!r}")
        for n in ("dropout_hold", "disturbance_hold"):
            if not isinstance(getattr(self, n), bool):
                raise ConfigError(f"fault {n} must be true or false, got {getattr(self, n)!r}")
        p = self.dropout_rate
        if isinstance(p, bool) or not isinstance(p, int | float) or not 0 < p <= 1:
            raise ConfigError(f"fault dropout_rate must be a probability in (0, 1], got {p!r}")
        for n in ("noise", "disturbance"):
            v = getattr(self, n)
            if v is not None and (
                isinstance(v, bool)
                or not isinstance(v, int | float)
                or not (math.isfinite(v) and v >= 0)
            ):
                raise ConfigError(f"fault {n} must be a finite multiple >= 0, got {v!r}")
        a = self.accel
        if a is not None and (
            isinstance(a, bool) or not isinstance(a, int | float) or not (0 < a <= 1)
        ):
            raise ConfigError(f"fault accel must be a fraction in (0, 1], got {a!r}")

    @property
    def active(self) -> tuple[str, ...]:
        """Names of the faults switched on, in :data:`FAULT_NAMES` order."""
        out = []
        if self.dropout > 0:
            out.append("dropout")
        if self.latency > 0:
            out.append("latency")
        for n in ("noise", "disturbance", "accel"):
            if getattr(self, n) is not None:
                out.append(n)
            if n == "disturbance" and self.disturbance_hold:
                out.append("disturbance_hold")
        if self.period > 1:
            out.append("period")
        return tuple(out)

    @property
    def outside_assumptions(self) -> bool:
        """Whether an active fault breaks a stated assumption (a held δ within its bound,
        ``disturbance_hold`` alone, does not)."""
        return any(n != "disturbance_hold" for n in self.active)

    def as_dict(self) -> dict[str, float | int | bool]:
        """The switches that differ from the defaults (JSON-ready; ``{}``: no fault)."""
        out: dict[str, float | int] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if v != f.default:
                out[f.name] = v
        if self.dropout == 0:
            out.pop("dropout_rate", None)
            out.pop("dropout_hold", None)
        return out

    @property
    def label(self) -> str:
        """Compact ``name=value`` list, e.g. ``"dropout=10,latency=2"``; ``"none"``."""
        d = self.as_dict()
        return ",".join(f"{k}={v:g}" for k, v in d.items()) if d else "none"

    def reasons(self, dt: float) -> list[str]:
        """One line per active fault, naming it and its size (for ``assumptions()``).

        ``disturbance_hold`` alone has none: a held δ within its bound is one of the
        realisations the assumptions allow (with ``disturbance`` above 1 the scale is named).
        """
        out = []
        if self.dropout > 0:
            out.append(
                f"fault dropout: {self.dropout} tick(s) at {self.dropout_rate:g}/tick "
                "(detections assumed every tick)"
                + ("; the last reading held through it" if self.dropout_hold else "")
            )
        if self.latency > 0:
            out.append(f"fault latency: detections {self.latency} tick(s) old")
        if self.noise is not None:
            out.append(f"fault noise: bound {self.noise:g} x {STATED_NOISE_FRACTION:g} r")
        if self.disturbance is not None:
            out.append(f"fault disturbance: bound {self.disturbance:g} x the stated bound")
        if self.accel is not None:
            out.append(f"fault accel: {self.accel:g} x the acceleration the proof needs")
        if self.period > 1:
            out.append(f"fault period: control period {self.period} x {dt:g} s")
        return out


FAULT_NAMES: tuple[str, ...] = tuple(f.name for f in fields(FaultConfig))
"""The switch names (``--fault NAME=VALUE``, a spec's ``faults:`` keys)."""


def faults_from_mapping(data: Mapping[str, object]) -> FaultConfig:
    """A :class:`FaultConfig` from ``{name: value}`` (whole floats accepted for tick counts).

    Raises
    ------
    ConfigError
        An unknown name (with a did-you-mean) or a bad value, in one line.
    """
    kw: dict[str, Any] = {}
    for name, value in data.items():
        if name not in FAULT_NAMES:
            raise ConfigError(unknown_name_message("fault", str(name), list(FAULT_NAMES)))
        if name in _FLAGS and not isinstance(value, bool) and value in (0, 1):
            value = bool(value)  # --fault dropout_hold=1
        if (
            name in _WHOLE
            and isinstance(value, float)
            and math.isfinite(value)
            and value == math.floor(value)
        ):
            value = int(value)
        kw[name] = value
    return FaultConfig(**kw)


def parse_fault_option(text: str) -> tuple[str, float | int | bool]:
    """``"dropout=5"`` -> ``("dropout", 5)`` (the CLI's ``--fault``); a flag fault takes
    ``true``/``false`` (or 1/0): ``"disturbance_hold=true"`` -> ``("disturbance_hold", True)``.

    Raises
    ------
    ConfigError
        Not ``NAME=NUMBER`` (``NAME=true|false`` for a flag), or an unknown name.
    """
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep:
        raise ConfigError(f"fault {text!r}: expected NAME=VALUE, e.g. dropout=5")
    if name not in FAULT_NAMES:
        raise ConfigError(unknown_name_message("fault", name, list(FAULT_NAMES)))
    if name in _FLAGS:
        flag = value.strip().lower()
        if flag in ("true", "false"):
            return name, flag == "true"
        try:
            on = float(flag)
        except ValueError:
            on = math.nan
        if on not in (0.0, 1.0):
            raise ConfigError(f"fault {name}: expected true or false, got {value.strip()!r}")
        return name, on == 1.0
    try:
        number = float(value)
    except ValueError:
        raise ConfigError(f"fault {name}: expected a number, got {value.strip()!r}") from None
    if name in _WHOLE and math.isfinite(number) and number == math.floor(number):
        return name, int(number)
    return name, number


def fault_rng(seed: int) -> np.random.Generator:
    """The fault stream of a run: seeded from ``(seed, FAULT_STREAM)``, independent of the
    run's own ``default_rng(seed)``."""
    return np.random.default_rng([int(seed), FAULT_STREAM])


class DropoutLatency:
    """The dropout and latency pattern over a sequence of readings (any reading type).

    Call :meth:`deliver` once per tick with that tick's reading; it returns the reading the
    controller gets, or ``None`` during a dropout.

    Parameters
    ----------
    faults : FaultConfig
        ``dropout``, ``dropout_rate`` and ``latency``.
    rng : numpy.random.Generator
        Source of the dropout draws (the fault stream).
    """

    def __init__(self, faults: FaultConfig, rng: np.random.Generator) -> None:
        self.faults = faults
        self.rng = rng
        self._queue: deque[object] = deque(maxlen=faults.latency + 1)
        self._blank = 0
        self._last: object | None = None

    def deliver(self, reading: object) -> object | None:
        """The delayed reading of this tick, or ``None`` while a dropout lasts (with
        ``dropout_hold``: the last delivered reading, ``None`` if there is none yet)."""
        self._queue.append(reading)
        out = self._queue[0]  # the reading latency ticks ago (the first one early on)
        if self._blank > 0:
            self._blank -= 1
            return self._last if self.faults.dropout_hold else None
        f = self.faults
        if f.dropout > 0 and float(self.rng.random()) < f.dropout_rate:
            self._blank = f.dropout
        self._last = out
        return out
