"""Reading robot files' values explicitly: text, mappings (JSON, YAML), numbers, limits, joint types, and the
Robot built from them.

Every error is a RobotFileError naming the file and the element; the reading is bounded (file_limits), and
a message describes what the file held without quoting more than a short scalar of it. Shared by the
screw-list, DH and URDF loaders.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import file_limits
from .model import Robot, RobotFileError

JOINT_TYPES = ("revolute", "prismatic", "continuous")


def read_text(path: Path) -> str:
    """The file as UTF-8 text, at most file_limits.MAX_TEXT_BYTES of it."""
    return file_limits.read_text(path)


def read_mapping(path: Path) -> dict:
    """A YAML or JSON robot file's top-level mapping, read with bounded work (see file_limits)."""
    text = read_text(path)
    data = file_limits.json_data(text, path) if path.suffix.lower() == ".json" else file_limits.yaml_data(text, path)
    if not isinstance(data, dict):
        raise RobotFileError(f"{path}: top level must be a mapping, got {type(data).__name__}")
    return data


def _got(x) -> str:
    """What a file held where a value belongs, described without quoting more than a short scalar."""
    if isinstance(x, str):
        shown = repr(x) if len(x) <= 24 and x.isprintable() else f"text of {len(x)} characters"
        try:
            file_limits.parse_float(x)
            return f"{shown} (YAML reads a number without a '.' or with an unsigned exponent as text: write 1.0e+3)"
        except ValueError:
            return shown
    if isinstance(x, bool):
        return repr(x)
    return f"a {type(x).__name__}"


def numbers(value, path: Path, where: str, shape: tuple[int, ...]) -> np.ndarray:
    """Parse a nested list of numbers explicitly; bools and strings are refused. (The readers have bounded
    the document's nesting and size, so the walk is too.)"""

    def walk(x, loc):
        if isinstance(x, bool) or not isinstance(x, (int, float, list, tuple)):
            raise RobotFileError(f"{path}: {loc}: expected a number, got {_got(x)}")
        if isinstance(x, (list, tuple)):
            return [walk(e, f"{loc}[{i}]") for i, e in enumerate(x)]
        try:
            return float(x)
        except OverflowError:
            raise RobotFileError(f"{path}: {loc}: number too large for a float") from None

    try:
        arr = np.asarray(walk(value, where), dtype=np.float64)
    except ValueError as exc:  # ragged nesting
        if isinstance(exc, RobotFileError):
            raise
        raise RobotFileError(f"{path}: {where}: rows of different lengths") from None
    if arr.shape != shape:
        raise RobotFileError(f"{path}: {where}: expected shape {shape}, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise RobotFileError(f"{path}: {where}: contains a non-finite number")
    return arr


def limits_entry(value, path: Path, where: str) -> np.ndarray:
    """[lower, upper] or null (unlimited: ±inf)."""
    if value is None:
        return np.array([-np.inf, np.inf])
    return numbers(value, path, where, (2,))


def joint_type(value, path: Path, where: str) -> tuple[str, bool]:
    """(type, continuous) from a file's joint type: revolute, prismatic or continuous (revolute, unlimited)."""
    if not isinstance(value, str) or value not in JOINT_TYPES:
        raise RobotFileError(
            f"{path}: {where}: unknown joint type {_got(value)} (use revolute, prismatic or continuous)"
        )
    return ("revolute", True) if value == "continuous" else (value, False)


def home_matrix(data: dict, path: Path) -> tuple[np.ndarray, str]:
    keys = [k for k in ("home", "M") if k in data]
    if not keys:
        raise RobotFileError(f"{path}: missing 'home' (the 4×4 end-effector pose M at θ = 0)")
    if len(keys) == 2:
        raise RobotFileError(f"{path}: give either 'home' or 'M', not both")
    return numbers(data[keys[0]], path, keys[0], (4, 4)), keys[0]


_ARRAYS = (
    ("screws", "joint screws overflow"),
    ("home", "home pose overflows"),
    ("joint_frames", "joint frames overflow"),
)


def _check_finite(file: Path, arrays: dict) -> None:
    """Numbers near 1e308 in a file overflow once multiplied: refuse them, naming the file."""
    for key, what in _ARRAYS:
        if key in arrays and not np.isfinite(np.asarray(arrays[key], dtype=np.float64)).all():
            raise RobotFileError(f"{file}: the {what} (not finite): a length in the file is far too large")


def file_robot(file: Path, build) -> Robot:
    """build() (a Robot) for a file, or a RobotFileError naming the file: every array finite, the fields
    consistent."""
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused just below
            robot = build()
    except RobotFileError:
        raise
    except ValueError as exc:
        raise RobotFileError(f"{file}: {' '.join(str(exc).split())}") from None
    _check_finite(file, {key: getattr(robot, key) for key, _ in _ARRAYS})
    return robot


def robot_from_fields(file: Path, **fields) -> Robot:
    """Robot(**fields) for a file, or a RobotFileError naming the file (see file_robot)."""
    _check_finite(file, fields)
    return file_robot(file, lambda: Robot(**fields))
