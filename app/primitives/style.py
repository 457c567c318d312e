"""Colours, label text and small mesh shapes shared by the primitives (drawing only, no screw math)."""

from __future__ import annotations

import contextlib
import math

import numpy as np
import trimesh
from viser import _messages as _viser_messages
from viser._assignable_props_api import AssignablePropsBase, colors_to_uint8
from viser._scene_handles import SceneNodeHandle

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


def wxyz(R: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) of rotation matrices (..., 3, 3), as viser wants them: Day's four cases
    ("Converting a Rotation Matrix to a Quaternion"), chosen as viser.transforms.SO3.from_matrix does."""
    R = np.asarray(R, dtype=float)
    if R.size <= 72:  # up to 8 rotations: the same cases in floats, cheaper than the array version
        q = [_wxyz_one(*m) for m in R.reshape(-1, 9).tolist()]
        return np.array(q).reshape(R.shape[:-2] + (4,))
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


def _wxyz_one(r00, r01, r02, r10, r11, r12, r20, r21, r22) -> tuple[float, float, float, float]:
    if r22 < 0:
        if r00 > r11:
            t = 1 + r00 - r11 - r22
            q = (r21 - r12, t, r10 + r01, r02 + r20)
        else:
            t = 1 - r00 + r11 - r22
            q = (r02 - r20, r10 + r01, t, r21 + r12)
    elif r00 < -r11:
        t = 1 - r00 - r11 + r22
        q = (r10 - r01, r02 + r20, r21 + r12, t)
    else:
        t = 1 + r00 + r11 + r22
        q = (t, r21 - r12, r02 - r20, r10 - r01)
    k = 0.5 / math.sqrt(t)
    return (q[0] * k, q[1] * k, q[2] * k, q[3] * k)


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
_PLAIN_TYPES = (str, bool, float, int)


def _live_node(handle):
    """The state of a live viser scene node handle whose queueing this module knows, else None."""
    impl = getattr(handle, "_impl", None)
    queue = getattr(getattr(impl, "api", None), "_queue_scene_message", None)
    if queue is None or getattr(impl, "removed", True) or not isinstance(handle, SceneNodeHandle):
        return None
    return impl


def _set_pose(handle, name: str, value) -> bool:
    """handle.position / handle.wxyz = value as viser's setter does it (store the value, queue the same
    message through the node's scene, skip it when np.allclose(value, old value)), with that test written
    out for 3 or 4 floats (np.allclose took about a third of the setter's time). False, and nothing done,
    when the handle is not a live scene node of the shape this relies on (then the setter is used)."""
    impl = _live_node(handle)
    current = getattr(impl, name, None)
    if impl is None or not isinstance(current, np.ndarray):
        return False
    make, size = _POSE_MESSAGES[name]
    v = tuple(map(float, np.ravel(value)))
    if len(v) != size or current.shape != (size,):
        return False
    if all(abs(a - b) <= 1e-8 + 1e-5 * abs(b) for a, b in zip(v, current.tolist())):
        return True  # what the setter's np.allclose(value, current) skips
    current[:] = v
    impl.api._queue_scene_message(make(impl.name, v))
    return True


def _same_plain_type(value, current) -> bool:
    """value and current are both str, bool, float or int (the same one), or tuples of as many floats."""
    if type(value) is not type(current):
        return False
    if type(value) is tuple:
        return len(value) == len(current) and all(type(x) is float for x in (*value, *current))
    return type(value) in _PLAIN_TYPES


def _set_props(handle, values: dict) -> bool:
    """handle.<name> = value for each plain props field of a scene node in `values` (points, colors,
    scales, text, ...), as viser's generic props assignment does it: an array is cast to the stored
    array's dtype (colours to uint8 by viser's own rule) and stored, a str / bool / number of the stored
    type is stored; then ONE SceneNodeUpdateMessage carries private copies of the changed values (viser
    sends one message per assignment, and skips nothing cheaper: its per-call matching of type hints was
    most of an assignment's cost). False, and nothing done, where that rule may not be what the handle
    does (a property setter, an assignment hook, a type change, a removed node): then setattr is used."""
    impl = _live_node(handle)
    cls = type(handle)
    if impl is None or cls._on_prop_assigned is not AssignablePropsBase._on_prop_assigned:
        return False
    props = impl.props
    for name, value in values.items():
        if isinstance(getattr(cls, name, None), property) or name not in handle._prop_hints:
            return False
        current = getattr(props, name)
        if not (isinstance(current, np.ndarray) or _same_plain_type(value, current)):
            return False
    updates = {}
    for name, value in values.items():
        current = getattr(props, name)
        if isinstance(current, np.ndarray):
            v = np.asarray(value)
            if current.dtype == np.uint8 and "color" in name:
                v = colors_to_uint8(v)
            v = v.astype(current.dtype)  # a copy: neither the caller's array nor the stored one
            if v.shape == current.shape:
                current[:] = v
            else:
                setattr(props, name, v.copy())
        elif value == current:
            continue
        else:
            v = value
            setattr(props, name, v)
        updates[name] = v
    if updates:
        impl.api._queue_scene_message(_viser_messages.SceneNodeUpdateMessage(impl.name, updates))
    return True


def _token(value):
    return value if isinstance(value, str | bool) else np.asarray(value, dtype=np.float64).tobytes()


class Assigner:
    """put(handle, name, value): assign a handle property unless it equals the last value put there
    (a bytes comparison, cheaper than viser's own check; viser sends nothing for unchanged values either).
    A scene node's position and wxyz go through _set_pose, its other plain props through _set_props;
    put.props(handle, name=value, ...) sends the changed ones of several props in one message."""

    def __init__(self):
        self._last: dict[tuple[int, str], object] = {}

    def __call__(self, handle, name: str, value) -> None:
        self.props(handle, **{name: value})

    def props(self, handle, **values) -> None:
        changed, tokens = {}, {}
        for name, value in values.items():
            key, token = (id(handle), name), _token(value)
            if self._last.get(key) != token:
                changed[name], tokens[key] = value, token
        if not changed:
            return
        poses = {k: changed.pop(k) for k in _POSE_MESSAGES if k in changed}
        for name, value in poses.items():
            if not _set_pose(handle, name, value):
                setattr(handle, name, value)
        if changed and not _set_props(handle, changed):
            for name, value in changed.items():
                setattr(handle, name, value)
        self._last.update(tokens)


class Layer:
    """A primitive whose nodes all hang below one frame, `self.root`: `visible` shows or hides them together."""

    root: object

    @property
    def visible(self) -> bool:
        return self.root.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.root.visible = bool(value)
