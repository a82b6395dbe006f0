"""The smooth saturation function of (2.23)."""

from __future__ import annotations

import math

from navstack.kernels.jit import kernel


@kernel
def sigma(x: float) -> float:
    """σ(x) = x / sqrt(x² + 1), the saturation of section 2.5.2 (meets every property (2.23))."""
    return x / math.sqrt(x * x + 1.0)
