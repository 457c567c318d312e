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


class FramesView:
    """N poses T (N, 4, 4) as one batched-axes node (N may change between updates: the node is then added
    again under the same name)."""

    def __init__(self, scene, prefix: str, *, axes_length: float = 0.25, visible: bool = True):
        self.scene, self.prefix, self.axes_length = scene, prefix, axes_length
        self.visible_at_start = visible
        self.handle = None
        self.n = 0
        self.put = viser_adapter.Assigner()

    @property
    def visible(self) -> bool:
        return self.handle.visible if self.handle is not None else self.visible_at_start

    @visible.setter
    def visible(self, value: bool) -> None:
        if self.handle is None:
            self.visible_at_start = bool(value)
        else:
            self.handle.visible = bool(value)

    def update(self, T) -> None:
        T = np.asarray(T, dtype=float).reshape(-1, 4, 4)
        q, p = quaternions.wxyz(T[:, :3, :3]), T[:, :3, 3]
        if len(T) != self.n:
            visible = self.visible
            self.handle = self.scene.add_batched_axes(
                self.prefix,
                q,
                p,
                axes_length=self.axes_length,
                axes_radius=self.axes_length / 20,
                visible=visible,
            )
            self.n, self.put = len(T), viser_adapter.Assigner()
        else:
            self.put.props(self.handle, batched_wxyzs=q, batched_positions=p)
        self.T = T
