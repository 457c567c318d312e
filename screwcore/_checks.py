"""Input validation shared by every screwcore function: shapes, finiteness, float64."""

from __future__ import annotations

import math

import numpy as np

from .tolerances import ORTHONORMAL as ORTHONORMAL_TOL

_CHECKED: set[tuple] = set()  # the bytes of small transforms already found valid (a cache for hot loops)
_CHECKED_MAX = 256


def as_array(x, name: str, tail: tuple[int | None, ...] = ()) -> np.ndarray:
    """Return ``x`` as a float64 array whose trailing shape is ``tail``; raise ValueError otherwise.

    ``None`` in ``tail`` accepts any length in that position.
    """
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    k = len(tail)
    shape = a.shape[a.ndim - k :] if k else ()
    if a.ndim < k or (shape != tail and any(t is not None and s != t for s, t in zip(shape, tail))):
        want = ", ".join("n" if t is None else str(t) for t in tail)
        raise ValueError(f"{name} must have shape (..., {want}), got {a.shape}")
    # for a few values a Python loop is cheaper than a numpy reduction
    finite = all(map(math.isfinite, a.ravel().tolist())) if a.size <= 64 else np.isfinite(a).all()
    if not finite:
        raise ValueError(f"{name} contains non-finite values (nan or inf)")
    return a


def check_rotation(R: np.ndarray, name: str) -> None:
    """Raise ValueError unless every R in the batch is orthonormal (|RᵀR - I| ≤ 1e-6) with det R > 0.

    The six distinct entries of RᵀR are dot products of the columns c0, c1, c2, and for an orthonormal
    R, det R = (c0 × c1)·c2 = ±1."""
    x0, y0, z0 = R[..., 0, 0], R[..., 1, 0], R[..., 2, 0]
    x1, y1, z1 = R[..., 0, 1], R[..., 1, 1], R[..., 2, 1]
    x2, y2, z2 = R[..., 0, 2], R[..., 1, 2], R[..., 2, 2]
    err = np.abs(x0 * x0 + y0 * y0 + z0 * z0 - 1.0)
    for g in (
        x1 * x1 + y1 * y1 + z1 * z1 - 1.0,
        x2 * x2 + y2 * y2 + z2 * z2 - 1.0,
        x0 * x1 + y0 * y1 + z0 * z1,
        x0 * x2 + y0 * y2 + z0 * z2,
        x1 * x2 + y1 * y2 + z1 * z2,
    ):
        err = np.maximum(err, np.abs(g))
    err = err.max(initial=0.0)
    if err > ORTHONORMAL_TOL:
        raise ValueError(f"{name} is not a rotation: |RᵀR - I| = {err:.3g} exceeds {ORTHONORMAL_TOL:g}")
    det = (y0 * z1 - z0 * y1) * x2 + (z0 * x1 - x0 * z1) * y2 + (x0 * y1 - y0 * x1) * z2
    if np.min(det, initial=1.0) < 0:
        raise ValueError(f"{name} is not a rotation: det R = -1 (a reflection)")


def as_transform(T, name: str, entry_major: bool = False) -> np.ndarray:
    """Return ``T`` as float64 (..., 4, 4), checking its rotation block and bottom row.

    Small inputs (up to four transforms) that passed before are recognised by their bytes and not
    checked again, so that a loop calling with the same home pose M pays for its check once.
    With ``entry_major``, a large batch is returned as a (..., 4, 4) view of a (4, 4, ...) copy, so that
    every entry T[..., i, j] is a contiguous array (much faster to compute with entry by entry)."""
    try:
        a = np.asarray(T, dtype=np.float64)
        key = (a.shape, a.tobytes()) if a.size <= 64 else None
    except (TypeError, ValueError):
        key = None
    if key is not None and key in _CHECKED:
        return a
    T = as_array(T, name, (4, 4))
    if entry_major and T.size > 64:
        T = np.moveaxis(np.ascontiguousarray(np.moveaxis(T, (-2, -1), (0, 1))), (0, 1), (-2, -1))
    check_rotation(T[..., :3, :3], f"{name}[:3, :3]")
    bottom = np.abs(T[..., 3, :] - (0.0, 0.0, 0.0, 1.0)).max(initial=0.0)
    if bottom > ORTHONORMAL_TOL:
        raise ValueError(f"{name} is not in SE(3): its last row must be (0, 0, 0, 1)")
    if key is not None:
        if len(_CHECKED) >= _CHECKED_MAX:
            _CHECKED.clear()
        _CHECKED.add(key)
    return T
