"""The OMPL geometric planners navstack can run, by name, and how their parameters are set.

A planner preset's ``algorithm`` is one of :data:`ALGORITHMS` (``rrt``, ``rrtconnect``,
``prmstar``, ``bitstar``, ...) or the exact name of any class of ``ompl.geometric`` that is a
planner (``LBKPIECE1``). Its ``params`` mapping sets the planner's parameters through OMPL's
setters: ``samples_per_batch: 200`` calls ``setSamplesPerBatch(200)`` (OMPL 2.0's Python
bindings do not expose the generic ``ParamSet``). This module names what exists; the planner
module (:mod:`navstack.planning.ompl_planner`) builds them.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass

from navstack.errors import ConfigError


@dataclass(frozen=True)
class Algorithm:
    """One OMPL geometric planner.

    Attributes
    ----------
    name : str
        navstack's name (lower case).
    ompl_class : str
        The class in ``ompl.geometric``.
    optimizing : bool
        Asymptotically optimal: refines its path until the budget ends unless told that any
        path will do (``stop_at_first``).
    description : str
        One line.
    tree : bool
        Whether its search graph is read back for figures (OMPL's ``PlannerData``). BIT*'s
        keeps the space information alive past the end of the program, so nanobind reports
        leaks at exit: its figures show no tree.
    threaded : bool
        Its solve runs in threads of its own (the PRM family grows its roadmap in one): such a
        planner must not be stopped by a Python termination condition, which it would call from
        its thread while the caller holds the interpreter (a deadlock seen with PRM*).
    """

    name: str
    ompl_class: str
    optimizing: bool
    description: str
    threaded: bool = False
    tree: bool = True


_KNOWN = (
    Algorithm("rrt", "RRT", False, "rapidly-exploring random tree (the thesis's)"),
    Algorithm("rrtstar", "RRTstar", True, "RRT* (asymptotically optimal RRT)"),
    Algorithm("rrtconnect", "RRTConnect", False, "bidirectional RRT, two trees meet"),
    Algorithm("informed_rrtstar", "InformedRRTstar", True, "RRT* sampling an informed ellipse"),
    Algorithm("sorrtstar", "SORRTstar", True, "sorted informed RRT*"),
    Algorithm("prm", "PRM", False, "probabilistic roadmap", threaded=True),
    Algorithm("prmstar", "PRMstar", True, "PRM* (asymptotically optimal roadmap)", threaded=True),
    Algorithm("bitstar", "BITstar", True, "batch informed trees", tree=False),
    Algorithm("fmt", "FMT", True, "fast marching tree (batch of samples)"),
    Algorithm("bfmt", "BFMT", True, "bidirectional FMT*"),
    Algorithm("kpiece1", "KPIECE1", False, "interior-exterior cell exploration"),
    Algorithm("bkpiece1", "BKPIECE1", False, "bidirectional KPIECE"),
    Algorithm("lbkpiece1", "LBKPIECE1", False, "lazy bidirectional KPIECE"),
    Algorithm("aorrtc", "AORRTC", True, "asymptotically optimal RRT-Connect"),
)
ALGORITHMS: Mapping[str, Algorithm] = {a.name: a for a in _KNOWN}
"""The planners with a navstack name."""


def _ompl_geometric() -> object:
    from ompl import geometric as og

    return og


def resolve(name: str) -> Algorithm:
    """The planner called ``name``: a navstack name or an ``ompl.geometric`` class name.

    Raises
    ------
    ConfigError
        No such planner; the message names the closest known names.
    """
    if name in ALGORITHMS:
        return ALGORITHMS[name]
    by_class = {a.ompl_class: a for a in _KNOWN}
    if name in by_class:
        return by_class[name]
    og = _ompl_geometric()
    cls = getattr(og, name, None)
    if isinstance(cls, type) and hasattr(cls, "solve") and hasattr(cls, "getName"):
        optimizing = hasattr(cls, "bestCost")
        threaded = "PRM" in name  # the roadmap planners grow their roadmap in a thread
        return Algorithm(
            name, name, optimizing, f"ompl.geometric.{name}", threaded, name != "BITstar"
        )
    names = [*ALGORITHMS, *by_class]
    close = difflib.get_close_matches(name, names, n=2, cutoff=0.6)
    hint = f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else ""
    raise ConfigError(
        f"planner algorithm {name!r} is not an OMPL geometric planner{hint}; "
        f"known: {', '.join(ALGORITHMS)} (or any ompl.geometric planner class)"
    )


def setter_name(param: str) -> str:
    """OMPL's setter for a snake_case parameter: ``samples_per_batch`` -> ``setSamplesPerBatch``."""
    return "set" + "".join(part[:1].upper() + part[1:] for part in param.split("_"))


def setters(algorithm: Algorithm) -> list[str]:
    """The snake_case parameters ``algorithm``'s OMPL class has a setter for, sorted."""
    og = _ompl_geometric()
    cls = getattr(og, algorithm.ompl_class)
    skip = {"setup", "setName", "setProblemDefinition", "setProjectionEvaluator"}
    out = []
    for attr in dir(cls):
        if attr.startswith("set") and attr not in skip and attr[3:4].isupper():
            words = []
            word = ""
            for ch in attr[3:]:
                if ch.isupper() and word:
                    words.append(word)
                    word = ""
                word += ch.lower()
            words.append(word)
            out.append("_".join(words))
    return sorted(out)


def check_params(algorithm: Algorithm, params: Mapping[str, object]) -> None:
    """Every key of ``params`` has a setter on ``algorithm`` and a number or bool as its value.

    Raises
    ------
    ConfigError
        One line naming the parameter, the planner and the parameters it does have.
    """
    if not params:  # every PlannerConfig checks its params: no OMPL lookup for none
        return
    cls = getattr(_ompl_geometric(), algorithm.ompl_class)
    for key, value in params.items():
        if not hasattr(cls, setter_name(key)):
            known = setters(algorithm)
            close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(
                f"planner parameter {key!r}: {algorithm.ompl_class} has no "
                f"{setter_name(key)}{hint}; its parameters: {', '.join(known)}"
            )
        if not isinstance(value, bool | int | float):
            raise ConfigError(
                f"planner parameter {key!r}: expected a number or true/false, got {value!r}"
            )
