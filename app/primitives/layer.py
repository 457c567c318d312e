"""Layer: the base of primitives whose nodes hang below one frame."""

from __future__ import annotations


class Layer:
    """A primitive whose nodes all hang below one frame, `self.root`: `visible` shows or hides them together."""

    root: object

    @property
    def visible(self) -> bool:
        return self.root.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.root.visible = bool(value)
