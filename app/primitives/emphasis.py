"""The projector style: labels larger and lines thicker, for a room that reads the screen from afar."""

from __future__ import annotations

import viser

from .. import viser_adapter

PROJECTOR = 1.6  # how much larger labels and how much thicker lines are in the projector style


def emphasize(scene, factor: float) -> int:
    """Multiply the font size of every label and the thickness of every line of `scene` by `factor`; the
    number of nodes changed. emphasize(scene, 1 / factor) undoes it."""
    changed = 0
    for handle in viser_adapter.scene_nodes(scene).values():
        if isinstance(handle, viser.LabelHandle):
            handle.font_screen_scale = float(handle.font_screen_scale) * factor
        elif isinstance(handle, viser.LineSegmentsHandle):
            handle.thickness = float(handle.thickness) * factor  # (in its own units, world or screen)
        else:
            continue
        changed += 1
    return changed
