"""Bundled maps load by name from any directory (the README's library snippet)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from navstack.errors import MapError
from navstack.world.mapfile import BUNDLED_MAPS, load_map


def test_a_bundled_map_loads_by_name_from_another_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    spec = load_map("fig3_1")
    assert Path(spec.source) == BUNDLED_MAPS / "fig3_1.yaml"
    assert load_map("liveness/hole_10").name == "hole_10"
    (tmp_path / "fig3_1").write_text("not yaml: [")  # a file of that name wins over the bundle
    with pytest.raises(MapError, match=r"^fig3_1: YAML syntax error"):
        load_map("fig3_1")
    with pytest.raises(MapError, match=r"^nonesuch: file not found$"):
        load_map("nonesuch")
    assert os.getcwd() == str(tmp_path)
