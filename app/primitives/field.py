"""VelocityFieldView: the helicoidal field v_P = v + ω × P of a twist on a grid around its axis."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

import screwcore as sc
from screwcore import geometry

from .. import viser_adapter
from . import palette
from .layer import Layer
from .screw_axis import ScrewAxisView


class FieldData(NamedTuple):
    """The field on its grid: the points that move, their velocities and speeds."""

    axis: sc.ScrewAxis
    grid: np.ndarray
    velocities: np.ndarray
    speed: np.ndarray
    max_speed: float
    extent: float
    density: int


class VelocityFieldView(Layer):
    """One batched arrow per point of an n×n×n grid (side 2·extent, n = density) centred on the twist's axis
    at the axis point nearest `near` and aligned with it, so the field's symmetry about the axis shows.
    Arrows are scaled so the fastest is 0.9 grid spacings long and coloured by speed; points where the
    field vanishes (on the axis of a pitch-0 twist) get no arrow. With axis=True the view also draws the
    axis."""

    def __init__(
        self, scene, prefix: str, *, extent: float = 2.0, density: int = 14, axis: bool = False, visible: bool = True
    ):
        self.scene = scene
        self.extent = float(extent)
        self.density = int(density)
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        n = self.density**3
        self.arrows = scene.add_arrows(f"{prefix}/arrows", np.zeros((n, 2, 3)), np.zeros((n, 3), dtype=np.uint8))
        self.axis = ScrewAxisView(scene, f"{prefix}/axis", length=4 * self.extent) if axis else None
        self.data: FieldData | None = None
        self.put = viser_adapter.Assigner()

    @property
    def count(self) -> int:
        """The number of arrows drawn."""
        return len(self.arrows.points)

    def compute(self, V, near=(0.0, 0.0, 0.0), extent: float | None = None, density: int | None = None) -> FieldData:
        """Everything draw() needs, without touching the scene (raises ValueError on bad input)."""
        extent = self.extent if extent is None else float(extent)
        density = self.density if density is None else int(density)
        f = geometry.helical_field(V, near, extent, density)
        top = float(f.speed.max(initial=0.0))
        return FieldData(f.axis, f.points, f.velocities, f.speed, top, extent, density)

    def draw(self, d: FieldData) -> None:
        spacing = 2 * d.extent / max(d.density - 1, 1)
        k = 0.9 * spacing / d.max_speed if d.max_speed > 0 else 0.0
        points = np.stack([d.grid, d.grid + d.velocities * k], axis=1)
        with viser_adapter.atomic(self.scene):
            if d.density != self.density or d.extent != self.extent or self.data is None:
                self.arrows.shaft_radius = 0.025 * spacing
                self.arrows.head_radius = 0.08 * spacing
                self.arrows.head_length = 0.25 * spacing
            self.put.props(self.arrows, points=points, colors=palette.speed_colors(d.speed))
        self.extent, self.density, self.data = d.extent, d.density, d
        if self.axis is not None:
            self.axis.update(d.axis)

    def update(self, V, near=(0.0, 0.0, 0.0), extent: float | None = None, density: int | None = None) -> None:
        self.draw(self.compute(V, near, extent, density))

    @property
    def grid(self):
        return None if self.data is None else self.data.grid

    @property
    def velocities(self):
        return None if self.data is None else self.data.velocities

    @property
    def max_speed(self) -> float:
        return 0.0 if self.data is None else self.data.max_speed
