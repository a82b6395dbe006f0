"""Monte Carlo trial kinds, one per robot, behind one registry.

Each robot kind names its trial kind (``RobotKind.trial_kind``); :data:`TRIAL_KINDS` holds, for
every robot in :data:`navstack.robots.ROBOTS`, that name's factory from this package
(``unicycle.py``, ``quad.py``; the contract is :class:`~navstack.experiments.kinds.base.TrialKind`).
Workers resolve kinds by name through :func:`get_kind`.
"""

from __future__ import annotations

from collections.abc import Callable

from navstack.experiments.kinds.base import TrialKind
from navstack.experiments.kinds.quad import quad_mission
from navstack.experiments.kinds.unicycle import unicycle_mission
from navstack.registry import Registry
from navstack.robots.registry import ROBOTS, get_robot

_BY_ROBOT: dict[str, Callable[[], TrialKind]] = {"unicycle": unicycle_mission, "quad": quad_mission}
"""Each robot's trial-kind factory (a new robot adds its module and one entry)."""

TRIAL_KINDS: Registry[TrialKind] = Registry("trial kind")
for _name in ROBOTS.names():
    TRIAL_KINDS.register(get_robot(_name).trial_kind)(_BY_ROBOT[_name])


def get_kind(name: str) -> TrialKind:
    """The kind registered as ``name`` (an :class:`~navstack.errors.UnknownNameError` if none)."""
    return TRIAL_KINDS.get(name)()


__all__ = ["TRIAL_KINDS", "TrialKind", "get_kind"]
