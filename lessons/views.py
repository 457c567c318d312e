"""Small drawing pieces for lesson scenes: each owns its viser handles, built once, updated by assignment.

They draw what the lesson computed with screwcore (no screw math here). To be replaced by the
app's primitives (app/primitives) once those exist.
"""

from __future__ import annotations

import numpy as np
import viser.transforms as vtf

RED, GREEN, BLUE = (220, 50, 47), (40, 160, 60), (38, 110, 210)
ORANGE, PURPLE, GREY, BLACK = (240, 140, 0), (150, 60, 180), (150, 150, 150), (30, 30, 30)


class Arrows:
    """A batch of arrows from `starts` along `vectors` (N may change between updates)."""

    def __init__(self, scene, name: str, color=BLUE, shaft_radius=0.02, head_radius=0.05, head_length=0.1):
        self.scene, self.name, self.color = scene, name, color
        self.style = dict(shaft_radius=shaft_radius, head_radius=head_radius, head_length=head_length)
        self.handle = scene.add_arrows(name, np.zeros((1, 2, 3), np.float32), color, **self.style)
        self.n = 1

    def update(self, starts, vectors, visible: bool = True) -> None:
        starts = np.atleast_2d(np.asarray(starts, dtype=np.float64))
        vectors = np.atleast_2d(np.asarray(vectors, dtype=np.float64))
        starts = np.broadcast_to(starts, vectors.shape)
        pts = np.stack([starts, starts + vectors], axis=1).astype(np.float32)
        if len(pts) == 0:
            self.handle.visible = False
            return
        if len(pts) != self.n:
            self.handle = self.scene.add_arrows(self.name, pts, self.color, visible=visible, **self.style)
            self.n = len(pts)
        else:
            self.handle.points = pts
            self.handle.visible = visible


class Polyline:
    """Connected segments through points (M, 3), or several polylines (K, M, 3)."""

    def __init__(self, scene, name: str, color=GREY, thickness: float = 3.0):
        self.scene, self.name, self.color, self.thickness = scene, name, color, thickness
        self.handle = scene.add_line_segments(
            name, np.zeros((1, 2, 3), np.float32), color, thickness=thickness, thickness_units="screen"
        )
        self.n = 1

    def update(self, points, visible: bool = True) -> None:
        p = np.asarray(points, dtype=np.float64)
        p = p[None] if p.ndim == 2 else p
        segs = np.stack([p[:, :-1], p[:, 1:]], axis=2).reshape(-1, 2, 3).astype(np.float32)
        if len(segs) != self.n:
            self.handle = self.scene.add_line_segments(
                self.name, segs, self.color, thickness=self.thickness, thickness_units="screen", visible=visible
            )
            self.n = len(segs)
        else:
            self.handle.points = segs
            self.handle.visible = visible


class Pose:
    """A coordinate frame (with an optional box as the body) at a 4×4 pose."""

    def __init__(self, scene, name: str, axes_length=0.4, box=None, box_color=ORANGE, opacity=None):
        self.frame = scene.add_frame(name, axes_length=axes_length, axes_radius=0.02 * axes_length / 0.5)
        self.box = None
        if box is not None:
            self.box = scene.add_box(name + "/box", box_color, dimensions=box, opacity=opacity)

    def update(self, T, visible: bool = True) -> None:
        T = np.asarray(T, float)
        self.frame.wxyz = vtf.SO3.from_matrix(T[:3, :3]).wxyz
        self.frame.position = tuple(T[:3, 3])
        self.frame.visible = visible


class Points:
    """Small spheres-like point cloud markers."""

    def __init__(self, scene, name: str, color=BLACK, size: float = 0.06):
        self.scene, self.name, self.color, self.size = scene, name, color, size
        self.handle = scene.add_point_cloud(
            name, np.zeros((1, 3), np.float32), color, point_size=size, point_shape="circle", precision="float32"
        )
        self.n = 1

    def update(self, points, visible: bool = True) -> None:
        p = np.atleast_2d(np.asarray(points, dtype=np.float32))
        if len(p) != self.n:
            self.handle = self.scene.add_point_cloud(
                self.name,
                p,
                self.color,
                point_size=self.size,
                point_shape="circle",
                precision="float32",
                visible=visible,
            )
            self.n = len(p)
        else:
            self.handle.points = p
            self.handle.visible = visible
