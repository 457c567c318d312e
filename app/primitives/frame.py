"""FrameView: a pose T ∈ SE(3) drawn as axes, with a label and, optionally, a box as the body it carries."""

from __future__ import annotations

import numpy as np

from .. import viser_adapter
from . import palette, quaternions


class FrameView:
    """Axes of length `axes_length` at T; `label` text beside them (none when empty); `box` (dx, dy, dz),
    a box of `box_color` and `opacity` centred on the frame."""

    def __init__(
        self,
        scene,
        prefix: str,
        label: str = "",
        *,
        axes_length: float = 0.25,
        visible: bool = True,
        box=None,
        box_color=palette.ORANGE,
        opacity: float | None = None,
    ):
        self.scene, self.prefix = scene, prefix
        self.frame = scene.add_frame(
            prefix, show_axes=True, axes_length=axes_length, axes_radius=axes_length / 20, visible=visible
        )
        self.label = scene.add_label(f"{prefix}/label", label, font_screen_scale=0.8) if label else None
        self.box = None if box is None else scene.add_box(f"{prefix}/box", box_color, dimensions=box, opacity=opacity)
        self.T: np.ndarray | None = None
        self.put = viser_adapter.Assigner()

    @property
    def visible(self) -> bool:
        return self.frame.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.frame.visible = bool(value)

    def update(self, T, label: str | None = None) -> None:
        T = np.asarray(T, dtype=float)
        self.put(self.frame, "position", T[:3, 3])
        self.put(self.frame, "wxyz", quaternions.wxyz(T[:3, :3]))
        if label is not None:
            if self.label is None:
                self.label = self.scene.add_label(f"{self.prefix}/label", label, font_screen_scale=0.8)
            self.put(self.label, "text", label)
        self.T = T
