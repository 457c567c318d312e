"""ReferenceFrameView: the end-effector pose from a robot file's own kinematics, drawn over the POE one."""

from __future__ import annotations

import numpy as np

from .. import viser_adapter
from .frame import FrameView
from .layer import Layer

GAP = (230, 30, 30)


class ReferenceFrameView(Layer):
    """Thin, longer axes at the reference pose T_ref, and a red segment from the POE end-effector origin
    to the reference origin (zero length, so invisible, when the two agree)."""

    def __init__(self, scene, prefix: str, label: str, *, axes_length: float = 0.3):
        self.root = scene.add_frame(prefix, show_axes=False)
        self.frame = FrameView(scene, f"{prefix}/frame", label, axes_length=axes_length)
        self.frame.frame.axes_radius = axes_length / 60
        if self.frame.label is not None:  # at the tip of its z axis, off the POE end-effector's label
            self.frame.label.position = (0.0, 0.0, axes_length)
        self.gap = scene.add_line_segments(f"{prefix}/gap", np.zeros((1, 2, 3)), np.array(GAP), thickness=3.0)
        self.put = viser_adapter.Assigner()

    def update(self, T_poe, T_ref) -> None:
        T_poe, T_ref = np.asarray(T_poe, dtype=float), np.asarray(T_ref, dtype=float)
        self.frame.update(T_ref)
        self.put(self.gap, "points", np.stack([T_poe[:3, 3], T_ref[:3, 3]])[None])
