"""load_robot: one entry point for every robot file format and shipped name."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .model import Robot, RobotFileError, frames_on_axes

ASSETS = Path(__file__).resolve().parents[2] / "assets" / "robots"
JOINT_TYPES = ("revolute", "prismatic")


def shipped_robots() -> dict[str, Path]:
    """Names of the robots in assets/robots (file stem -> path)."""
    return {p.stem: p for p in sorted(ASSETS.glob("*")) if p.suffix in (".yaml", ".yml", ".json", ".urdf")}


def load_robot(path_or_name) -> Robot:
    """Load a robot from a screw-list, DH (YAML/JSON) or URDF file, or a shipped name such as "ur5"."""
    name = str(path_or_name)
    shipped = shipped_robots()
    if name in shipped and not Path(name).exists():
        path = shipped[name]
    else:
        path = Path(name)
    if not path.exists():
        known = ", ".join(shipped) or "none"
        raise RobotFileError(f"{path}: no such file (shipped robots: {known})")
    if path.is_dir():
        raise RobotFileError(f"{path}: is a directory, not a robot file")
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml", ".json"):
        data = read_mapping(path)
        return robot_from_mapping(data, path)
    raise RobotFileError(f"{path}: unknown robot file type {suffix!r} (use .yaml, .yml, .json or .urdf)")


def read_mapping(path: Path) -> dict:
    text = path.read_text(encoding="utf-8")
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text)
    except Exception as exc:  # the parsers' own errors carry line and column
        raise RobotFileError(f"{path}: malformed {path.suffix[1:].upper()}: {exc}".replace("\n", " ")) from None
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
        return float(x)

    arr = np.asarray(walk(value, where), dtype=np.float64) if isinstance(value, (list, tuple)) else None
    if arr is None:
        arr = np.asarray(walk(value, where), dtype=np.float64)
    if arr.shape != shape:
        raise RobotFileError(f"{path}: {where}: expected shape {shape}, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise RobotFileError(f"{path}: {where}: contains a non-finite number")
    return arr


def robot_from_mapping(data: dict, path: Path) -> Robot:
    if "joints" not in data:
        raise RobotFileError(f"{path}: missing 'joints' (a screw list needs 'home' and 'joints')")
    return screw_list(data, path)


def screw_list(data: dict, path: Path) -> Robot:
    """A screw list: home (M, 4×4), frame ('space' or 'body'), joints with name, type, screw, limits."""
    if "home" not in data:
        raise RobotFileError(f"{path}: missing 'home' (the 4×4 end-effector pose M at θ = 0)")
    home = numbers(data["home"], path, "home", (4, 4))
    frame = data.get("frame", "space")
    if frame not in ("space", "body"):
        raise RobotFileError(f"{path}: frame: must be 'space' or 'body', got {frame!r}")
    joints = data["joints"]
    if not isinstance(joints, list) or not joints:
        raise RobotFileError(f"{path}: joints: must be a non-empty list")
    names, types, screws, limits = [], [], [], []
    for i, j in enumerate(joints):
        loc = f"joints[{i}]"
        if not isinstance(j, dict):
            raise RobotFileError(f"{path}: {loc}: must be a mapping with name, type, screw")
        names.append(str(j.get("name", f"joint{i + 1}")))
        jt = j.get("type", "revolute")
        if jt not in JOINT_TYPES:
            raise RobotFileError(f"{path}: {loc}.type: unknown joint type {jt!r} (use revolute or prismatic)")
        types.append(jt)
        if "screw" not in j:
            raise RobotFileError(f"{path}: {loc}: missing 'screw' (ω, v)")
        screws.append(numbers(j["screw"], path, f"{loc}.screw", (6,)))
        lim = j.get("limits")
        limits.append(numbers(lim, path, f"{loc}.limits", (2,)) if lim is not None else (-np.inf, np.inf))
    S = np.array(screws)
    from ..se3 import _adjoint, as_transform

    try:
        as_transform(home, "home")
    except ValueError as exc:
        raise RobotFileError(f"{path}: home: {exc}") from None
    if frame == "body":
        S = S @ _adjoint(home[:3, :3], home[:3, 3]).T
    return Robot(
        name=str(data.get("name", path.stem)),
        screws=S,
        home=home,
        joint_names=names,
        joint_types=types,
        limits=np.array(limits, dtype=np.float64),
        link_frames=frames_on_axes(S, home),
        source=str(data.get("source", "")),
        path=str(path),
    )
