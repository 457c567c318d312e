"""ScrewAxisView: screw axes with their pitch and magnitude."""

from __future__ import annotations

import math

import numpy as np

from screwcore import ScrewAxis, geometry

from .. import viser_adapter
from . import formatting, palette, quaternions
from .layer import Layer


class ScrewAxesView(Layer):
    """`count` screw axes: each the line through `point` along `direction` (length `length`), an arrow
    along its direction, and a label with pitch and magnitude,
    coloured by pitch class. The line and arrow are centred on the axis point nearest the anchor (default:
    the axis point nearest the origin). A pure translation (pitch ∞) is drawn as a free arrow at its anchor.

    Units for the label: twists ("rad/s", "m/s", "m/rad"), wrenches ("N", "N·m", "m"). labels=False draws
    no labels (and adds no label nodes).
    """

    def __init__(
        self,
        scene,
        prefix: str,
        count: int = 1,
        *,
        length: float = 4.0,
        arrow_length: float = 0.5,
        thickness: float = 0.012,
        names: list[str] | None = None,
        units: tuple[str, str, str] = ("rad/s", "m/s", "m/rad"),
        magnitude_names: tuple[str, str] = ("|ω|", "|v|"),
        labels: bool = True,
        show_magnitude: bool = True,
        visible: bool = True,
    ):
        self.scene = scene
        self.prefix = prefix
        self.count = count
        self.length = length
        self.arrow_length = arrow_length
        self.units = units
        self.magnitude_names = magnitude_names
        self.show_magnitude = show_magnitude
        self.pitch_in_label = True  # False: a label is its name alone
        self.names = list(names) if names is not None else ([""] * count)
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        zeros = np.zeros((count, 2, 3))
        self.lines = scene.add_line_segments(f"{prefix}/lines", zeros, np.array(palette.ROTATION), thickness=thickness)
        tip = zeros.copy()
        tip[:, 1, 2] = arrow_length
        self.arrows = scene.add_arrows(
            f"{prefix}/arrows",
            tip,
            np.array(palette.ROTATION),
            shaft_radius=thickness * 1.2,
            head_radius=thickness * 4,
            head_length=min(0.12, arrow_length * 0.4),
        )
        # labels=False adds no label nodes (a batch of many axes)
        self.labels = [scene.add_label(f"{prefix}/label{i}", "", font_screen_scale=0.8) for i in range(count * labels)]
        self.axes: ScrewAxis | None = None
        self.highlight: dict[int, tuple[int, int, int]] = {}  # axis index -> colour drawn instead of its pitch class
        self.put = viser_adapter.Assigner()

    def label_text(self, i: int, h: float, magnitude: float) -> str:
        if not self.pitch_in_label:
            return self.names[i]
        kind = 1 if math.isinf(h) else 0
        parts = [self.names[i]] if self.names[i] else []
        parts.append(f"h = {formatting.pitch_text(h, self.units[2])}")
        if self.show_magnitude:
            parts.append(f"{self.magnitude_names[kind]} = {formatting.num(magnitude)} {self.units[kind]}")
        return "  ".join(parts)

    def update(self, axes: ScrewAxis, anchors=None) -> None:
        """Draw screw_axis(...) results (batched over `count`, or one axis when count = 1).
        anchors (count, 3): centre each line on its axis point nearest the anchor; a pure translation starts there."""
        point = np.asarray(axes.point, dtype=float).reshape(self.count, 3)
        direction = np.asarray(axes.direction, dtype=float).reshape(self.count, 3)
        pitch = np.asarray(axes.pitch, dtype=float).reshape(self.count)
        magnitude = np.asarray(axes.magnitude, dtype=float).reshape(self.count)
        translation = np.isinf(pitch)
        if anchors is None:
            anchor = centre = point
        else:
            anchor = np.asarray(anchors, dtype=float).reshape(self.count, 3)
            centre = geometry.nearest_axis_point(point, direction, anchor)
        half = direction * (self.length / 2)
        lines = np.stack([centre - half, centre + half], axis=1)
        lines[translation] = anchor[translation, None, :]  # no line for a pure translation
        start = np.where(translation[:, None], anchor, centre)
        arrows = np.stack([start, start + direction * self.arrow_length], axis=1)
        label_at = np.where(translation[:, None], arrows[:, 1], centre + half)
        self.axes, self._pitch, self._magnitude = axes, pitch.tolist(), magnitude.tolist()
        colors = self._colors()
        self.put.props(self.lines, points=lines, colors=np.repeat(colors[:, None, :], 2, axis=1))
        self.put.props(self.arrows, points=arrows, colors=colors)
        for i, label in enumerate(self.labels):
            self.put.props(label, position=label_at[i], text=self.label_text(i, self._pitch[i], self._magnitude[i]))

    def _colors(self) -> np.ndarray:
        return np.array(
            [self.highlight.get(i, palette.pitch_color(h)) for i, h in enumerate(self._pitch)], dtype=np.uint8
        )

    def refresh(self) -> None:
        """Redraw the labels and colours from the last axes drawn (after `names` or `highlight` changed)."""
        if self.axes is None:
            return
        colors = self._colors()
        self.put.props(self.lines, colors=np.repeat(colors[:, None, :], 2, axis=1))
        self.put.props(self.arrows, colors=colors)
        self.relabel()

    def relabel(self) -> None:
        """Redraw the labels' text from the last axes drawn (after `names` changed)."""
        if self.axes is None:
            return
        for i, label in enumerate(self.labels):
            self.put(label, "text", self.label_text(i, self._pitch[i], self._magnitude[i]))


class ScrewAxisView(ScrewAxesView):
    """One screw axis (see ScrewAxesView)."""

    def __init__(self, scene, prefix: str, *, name: str = "", **kwargs):
        super().__init__(scene, prefix, 1, names=[name], **kwargs)

    def update(self, axis: ScrewAxis, anchor=None) -> None:
        super().update(axis, None if anchor is None else np.reshape(anchor, (1, 3)))


class MovingScrewAxisView(ScrewAxisView):
    """One screw axis drawn once in its own frame, the root node: its line, arrow and label lie along the
    local z axis, and update() poses the root at the drawn centre with z along the axis (geometry.axis_frame),
    so a moved axis costs one pose and no geometry; the local drawing is redone only when the label's text,
    the kind of axis (a line, or a free vector for pitch ∞) or the line's length (update(length=...), e.g.
    the part of the axis inside the robot's box) changes by more than 2 %."""

    def __init__(self, scene, prefix: str, **kwargs):
        super().__init__(scene, prefix, **kwargs)
        self._drawn: tuple | None = None

    def update(self, axis: ScrewAxis, anchor=None, length: float | None = None) -> None:
        if length is not None and abs(length - self.length) > 0.02 * self.length:
            self.length, self._drawn = float(length), None
        point = np.asarray(axis.point, dtype=float).reshape(3)
        direction = np.asarray(axis.direction, dtype=float).reshape(3)
        pitch, magnitude = float(np.reshape(axis.pitch, ())), float(np.reshape(axis.magnitude, ()))
        translation = math.isinf(pitch)
        if anchor is None:
            start = point
        else:
            anchor = np.asarray(anchor, dtype=float).reshape(3)
            start = anchor if translation else geometry.nearest_axis_point(point, direction, anchor)
        T = geometry.axis_frame(start, direction)
        self.put.props(self.root, position=T[:3, 3], wxyz=quaternions.wxyz(T[:3, :3]))
        key = (translation, self.label_text(0, pitch, magnitude))
        if key != self._drawn:
            local = ScrewAxis(np.zeros(3), np.array([0.0, 0.0, 1.0]), pitch, magnitude)
            super().update(local, anchor=np.zeros(3))
            self._drawn = key
        self.axes = axis
