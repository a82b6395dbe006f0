"""Monte Carlo results in SQLite (standard library ``sqlite3``), one row per trial.

Tables:

- ``specs``: one row per spec hash: ``spec_hash`` (primary key), ``name``, ``kind``,
  ``source``, ``document`` (the spec as JSON), ``total`` (trials), ``created`` (UTC time).
- ``trials``: one row per finished trial, primary key ``(spec_hash, trial_index)`` so a trial
  is never counted twice. Fixed columns: ``spec_name``, ``cell``, ``kind``, ``scenario``,
  ``law``, ``planner``; the seeds ``master_seed``, ``seed_sample``, ``seed_sim``,
  ``seed_planner``; ``assumptions`` (empty within the thesis's assumptions, else the reason)
  and ``within_assumptions`` (1/0); ``params`` (the realised parameters as JSON); ``status``
  (the exit status, or ``error``), ``error`` (the error text, else NULL), ``metrics`` (every
  metric as JSON); ``compute_time`` and ``compute_time_per_tick`` (s), ``worker``,
  ``finished`` (UTC time). Every scalar metric also gets its own column, added the first time
  it appears (``min_clearance_minus_r``, ``time_to_goal``, ``planning_time``...; a metric
  whose name is taken by a fixed column other than ``status`` is stored as
  ``metric_<name>``), and every scalar realised parameter a ``param_<name>`` column.

Rows are written by the parent process only, one transaction per finished task, in WAL mode:
a batch killed at any moment leaves every committed row intact and no partial one. A batch
holds an exclusive lock on the file (``flock``) while it runs, so a second batch on the same
database is refused in one line; reports open it read-only and need no lock. Every SQLite
failure (a corrupted file, found by ``PRAGMA quick_check`` on opening; a read-only one; a file
that is not a results database) is a one-line :class:`~navstack.errors.NavstackError`, and
integers (seeds) outside SQLite's signed 64-bit range are refused before a row is written.
"""

from __future__ import annotations

import csv
import datetime as _dt
import json
import math
import os
import re
import sqlite3
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, Concatenate, NoReturn, ParamSpec, TypeVar

try:
    import fcntl
except ImportError:  # pragma: no cover - not on POSIX
    fcntl = None  # type: ignore[assignment]

from navstack.errors import NavstackError

FIXED_COLUMNS: dict[str, str] = {
    "spec_hash": "TEXT NOT NULL",
    "spec_name": "TEXT NOT NULL",
    "trial_index": "INTEGER NOT NULL",
    "cell": "INTEGER",
    "kind": "TEXT",
    "scenario": "TEXT",
    "law": "TEXT",
    "planner": "TEXT",
    "master_seed": "INTEGER",
    "seed_sample": "INTEGER",
    "seed_sim": "INTEGER",
    "seed_planner": "INTEGER",
    "assumptions": "TEXT",
    "within_assumptions": "INTEGER",
    "params": "TEXT",
    "status": "TEXT NOT NULL",
    "error": "TEXT",
    "metrics": "TEXT",
    "compute_time": "REAL",
    "compute_time_per_tick": "REAL",
    "worker": "TEXT",
    "finished": "TEXT",
}

TIMING_COLUMNS = frozenset(
    {
        "compute_time",
        "compute_time_per_tick",
        "planning_time",
        "simplify_time",
        "worker",
        "finished",
    }
)
"""Columns that depend on the machine and the moment, not on the spec (left out when two runs
of one spec are compared)."""

_NAME = re.compile(r"[^a-z0-9_]+")


def column_name(key: str) -> str:
    """A safe SQLite column name for a metric key (lower case letters, digits, ``_``)."""
    name = _NAME.sub("_", key.lower()).strip("_") or "x"
    return name if not name[0].isdigit() else f"m_{name}"


def _sql_type(value: object) -> str | None:
    if isinstance(value, bool | int):
        return "INTEGER"
    if isinstance(value, float):
        return "REAL"
    if isinstance(value, str):
        return "TEXT"
    return None


def _scalar(value: object) -> object:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, bool):
        return int(value)
    return value


def _now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


SQLITE_INT_MIN, SQLITE_INT_MAX = -(2**63), 2**63 - 1
"""The range of SQLite's INTEGER (signed 64-bit); seeds and counts are checked against it."""

_P = ParamSpec("_P")
_R = TypeVar("_R")


def _one_line(
    method: Callable[Concatenate[ResultStore, _P], _R],
) -> Callable[Concatenate[ResultStore, _P], _R]:
    """Turn an SQLite failure inside ``method`` into the store's one-line error."""

    def wrapper(self: ResultStore, /, *args: _P.args, **kwargs: _P.kwargs) -> _R:
        try:
            return method(self, *args, **kwargs)
        except sqlite3.Error as err:
            self._fail(err)

    wrapper.__doc__ = method.__doc__
    wrapper.__name__ = method.__name__
    wrapper.__qualname__ = method.__qualname__
    return wrapper


def _check_int(key: str, value: object) -> None:
    big = isinstance(value, int) and not SQLITE_INT_MIN <= value <= SQLITE_INT_MAX
    if big:
        raise NavstackError(
            f"{key} = {value!r:.40}: outside SQLite's signed 64-bit INTEGER range "
            f"(at most {SQLITE_INT_MAX})"
        )


class ResultStore:
    """A results database (created if missing).

    Parameters
    ----------
    path : Path
        The SQLite file; its folder is created if missing.
    """

    def __init__(self, path: str | Path, *, readonly: bool = False, lock: bool = False) -> None:
        self.path = Path(path)
        self.readonly = readonly
        self._lock_fd: int | None = None
        if self.path.is_dir():
            raise NavstackError(f"{self.path}: is a folder, not a results database")
        if readonly:
            self._db = self._connect_readonly()
        else:
            self._db = self._connect_writable()
        try:
            self._check_integrity()
            if lock:
                self._take_lock()
            self._columns = self._table_columns()
        except BaseException:
            self.close()
            raise

    def _fail(self, err: sqlite3.Error) -> NoReturn:
        """Raise the one-line error of an SQLite failure on this database."""
        text = " ".join(str(err).split()) or type(err).__name__
        if "readonly" in text or "read-only" in text:
            raise NavstackError(
                f"{self.path}: the results database is read-only ({text}); make it writable "
                "or give another --db"
            ) from None
        if "malformed" in text or "corrupt" in text:
            raise NavstackError(
                f"{self.path}: the results database is corrupted ({text}); restore it or "
                "give another --db"
            ) from None
        if isinstance(err, sqlite3.OperationalError) and "locked" in text:
            raise NavstackError(
                f"{self.path}: the results database is in use ({text}); try again later"
            ) from None
        raise NavstackError(f"{self.path}: not a usable results database ({text})") from None

    def _connect_writable(self) -> sqlite3.Connection:
        if self.path.exists() and not os.access(self.path, os.W_OK):
            raise NavstackError(
                f"{self.path}: the results database is read-only (no write permission); "
                "make it writable or give another --db"
            )
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise NavstackError(
                f"{self.path}: cannot create its folder ({err.strerror or err})"
            ) from None
        try:
            db = sqlite3.connect(self.path, timeout=30.0)
        except sqlite3.Error as err:
            self._fail(err)
        try:
            names = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
            if names and not {"specs", "trials"} <= names:
                db.close()
                raise NavstackError(
                    f"{self.path}: not a results database (it holds other tables: "
                    f"{', '.join(sorted(names)[:5])}); give another --db"
                )
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA synchronous=NORMAL")
            cols = ", ".join(f'"{k}" {t}' for k, t in FIXED_COLUMNS.items())
            db.executescript(
                "CREATE TABLE IF NOT EXISTS specs (spec_hash TEXT PRIMARY KEY, name TEXT NOT NULL,"
                " kind TEXT, source TEXT, document TEXT NOT NULL, total INTEGER, created TEXT);"
                f"CREATE TABLE IF NOT EXISTS trials ({cols}, "
                "PRIMARY KEY (spec_hash, trial_index));"
            )
        except sqlite3.Error as err:
            db.close()
            self._fail(err)
        return db

    def _connect_readonly(self) -> sqlite3.Connection:
        uri = self.path.resolve().as_uri()
        last: sqlite3.Error | None = None
        # mode=ro first; a WAL database in a folder we cannot write needs immutable=1
        for query in ("mode=ro", "mode=ro&immutable=1"):
            try:
                db = sqlite3.connect(f"{uri}?{query}", uri=True, timeout=30.0)
                db.execute("SELECT count(*) FROM sqlite_master").fetchone()
            except sqlite3.Error as err:
                last = err
                continue
            return db
        assert last is not None
        self._fail(last)

    def _check_integrity(self) -> None:
        """A one-line error for a damaged file or one without the two tables."""
        try:
            result = self._db.execute("PRAGMA quick_check").fetchone()
            names = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master")}
        except sqlite3.Error as err:
            self._fail(err)
        if result is None or result[0] != "ok":
            detail = " ".join(str(result[0] if result else "no answer").split())[:120]
            raise NavstackError(
                f"{self.path}: the results database is corrupted ({detail}); restore it or "
                "give another --db"
            )
        missing = {"specs", "trials"} - names
        if missing:
            raise NavstackError(
                f"{self.path}: not a results database (no table {', '.join(sorted(missing))})"
            )

    def _take_lock(self) -> None:
        """Hold an exclusive ``flock`` on the file while open: a second batch on the same
        database is refused in one line instead of racing this one."""
        if fcntl is None:  # pragma: no cover - not on POSIX
            return
        fd = os.open(self.path, os.O_RDONLY)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise NavstackError(
                f"{self.path}: the results database is in use by another navstack montecarlo "
                "run; wait for it to finish or give another --db"
            ) from None
        self._lock_fd = fd

    def _table_columns(self) -> set[str]:
        try:
            return {row[1] for row in self._db.execute("PRAGMA table_info(trials)")}
        except sqlite3.Error as err:
            self._fail(err)

    def close(self) -> None:
        """Close the connection (and release the lock)."""
        self._db.close()
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # releases the flock
            self._lock_fd = None

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- writing ----------------------------------------------------------------------------

    @_one_line
    def register_spec(
        self, *, spec_hash: str, name: str, kind: str, source: str, document: object, total: int
    ) -> None:
        """Record a spec (its total is updated when ``trials`` was raised)."""
        _check_int("total", total)
        with self._db:
            self._db.execute(
                "INSERT INTO specs (spec_hash, name, kind, source, document, total, created) "
                "VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT(spec_hash) DO UPDATE SET "
                "total = max(total, excluded.total), document = excluded.document",
                (spec_hash, name, kind, source, json.dumps(document), total, _now()),
            )

    @_one_line
    def done_indices(self, spec_hash: str) -> set[int]:
        """Indices of the trials of ``spec_hash`` already stored."""
        cur = self._db.execute("SELECT trial_index FROM trials WHERE spec_hash = ?", (spec_hash,))
        return {int(r[0]) for r in cur}

    @_one_line
    def write(self, rows: Sequence[Mapping[str, Any]]) -> None:
        """Store finished trials in one transaction (see :func:`trial_record` for a row).

        Raises
        ------
        NavstackError
            A trial of the same spec hash and index is already stored, an integer (a seed)
            does not fit SQLite's INTEGER, or the database cannot be written.
        """
        records = [self._flatten(r) for r in rows]
        for rec in records:
            for key, value in rec.items():
                _check_int(key, value)
        with self._db:
            for rec in records:
                for key, value in rec.items():
                    if key not in self._columns:
                        kind = _sql_type(value) or "REAL"
                        self._db.execute(f'ALTER TABLE trials ADD COLUMN "{key}" {kind}')
                        self._columns.add(key)
            for rec in records:
                names = ", ".join(f'"{k}"' for k in rec)
                marks = ", ".join("?" for _ in rec)
                self._db.execute(
                    f"INSERT INTO trials ({names}) VALUES ({marks})",
                    [_scalar(v) for v in rec.values()],
                )

    @staticmethod
    def _flatten(row: Mapping[str, Any]) -> dict[str, Any]:
        rec = {k: row.get(k) for k in FIXED_COLUMNS if k in row}
        metrics = row.get("metrics") or {}
        params = row.get("params") or {}
        rec["metrics"] = json.dumps(metrics) if row.get("metrics") is not None else None
        rec["params"] = json.dumps(params) if row.get("params") is not None else None
        rec.setdefault("finished", _now())
        for key, value in metrics.items():
            if _sql_type(value) is None and value is not None:
                continue
            col = column_name(key)
            if col in FIXED_COLUMNS:
                if col == "status":
                    continue
                col = f"metric_{col}"
            rec[col] = value
        for key, value in params.items():
            if _sql_type(value) is not None:
                rec[f"param_{column_name(key)}"] = value
        return rec

    # -- reading ----------------------------------------------------------------------------

    @_one_line
    def specs(self) -> list[dict[str, Any]]:
        """Every stored spec, oldest first."""
        cur = self._db.execute(
            "SELECT spec_hash, name, kind, source, document, total, created FROM specs "
            "ORDER BY created, rowid"
        )
        keys = ("spec_hash", "name", "kind", "source", "document", "total", "created")
        return [dict(zip(keys, r, strict=True)) for r in cur]

    @_one_line
    def rows(self, spec_hash: str | None = None) -> list[dict[str, Any]]:
        """Stored trials as dicts of column values, by spec then trial index."""
        sql = "SELECT * FROM trials"
        args: tuple[str, ...] = ()
        if spec_hash is not None:
            sql += " WHERE spec_hash = ?"
            args = (spec_hash,)
        cur = self._db.execute(sql + " ORDER BY spec_hash, trial_index", args)
        names = [d[0] for d in cur.description]
        return [dict(zip(names, r, strict=True)) for r in cur]

    @_one_line
    def count(self, spec_hash: str | None = None) -> int:
        """Number of stored trials (of one spec if given)."""
        if spec_hash is None:
            return int(self._db.execute("SELECT count(*) FROM trials").fetchone()[0])
        cur = self._db.execute("SELECT count(*) FROM trials WHERE spec_hash = ?", (spec_hash,))
        return int(cur.fetchone()[0])


def open_existing(path: str | Path) -> ResultStore:
    """Open a results database that must exist, for reading only (a one-line error
    otherwise: missing, a folder, corrupted, not a results database)."""
    if Path(path).is_dir():
        raise NavstackError(f"{path}: is a folder, not a results database")
    if not Path(path).is_file():
        raise NavstackError(f"{path}: no such results database")
    return ResultStore(path, readonly=True)


def export_csv(rows: Iterable[Mapping[str, Any]], path: str | Path) -> int:
    """Write trial rows to a CSV file (header: the union of the columns); return the count."""
    rows = list(rows)
    names: list[str] = []
    for r in rows:
        names.extend(k for k in r if k not in names)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=names)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in names})
    return len(rows)


def export_parquet(rows: Iterable[Mapping[str, Any]], path: str | Path) -> bool:
    """Write trial rows to a Parquet file if ``pyarrow`` is installed; return whether it was."""
    try:
        import pyarrow as pa  # type: ignore[import-not-found,import-untyped,unused-ignore]
        import pyarrow.parquet as pq  # type: ignore[import-not-found,import-untyped,unused-ignore]
    except ImportError:
        return False
    rows = list(rows)
    names: list[str] = []
    for r in rows:
        names.extend(k for k in r if k not in names)
    table = pa.table({k: [r.get(k) for r in rows] for k in names})
    pq.write_table(table, str(path))
    return True
