"""Random exercise parameters that give hand-computable numbers (all drawn from the given rng)."""

from __future__ import annotations

import numpy as np

AXES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)


def axis(rng: np.random.Generator) -> np.ndarray:
    """One of ±x, ±y, ±z."""
    return AXES[rng.integers(len(AXES))].copy()


def integers(rng: np.random.Generator, lo: int, hi: int, n: int = 3, nonzero: bool = False) -> np.ndarray:
    """n integers in [lo, hi] as floats (not all zero when nonzero)."""
    while True:
        x = rng.integers(lo, hi + 1, n).astype(np.float64)
        if not nonzero or np.any(x != 0):
            return x


def nonzero_int(rng: np.random.Generator, lo: int, hi: int) -> float:
    """One integer in [lo, hi] other than 0."""
    while True:
        x = int(rng.integers(lo, hi + 1))
        if x != 0:
            return float(x)


def choice(rng: np.random.Generator, options) -> float:
    return float(options[rng.integers(len(options))])


def perpendicular_point(rng: np.random.Generator, direction, lo: int = -3, hi: int = 3) -> np.ndarray:
    """An integer point with its component along the (axis-aligned) direction set to 0: the axis
    point closest to the origin."""
    q = integers(rng, lo, hi, nonzero=True)
    q[np.abs(direction) > 0.5] = 0.0
    return q
