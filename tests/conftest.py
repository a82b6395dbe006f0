"""Shared test set-up: the repository's folders, and this folder on ``sys.path`` (pytest puts a
root ``conftest.py``'s folder there) so that the test helpers here (``campaign_record``) import
from every subfolder."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
"""The repository's root."""


@pytest.fixture(scope="session")
def maps_dir() -> Path:
    """The bundled maps, ``maps/``."""
    return ROOT / "maps"


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Order the quad-rotor's tests first, the rest after them, each group in its own order.

    pytest-xdist's ``worksteal`` hands each worker an equal, contiguous share of this order to
    start with, so with two workers one begins on the quad-rotor's kernels and the other on
    the unicycle's: in a fresh clone each compiles one set into the shared numba cache while
    the other compiles the other, where both had compiled the same kernels side by side."""
    items.sort(key=lambda item: "quad" not in item.nodeid)
