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
