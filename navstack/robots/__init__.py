"""Robots: one package per robot (``unicycle/``, ``quad/``) behind one registry.

Contract: :data:`ROBOTS` maps a robot's name to its :class:`~navstack.robots.base.RobotKind`
(which map dimensions it takes, its layers, how it builds a run spec, runs, checks its
assumptions and writes its outputs). Everything that is one robot's lives in its package.
"""

from navstack.robots.base import RobotKind
from navstack.robots.registry import ROBOTS, get_robot, robot_for_map

__all__ = ["ROBOTS", "RobotKind", "get_robot", "robot_for_map"]
