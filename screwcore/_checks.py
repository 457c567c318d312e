"""Input validation shared by every screwcore function: shapes, finiteness, float64."""

from __future__ import annotations

import numpy as np

ORTHONORMAL_TOL = 1e-6


def as_array(x, name: str, tail: tuple[int | None, ...] = ()) -> np.ndarray:
    """Return ``x`` as a float64 array whose trailing shape is ``tail``; raise ValueError otherwise.

    ``None`` in ``tail`` accepts any length in that position.
    """
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    k = len(tail)
    if a.ndim < k or any(t is not None and s != t for s, t in zip(a.shape[a.ndim - k :], tail)):
        want = ", ".join("n" if t is None else str(t) for t in tail)
        raise ValueError(f"{name} must have shape (..., {want}), got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains non-finite values (nan or inf)")
    return a


def check_rotation(R: np.ndarray, name: str) -> None:
    """Raise ValueError unless every R in the batch is orthonormal with det +1 (to 1e-6)."""
    err = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max(initial=0.0)
    if err > ORTHONORMAL_TOL:
        raise ValueError(f"{name} is not a rotation: |RᵀR - I| = {err:.3g} exceeds {ORTHONORMAL_TOL:g}")
    if R.size and np.linalg.det(R).min() < 0:
        raise ValueError(f"{name} is not a rotation: det R = -1 (a reflection)")


def as_transform(T, name: str) -> np.ndarray:
    """Return ``T`` as float64 (..., 4, 4), checking its rotation block and bottom row."""
    T = as_array(T, name, (4, 4))
    check_rotation(T[..., :3, :3], f"{name}[:3, :3]")
    bottom = np.abs(T[..., 3, :] - (0.0, 0.0, 0.0, 1.0)).max(initial=0.0)
    if bottom > ORTHONORMAL_TOL:
        raise ValueError(f"{name} is not in SE(3): its last row must be (0, 0, 0, 1)")
    return T
