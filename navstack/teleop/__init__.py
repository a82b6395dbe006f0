"""Tele-operation (thesis section 3.1, Fig 3.3/3.4): the operator steers, the controller keeps
the robot safe.

Contract: the safe vector is a constant 1 m in the direction of the last arrow key pressed
(up +y, down -y, left -x, right +x), recomputed every tick from the robot's position; before
the first key the robot holds its start position. The run has no destination: it ends at its
time limit (``ExitStatus.ENDED``) or when the operator quits. Keys come either from a live
matplotlib window (:mod:`navstack.teleop.window`, arrow keys, 'q' to quit) or from a timed key
script replayed headless (:mod:`navstack.teleop.keys`); both drive the same
:class:`~navstack.sim.loop.Simulation` stepper (:mod:`navstack.teleop.session`).
"""

from navstack.teleop.goal import REACH, KeyState, TeleopGoal
from navstack.teleop.keys import (
    KEY_DIRECTIONS,
    KeyPress,
    KeyScript,
    KeyScriptError,
    load_key_script,
    parse_key_script,
)
from navstack.teleop.session import run_script, teleop_run_spec, teleop_simulation

__all__ = [
    "KEY_DIRECTIONS",
    "REACH",
    "KeyPress",
    "KeyScript",
    "KeyScriptError",
    "KeyState",
    "TeleopGoal",
    "load_key_script",
    "parse_key_script",
    "run_script",
    "teleop_run_spec",
    "teleop_simulation",
]
