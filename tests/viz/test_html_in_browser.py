"""The HTML reports in a real browser: headless Chromium loads every committed Monte Carlo
report and an experiment index; every image must load and every link resolve, and a screenshot
of each page is written.

Chromium is Debian's ``chromium`` package (``.ci/run`` installs it); without it these tests skip
and say so. The check runs in the page itself: a copy of the page with a probe script appended
is loaded with ``--dump-dom``; after the load event the script writes, into the DOM Chromium
prints, how many images the page has and which of them did not decode.
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REPORTS = sorted((ROOT / "experiments" / "montecarlo" / "reports").glob("*/report.html"))
CHROMIUM = next((p for p in (shutil.which(n) for n in ("chromium", "chromium-browser")) if p), None)

pytestmark = [
    pytest.mark.slow,  # a long sweep: run with -m slow (pyproject's markers)
    pytest.mark.skipif(
        CHROMIUM is None, reason="headless Chromium is not installed (Debian's chromium package)"
    ),
]

PROBE = """<script>
window.addEventListener("load", () => {
  const imgs = Array.from(document.images);
  const broken = imgs.filter((i) => !(i.complete && i.naturalWidth > 0))
                     .map((i) => i.getAttribute("src"));
  document.body.setAttribute("data-probe", JSON.stringify({images: imgs.length, broken}));
});
</script>"""

SHOTS = {"bug_trap", "quad_field"}
"""Reports whose screenshot is written (in the test's temporary folder)."""

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"]


class _Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.hrefs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        href = dict(attrs).get("href")
        if tag == "a" and href:
            self.hrefs.append(href)


def _chromium(*args: str) -> subprocess.CompletedProcess[str]:
    assert CHROMIUM is not None
    env = {**os.environ, "HOME": os.environ.get("TMPDIR", "/tmp")}
    return subprocess.run(
        [CHROMIUM, *FLAGS, *args], capture_output=True, text=True, timeout=120, env=env
    )


def _probe(page: Path, shot: Path | None = None) -> dict[str, object]:
    """Images found and broken on ``page`` in Chromium; a screenshot of it to ``shot``."""
    probe = page.with_name(f"probe-{page.name}")
    probe.write_text(page.read_text(encoding="utf-8").replace("</body>", PROBE + "</body>"))
    try:
        out = _chromium("--virtual-time-budget=10000", "--dump-dom", probe.as_uri())
    finally:
        probe.unlink()
    if shot is not None:
        _chromium(f"--screenshot={shot}", "--window-size=1280,2000", page.as_uri())
    m = re.search(r'data-probe="([^"]*)"', out.stdout)
    assert m, f"the probe did not run in {page.name}: {out.stderr[-500:]}"
    result: dict[str, object] = json.loads(html.unescape(m.group(1)))
    return result


def _dead_links(page: Path) -> list[str]:
    parser = _Links()
    parser.feed(page.read_text(encoding="utf-8"))
    local = [h for h in parser.hrefs if not re.match(r"^[a-z]+:|^#", h)]
    return [h for h in local if not (page.parent / h.split("#")[0]).exists()]


@pytest.mark.parametrize("page", REPORTS, ids=[p.parent.name for p in REPORTS])
def test_monte_carlo_report_loads_every_image_in_chromium(page: Path, tmp_path: Path) -> None:
    copy = tmp_path / page.parent.name
    shutil.copytree(page.parent, copy)
    # a screenshot of two of them (each costs another browser start)
    shot = tmp_path / f"{page.parent.name}.png" if page.parent.name in SHOTS else None
    found = _probe(copy / page.name, shot)
    assert found["broken"] == [], found
    assert int(str(found["images"])) == len(re.findall(r"<img\b", page.read_text()))
    assert int(str(found["images"])) >= 1
    assert shot is None or shot.stat().st_size > 10_000  # a rendered page, not a blank one
    assert _dead_links(page) == []


def test_experiment_index_links_resolve_in_chromium(tmp_path: Path) -> None:
    import sys

    run = subprocess.run(
        [sys.executable, "-m", "navstack", "experiment", str(ROOT / "experiments" / "fig3_3.yaml"),
         "--out", str(tmp_path), "--no-figures"],
        capture_output=True, text=True, timeout=600, cwd=ROOT,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-1000:]
    index = tmp_path / "index.html"
    found = _probe(index, tmp_path / "index.png")
    assert found["broken"] == [] and found["images"] == 0
    assert _dead_links(index) == [] and "fig3_3/report.md" in index.read_text()
