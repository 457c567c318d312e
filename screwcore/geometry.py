"""Geometry for showing screws: frames on axes, grids around them, paths they generate, ellipsoid poses.

Everything the app places in the scene that needs a formula comes from here (or the rest of screwcore).
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

from . import _core, tolerances
from ._checks import as_array
from .screws import ScrewAxis, screw_axis


def _unit(d: np.ndarray, name: str) -> np.ndarray:
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    if np.any(n == 0):
        raise ValueError(f"{name} must be a non-zero vector")
    return d / n


def axis_frame(point, direction) -> np.ndarray:
    """T (..., 4, 4) with origin `point` and z along `direction`; x is the projection of the world x axis
    (of the world y axis when the direction is within ~26° of x), y = z × x. Identity for z through 0."""
    p = as_array(point, "point", (3,))
    d = as_array(direction, "direction", (3,))
    if p.shape == d.shape == (3,):
        return _axis_frame_one(p, *d.tolist())
    z = _unit(d, "direction")
    a = np.where((np.abs(z[..., :1]) < 0.9), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    x = _unit(a - np.sum(a * z, axis=-1, keepdims=True) * z, "direction")
    y = _core.cross(z, x)
    R = np.stack([x, y, z], axis=-1)
    return _core.compose(R, p * np.ones_like(z))


def _axis_frame_one(p: np.ndarray, z0: float, z1: float, z2: float) -> np.ndarray:
    """axis_frame for one point and direction, in floats (the same construction)."""
    nz = math.sqrt(z0 * z0 + z1 * z1 + z2 * z2)
    if nz == 0:
        raise ValueError("direction must be a non-zero vector")
    z0, z1, z2 = z0 / nz, z1 / nz, z2 / nz
    a0, a1 = (1.0, 0.0) if abs(z0) < 0.9 else (0.0, 1.0)
    dot = a0 * z0 + a1 * z1
    x0, x1, x2 = a0 - dot * z0, a1 - dot * z1, -dot * z2
    nx = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    x0, x1, x2 = x0 / nx, x1 / nx, x2 / nx
    y0, y1, y2 = z1 * x2 - z2 * x1, z2 * x0 - z0 * x2, z0 * x1 - z1 * x0
    T = np.array([[x0, y0, z0, 0.0], [x1, y1, z1, 0.0], [x2, y2, z2, 0.0], [0.0, 0.0, 0.0, 1.0]])
    T[:3, 3] = p
    return T


def segment_poses(a, b) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(midpoints, wxyz, lengths) for segments from a to b (..., 3): wxyz (..., 4) is the unit quaternion
    of the shortest rotation taking z to (b − a)/|b − a|, q ∝ (1 + ẑ·u, ẑ × u) (a half turn about x for
    u = −z, the identity for a = b): it poses a unit cylinder of height 1 along local z between a and b.
    Near u = −z, 1 + u_z is computed as (u_x² + u_y²)/(1 − u_z), which loses no digits to cancellation."""
    a = as_array(a, "a", (3,))
    b = as_array(b, "b", (3,))
    d = b - a
    lengths = np.sqrt(np.einsum("...i,...i->...", d, d))
    u = d / np.where(lengths > 0, lengths, 1.0)[..., None]
    q = np.zeros(d.shape[:-1] + (4,))
    ux, uy, uz = u[..., 0], u[..., 1], u[..., 2]
    below = uz < 0
    q[..., 0] = np.where(below, (ux * ux + uy * uy) / np.where(below, 1.0 - uz, 1.0), 1.0 + uz)
    q[..., 1] = -uy
    q[..., 2] = ux
    q[lengths == 0] = (1.0, 0.0, 0.0, 0.0)
    q[(lengths > 0) & (q[..., 0] == 0) & (ux == 0) & (uy == 0)] = (0.0, 1.0, 0.0, 0.0)  # exactly u = −z
    q /= np.sqrt(np.einsum("...i,...i->...", q, q))[..., None]
    return (a + b) / 2, q, lengths


def nearest_axis_point(point, direction, near) -> np.ndarray:
    """The point of the line through `point` along `direction` that is nearest to `near`."""
    p = as_array(point, "point", (3,))
    d = as_array(direction, "direction", (3,))
    r = as_array(near, "near", (3,))
    if p.shape == d.shape == r.shape == (3,):  # one line, in floats (the same formula)
        p0, p1, p2 = p.tolist()
        d0, d1, d2 = d.tolist()
        r0, r1, r2 = r.tolist()
        nd = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        if nd == 0:
            raise ValueError("direction must be a non-zero vector")
        d0, d1, d2 = d0 / nd, d1 / nd, d2 / nd
        t = (r0 - p0) * d0 + (r1 - p1) * d1 + (r2 - p2) * d2
        return np.array([p0 + t * d0, p1 + t * d1, p2 + t * d2])
    d = _unit(d, "direction")
    return p + np.sum((r - p) * d, axis=-1, keepdims=True) * d


def axis_grid(point, direction, extent: float, n: int, n_axial: int | None = None) -> np.ndarray:
    """Points (n·n·n_axial, 3) of a grid of side 2·extent centred on `point`, aligned with
    axis_frame(point, direction): n points across the axis in each of x and y, n_axial (default n) along it.
    It is symmetric under quarter turns about the axis; an even n keeps every point off the axis."""
    n_axial = n if n_axial is None else n_axial
    for name, k in (("n", n), ("n_axial", n_axial)):
        if not (isinstance(k, int | np.integer) and k >= 1):
            raise ValueError(f"{name} must be a positive integer, got {k!r}")
    if not (isinstance(extent, int | float | np.floating) and math.isfinite(extent) and extent > 0):
        raise ValueError(f"extent must be a positive finite number, got {extent!r}")
    T = axis_frame(point, direction)
    return _local_grid(float(extent), int(n), int(n_axial)) @ T[:3, :3].T + T[:3, 3]


class HelicalField(NamedTuple):
    """The velocity field of one twist sampled on a grid around its axis (see helical_field)."""

    axis: ScrewAxis
    points: np.ndarray  # (m, 3)
    velocities: np.ndarray  # (m, 3): v + ω × p
    speed: np.ndarray  # (m,)


def helical_field(V, near, extent: float, n: int) -> HelicalField:
    """v_p = v + ω × p = v + [ω]p of one twist V (6,) at the points of axis_grid(c, ŝ, extent, n), c the
    point of V's axis nearest `near` and ŝ its direction; points where the field vanishes (speed at most
    1e-9 of the largest, i.e. on the axis of a pitch-0 twist) are left out."""
    V = as_array(V, "V", (6,))
    if V.shape != (6,):
        raise ValueError(f"V must be one twist of shape (6,), got {V.shape}")
    axis = screw_axis(V)
    points = axis_grid(nearest_axis_point(axis.point, axis.direction, near), axis.direction, extent, n)
    w0, w1, w2 = V[:3].tolist()
    velocities = points @ np.array([[0.0, w2, -w1], [-w2, 0.0, w0], [w1, -w0, 0.0]]) + V[3:]  # p @ [ω]ᵀ
    speed = np.sqrt(np.einsum("ij,ij->i", velocities, velocities))
    moving = speed > tolerances.FIELD_ZERO * float(speed.max(initial=0.0))
    if not moving.all():
        points, velocities, speed = points[moving], velocities[moving], speed[moving]
    return HelicalField(axis, points, velocities, speed)


@functools.lru_cache(maxsize=16)
def _local_grid(extent: float, n: int, n_axial: int) -> np.ndarray:
    s = np.linspace(-extent, extent, n) if n > 1 else np.zeros(1)
    a = np.linspace(-extent, extent, n_axial) if n_axial > 1 else np.zeros(1)
    grid = np.stack(np.meshgrid(s, s, a, indexing="ij"), axis=-1).reshape(-1, 3)
    grid.flags.writeable = False
    return grid


def screw_path(S, point, thetas) -> np.ndarray:
    """Positions (m, 3) of the body point `point` (at θ = 0) moved by exp([S]θ) for each θ in `thetas`:
    a helix about the axis of S (a circle for pitch 0, a line for pitch ∞)."""
    S = as_array(S, "S", (6,))
    p = as_array(point, "point", (3,))
    th = as_array(thetas, "thetas").reshape(-1)
    R, t = _core.exp_rp(S[None, :] * th[:, None])
    return np.einsum("mij,j->mi", R, p) + t


def wrench_axis(F) -> ScrewAxis:
    """The screw of a wrench F = (m, f): the line of action through q = f × m / |f|² along f/|f|,
    pitch h = f·m / |f|², magnitude |f|; a pure couple (f = 0): direction m/|m|, pitch inf, magnitude |m|."""
    F = as_array(F, "F", (6,))
    try:
        return screw_axis(np.concatenate([F[..., 3:], F[..., :3]], axis=-1))
    except ValueError:
        raise ValueError("F is the zero wrench: it has no axis or pitch") from None


def twist_from_rates(J, rates) -> np.ndarray:
    """V = J θ̇ (..., 6): the twist produced by joint rates θ̇ (..., n) through a Jacobian J (..., 6, n)."""
    J = as_array(J, "J", (6, None))
    r = as_array(rates, "rates", (J.shape[-1],))
    return np.einsum("...ij,...j->...i", J, r)


def ellipsoid_pose(axes) -> tuple[np.ndarray, np.ndarray]:
    """(R, radii) of the ellipsoid whose semi-axis vectors are the columns of `axes` (..., 3, 3)
    (mutually orthogonal, as Manipulability.linear_axes): R a rotation (det +1) whose columns are the unit
    semi-axis directions, radii their lengths (a zero-length axis gets a direction completing R)."""
    A = as_array(axes, "axes", (3, 3))
    radii = np.linalg.norm(A, axis=-2)
    U, _, Vt = np.linalg.svd(A)
    # The orthogonal factor nearest A·diag(1/radii): U Vᵀ, with a column sign flip to make det +1.
    R = U @ Vt
    flip = np.linalg.det(R) < 0
    small = np.argmin(radii, axis=-1)
    sign = np.ones(radii.shape)
    np.put_along_axis(sign, small[..., None], np.where(flip, -1.0, 1.0)[..., None], axis=-1)
    return R * sign[..., None, :], radii


def to_frame(T, points) -> np.ndarray:
    """Coordinates in the frame T (4, 4) of points (..., 3) given in space coordinates: R⁻¹(p − t)."""
    T = as_array(T, "T", (4, 4))
    p = as_array(points, "points", (3,))
    return np.einsum("ji,...j->...i", T[:3, :3], p - T[:3, 3])


def line_angle(d1, d2) -> np.ndarray:
    """The angle (rad, in [0, π]) between directions d1 and d2 (..., 3): atan2(|d1 × d2|, d1 · d2)."""
    a = as_array(d1, "d1", (3,))
    b = as_array(d2, "d2", (3,))
    return np.arctan2(np.linalg.norm(_core.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def line_distance(p1, d1, p2, d2) -> np.ndarray:
    """The distance between the line through p1 along d1 and the line through p2 along d2 (..., 3):
    |(p2 − p1) · n̂| with n = d1 × d2, or |(p2 − p1) × d̂1| for parallel lines (|n| < tolerances.PARALLEL)."""
    p1, d1 = as_array(p1, "p1", (3,)), _unit(as_array(d1, "d1", (3,)), "d1")
    p2, d2 = as_array(p2, "p2", (3,)), _unit(as_array(d2, "d2", (3,)), "d2")
    r = p2 - p1
    n = _core.cross(d1, d2)
    s = np.linalg.norm(n, axis=-1)
    parallel = s < tolerances.PARALLEL
    skew = np.abs(np.sum(r * n, axis=-1)) / np.where(parallel, 1.0, s)
    return np.where(parallel, np.linalg.norm(_core.cross(r, d1), axis=-1), skew)


def clip_line(point, direction, lo, hi, *, min_length: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(a, b): the part of the line through `point` along `direction` inside the box lo ≤ x ≤ hi (slab
    clipping). A line that misses the box, or whose part inside is shorter than min_length, gives the
    min_length segment centred on its point nearest the box's centre."""
    p = np.asarray(as_array(point, "point", (3,)), dtype=float).reshape(3)
    d = _unit(np.asarray(as_array(direction, "direction", (3,)), dtype=float).reshape(3), "direction")
    lo, hi = np.asarray(lo, dtype=float).reshape(3), np.asarray(hi, dtype=float).reshape(3)
    t0, t1 = -np.inf, np.inf
    for k in range(3):
        if abs(d[k]) < tolerances.PARALLEL:
            if not lo[k] <= p[k] <= hi[k]:
                t0, t1 = 1.0, 0.0  # parallel to this slab and outside it
                break
            continue
        a, b = (lo[k] - p[k]) / d[k], (hi[k] - p[k]) / d[k]
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    if t1 - t0 >= min_length and np.isfinite(t1 - t0):
        return p + t0 * d, p + t1 * d
    c = nearest_axis_point(p, d, (lo + hi) / 2)
    return c - d * (min_length / 2), c + d * (min_length / 2)


def bounding_box(points) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (3,): the axis-aligned box of points (..., 3)."""
    pts = np.asarray(as_array(points, "points", (3,)), dtype=float).reshape(-1, 3)
    if not len(pts):
        raise ValueError("bounding_box needs at least one point")
    return pts.min(axis=0), pts.max(axis=0)


def frame_view(lo, hi, fov: float, aspect: float = 1.0, direction=(1.0, -1.0, 0.75), margin: float = 1.05):
    """(position, look_at): a camera at look_at + D·d̂ looking at the centre of the box lo..hi (3,), up +z,
    with a vertical field of view `fov` (rad) on a picture `aspect` = width / height wide, at the smallest
    distance D that shows every corner of the box (then × margin). With the camera's right r̂, up û and
    forward f̂ = −d̂, a corner at offset p from the centre is seen when |p·r̂| ≤ (D + p·f̂) tan(fov_h / 2) and
    |p·û| ≤ (D + p·f̂) tan(fov / 2)."""
    lo, hi = np.asarray(lo, dtype=float).reshape(3), np.asarray(hi, dtype=float).reshape(3)
    d = _unit(np.asarray(direction, dtype=float).reshape(3), "direction")
    if not (0 < fov < math.pi) or not aspect > 0:
        raise ValueError(f"fov must be in (0, π) and aspect > 0, got {fov!r} and {aspect!r}")
    f = -d
    right = np.cross(f, [0.0, 0.0, 1.0])
    right = right / np.linalg.norm(right) if np.linalg.norm(right) > 1e-9 else np.array([1.0, 0.0, 0.0])
    up = np.cross(right, f)
    centre = (lo + hi) / 2
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]) - centre
    tv = math.tan(fov / 2)
    th = tv * aspect
    need = np.maximum(np.abs(corners @ right) / th, np.abs(corners @ up) / tv) - corners @ f
    distance = max(float(need.max()), 1e-3) * margin
    return centre + distance * d, centre
