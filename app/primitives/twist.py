"""TwistView: the ω and v arrows of a twist at a reference point, and the velocity of a body point."""

from __future__ import annotations

import numpy as np

import screwcore as sc

from . import formatting, palette
from .layer import Layer

_TINY = 1e-12


class _Arrow:
    """One labelled arrow, hidden when its vector is zero."""

    def __init__(self, scene, name: str, text: str, color, radius: float):
        self.text = text
        self.handle = scene.add_arrows(
            name, np.array([[[0, 0, 0], [0, 0, 1.0]]]), np.array(color), shaft_radius=radius, head_radius=radius * 3
        )
        self.label = scene.add_label(name + "_label", text, font_screen_scale=0.8)

    def update(self, start, vector, scale: float, unit: str) -> None:
        start = np.asarray(start, dtype=float)
        vector = np.asarray(vector, dtype=float)
        n = float(np.linalg.norm(vector))
        shown = n > _TINY
        self.handle.visible = shown
        self.label.visible = shown
        if shown:
            end = start + vector * scale
            self.handle.points = np.stack([start, end])[None]
            self.label.position = end
            self.label.text = f"{self.text} = {formatting.vec(vector)} {unit}"


class TwistView(Layer):
    """V = (ω, v): the ω arrow and the velocity arrow of the body point at `reference` (v itself when the
    reference is the origin), and the velocity v_P = v + ω × P of the body point P."""

    def __init__(self, scene, prefix: str, *, scale: float = 0.5, radius: float = 0.015, visible: bool = True):
        self.scene = scene
        self.scale = scale
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        self.omega = _Arrow(scene, f"{prefix}/omega", "ω", palette.OMEGA, radius)
        self.v = _Arrow(scene, f"{prefix}/v", "v", palette.VELOCITY, radius)
        self.v_point = _Arrow(scene, f"{prefix}/v_point", "v_P", palette.POINT_VELOCITY, radius)
        self.point = scene.add_icosphere(f"{prefix}/point", radius=radius * 2.5, color=palette.POINT_VELOCITY)

    def update(self, V, reference=(0.0, 0.0, 0.0), body_point=None) -> None:
        V = np.asarray(V, dtype=float)
        ref = np.asarray(reference, dtype=float)
        self.omega.update(ref, V[:3], self.scale, "rad/s")
        self.v.text = "v" if not np.any(ref) else "v_ref"
        self.v.update(ref, sc.point_velocity(V, ref), self.scale, "m/s")
        has_point = body_point is not None
        self.point.visible = has_point
        if has_point:
            p = np.asarray(body_point, dtype=float)
            self.point.position = p
            self.v_point.update(p, sc.point_velocity(V, p), self.scale, "m/s")
        else:
            self.v_point.handle.visible = self.v_point.label.visible = False
