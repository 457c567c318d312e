"""FrameView: a pose T ∈ SE(3) drawn as labelled axes."""

from __future__ import annotations

import numpy as np

from . import style


class FrameView:
    def __init__(self, scene, prefix: str, label: str = "", *, axes_length: float = 0.25, visible: bool = True):
        self.frame = scene.add_frame(
            prefix, show_axes=True, axes_length=axes_length, axes_radius=axes_length / 20, visible=visible
        )
        self.label = scene.add_label(f"{prefix}/label", label, font_screen_scale=0.8)
        self.T: np.ndarray | None = None
        self.put = style.Assigner()

    @property
    def visible(self) -> bool:
        return self.frame.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.frame.visible = bool(value)

    def update(self, T, label: str | None = None) -> None:
        T = np.asarray(T, dtype=float)
        self.put(self.frame, "position", T[:3, 3])
        self.put(self.frame, "wxyz", style.wxyz(T[:3, :3]))
        if label is not None:
            self.put(self.label, "text", label)
        self.T = T
