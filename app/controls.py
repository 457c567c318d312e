"""What a browser may send for each kind of control: a value inside the control's own bounds, options and type.

`checked(handle, value)` is the value as the control stores it (float or int for a slider or number field,
a tuple of floats for a vector, ...) or raises Refused, whose one-line reason names the bound and never echoes
what was sent. Every GUI value from a browser goes through it (screwlab.viser_adapter.guard_gui calls it before viser
stores the value or runs a callback), so pages can trust `.value`; values a page assigns itself are its own.

Bounds are the control's own: a slider's [min, max] (and whole numbers for an integer slider), a number
field's or vector's min/max where given, a dropdown's or button group's options, a checkbox's on/off, a
button's click, a colour's 0…255 channels, a text field's length (TEXT_LIMIT characters). A disabled
control takes nothing. Numbers must be finite.
"""

from __future__ import annotations

import math

import viser

TEXT_LIMIT = 1000  # characters of a text field (an answer, a matrix of 36 entries, fits many times)
_TOLERANCE = 1e-9  # relative to a slider's span: a browser's step arithmetic may land a hair outside


class Refused(ValueError):
    """A value a control does not take; the message is the reason, without the value."""


def _number(value, lo, hi, integer: bool, span: float | None = None) -> float | int:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise Refused("must be a number")
    x = float(value)
    if not math.isfinite(x):
        raise Refused("must be a finite number")
    tol = _TOLERANCE * (span if span is not None else 0.0)
    if (lo is not None and x < lo - tol) or (hi is not None and x > hi + tol):
        if lo is not None and hi is not None:
            raise Refused(f"must be a number from {lo:g} to {hi:g}")
        raise Refused(f"must be at least {lo:g}" if lo is not None else f"must be at most {hi:g}")
    if lo is not None:
        x = max(x, lo)
    if hi is not None:
        x = min(x, hi)
    if integer:
        if x != round(x):
            raise Refused("must be a whole number")
        return int(round(x))
    return x


def _numbers(value, n: int, lo, hi) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise Refused(f"must be {n} numbers")
    lo = (None,) * n if lo is None else tuple(lo)
    hi = (None,) * n if hi is None else tuple(hi)
    return tuple(float(_number(v, a, b, False)) for v, a, b in zip(value, lo, hi))


def _is_integer_control(handle) -> bool:
    return type(handle.value) is int and all(float(x).is_integer() for x in (handle.min, handle.max, handle.step))


def checked(handle, value):
    """The value `handle` stores for `value` from a browser, or Refused."""
    if getattr(handle, "disabled", False):
        raise Refused("is disabled")
    if isinstance(handle, viser.GuiButtonHandle):
        if value is not True:
            raise Refused("a button only takes a click")
        return True
    if isinstance(handle, viser.GuiUploadButtonHandle):
        raise Refused("takes a file only as an upload")
    if isinstance(handle, viser.GuiCheckboxHandle):
        if not isinstance(value, bool):
            raise Refused("must be on or off")
        return value
    if isinstance(handle, (viser.GuiDropdownHandle, viser.GuiButtonGroupHandle)):
        if not isinstance(value, str) or value not in tuple(handle.options):
            raise Refused(f"must be one of its {len(handle.options)} options")
        return value
    if isinstance(handle, viser.GuiTextHandle):
        if not isinstance(value, str) or len(value) > TEXT_LIMIT:
            raise Refused(f"must be text of at most {TEXT_LIMIT} characters")
        return value
    if isinstance(handle, viser.GuiSliderHandle):
        span = float(handle.max) - float(handle.min)
        x = _number(value, float(handle.min), float(handle.max), _is_integer_control(handle), span)
        return x if type(handle.value) is int else float(x)
    if isinstance(handle, viser.GuiNumberHandle):
        x = _number(value, handle.min, handle.max, type(handle.value) is int)
        return x if type(handle.value) is int else float(x)
    if isinstance(handle, viser.GuiMultiSliderHandle):
        n = len(handle.value)
        lo, hi = float(handle.min), float(handle.max)
        xs = _numbers(value, n, (lo,) * n, (hi,) * n)
        if list(xs) != sorted(xs):
            raise Refused("its values must be in increasing order")
        return tuple(type(c)(x) for c, x in zip(handle.value, xs))
    if isinstance(handle, (viser.GuiVector2Handle, viser.GuiVector3Handle)):
        return _numbers(value, len(handle.value), handle.min, handle.max)
    if isinstance(handle, (viser.GuiRgbHandle, viser.GuiRgbaHandle)):
        n = len(handle.value)
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise Refused(f"must be {n} whole numbers from 0 to 255")
        return tuple(int(_number(v, 0, 255, True)) for v in value)
    raise Refused("takes no value from the browser")
