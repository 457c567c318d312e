"""Small meshes and point sets the primitives draw with: unit cylinder and box, a nut, arcs, polylines."""

from __future__ import annotations

import numpy as np
import trimesh


def unit_cylinder(sections: int = 20) -> trimesh.Trimesh:
    """Radius 1, height 1 along z, centred: posed and scaled by (radius, radius, length)."""
    return trimesh.creation.cylinder(radius=1.0, height=1.0, sections=sections)


def unit_box() -> trimesh.Trimesh:
    return trimesh.creation.box(extents=(1.0, 1.0, 1.0))


def nut(radius: float = 0.3, hole: float = 0.12, height: float = 0.2) -> trimesh.Trimesh:
    """A hexagonal nut centred on the origin, its hole along z."""
    return trimesh.creation.annulus(r_min=hole, r_max=radius, height=height, sections=6)


def arc(radius: float, start: float, stop: float, count: int = 32) -> np.ndarray:
    """Points (count, 3) of a circular arc in the local xy plane (a glyph for a couple)."""
    t = np.linspace(start, stop, count)
    return np.stack([radius * np.cos(t), radius * np.sin(t), np.zeros_like(t)], axis=-1)


def polyline(points: np.ndarray) -> np.ndarray:
    """Segments (m − 1, 2, 3) joining consecutive points."""
    p = np.asarray(points, dtype=float)
    return np.stack([p[:-1], p[1:]], axis=1)
