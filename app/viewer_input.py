"""The Python viewer's boundary: what a script passes, as the arrays screwcore takes, or a ValueError that
names the argument and says what was wrong.

Screws, twists and wrenches are rows (n, 6) (ω, v) or (m, f), as screwcore takes them; a Modern Robotics
Slist (6, n), one screw per column, is accepted with layout="mr". A 6×6 array could be either, so it needs
layout ("rows" or "mr")."""

from __future__ import annotations

import math
import os

import numpy as np

import screwcore as sc
from screwcore._checks import as_array, as_transform

LAYOUTS = ("rows", "mr")


def sixes(x, name: str, layout: str | None = None) -> tuple[np.ndarray, bool]:
    """(rows (N, 6), one): `x` as rows of 6-vectors; one is True when a single vector (6,) was given."""
    if layout not in (None, *LAYOUTS):
        raise ValueError(f"layout must be 'rows' or 'mr', got {layout!r}")
    a = as_array(x, name)
    if a.ndim == 1 and a.shape == (6,):
        return a[None].copy(), True
    if a.ndim != 2:
        raise ValueError(f"{name} must have shape (6,) or (n, 6) (or (6, n) with layout='mr'), got {a.shape}")
    rows, cols = a.shape
    if layout is None and a.shape == (6, 6):
        raise ValueError(
            f"{name} is 6×6: pass layout='rows' if each row is a screw (ω, v) (screwcore's (n, 6)), or "
            f"layout='mr' if each column is one (a Modern Robotics Slist (6, n))"
        )
    if layout == "mr":
        if rows != 6:
            raise ValueError(f"{name} with layout='mr' must have shape (6, n), one screw per column; got {a.shape}")
        return a.T.copy(), False
    if cols != 6:
        hint = " (a Modern Robotics Slist, one screw per column? pass layout='mr')" if rows == 6 else ""
        raise ValueError(f"{name} must have shape (n, 6), one screw (ω, v) per row; got {a.shape}{hint}")
    if rows == 0:
        raise ValueError(f"{name} is empty: give at least one 6-vector")
    return a.copy(), False


def nonzero(rows: np.ndarray, name: str, what: str = "screw") -> None:
    """ValueError naming the first zero row: a zero screw, twist or wrench has no axis."""
    zero = ~np.any(rows != 0, axis=1)
    if zero.any():
        i = int(np.argmax(zero))
        where = name if len(rows) == 1 else f"{name}[{i}]"
        raise ValueError(f"{where} is zero: a {what} needs ω or v (m or f for a wrench) non-zero to have an axis")


def points(x, name: str, count: int | None = None) -> np.ndarray:
    """(N, 3) from (3,) or (N, 3); with count, (3,) is repeated to count rows and (N, 3) must have N = count."""
    a = as_array(x, name, (3,))
    if a.ndim == 1:
        return np.tile(a, (count or 1, 1))
    if a.ndim != 2 or (count is not None and len(a) != count):
        want = "(3,) or (N, 3)" if count is None else f"(3,) or ({count}, 3)"
        raise ValueError(f"{name} must have shape {want}, got {a.shape}")
    return a.copy()


def transforms(x, name: str) -> tuple[np.ndarray, bool]:
    """(T (N, 4, 4), one): poses in SE(3) (rotation block orthonormal, det +1; last row (0, 0, 0, 1))."""
    T = as_transform(x, name)
    if T.ndim not in (2, 3):
        raise ValueError(f"{name} must have shape (4, 4) or (N, 4, 4), got {T.shape}")
    return (T[None].copy(), True) if T.ndim == 2 else (T.copy(), False)


def screw_axes(axis, name: str) -> tuple[sc.ScrewAxis, bool]:
    """A ScrewAxis (one, or a batch from screw_axis) checked: finite point, non-zero direction, pitch not nan."""
    point, direction = points(axis.point, f"{name}.point"), points(axis.direction, f"{name}.direction")
    n = len(point)
    pitch = np.broadcast_to(np.asarray(axis.pitch, dtype=float).reshape(-1), (n,))
    magnitude = np.broadcast_to(as_array(axis.magnitude, f"{name}.magnitude").reshape(-1), (n,))
    if len(direction) != n or np.isnan(pitch).any():
        raise ValueError(f"{name}: point, direction and pitch must describe as many axes, and pitch must not be nan")
    length = np.linalg.norm(direction, axis=1)
    if np.any(length == 0):
        raise ValueError(f"{name}.direction must be non-zero")
    one = np.ndim(axis.point) == 1
    return sc.ScrewAxis(point, direction / length[:, None], pitch.copy(), magnitude.copy()), one


def theta(x, n: int, name: str = "theta") -> np.ndarray:
    """One configuration (n,)."""
    a = as_array(x, name)
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},) (one configuration of {n} joints), got {a.shape}")
    return a.copy()


def thetas(x, n: int, name: str = "thetas") -> np.ndarray:
    """A trajectory (m, n) of m ≥ 1 configurations."""
    a = as_array(x, name)
    if a.ndim != 2 or a.shape[1] != n or len(a) == 0:
        raise ValueError(f"{name} must have shape (m, {n}) (m configurations of {n} joints), got {a.shape}")
    return a.copy()


def positive(x, name: str) -> float:
    if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating) or not math.isfinite(x):
        raise ValueError(f"{name} must be a positive finite number, got {x!r}")
    if x <= 0:
        raise ValueError(f"{name} must be positive, got {x!r}")
    return float(x)


def count(x, name: str, lo: int = 1) -> int:
    if isinstance(x, bool) or not isinstance(x, int | np.integer) or x < lo:
        raise ValueError(f"{name} must be an integer ≥ {lo}, got {x!r}")
    return int(x)


def finite(x, name: str) -> float:
    if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating) or not math.isfinite(x):
        raise ValueError(f"{name} must be a finite number, got {x!r}")
    return float(x)


def color(x, name: str = "color") -> tuple[int, int, int]:
    """An RGB colour: three integers 0–255 (or three floats 0–1)."""
    a = as_array(x, name, (3,))
    if a.shape != (3,) or a.min() < 0 or a.max() > 255:
        raise ValueError(f"{name} must be RGB, three numbers 0–255 (or 0–1), got {x!r}")
    if np.all(a <= 1.0) and not np.issubdtype(np.asarray(x).dtype, np.integer):
        a = a * 255
    return tuple(int(round(v)) for v in a)


def labels(label, n: int, name: str = "label") -> list[str]:
    """n label texts from one string (numbered when n > 1) or a list of n strings."""
    if label is None:
        return [""] * n
    if isinstance(label, str):
        return [label] if n == 1 else [f"{label}{i + 1}" if label else "" for i in range(n)]
    texts = [str(t) for t in label]
    if len(texts) != n:
        raise ValueError(f"{name} must be one string or a list of {n} strings, got {len(texts)}")
    return texts


def robot(x, layout: str | None = None, name: str | None = None) -> sc.Robot:
    """A Robot, a robot file path or shipped name (load_robot), or (S, M): screws and the home pose."""
    if isinstance(x, sc.Robot):
        return x
    if isinstance(x, str | os.PathLike):
        return sc.load_robot(x)
    if isinstance(x, tuple | list) and len(x) == 2:
        S, _ = sixes(x[0], "S", layout)
        nonzero(S, "S", "joint screw")
        M = as_transform(x[1], "M")
        if M.shape != (4, 4):
            raise ValueError(f"M must have shape (4, 4), got {M.shape}")
        return sc.robots.robot_from_screws(S, M, name=name or "robot")
    raise ValueError(
        f"robot must be a screwcore Robot, a robot file (path or shipped name) or a pair (S, M); got {type(x).__name__}"
    )
