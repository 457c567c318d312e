"""The one palette of screwlab's scenes: colours by meaning, a screw's colour by its pitch class, and the
speed colour map of velocity fields (drawing only, no screw math)."""

from __future__ import annotations

import math

import numpy as np

ROTATION = (40, 110, 230)  # pitch 0
POSITIVE = (235, 130, 20)  # finite pitch > 0 (right-handed screw)
NEGATIVE = (160, 60, 200)  # finite pitch < 0 (left-handed screw)
TRANSLATION = (20, 160, 70)  # pitch ∞
OMEGA = (220, 40, 40)
VELOCITY = (30, 120, 220)
POINT_VELOCITY = (240, 160, 0)
FORCE = (200, 30, 30)
COUPLE = (130, 40, 170)
LINK = (170, 175, 185)
REVOLUTE = (60, 130, 230)
PRISMATIC = (240, 150, 30)
BODY = (205, 170, 90)
BOLT = (120, 120, 130)
PATH = (230, 60, 140)
ELLIPSOID = (80, 200, 200)
DEPENDENT = (250, 200, 0)  # joint screws of a minimal dependent set at a singular configuration
LINT_ERROR = (230, 30, 30)  # joints with a lint error
COMPARED = (120, 120, 120)  # the joint screws of the model compared with (the second chain)
DISAGREE = (255, 90, 180)  # joints that disagree with the model compared with
FLOOR, FLOOR_SECTION = (205, 208, 214), (160, 164, 172)  # the floor grid's cells and sections

# plain colours, for scenes that name an object by its colour
RED, GREEN, BLUE = (220, 50, 47), (40, 160, 60), (38, 110, 210)
ORANGE, PURPLE, GREY, BLACK = (240, 140, 0), (150, 60, 180), (150, 150, 150), (30, 30, 30)

ZERO_PITCH = 1e-9

# Speed colour map (low → high): dark blue, teal, yellow-green, orange, red.
_STOPS = np.array([[40, 40, 150], [30, 150, 170], [150, 210, 60], [250, 160, 30], [220, 30, 30]], dtype=float)


def pitch_color(h: float) -> tuple[int, int, int]:
    """Colour of a screw by its pitch class: 0, > 0, < 0, ∞."""
    if math.isinf(h):
        return TRANSLATION
    if abs(h) <= ZERO_PITCH:
        return ROTATION
    return POSITIVE if h > 0 else NEGATIVE


def _speed_table(steps: int = 1024) -> np.ndarray:
    """The colour map sampled at steps + 1 equal steps (exact at its stops when steps is a multiple of 4)."""
    x = np.linspace(0.0, len(_STOPS) - 1, steps + 1)
    i = np.minimum(np.floor(x).astype(int), len(_STOPS) - 2)
    f = (x - i)[:, None]
    return np.round(_STOPS[i] * (1 - f) + _STOPS[i + 1] * f).astype(np.uint8)


_SPEED_LUT = _speed_table()


def speed_colors(speed: np.ndarray) -> np.ndarray:
    """(N, 3) uint8 colours for speeds, scaled to the largest one, looked up in _SPEED_LUT."""
    speed = np.asarray(speed, dtype=float)
    top = float(speed.max(initial=0.0))
    steps = len(_SPEED_LUT) - 1
    k = steps / top if top > 0 else 0.0
    return _SPEED_LUT[np.clip(np.rint(speed * k), 0, steps).astype(np.intp)]
