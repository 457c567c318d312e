"""Numbers and vectors as short readout text ('0' for tiny values, a true minus sign, ∞)."""

from __future__ import annotations

import math

import numpy as np

from .palette import ZERO_PITCH


def pitch_text(h: float, unit: str = "m/rad") -> str:
    if math.isinf(h):
        return "∞"
    if abs(h) <= ZERO_PITCH:
        return "0"
    return f"{h:.3g} {unit}"


def num(x: float) -> str:
    """A short number for readouts ('0' for tiny values, no '-0')."""
    if not math.isfinite(x):
        return "∞" if x > 0 else ("−∞" if x < 0 else "nan")
    if abs(x) < 5e-10:
        return "0"
    return f"{x:.4g}".replace("-", "−")


def vec(v) -> str:
    return "(" + ", ".join(num(float(x)) for x in np.ravel(v)) + ")"
