"""TwistView: the ω and v arrows of a twist at a reference point, and the velocity of a body point;
TwistsView: the ω and v arrows of many twists, batched."""

from __future__ import annotations

import numpy as np

import screwcore as sc

from . import formatting, palette
from .batched import ArrowsView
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


class TwistsView(Layer):
    """N twists V (N, 6) at N reference points (N, 3): the ω arrows and the arrows of the velocities
    v + ω × ref of the body points at the references, two batched nodes; zero vectors get no arrow."""

    def __init__(self, scene, prefix: str, *, scale: float = 0.5, radius: float = 0.015, visible: bool = True):
        self.scale = scale
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        style = dict(shaft_radius=radius, head_radius=radius * 3, head_length=radius * 8)
        self.omega = ArrowsView(scene, f"{prefix}/omega", palette.OMEGA, **style)
        self.v = ArrowsView(scene, f"{prefix}/v", palette.VELOCITY, **style)

    def update(self, V, reference=(0.0, 0.0, 0.0)) -> None:
        V = np.asarray(V, dtype=float).reshape(-1, 6)
        ref = np.broadcast_to(np.asarray(reference, dtype=float), (len(V), 3))
        for view, vectors in ((self.omega, V[:, :3]), (self.v, sc.point_velocity(V, ref))):
            shown = np.linalg.norm(vectors, axis=1) > _TINY
            view.update(ref[shown], vectors[shown] * self.scale)
