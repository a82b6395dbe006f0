"""The kernels' cache key follows every source a compiled kernel may have inlined."""

from __future__ import annotations

from pathlib import Path

import pytest

from navstack.kernels.jit import cache_dir, source_key


def _tree(root: Path) -> Path:
    pkg = root / "navstack"
    (pkg / "world").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "world" / "__init__.py").write_text("")
    (pkg / "world" / "consts.py").write_text("SLACK = 1e-6\n")
    (pkg / "caller.py").write_text(
        "from navstack.world.consts import SLACK\nfrom navstack.kernels.jit import kernel\n"
        "@kernel\ndef f(x):\n    return x + SLACK\n"
    )
    (pkg / "plain.py").write_text("X = 1\n")
    (pkg / "ieee.py").write_text(
        "from navstack.kernels.jit import ieee_kernel\n@ieee_kernel\ndef g(x):\n    return 1 / x\n"
    )
    return pkg


def test_key_changes_with_a_kernel_module_and_what_it_imports_only(tmp_path: Path) -> None:
    pkg = _tree(tmp_path)
    k0 = source_key(pkg)
    (pkg / "plain.py").write_text("X = 2\n")  # no kernel, not imported by one
    assert source_key(pkg) == k0
    (pkg / "world" / "consts.py").write_text("SLACK = 1e-5\n")  # a constant a kernel reads
    k1 = source_key(pkg)
    assert k1 != k0
    (pkg / "caller.py").write_text((pkg / "caller.py").read_text() + "# edited\n")
    k2 = source_key(pkg)
    assert k2 not in (k0, k1)
    # a module of IEEE-division kernels only (the quad-rotor's) counts as a kernel module
    (pkg / "ieee.py").write_text((pkg / "ieee.py").read_text() + "# edited\n")
    assert source_key(pkg) not in (k0, k1, k2)


def test_cache_dir_honours_numba_cache_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert cache_dir("abc") == tmp_path / "abc"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    assert cache_dir("abc").name == "abc" and cache_dir("abc") != tmp_path / "abc"
