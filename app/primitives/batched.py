"""Batched marks: N arrows, polyline segments or points in one scene node each, updated by assignment.

When N changes, the node is added again under the same name (every per-item array changes at once)."""

from __future__ import annotations

import numpy as np

from . import palette


class ArrowsView:
    """A batch of arrows from `starts` along `vectors` (N may change between updates)."""

    def __init__(self, scene, name: str, color=palette.BLUE, shaft_radius=0.02, head_radius=0.05, head_length=0.1):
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


class PolylineView:
    """Connected segments through points (M, 3), or several polylines (K, M, 3)."""

    def __init__(self, scene, name: str, color=palette.GREY, thickness: float = 3.0):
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


class PointsView:
    """Round point markers of one colour and size."""

    def __init__(self, scene, name: str, color=palette.BLACK, size: float = 0.06):
        self.scene, self.name, self.color, self.size = scene, name, color, size
        self.handle = self._add(np.zeros((1, 3), np.float32), True)
        self.n = 1

    def _add(self, p, visible: bool):
        return self.scene.add_point_cloud(
            self.name, p, self.color, point_size=self.size, point_shape="circle", precision="float32", visible=visible
        )

    def update(self, points, visible: bool = True) -> None:
        p = np.atleast_2d(np.asarray(points, dtype=np.float32))
        if len(p) != self.n:
            self.handle = self._add(p, visible)
            self.n = len(p)
        else:
            self.handle.points = p
            self.handle.visible = visible
