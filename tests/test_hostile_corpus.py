"""The hostile-input corpus: every case in ``tests/data/hostile/cases.yaml`` gives its
expected exit code and one-line message, with no traceback and no crash.

Each case is a ``navstack`` command line over hostile or careless files (maps, planner
presets, Monte Carlo specs, experiment specs, databases) or options, run as a subprocess
(``sys.executable -m navstack``) in a fresh copy of the corpus folder, so a segfault shows as
a negative return code instead of killing pytest. The first case runs as exactly that; the
others are forked from warm copies of it (``tests/hostile_zygote.py``: the interpreter's
start-up and navstack's imports, about 1.5 CPU-s of each case, are paid once per copy), each
child still its own process with its own exit code, output files and signals. The cases run
concurrently once per session (:func:`outcomes`); the parametrised test checks each one.
"""

from __future__ import annotations

import fcntl
import json
import os
import queue
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from navstack.yamlsafe import load_yaml

pytestmark = pytest.mark.slow  # a long sweep: run with -m slow (pyproject's markers)

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "data" / "hostile"
CASES: list[dict[str, Any]] = load_yaml((CORPUS / "cases.yaml").read_text(encoding="utf-8"))  # type: ignore[assignment]
TIMEOUT = 30.0
"""Seconds a case may take (each takes about half a second)."""

TIMED_OUT = 1000
"""The exit code recorded for a case that ran past :data:`TIMEOUT` (and was killed)."""

ZYGOTE = ROOT / "tests" / "hostile_zygote.py"
COPIES = 2
"""Warm processes the cases are forked from (they run one case at a time each)."""


@dataclass(frozen=True)
class Outcome:
    """What one case's subprocess did."""

    code: int
    stdout: str
    stderr: str


def _generate(kind: str, tmp: Path) -> None:
    if kind == "big_map":  # about 6 MiB: over the map size limit
        head = (CORPUS / "maps" / "tiny.yaml").read_text(encoding="utf-8")
        line = "  - {id: c%d, type: circle, center: [7.5, 7.5], radius: 0.01}\n"
        with open(tmp / "big.yaml", "w", encoding="utf-8") as fh:
            fh.write(head)
            fh.writelines(line % i for i in range(100_000))
    else:
        raise ValueError(kind)


def _env(pycache: Path) -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    # byte code compiled once for the session, outside the repository
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(pycache)
    return env


class _Zygote:
    """One warm ``tests/hostile_zygote.py`` process: :meth:`run` forks a case from it."""

    def __init__(self, pycache: Path) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, str(ZYGOTE)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=_env(pycache),
            cwd=ROOT,
        )

    def run(self, cwd: Path, args: list[str], scratch: Path) -> Outcome:
        out, err = scratch / "stdout.txt", scratch / "stderr.txt"
        req = {"cwd": str(cwd), "args": args, "stdout": str(out), "stderr": str(err)}
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(json.dumps({**req, "timeout": TIMEOUT}) + "\n")
        self.proc.stdin.flush()
        reply = json.loads(self.proc.stdout.readline())
        text = [p.read_bytes().decode("utf-8", errors="replace") for p in (out, err)]
        if reply["code"] is None:
            return Outcome(TIMED_OUT, text[0], f"timed out after {TIMEOUT} s")
        return Outcome(int(reply["code"]), text[0], text[1])

    def close(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        self.proc.wait(timeout=30)


def _run(case: dict[str, Any], pycache: Path, zygote: _Zygote | None = None) -> Outcome:
    """Run one case in a fresh copy of the corpus: forked from ``zygote``, or (None) as
    ``python -m navstack`` in a new interpreter."""
    with tempfile.TemporaryDirectory() as d:
        work, tmp, scratch = Path(d) / "corpus", Path(d) / "tmp", Path(d) / "out"
        shutil.copytree(CORPUS, work)
        tmp.mkdir()
        scratch.mkdir()
        if "generate" in case:
            _generate(case["generate"], tmp)
        args = [str(a).replace("{tmp}", str(tmp)) for a in case["args"]]
        lock_fd = None
        if "lock" in case:  # another batch holds the database
            lock_fd = os.open(work / case["lock"], os.O_RDONLY)
            fcntl.flock(lock_fd, fcntl.LOCK_EX)
        try:
            if zygote is not None:
                return zygote.run(work, args, scratch)
            proc = subprocess.run(
                [sys.executable, "-m", "navstack", *args],
                cwd=work,
                env=_env(pycache),
                capture_output=True,
                text=True,
                errors="replace",
                timeout=TIMEOUT,
            )
        except subprocess.TimeoutExpired as err:
            return Outcome(TIMED_OUT, str(err.stdout or ""), f"timed out after {TIMEOUT} s")
        finally:
            if lock_fd is not None:
                os.close(lock_fd)
        return Outcome(proc.returncode, proc.stdout, proc.stderr)


@pytest.fixture(scope="session")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Outcome]]:
    """Every case: the first as a new interpreter (it also compiles the byte code the others
    re-use), the rest forked from :data:`COPIES` warm processes, one case each at a time."""
    pycache = tmp_path_factory.mktemp("pycache")
    first = _run(CASES[0], pycache)
    zygotes: queue.Queue[_Zygote] = queue.Queue()
    started = [_Zygote(pycache) for _ in range(COPIES)]
    for z in started:
        zygotes.put(z)

    def forked(case: dict[str, Any]) -> Outcome:
        z = zygotes.get()
        try:
            return _run(case, pycache, z)
        finally:
            zygotes.put(z)

    try:
        with ThreadPoolExecutor(max_workers=COPIES) as pool:
            runs = [first, *pool.map(forked, CASES[1:])]
    finally:
        for z in started:
            z.close()
    yield dict(zip((c["id"] for c in CASES), runs, strict=True))


def test_corpus_is_large_and_covers_every_category() -> None:
    ids = [c["id"] for c in CASES]
    assert len(ids) == len(set(ids)), "case ids repeat"
    assert len(CASES) >= 80
    categories = {c["category"] for c in CASES}
    assert categories == {"map", "preset", "spec", "experiment", "database", "cli"}


@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_hostile_case(case: dict[str, Any], outcomes: dict[str, Outcome]) -> None:
    out = outcomes[case["id"]]
    text = out.stdout + out.stderr
    assert out.code >= 0, f"killed by signal {-out.code} (a crash)\n{text[-2000:]}"
    assert "Traceback" not in text, text[-3000:]
    assert out.code == case["expect"], f"exit code {out.code}, expected {case['expect']}\n{text}"
    assert case["fragment"] in text, f"{case['fragment']!r} not in\n{text}"
    if "forbid" in case:
        assert case["forbid"] not in text
    if case["expect"] == 2:  # one line: the error, after any usage text argparse prints
        errors = [line for line in out.stderr.splitlines() if "error:" in line]
        assert len(errors) == 1, out.stderr
        assert case["fragment"] in errors[0], errors[0]
