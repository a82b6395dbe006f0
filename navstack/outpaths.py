"""Output paths checked before any work starts.

A run, a plan, a tele-operation, an experiment, a Monte Carlo batch or a report can take
minutes; finding only at the end that ``--out`` names an existing file, or a folder nobody may
write, loses it all. The verbs call :func:`check_args` (or the functions below) first; every
problem is one line naming the option, the path and what is wrong, exit code 2.

- A folder option (``--out``, ``montecarlo --report``) must be an existing writable folder or
  a path whose nearest existing ancestor is a writable folder; not an existing file, and not
  empty (``--out ""`` would write into the current folder).
- A file option (``--db``, ``--csv``, ``--parquet``, ``--arena``) must not be an existing
  folder; an existing file must be writable; a new one's nearest existing ancestor must be a
  writable folder.

Writability is tested by creating (and removing) a temporary file there, so it holds for a
read-only file system or a user for whom ``os.access`` answers wrongly.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import tempfile
from pathlib import Path

from navstack.errors import ConfigError
from navstack.text import printable

__all__ = ["check_args", "check_file", "check_folder", "path_arg"]

FOLDER_OPTIONS = {"out": "--out", "report": "--report"}
"""Namespace attributes holding output folders, with their option names."""

FILE_OPTIONS = {"csv": "--csv", "parquet": "--parquet", "arena": "--arena"}
"""Namespace attributes holding output files, with their option names (``--db`` of
``montecarlo`` is checked by that verb, after its default is known)."""


def path_arg(text: str) -> Path:
    """``argparse`` type of an output path: refuses an empty string (which ``Path`` would
    turn into the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a path, got an empty string")
    return Path(text)


def _shown(path: Path) -> str:
    return printable(str(path), 120)


def _writable_folder(folder: Path) -> bool:
    """Whether a file can be created in ``folder`` (tried, then removed)."""
    try:
        fd, name = tempfile.mkstemp(prefix=".navstack-write-test-", dir=folder)
    except OSError:
        return False
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(name)
    return True


def _nearest_existing(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (the current folder at worst)."""
    probe = path.absolute()
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    return probe


def _check_new(path: Path, option: str) -> None:
    """A path that does not exist yet: its nearest existing ancestor must be a writable
    folder (not a file)."""
    ancestor = _nearest_existing(path)
    if not ancestor.is_dir():
        raise ConfigError(
            f"{option} {_shown(path)}: {_shown(ancestor)} is a file, so no folder can be "
            "created under it"
        )
    if not _writable_folder(ancestor):
        raise ConfigError(f"{option} {_shown(path)}: cannot write in {_shown(ancestor)}")


def check_folder(path: Path | str | None, option: str = "--out") -> None:
    """Check an output folder before any work (see the module docstring).

    Parameters
    ----------
    path : Path, str or None
        The folder (None: no output; nothing to check).
    option : str
        The option's name, for the message.

    Raises
    ------
    ConfigError
        One line: empty, an existing file, or not writable.
    """
    if path is None:
        return
    if not str(path).strip():
        raise ConfigError(f"{option}: expected a folder, got an empty path")
    p = Path(path)
    if len(str(p)) > 4096 or any(len(part) > 255 for part in p.parts):
        raise ConfigError(f"{option} {_shown(p)}: the path is too long")
    if p.exists():
        if not p.is_dir():
            raise ConfigError(f"{option} {_shown(p)}: exists and is not a folder")
        if not _writable_folder(p):
            raise ConfigError(f"{option} {_shown(p)}: the folder is not writable")
        return
    _check_new(p, option)


def check_file(path: Path | str | None, option: str) -> None:
    """Check an output file before any work (see the module docstring).

    Parameters
    ----------
    path : Path, str or None
        The file (None: nothing to check).
    option : str
        The option's name, for the message.

    Raises
    ------
    ConfigError
        One line: empty, an existing folder, a read-only file, or not writable.
    """
    if path is None:
        return
    if not str(path).strip():
        raise ConfigError(f"{option}: expected a file, got an empty path")
    p = Path(path)
    if len(str(p)) > 4096 or any(len(part) > 255 for part in p.parts):
        raise ConfigError(f"{option} {_shown(p)}: the path is too long")
    if p.is_dir():
        raise ConfigError(f"{option} {_shown(p)}: is a folder, expected a file")
    if p.exists():
        if not os.access(p, os.W_OK):
            raise ConfigError(f"{option} {_shown(p)}: the file is read-only")
        if not _writable_folder(p.absolute().parent):
            raise ConfigError(f"{option} {_shown(p)}: cannot write in its folder")
        return
    _check_new(p, option)


def check_args(args: argparse.Namespace) -> None:
    """Check every output path an argument namespace holds (:data:`FOLDER_OPTIONS`,
    :data:`FILE_OPTIONS`), before the verb does any work.

    Raises
    ------
    ConfigError
        The first bad path, in one line.
    """
    for attr, option in FOLDER_OPTIONS.items():
        value = getattr(args, attr, None)
        if isinstance(value, str | Path):
            check_folder(value, option)
    for attr, option in FILE_OPTIONS.items():
        value = getattr(args, attr, None)
        if isinstance(value, str | Path):
            check_file(value, option)
