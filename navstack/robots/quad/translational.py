"""Translational quad-rotor model (thesis 4.1): a double integrator per axis.

``p̈_i = u_i - δ_i`` with ``|u_i| <= u_i,max`` and ``|δ_i| <= α_i`` (4.1), plus the velocity
cut-off the thesis's simulations use (section 6.1): each velocity component is held within
``±v_i,max``. The step is exact for a command and a disturbance held over the tick (the cut-off
included: an axis that reaches its limit inside the tick coasts at it for the rest).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad.laws_kernel import integrate

Array = NDArray[np.float64]
Vec3 = tuple[float, float, float]


def _vec3(name: str, value: Vec3, *, allow_zero: bool = False) -> None:
    if len(value) != 3 or not all(math.isfinite(x) for x in value):
        raise ConfigError(f"{name} must be 3 finite numbers, got {value}")
    if any(x < 0 or (x == 0 and not allow_zero) for x in value):
        raise ConfigError(f"{name} must be {'>= 0' if allow_zero else '> 0'}, got {value}")


@dataclass(frozen=True, kw_only=True)
class TranslationalConfig:
    """Limits of the translational model.

    Attributes
    ----------
    u_max : tuple of 3 float
        Per-axis acceleration limits ``u_i,max``, m/s² (each > 0).
    v_max : tuple of 3 float or None
        Per-axis velocity cut-off, m/s (each > 0); None: no cut-off.
    alpha : tuple of 3 float
        Per-axis disturbance bounds ``α_i``, m/s² (each >= 0; the thesis writes metres).
    """

    u_max: Vec3
    v_max: Vec3 | None
    alpha: Vec3

    def __post_init__(self) -> None:
        _vec3("u_max", self.u_max)
        if self.v_max is not None:
            _vec3("v_max", self.v_max)
        _vec3("alpha", self.alpha, allow_zero=True)

    @property
    def alpha_max(self) -> float:
        """``α_max = ||α||``, m/s² (section 5.1)."""
        return math.sqrt(sum(a * a for a in self.alpha))


@dataclass(frozen=True, slots=True)
class TranslationalState:
    """Position (m) and velocity (m/s), each shape (3,), world frame, z up."""

    position: Array
    velocity: Array


_NO_DELTA = np.zeros(3)


class TranslationalModel:
    """The double integrator (4.1) with saturation and velocity cut-off.

    Parameters
    ----------
    config : TranslationalConfig
        Limits.
    """

    def __init__(self, config: TranslationalConfig) -> None:
        self.config = config
        self.u_max = np.asarray(config.u_max, dtype=float)
        vmax = config.v_max if config.v_max is not None else (math.inf,) * 3
        self._vmax = np.asarray(vmax, dtype=np.float64)

    @property
    def v_cut(self) -> Array:
        """Per-axis velocity cut-off as the kernels take it, m/s, shape (3,) (inf: none)."""
        return self._vmax

    def initial(self, position: Array) -> TranslationalState:
        """At rest at ``position`` (shape (3,), m)."""
        return TranslationalState(np.asarray(position, dtype=float).copy(), np.zeros(3))

    def step(
        self, state: TranslationalState, u: Array, dt: float, delta: Array | None = None
    ) -> TranslationalState:
        """Advance ``dt`` s under command ``u`` (clipped to ±u_max) and disturbance ``δ``.

        Parameters
        ----------
        state : TranslationalState
            Current state.
        u : ndarray, shape (3,)
            Commanded acceleration, m/s².
        dt : float
            Step, s.
        delta : ndarray, shape (3,), optional
            Input disturbance δ of (4.1), m/s² (``p̈ = u - δ``); zero if omitted.

        Returns
        -------
        TranslationalState
            The state after ``dt``.
        """
        out_p, out_v = integrate(
            np.asarray(state.position, dtype=np.float64),
            np.asarray(state.velocity, dtype=np.float64),
            np.asarray(u, dtype=np.float64),
            _NO_DELTA if delta is None else np.asarray(delta, dtype=np.float64),
            float(dt),
            self.u_max,
            self._vmax,
        )
        return TranslationalState(out_p, out_v)


DisturbanceKind = Literal["uniform", "constant", "none"]


@dataclass(frozen=True, kw_only=True)
class InputDisturbance:
    """Bounded input disturbance ``|δ_i| <= α_i`` of (4.1).

    Attributes
    ----------
    alpha : tuple of 3 float
        Bounds, m/s².
    kind : {"uniform", "constant", "none"}
        ``"uniform"``: a fresh uniform draw in ``[-α_i, α_i]`` every tick; ``"constant"``: one
        draw per run at a corner ``±α_i`` (the worst case for the steady-state error);
        ``"none"``: zero.
    """

    alpha: Vec3
    kind: DisturbanceKind = "uniform"

    def __post_init__(self) -> None:
        _vec3("alpha", self.alpha, allow_zero=True)
        if self.kind not in ("uniform", "constant", "none"):
            raise ConfigError(f"disturbance kind must be uniform/constant/none, got {self.kind}")

    def sample(self, rng: np.random.Generator, n: int) -> Array:
        """``n`` realisations, shape (n, 3), m/s², drawn from ``rng``."""
        a = np.asarray(self.alpha, dtype=float)
        if self.kind == "none":
            return np.zeros((n, 3))
        if self.kind == "constant":
            return np.tile(a * rng.choice([-1.0, 1.0], size=3), (n, 1))
        return np.asarray(rng.uniform(-a, a, size=(n, 3)), dtype=np.float64)
