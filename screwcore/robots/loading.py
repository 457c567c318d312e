"""load_robot: one entry point for every robot file format and shipped name.

Formats: URDF (.urdf, see urdf.py), xacro (.xacro, .urdf.xacro: xacro_files.py, optional package xacro),
MuJoCo MJCF (.xml with a <mujoco> root: mjcf.py, optional package mujoco), Denavit–Hartenberg tables
(YAML/JSON with a `dh` key, see dh.py) and screw lists (YAML/JSON with `home`/`M` and `joints`, or `S`/`B`
arrays; export.py writes them). Names: a shipped robot
("ur5", see shipped_robots()) or "example:NAME" from the optional example-robot-data package.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from .. import _core
from . import file_limits as limits
from .dh import robot_from_dh
from .lint import se3_problem
from .model import Robot, RobotFileError, robot_from_screws
from .parsing import _got, file_robot, home_matrix, joint_type, limits_entry, numbers, read_mapping

SUFFIXES = (".yaml", ".yml", ".json", ".urdf", ".xacro", ".xml")


def assets() -> Path:
    """The folder of shipped files (the repository's assets/, installed as the package screwcore.assets)."""
    return Path(str(resources.files("screwcore.assets")))


def shipped_robots() -> dict[str, Path]:
    """Names of the robots in assets/robots (file stem -> path)."""
    return {p.stem: p for p in sorted((assets() / "robots").glob("*")) if p.suffix in SUFFIXES}


def resolve_path(path_or_name) -> Path:
    """The file behind a path, a shipped name or an "example:NAME"; RobotFileError if there is none."""
    name = str(path_or_name)
    if name.startswith("example:"):
        from .example_data import example_robot_path

        return example_robot_path(name[len("example:") :])
    shipped = shipped_robots()
    path = shipped[name] if name in shipped and not Path(name).exists() else Path(name)
    if not path.exists():
        known = ", ".join(shipped) or "none"
        raise RobotFileError(f"{path}: no such file (shipped robots: {known}; or example:NAME)")
    if path.is_dir():
        raise RobotFileError(f"{path}: is a directory, not a robot file")
    return path


def load_robot(
    path_or_name,
    base_link: str | None = None,
    tip_link: str | None = None,
    meshes: bool = True,
    xacro_args: dict | None = None,
    mesh_files: bool = True,
) -> Robot:
    """Load a robot from a screw-list, DH (YAML/JSON), URDF, xacro or MJCF file, a shipped name such as "ur5",
    or "example:ur5" (example-robot-data). base_link / tip_link choose the chain of a URDF, xacro or MJCF
    (defaults: the root, and the arm's flange: chains.default_tip); meshes=False skips loading the meshes;
    xacro_args are a xacro file's substitution arguments (name -> value). mesh_files=False, for a file from
    elsewhere, opens no other file: a URDF's meshes are drawn as simple shapes, and xacro (which reads its
    includes and evaluates expressions) and MJCF (whose compiler reads its assets) are refused.
    The work is bounded (file_limits). Raises RobotFileError (a ValueError) whose one-line message names the
    file and the element."""
    path = resolve_path(path_or_name)
    suffix = path.suffix.lower()
    from .xacro_files import is_xacro

    if xacro_args and not is_xacro(path):
        raise RobotFileError(f"{path}: xacro arguments apply to .xacro files only")
    if not mesh_files and (is_xacro(path) or suffix == ".xml"):
        raise RobotFileError(f"{path}: xacro and MJCF files read other files: open them only from a path you trust")
    if suffix == ".urdf":
        from .urdf import robot_from_urdf

        return robot_from_urdf(path, base_link=base_link, tip_link=tip_link, meshes=meshes, mesh_files=mesh_files)
    if is_xacro(path):
        from .xacro_files import robot_from_xacro

        return robot_from_xacro(path, xacro_args, base_link=base_link, tip_link=tip_link, meshes=meshes)
    if suffix == ".xml":
        from .mjcf import is_mjcf, robot_from_mjcf

        if not is_mjcf(path):
            raise RobotFileError(f"{path}: an .xml robot file must be MuJoCo MJCF (a <mujoco> root element)")
        return robot_from_mjcf(path, base_link=base_link, tip_link=tip_link, meshes=meshes)
    if suffix not in (".yaml", ".yml", ".json"):
        raise RobotFileError(
            f"{path}: unknown robot file type {suffix!r} (use .yaml, .yml, .json, .urdf, .xacro or MJCF .xml)"
        )
    if base_link is not None or tip_link is not None:
        raise RobotFileError(f"{path}: base and tip links apply to URDF, xacro and MJCF files only")
    data = read_mapping(path)
    return robot_from_mapping(data, path)


def robot_from_mapping(data: dict, path: Path) -> Robot:
    if "dh" in data:
        return robot_from_dh(data, path)
    if "joints" in data or "S" in data or "B" in data:
        return screw_list(data, path)
    raise RobotFileError(f"{path}: no 'joints', 'S', 'B' or 'dh' key (a screw list needs 'home' and 'joints')")


def screw_list(data: dict, path: Path) -> Robot:
    """A screw list: home (M, 4×4); either joints [{name, type, screw, limits}] with frame 'space' or 'body',
    or arrays S (space) / B (body) (n, 6) with optional joint_names, joint_types, limits."""
    home, home_key = home_matrix(data, path)
    name = limits.check_name(data.get("name", path.stem), path, "name")
    source = limits.check_name(data.get("source", ""), path, "source", limit=limits.MAX_SOURCE)
    if "joints" in data:
        if "S" in data or "B" in data:
            raise RobotFileError(f"{path}: give either 'joints' or an 'S'/'B' array, not both")
        frame = data.get("frame", "space")
        names, types, continuous, screws, bounds = joints_list(data["joints"], path)
    else:
        if "S" in data and "B" in data:
            raise RobotFileError(f"{path}: give either 'S' (space screws) or 'B' (body screws), not both")
        key = "S" if "S" in data else "B"
        frame = "space" if key == "S" else "body"
        if data.get("frame", frame) != frame:
            raise RobotFileError(f"{path}: frame: {_got(data['frame'])} contradicts '{key}' ({frame} screws)")
        names, types, continuous, screws, bounds = screw_arrays(data, key, path)
    if not isinstance(frame, str) or frame not in ("space", "body"):
        raise RobotFileError(f"{path}: frame: must be 'space' or 'body', got {_got(frame)}")
    S = np.array(screws, dtype=np.float64).reshape(-1, 6)
    if frame == "body":
        S = S @ _core.adjoint_matrix(home[:3, :3], home[:3, 3]).T
    problem = se3_problem(home)
    robot = file_robot(
        path,
        lambda: robot_from_screws(
            S,
            home,
            name=name,
            joint_names=names,
            joint_types=types,
            limits=np.array(bounds, dtype=np.float64).reshape(-1, 2),
            continuous=continuous,
        ),
    )
    robot.source, robot.path = source, str(path)
    robot.warnings = [f"{path}: {home_key}: {problem}"] if problem else []
    return robot


def joints_list(joints, path: Path):
    if not isinstance(joints, list) or not joints:
        raise RobotFileError(f"{path}: joints: must be a non-empty list")
    limits.check_count(len(joints), limits.MAX_JOINTS, path, "joints")
    names, types, continuous, screws, bounds = [], [], [], [], []
    for i, j in enumerate(joints):
        loc = f"joints[{i}]"
        if not isinstance(j, dict):
            raise RobotFileError(f"{path}: {loc}: must be a mapping with name, type, screw")
        names.append(limits.check_name(j.get("name", f"joint{i + 1}"), path, f"{loc}.name"))
        jt, cont = joint_type(j.get("type", "revolute"), path, f"{loc}.type")
        types.append(jt)
        continuous.append(cont)
        if "screw" not in j:
            raise RobotFileError(f"{path}: {loc}: missing 'screw' (ω, v)")
        screws.append(numbers(j["screw"], path, f"{loc}.screw", (6,)))
        bounds.append(limits_entry(j.get("limits"), path, f"{loc}.limits"))
    return names, types, continuous, screws, bounds


def screw_arrays(data: dict, key: str, path: Path):
    raw = data[key]
    if not isinstance(raw, list) or not raw:
        raise RobotFileError(f"{path}: {key}: must be a non-empty list of 6-vectors")
    n = len(raw)
    limits.check_count(n, limits.MAX_JOINTS, path, f"screws in {key}")
    screws = list(numbers(raw, path, key, (n, 6)))

    def per_joint(name, default):
        value = data.get(name, default)
        if not isinstance(value, list) or len(value) != n:
            raise RobotFileError(f"{path}: {name}: must be a list of {n} entries (one per screw in {key})")
        return value

    names = [
        limits.check_name(x, path, f"joint_names[{i}]")
        for i, x in enumerate(per_joint("joint_names", [f"joint{i + 1}" for i in range(n)]))
    ]
    raw_types = per_joint("joint_types", ["revolute"] * n)
    parsed = [joint_type(t, path, f"joint_types[{i}]") for i, t in enumerate(raw_types)]
    bounds = [limits_entry(v, path, f"limits[{i}]") for i, v in enumerate(per_joint("limits", [None] * n))]
    return names, [t for t, _ in parsed], [c for _, c in parsed], screws, bounds
