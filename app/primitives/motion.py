"""ScrewMotionView: a body screwed along an axis by exp([S]θ), and the helix a body point traces."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry

from . import palette, quaternions, shapes


class ScrewMotionView:
    """A nut (or a box) whose pose at θ is exp([S]θ)·T₀, with T₀ on the bolt through `home` along the axis
    direction of S; and the path exp([S]θ)·P of a body point P over θ ∈ theta_range, with a marker at
    the current θ. Two layers: `motion_visible` (bolt and body) and `path_visible` (path and marker)."""

    def __init__(
        self,
        scene,
        prefix: str,
        *,
        body: str = "nut",
        theta_range: tuple[float, float] = (-2 * math.pi, 2 * math.pi),
        samples: int = 240,
        bolt_length: float = 4.0,
        visible: bool = True,
    ):
        self.scene = scene
        self.theta_range = theta_range
        self.thetas = np.linspace(theta_range[0], theta_range[1], samples)
        self.bolt_length = bolt_length
        self.motion_root = scene.add_frame(f"{prefix}/motion", show_axes=False, visible=visible)
        self.path_root = scene.add_frame(f"{prefix}/path", show_axes=False, visible=visible)
        cyl = shapes.unit_cylinder()
        self.bolt = scene.add_mesh_simple(
            f"{prefix}/motion/bolt", cyl.vertices, cyl.faces, color=palette.BOLT, scale=(0.1, 0.1, bolt_length)
        )
        shape = shapes.nut() if body == "nut" else shapes.unit_box()
        self.body = scene.add_mesh_simple(
            f"{prefix}/motion/body",
            shape.vertices,
            shape.faces,
            color=palette.BODY,
            scale=1.0 if body == "nut" else (0.5, 0.35, 0.25),
            flat_shading=True,
        )
        self.path = scene.add_line_segments(
            f"{prefix}/path/line", np.zeros((samples - 1, 2, 3)), np.array(palette.PATH), thickness=0.015
        )
        self.marker = scene.add_icosphere(f"{prefix}/path/marker", radius=0.05, color=palette.PATH)
        self.pose: np.ndarray | None = None

    @property
    def motion_visible(self) -> bool:
        return self.motion_root.visible

    @motion_visible.setter
    def motion_visible(self, value: bool) -> None:
        self.motion_root.visible = bool(value)

    @property
    def path_visible(self) -> bool:
        return self.path_root.visible

    @path_visible.setter
    def path_visible(self, value: bool) -> None:
        self.path_root.visible = bool(value)

    def compute_shape(self, S, home, body_point):
        axis = sc.screw_axis(S)
        T0 = geometry.axis_frame(home, axis.direction)
        path = geometry.screw_path(S, body_point, self.thetas)
        return T0, path

    def update(self, S, theta: float, home, body_point) -> None:
        """Redraw everything for the screw S (bolt, path) and the current θ (body, marker)."""
        T0, path = self.compute_shape(S, home, body_point)
        self.bolt.position = T0[:3, 3]
        self.bolt.wxyz = quaternions.wxyz(T0[:3, :3])
        self.path.points = shapes.polyline(path)
        self._S, self._T0, self._point = np.asarray(S, dtype=float), T0, np.asarray(body_point, dtype=float)
        self.set_theta(theta)

    def set_theta(self, theta: float) -> None:
        """Move only the body and the marker (the bolt and the path depend on S alone)."""
        T = sc.exp_se3(self._S * theta) @ self._T0
        marker = geometry.screw_path(self._S, self._point, [theta])[0]
        self.body.position = T[:3, 3]
        self.body.wxyz = quaternions.wxyz(T[:3, :3])
        self.marker.position = marker
        self.pose = T
