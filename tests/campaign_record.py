"""Campaign bookkeeping shared by the property tests: with ``NAVSTACK_HYPOTHESIS_RECORD=FILE``
set, each example appends one JSON line to FILE (its settings, margin and seconds), so a
campaign split over processes can be counted afterwards (the lines include shrink replays)."""

from __future__ import annotations

import json
import os
import time
from typing import Any

RECORD = os.environ.get("NAVSTACK_HYPOTHESIS_RECORD")
"""The file to append to; None: recording is off."""


def record(line: dict[str, Any], started: float) -> None:
    """Append ``line`` plus ``seconds`` since ``started`` (a ``time.perf_counter()``)."""
    if RECORD:
        with open(RECORD, "a") as f:
            f.write(json.dumps({**line, "seconds": time.perf_counter() - started}) + "\n")
