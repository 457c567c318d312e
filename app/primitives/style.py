"""Colours, label text and small mesh shapes shared by the primitives (drawing only, no screw math)."""

from __future__ import annotations

import contextlib
import math

import numpy as np
import trimesh
from viser import _messages as _viser_messages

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


def pitch_text(h: float, unit: str = "m/rad") -> str:
    if math.isinf(h):
        return "∞"
    if abs(h) <= ZERO_PITCH:
        return "0"
    return f"{h:.3g} {unit}"


def num(x: float) -> str:
    """A short number for readouts ('0' for tiny values, no '-0')."""
    if not math.isfinite(x):
        return "∞" if x > 0 else ("−∞" if x < 0 else "nan")
    if abs(x) < 5e-10:
        return "0"
    return f"{x:.4g}".replace("-", "−")


def vec(v) -> str:
    return "(" + ", ".join(num(float(x)) for x in np.ravel(v)) + ")"


def speed_colors(speed: np.ndarray) -> np.ndarray:
    """(N, 3) uint8 colours for speeds, scaled to the largest one."""
    speed = np.asarray(speed, dtype=float)
    top = float(speed.max(initial=0.0))
    t = speed / top if top > 0 else np.zeros_like(speed)
    x = t * (len(_STOPS) - 1)
    i = np.clip(np.floor(x).astype(int), 0, len(_STOPS) - 2)
    f = (x - i)[:, None]
    return np.round(_STOPS[i] * (1 - f) + _STOPS[i + 1] * f).astype(np.uint8)


def wxyz(R: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) of rotation matrices (..., 3, 3), as viser wants them: Day's four cases
    ("Converting a Rotation Matrix to a Quaternion"), chosen as viser.transforms.SO3.from_matrix does."""
    R = np.asarray(R, dtype=float)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R.reshape(-1, 9).T
    t = np.array([1 + r00 - r11 - r22, 1 - r00 + r11 - r22, 1 - r00 - r11 + r22, 1 + r00 + r11 + r22])
    q = np.array(  # (case, w x y z, matrix)
        [
            [r21 - r12, t[0], r10 + r01, r02 + r20],
            [r02 - r20, r10 + r01, t[1], r21 + r12],
            [r10 - r01, r02 + r20, r21 + r12, t[2]],
            [t[3], r21 - r12, r02 - r20, r10 - r01],
        ]
    )
    case = np.where(r22 < 0, np.where(r00 > r11, 0, 1), np.where(r00 < -r11, 2, 3))
    k = np.arange(len(case))
    return (q[case, :, k] * (0.5 / np.sqrt(t[case, k]))[:, None]).reshape(R.shape[:-2] + (4,))


def unit_cylinder(sections: int = 20) -> trimesh.Trimesh:
    """Radius 1, height 1 along z, centred: posed and scaled by (radius, radius, length)."""
    return trimesh.creation.cylinder(radius=1.0, height=1.0, sections=sections)


def unit_box() -> trimesh.Trimesh:
    return trimesh.creation.box(extents=(1.0, 1.0, 1.0))


def nut(radius: float = 0.3, hole: float = 0.12, height: float = 0.2) -> trimesh.Trimesh:
    """A hexagonal nut centred on the origin, its hole along z."""
    return trimesh.creation.annulus(r_min=hole, r_max=radius, height=height, sections=6)


def arc(radius: float, start: float, stop: float, count: int = 32) -> np.ndarray:
    """Points (count, 3) of a circular arc in the local xy plane (a glyph for a couple)."""
    t = np.linspace(start, stop, count)
    return np.stack([radius * np.cos(t), radius * np.sin(t), np.zeros_like(t)], axis=-1)


def polyline(points: np.ndarray) -> np.ndarray:
    """Segments (m − 1, 2, 3) joining consecutive points."""
    p = np.asarray(points, dtype=float)
    return np.stack([p[:-1], p[1:]], axis=1)


def atomic(scene):
    """The scene's `atomic()` context (its websocket's): the browser applies the updates inside together."""
    interface = getattr(scene, "_websock_interface", None)
    return interface.atomic() if hasattr(interface, "atomic") else contextlib.nullcontext()


# viser's own messages for a scene node's pose (what its position / wxyz setters queue)
_POSE_MESSAGES = {
    "position": (_viser_messages.SetPositionMessage, 3),
    "wxyz": (_viser_messages.SetOrientationMessage, 4),
}


def _set_pose(handle, name: str, value) -> bool:
    """handle.position / handle.wxyz = value as viser's setter does it (store the value, queue the same
    message through the node's scene, skip it when np.allclose(value, old value)), with that test written
    out for 3 or 4 floats (np.allclose took about a third of the setter's time). False, and nothing done,
    when the handle is not a live scene node of the shape this relies on (then the setter is used)."""
    impl = getattr(handle, "_impl", None)
    current = getattr(impl, name, None)
    queue = getattr(getattr(impl, "api", None), "_queue_scene_message", None)
    if not isinstance(current, np.ndarray) or queue is None or getattr(impl, "removed", True):
        return False
    make, size = _POSE_MESSAGES[name]
    v = tuple(map(float, np.ravel(value)))
    if len(v) != size or current.shape != (size,):
        return False
    if all(abs(a - b) <= 1e-8 + 1e-5 * abs(b) for a, b in zip(v, current.tolist())):
        return True  # what the setter's np.allclose(value, current) skips
    current[:] = v
    queue(make(impl.name, v))
    return True


class Assigner:
    """put(handle, name, value): assign a handle property unless it equals the last value put there
    (a bytes comparison, cheaper than viser's own check; viser sends nothing for unchanged values either).
    A scene node's position and wxyz go through _set_pose."""

    def __init__(self):
        self._last: dict[tuple[int, str], object] = {}

    def __call__(self, handle, name: str, value) -> None:
        token = value if isinstance(value, str | bool) else np.asarray(value, dtype=np.float64).tobytes()
        key = (id(handle), name)
        if self._last.get(key) == token:
            return
        if not (name in _POSE_MESSAGES and _set_pose(handle, name, value)):
            setattr(handle, name, value)
        self._last[key] = token


class Layer:
    """A primitive whose nodes all hang below one frame, `self.root`: `visible` shows or hides them together."""

    root: object

    @property
    def visible(self) -> bool:
        return self.root.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.root.visible = bool(value)
