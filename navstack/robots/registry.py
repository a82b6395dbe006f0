"""The robot registry: name -> robot kind, with a "did you mean" for unknown names."""

from __future__ import annotations

from navstack.errors import ConfigError
from navstack.registry import Registry, unknown_name_message
from navstack.robots.base import RobotKind, robot_for_dims

ROBOTS: Registry[RobotKind] = Registry("robot")
"""Every robot kind, by name. ``ROBOTS.get(name)()`` builds it."""


@ROBOTS.register("unicycle")
def _unicycle() -> RobotKind:
    from navstack.robots.unicycle.kind import UnicycleKind

    return UnicycleKind()


@ROBOTS.register("quad")
def _quad() -> RobotKind:
    from navstack.robots.quad.kind import QuadKind

    return QuadKind()


def get_robot(name: str) -> RobotKind:
    """The robot kind registered as ``name`` (``UnknownNameError`` with close matches)."""
    return ROBOTS.get(name)()


def robot_for_trial_kind(trial_kind: str) -> RobotKind:
    """The robot whose Monte Carlo trial kind is ``trial_kind``."""
    for n in ROBOTS.names():
        kind = get_robot(n)
        if kind.trial_kind == trial_kind:
            return kind
    known = [get_robot(n).trial_kind for n in ROBOTS.names()]
    raise ConfigError(unknown_name_message("trial kind", trial_kind, known))


def robot_for_map(dim: int, name: str | None = None, source: str = "map") -> RobotKind:
    """The robot for a ``dim``-D map: ``name``'s if given (it must take ``dim``), else the
    first registered robot that takes ``dim``.

    Raises
    ------
    ConfigError
        If the named robot does not drive in ``dim``-D maps, or none does.
    """
    kinds = [get_robot(n) for n in ROBOTS.names()]
    if name is not None:
        kind = get_robot(name)
        if dim not in kind.dims:
            dims = " or ".join(f"{d}-D" for d in kind.dims)
            raise ConfigError(f"{source}: a {dim}-D map, but the {name} needs a {dims} map")
        return kind
    found = robot_for_dims(kinds, dim)
    if found is None:
        raise ConfigError(f"{source}: a {dim}-D map, and no robot drives in {dim}-D")
    return found
