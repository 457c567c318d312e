"""VelocityFieldView: the helicoidal field v_P = v + ω × P of a twist on a grid around its axis."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwcore import geometry

from . import style
from .screw_axis import ScrewAxisView


class VelocityFieldView:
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
        self.grid: np.ndarray | None = None
        self.velocities: np.ndarray | None = None
        self.max_speed = 0.0

    @property
    def visible(self) -> bool:
        return self.root.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.root.visible = bool(value)

    @property
    def count(self) -> int:
        """The number of arrows drawn."""
        return len(self.arrows.points)

    def compute(self, V, near=(0.0, 0.0, 0.0), extent: float | None = None, density: int | None = None):
        """Everything update() draws, without touching the scene (raises ValueError on bad input)."""
        extent = self.extent if extent is None else float(extent)
        density = self.density if density is None else int(density)
        axis = sc.screw_axis(V)
        centre = geometry.nearest_axis_point(axis.point, axis.direction, near)
        grid = geometry.axis_grid(centre, axis.direction, extent, density)
        vel = sc.point_velocity(V, grid)
        return axis, grid, vel, extent, density

    def update(self, V, near=(0.0, 0.0, 0.0), extent: float | None = None, density: int | None = None) -> None:
        axis, grid, vel, extent, density = self.compute(V, near, extent, density)
        speed = np.linalg.norm(vel, axis=-1)
        top = float(speed.max(initial=0.0))
        moving = speed > 1e-9 * top
        if not moving.all():
            grid, vel, speed = grid[moving], vel[moving], speed[moving]
        spacing = 2 * extent / max(density - 1, 1)
        k = 0.9 * spacing / top if top > 0 else 0.0
        points = np.stack([grid, grid + vel * k], axis=1)
        with style.atomic(self.scene):
            if density != self.density or extent != self.extent or self.grid is None:
                self.arrows.shaft_radius = 0.025 * spacing
                self.arrows.head_radius = 0.08 * spacing
                self.arrows.head_length = 0.25 * spacing
            self.arrows.points = points
            self.arrows.colors = style.speed_colors(speed)
        self.extent, self.density = extent, density
        self.grid, self.velocities, self.max_speed = grid, vel, top
        if self.axis is not None:
            self.axis.update(axis)
