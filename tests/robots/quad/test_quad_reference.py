"""The compiled quad-rotor controller reproduces the recorded reference runs bit for bit.

``tests/data/quad_reference.json`` holds, for each run of
``CASES`` in ``tests/quad_reference.py``, the status, tick count, metrics and one
SHA-256 per recorded column as the interpreted controller produced them (with every sum of
products in a fixed order, the order the kernels use). Each case reruns with the current code
and must match every column exactly: any change of a single bit in any tick fails.
"""

from __future__ import annotations

import json
import math

import pytest
from quad_reference import CASES, REFERENCE, digest

_REF = json.loads(REFERENCE.read_text())


def test_every_case_has_a_reference() -> None:
    assert sorted(_REF) == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_run_equals_reference_bit_for_bit(name: str) -> None:
    ref = _REF[name]
    got = digest(CASES[name]())
    assert (got["status"], got["ticks"]) == (ref["status"], ref["ticks"])
    differ = [c for c in ref["columns"] if got["columns"].get(c) != ref["columns"][c]]
    assert not differ, f"columns differ from the reference: {differ}"
    for key, want in ref["metrics"].items():
        have = got["metrics"][key]
        if isinstance(want, float) and math.isnan(want):
            assert isinstance(have, float) and math.isnan(have), key
        else:
            assert have == want, key
