"""WrenchView: a force on its line of action, a couple as a curved arrow, and the wrench's axis;
WrenchesView: many wrenches, batched (forces and axes)."""

from __future__ import annotations

import math

import numpy as np

from screwcore import geometry

from . import formatting, palette, quaternions, shapes
from .batched import ArrowsView
from .layer import Layer
from .screw_axis import ScrewAxesView, ScrewAxisView

_TINY = 1e-12


class WrenchView(Layer):
    """The force f as an arrow at its point of application on its line of action (a thin line through the
    point along f), the free couple c as a curved arrow about c at the same point, and the screw axis of
    the resulting wrench F = (m, f) (geometry.wrench_axis) with its pitch."""

    def __init__(self, scene, prefix: str, *, scale: float = 0.5, line_length: float = 6.0, visible: bool = True):
        self.scene = scene
        self.scale = scale
        self.line_length = line_length
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        self.force = scene.add_arrows(
            f"{prefix}/force",
            np.array([[[0, 0, 0], [0, 0, 1.0]]]),
            np.array(palette.FORCE),
            shaft_radius=0.02,
            head_radius=0.06,
            head_length=0.15,
        )
        self.line = scene.add_line_segments(
            f"{prefix}/line_of_action", np.zeros((1, 2, 3)), np.array(palette.FORCE), thickness=0.006
        )
        self.force_label = scene.add_label(f"{prefix}/force_label", "f", font_screen_scale=0.8)
        # The couple glyph: a 300° arc about local z ending in an arrowhead, posed with z along c.
        self.couple = scene.add_frame(f"{prefix}/couple", show_axes=False)
        r = 0.3
        arc = shapes.arc(r, 0.0, math.radians(300))
        self.couple_arc = scene.add_line_segments(
            f"{prefix}/couple/arc", shapes.polyline(arc), np.array(palette.COUPLE), thickness=0.02
        )
        end = arc[-1]
        tangent = np.array([-math.sin(math.radians(300)), math.cos(math.radians(300)), 0.0])
        self.couple_head = scene.add_arrows(
            f"{prefix}/couple/head",
            np.array([[end - 0.01 * tangent, end + 0.12 * tangent]]),
            np.array(palette.COUPLE),
            shaft_radius=0.02,
            head_radius=0.06,
            head_length=0.12,
        )
        self.couple_label = scene.add_label(f"{prefix}/couple/label", "c", position=(r, 0, 0), font_screen_scale=0.8)
        self.axis = ScrewAxisView(
            scene, f"{prefix}/axis", units=("N", "N·m", "m"), magnitude_names=("|f|", "|m|"), name="wrench axis"
        )

    def compute(self, F, point, force, couple):
        f = np.asarray(force, dtype=float)
        c = np.asarray(couple, dtype=float)
        axis = geometry.wrench_axis(F)
        has_force = float(np.linalg.norm(f)) > _TINY
        has_couple = float(np.linalg.norm(c)) > _TINY
        couple_pose = geometry.axis_frame(point, c) if has_couple else None
        return axis, f, c, has_force, has_couple, couple_pose

    def update(self, F, point, force, couple=(0.0, 0.0, 0.0)) -> None:
        axis, f, c, has_force, has_couple, pose = self.compute(F, point, force, couple)
        p = np.asarray(point, dtype=float)
        self.force.visible = self.line.visible = self.force_label.visible = has_force
        if has_force:
            u = f / np.linalg.norm(f)  # unit direction, to place the line
            tip = p + f * self.scale
            self.force.points = np.stack([p, tip])[None]
            self.line.points = np.stack([p - u * self.line_length / 2, p + u * self.line_length / 2])[None]
            self.force_label.position = tip
            self.force_label.text = f"f = {formatting.vec(f)} N"
        self.couple.visible = has_couple
        if has_couple:
            self.couple.position = pose[:3, 3]
            self.couple.wxyz = quaternions.wxyz(pose[:3, :3])
            self.couple_label.text = f"c = {formatting.vec(c)} N·m"
        self.axis.update(axis, anchor=p)


class WrenchesView(Layer):
    """N wrenches F (N, 6): each force f as an arrow at the point of its wrench axis nearest the origin
    (batched), and the N wrench axes with their pitch (a ScrewAxesView; a pure couple is a free arrow)."""

    def __init__(
        self, scene, prefix: str, count: int, *, scale: float = 0.5, labels: bool = True, visible: bool = True, **axes
    ):
        self.scale = scale
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        self.force = ArrowsView(scene, f"{prefix}/force", palette.FORCE, 0.02, 0.06, 0.15)
        units = dict(units=("N", "N·m", "m"), magnitude_names=("|f|", "|m|"))
        self.axes = ScrewAxesView(scene, f"{prefix}/axes", count, labels=labels, **units, **axes)

    def update(self, F) -> None:
        F = np.asarray(F, dtype=float).reshape(-1, 6)
        axes = geometry.wrench_axis(F)
        f = F[:, 3:]
        has_force = np.linalg.norm(f, axis=1) > _TINY
        self.force.update(np.asarray(axes.point)[has_force], f[has_force] * self.scale)
        self.axes.update(axes)
