"""The layout's rules, checked statically: no import cycles, robots behind one registry."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "navstack"


def _module(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path, modules: set[str]) -> set[str]:
    """Every navstack module ``path`` imports, at any depth (functions included), relative
    imports resolved; ``from a import b`` counts ``a.b`` when that is a module."""
    name = _module(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names)
    return {m for m in out if m in modules and m != name}


def _graph() -> dict[str, set[str]]:
    files = [p for p in PKG.rglob("*.py") if "__pycache__" not in p.parts]
    modules = {_module(p) for p in files}
    return {_module(p): _imports(p, modules) for p in files}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    # deep enough for the package's import graph; restored, since the limit is the process's
    # (left at 10,000 it let the pure-Python YAML parser of later tests in this worker go ten
    # times deeper into a nesting bomb before its RecursionError: 15 s instead of 1.3 s)
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10_000))
    try:
        for v in graph:
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(limit)
    return out


def test_no_import_cycles_in_the_package() -> None:
    graph = _graph()
    assert len(graph) > 80  # the scan found the package
    assert _cycles(graph) == []


def test_the_cycle_check_finds_a_cycle() -> None:
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == [["a", "b", "c"]]


def test_core_modules_never_import_figures() -> None:
    """Algorithms (world, planning, sequencing, sensors, sim, control, a robot's model and
    controller) import neither matplotlib nor a figures module at module level."""
    for path in PKG.rglob("*.py"):
        rel = path.relative_to(PKG).as_posix()
        if rel.startswith(("viz/", "teleop/")) or path.name in ("figures.py", "kind.py"):
            continue
        tree = ast.parse(path.read_text())
        for node in tree.body:
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom)
                else []
            )
            for n in names:
                assert not n.startswith(("matplotlib", "navstack.viz")), f"{rel} imports {n}"
                assert not n.endswith(".figures"), f"{rel} imports {n}"


def test_the_registry_names_both_robots() -> None:
    out = subprocess.run(
        [sys.executable, "-c", "from navstack.robots import ROBOTS; print(sorted(ROBOTS.names()))"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.strip() == "['quad', 'unicycle']"


def test_an_unknown_robot_gets_a_did_you_mean() -> None:
    import pytest

    from navstack.errors import UnknownNameError
    from navstack.robots import get_robot

    with pytest.raises(UnknownNameError, match="did you mean 'unicycle'"):
        get_robot("unicycel")


def test_robot_kinds_answer_the_protocol() -> None:
    from navstack.experiments.kinds import TRIAL_KINDS
    from navstack.robots import ROBOTS, get_robot, robot_for_map

    dims = set()
    for name in ROBOTS.names():
        kind = get_robot(name)
        assert (
            kind.name == name and kind.layer_names()[0] == "shared"
        ) or "shared" in kind.layer_names()
        assert kind.law_names() and kind.metric_columns[0] == "status"
        assert kind.trial_kind in TRIAL_KINDS
        assert robot_for_map(kind.dims[0]).name == name
        dims.update(kind.dims)
    assert dims == {2, 3}
