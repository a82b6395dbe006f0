"""The hostile-input corpus: every case in ``tests/data/hostile/cases.yaml`` gives its
expected exit code and one-line message, with no traceback and no crash.

Each case is a ``navstack`` command line over hostile or careless files (maps, planner
presets, Monte Carlo specs, experiment specs, databases) or options, run as a subprocess
(``sys.executable -m navstack``) in a fresh copy of the corpus folder, so a segfault shows as
a negative return code instead of killing pytest. The cases run concurrently once per session
(:func:`outcomes`); the parametrised test checks each one.
"""

from __future__ import annotations

import fcntl
import os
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

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "data" / "hostile"
CASES: list[dict[str, Any]] = load_yaml((CORPUS / "cases.yaml").read_text(encoding="utf-8"))  # type: ignore[assignment]
TIMEOUT = 30.0
"""Seconds a case may take (each takes about half a second)."""

TIMED_OUT = 1000
"""The exit code recorded for a case that ran past :data:`TIMEOUT` (and was killed)."""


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


def _run(case: dict[str, Any], pycache: Path) -> Outcome:
    with tempfile.TemporaryDirectory() as d:
        work, tmp = Path(d) / "corpus", Path(d) / "tmp"
        shutil.copytree(CORPUS, work)
        tmp.mkdir()
        if "generate" in case:
            _generate(case["generate"], tmp)
        args = [str(a).replace("{tmp}", str(tmp)) for a in case["args"]]
        env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
        # byte code compiled once for the session, outside the repository
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = str(pycache)
        lock_fd = None
        if "lock" in case:  # another batch holds the database
            lock_fd = os.open(work / case["lock"], os.O_RDONLY)
            fcntl.flock(lock_fd, fcntl.LOCK_EX)
        try:
            proc = subprocess.run(
                [sys.executable, "-m", "navstack", *args],
                cwd=work,
                env=env,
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
    """Every case, run four at a time."""
    pycache = tmp_path_factory.mktemp("pycache")
    _run(CASES[0], pycache)  # compiles the byte code the others re-use
    with ThreadPoolExecutor(max_workers=4) as pool:
        runs = pool.map(lambda case: _run(case, pycache), CASES)
        results = dict(zip((c["id"] for c in CASES), runs, strict=True))
    yield results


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
