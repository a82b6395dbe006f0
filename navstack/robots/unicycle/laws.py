"""Control laws of thesis section 2.5 and the Lyapunov function (2.17).

Both laws map the robot-frame error ε (2.11) and the virtual target's velocities (ν_d, ω_d)
(2.13) to a command (ν, ω). The shared controller uses the same law in both modes; only the
target it is given (the goal, or the projected target of (2.8)) changes with ζ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from navstack.control.saturation import sigma
from navstack.errors import ConfigError
from navstack.kernels.jit import kernel
from navstack.registry import Registry

Error = tuple[float, float, float]


def lyapunov(eps: Error, ky: float) -> float:
    """V(ε) = ½(ε_x² + ε_y²) + (1 - cos ε_θ)/k_y (2.17), m²."""
    return float(lyapunov_value(float(eps[0]), float(eps[1]), float(eps[2]), float(ky)))


@kernel
def lyapunov_value(ex: float, ey: float, et: float, ky: float) -> float:
    """V(ε) of (2.17) for ε = (ε_x m, ε_y m, ε_θ rad), m²."""
    return 0.5 * (ex * ex + ey * ey) + (1.0 - math.cos(et)) / ky


def lyapunov_rate(
    eps: Error,
    command: tuple[float, float],
    nu_d: float,
    omega_d: float,
    ky: float,
    delta: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> float:
    """V̇ = ε_x ε̇_x + ε_y ε̇_y + sin(ε_θ) ε̇_θ / k_y along the error dynamics (2.15), m²/s."""
    ex, ey, et = eps
    v, w = command
    dex = w * ey - v + nu_d * math.cos(et) + delta[0]
    dey = -w * ex + nu_d * math.sin(et) + delta[1]
    det = omega_d - w + delta[2]
    return ex * dex + ey * dey + math.sin(et) * det / ky


@kernel
def _sgn(x: float) -> float:
    return float((x > 0) - (x < 0))


@kernel
def sensor_noise_command(
    ex: float,
    ey: float,
    et: float,
    nu_d: float,
    omega_d: float,
    kx: float,
    ky: float,
    ktheta: float,
    alpha: float,
    lam: float,
    v_max: float,
    omega_max: float,
) -> tuple[float, float]:
    """(2.19), then the cut-off of section 3.1: (ν m/s, ω rad/s) (gains as
    :class:`SensorNoiseGains`)."""
    a2 = alpha * alpha
    ey2 = ey * ey / (lam * lam)
    # (2.19)
    v = kx * ex + nu_d * math.cos(et) + a2 / lam * ex + a2 * _sgn(ex) * ey2
    st = math.sin(et)
    w = omega_d + nu_d * ky * ey + (ktheta + a2 / lam) * st + ky * a2 * ey2 * _sgn(st)
    return (min(max(v, -v_max), v_max), min(max(w, -omega_max), omega_max))


@kernel
def saturation_command(
    ex: float,
    ey: float,
    et: float,
    nu_d: float,
    omega_d: float,
    kx: float,
    ky: float,
    ktheta: float,
    alpha: float,
    c1: float,
    c2: float,
    v_max: float,
    omega_max: float,
) -> tuple[float, float]:
    """(2.25) with the sign kept in the robust terms: (ν m/s, ω rad/s) (gains as
    :class:`SaturationGains`)."""
    a = alpha
    st = math.sin(et)
    vff = v_max * sigma(nu_d)
    v = kx * sigma(ex) + vff * math.cos(et) + a * a * ex / (a * abs(ex) + c1)
    w = omega_max * sigma(omega_d) + vff * ky * ey + ktheta * st + a * a * st / (a * abs(st) + c2)
    return (v, w)


class TrackingLaw(Protocol):
    """What the shared controller needs of a control law."""

    name: str
    ky: float

    def command(self, eps: Error, nu_d: float, omega_d: float) -> tuple[float, float]:
        """(ν m/s, ω rad/s) for error ``eps`` and target velocities (ν_d m/s, ω_d rad/s)."""
        ...


def _check_positive(obj: object, names: tuple[str, ...]) -> None:
    for n in names:
        v = getattr(obj, n)
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(f"{type(obj).__name__}.{n} must be a positive number, got {v}")


@dataclass(frozen=True, kw_only=True)
class SensorNoiseGains:
    """Gains of the sensor-noise law (2.19); defaults are the thesis's Fig 3.1 values.

    Attributes
    ----------
    kx, ky, ktheta : float
        Positive gains k_x (1/s), k_y (1/m²·... as in (2.17)), k_θ (rad/s).
    alpha : float
        Noise bound α of (2.15), m/s.
    lam : float
        λ of (2.19), with λ ≪ α.
    v_max, omega_max : float
        Cut-off applied to the output (section 3.1), m/s and rad/s.
    """

    kx: float = 0.3
    ky: float = 0.4
    ktheta: float = 0.5
    alpha: float = 0.3
    lam: float = 0.03
    v_max: float = 0.8
    omega_max: float = math.pi / 2

    def __post_init__(self) -> None:
        _check_positive(self, ("kx", "ky", "ktheta", "alpha", "lam", "v_max", "omega_max"))


@dataclass(frozen=True, kw_only=True)
class SaturationGains:
    """Gains of the input-disturbance-and-saturation law (2.25); defaults from Fig 3.1/3.2.

    Attributes
    ----------
    kx, ky, ktheta : float
        Positive gains.
    alpha : float
        Disturbance bound α, m/s.
    c1, c2 : float
        Small positive constants of the robust terms.
    v_max, omega_max : float
        Saturation levels of the desired velocities, ν_max σ(ν_d) and ω_max σ(ω_d).
    """

    kx: float = 0.3
    ky: float = 0.4
    ktheta: float = 0.5
    alpha: float = 0.3
    c1: float = 0.01
    c2: float = 0.01
    v_max: float = 0.8
    omega_max: float = math.pi / 2

    def __post_init__(self) -> None:
        _check_positive(self, ("kx", "ky", "ktheta", "alpha", "c1", "c2", "v_max", "omega_max"))


class SensorNoiseLaw:
    """The sensor-noise law (2.19), cut off at ±v_max, ±omega_max as in section 3.1.

    Parameters
    ----------
    gains : SensorNoiseGains, optional
        Gains; the thesis's values by default.
    """

    name = "sensor_noise"

    def __init__(self, gains: SensorNoiseGains | None = None) -> None:
        self.gains = gains or SensorNoiseGains()
        self.ky = self.gains.ky

    def command(self, eps: Error, nu_d: float, omega_d: float) -> tuple[float, float]:
        """(2.19), then the cut-off of section 3.1."""
        g = self.gains
        v, w = sensor_noise_command(
            float(eps[0]), float(eps[1]), float(eps[2]), float(nu_d), float(omega_d),
            g.kx, g.ky, g.ktheta, g.alpha, g.lam, g.v_max, g.omega_max,
        )  # fmt: skip
        return (float(v), float(w))


class SaturationLaw:
    """The input-disturbance-and-saturation law (2.25).

    The robust terms keep their sign, ``α² ε_x / (α|ε_x| + c1)`` and
    ``α² sin ε_θ / (α|sin ε_θ| + c2)``: with the absolute values printed in (2.25) the step
    from (2.26) to (2.27) fails (the term would push ε_x away from 0 when ε_x < 0).

    Parameters
    ----------
    gains : SaturationGains, optional
        Gains; the thesis's values by default.
    """

    name = "saturation"

    def __init__(self, gains: SaturationGains | None = None) -> None:
        self.gains = gains or SaturationGains()
        self.ky = self.gains.ky

    def command(self, eps: Error, nu_d: float, omega_d: float) -> tuple[float, float]:
        """(2.25) with the sign kept in the robust terms."""
        g = self.gains
        v, w = saturation_command(
            float(eps[0]), float(eps[1]), float(eps[2]), float(nu_d), float(omega_d),
            g.kx, g.ky, g.ktheta, g.alpha, g.c1, g.c2, g.v_max, g.omega_max,
        )  # fmt: skip
        return (float(v), float(w))


LAWS: Registry[TrackingLaw] = Registry("law")
LAWS.register("sensor_noise")(SensorNoiseLaw)
LAWS.register("saturation")(SaturationLaw)


def make_law(name: str) -> TrackingLaw:
    """A law by registry name (``"sensor_noise"`` or ``"saturation"``) with the thesis's gains."""
    return LAWS.get(name)()


def ultimate_radius(law: TrackingLaw, forward_bound: float) -> float:
    """The goal distance at which a forward push held at its bound balances the law, m.

    The laws are ultimately bounded, not asymptotically stable, under a disturbance (the
    thesis's GUUB results after (2.21) and (2.27): V̇ < 0 only outside a ball): with a
    static goal (ν_d = ω_d = 0) the forward command on the goal's axis,
    ``ν(ε_x) = law.command((ε_x, 0, 0), 0, 0)[0]``, grows from 0, and a forward
    disturbance held at ``forward_bound`` stops the robot where ``ν(ε_x) = forward_bound``:
    short of the goal by that ``ε_x``. For the thesis's gains this is 3.6 mm at δ̄ = 0.03
    and 0.168 m at 0.3 for (2.25), 9.1 mm and 0.091 m for (2.19).

    Parameters
    ----------
    law : TrackingLaw
        The tracking law (its own ``command`` is evaluated: one source for the equation).
    forward_bound : float
        The held forward disturbance, m/s (>= 0).

    Returns
    -------
    float
        That ``ε_x``, m (bisection to 1e-9 m on ``[0, 1000]``); 0 for no disturbance; ``inf``
        when the law's forward command never reaches ``forward_bound`` there (the push
        outruns the law).
    """
    if not (math.isfinite(forward_bound) and forward_bound >= 0.0):
        raise ConfigError(f"forward_bound must be a finite number >= 0, got {forward_bound}")
    if forward_bound == 0.0:
        return 0.0
    lo, hi = 0.0, 1000.0
    if law.command((hi, 0.0, 0.0), 0.0, 0.0)[0] < forward_bound:
        return math.inf
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        if law.command((mid, 0.0, 0.0), 0.0, 0.0)[0] < forward_bound:
            lo = mid
        else:
            hi = mid
    return hi
