"""Reading robot files' values explicitly: text, mappings (JSON, YAML), numbers, limits, joint types.

Every error is a RobotFileError naming the file and the element. Shared by the screw-list and DH loaders.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .model import RobotFileError

JOINT_TYPES = ("revolute", "prismatic", "continuous")


def read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise RobotFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise RobotFileError(f"{path}: cannot read: {exc.strerror or exc}") from None


def read_mapping(path: Path) -> dict:
    text = read_text(path)
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text)
    except Exception as exc:  # the parsers' own errors carry line and column
        msg = " ".join(str(exc).replace('in "<unicode string>", ', "").split())
        raise RobotFileError(f"{path}: malformed {path.suffix[1:].upper()}: {msg}") from None
    if not isinstance(data, dict):
        raise RobotFileError(f"{path}: top level must be a mapping, got {type(data).__name__}")
    return data


def numbers(value, path: Path, where: str, shape: tuple[int, ...]) -> np.ndarray:
    """Parse a nested list of numbers explicitly; bools and strings are refused."""

    def walk(x, loc):
        if isinstance(x, bool) or not isinstance(x, (int, float, list, tuple)):
            raise RobotFileError(f"{path}: {loc}: expected a number, got {x!r}")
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
    if value not in JOINT_TYPES:
        raise RobotFileError(f"{path}: {where}: unknown joint type {value!r} (use revolute, prismatic or continuous)")
    return ("revolute", True) if value == "continuous" else (value, False)


def home_matrix(data: dict, path: Path) -> tuple[np.ndarray, str]:
    keys = [k for k in ("home", "M") if k in data]
    if not keys:
        raise RobotFileError(f"{path}: missing 'home' (the 4×4 end-effector pose M at θ = 0)")
    if len(keys) == 2:
        raise RobotFileError(f"{path}: give either 'home' or 'M', not both")
    return numbers(data[keys[0]], path, keys[0], (4, 4)), keys[0]
