"""Denavit–Hartenberg tables, standard and modified (Craig), and their conversion to POE screws.

standard:  A_i = Rot_z(θ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i); joint i moves about/along z_{i-1}.
modified:  A_i = Rot_x(α_{i-1}) Trans_x(a_{i-1}) Rot_z(θ_i) Trans_z(d_i); joint i moves about/along z_i
           (row i of a modified table holds a_{i-1}, α_{i-1}, d_i, θ_i, as in Craig's and Franka's tables).
Revolute joint i: θ_i = q_i + theta_offset_i; prismatic: d_i = q_i + d_i⁰ (θ_i = theta_offset_i).
T(q) = base · A_1(q_1) ⋯ A_n(q_n) · tool. At q = 0 each joint's axis is the z axis of a frame Z_i
(position p_i, z direction ω_i); the screw is S_i = (ω_i, -ω_i × p_i) (revolute) or (0, ω_i) (prismatic),
and M = T(0).

File format (YAML/JSON):
    dh:
      convention: standard | modified
      joints: [{name, type: revolute|prismatic|continuous, a, alpha, d, theta_offset, limits: [lo, hi]}]
      base: 4×4 (optional)       tool: 4×4, or {a, alpha, d, theta} in the same convention (optional)
Angles in radians, lengths in metres; missing a, alpha, d, theta_offset are 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from .._checks import as_array
from . import file_limits
from .lint import se3_problem
from .model import Robot, RobotFileError, joint_screw
from .parsing import _got, joint_type, limits_entry, numbers, robot_from_fields

CONVENTIONS = ("standard", "modified")
JOINT_KEYS = {"name", "type", "a", "alpha", "d", "theta_offset", "theta", "offset", "limits"}


@dataclass
class DHTable:
    """One row per joint: a, alpha, d, theta_offset (n,), types ("revolute"/"prismatic"); base, tool (4, 4)."""

    convention: str
    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    theta_offset: np.ndarray
    types: list
    base: np.ndarray
    tool: np.ndarray

    @property
    def prismatic(self) -> np.ndarray:
        return np.array([t == "prismatic" for t in self.types], dtype=bool)


def dh_matrix(a, alpha, d, theta, convention: str) -> np.ndarray:
    """A(a, α, d, θ) (..., 4, 4) in the given convention (see the module docstring)."""
    a, alpha, d, theta = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (a, alpha, d, theta)))
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    T = np.zeros(a.shape + (4, 4))
    T[..., 3, 3] = 1.0
    if convention == "standard":
        rows = [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0 * a, sa, ca, d]]
    elif convention == "modified":
        rows = [[ct, -st, 0 * a, a], [st * ca, ct * ca, -sa, -d * sa], [st * sa, ct * sa, ca, d * ca]]
    else:
        raise ValueError(f"convention must be 'standard' or 'modified', got {convention!r}")
    for i, row in enumerate(rows):
        for j, x in enumerate(row):
            T[..., i, j] = x
    return T


def dh_joint_matrices(table: DHTable, q) -> np.ndarray:
    """A_i(q_i) (..., n, 4, 4)."""
    q = as_array(q, "theta", (len(table.types),))
    pr = table.prismatic
    theta = table.theta_offset + np.where(pr, 0.0, q)
    d = table.d + np.where(pr, q, 0.0)
    return dh_matrix(table.a, table.alpha, d, theta, table.convention)


def dh_fk(table: DHTable, q) -> np.ndarray:
    """T(q) = base · A_1(q_1) ⋯ A_n(q_n) · tool, computed directly from the table (..., 4, 4)."""
    A = dh_joint_matrices(table, q)
    T = np.broadcast_to(table.base, A.shape[:-3] + (4, 4))
    for i in range(A.shape[-3]):
        T = T @ A[..., i, :, :]
    return T @ table.tool


def dh_frames(table: DHTable, q) -> np.ndarray:
    """The DH frames (..., n + 1, 4, 4) at q: base · A_1(q_1) ⋯ A_i(q_i) for i = 0 … n (frame 0 is base;
    the tool transform is not applied: dh_fk(table, q) = dh_frames(table, q)[..., n, :, :] · tool)."""
    A = dh_joint_matrices(table, q)
    F = [np.broadcast_to(table.base, A.shape[:-3] + (4, 4))]
    for i in range(A.shape[-3]):
        F.append(F[-1] @ A[..., i, :, :])
    return np.stack(F, axis=-3)


def dh_to_poe(table: DHTable) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(S (n, 6), M (4, 4), joint_frames (n + 1, 4, 4)) from the DH frames at q = 0.

    joint_frames[i] is a frame fixed to link i with its origin on joint i's axis: Z_i itself for the
    modified convention, Z_i · Rot_z(θ_i⁰) Trans_z(d_i⁰) (= F_i (Trans_x(a_i) Rot_x(α_i))⁻¹) for the standard one."""
    n = len(table.types)
    A = dh_joint_matrices(table, np.zeros(n))
    F = table.base.copy()
    S, frames = np.zeros((n, 6)), np.zeros((n + 1, 4, 4))
    for i in range(n):
        if table.convention == "standard":
            Z = F
            frames[i] = F @ dh_matrix(0.0, 0.0, table.d[i], table.theta_offset[i], "standard")
        F = F @ A[i]
        if table.convention == "modified":
            Z = F
            frames[i] = F
        w, p = Z[:3, 2], Z[:3, 3]
        S[i] = joint_screw(w, p, table.prismatic[i])
    frames[n] = F @ table.tool
    return S, frames[n].copy(), frames


def robot_from_dh(data: dict, path: Path) -> Robot:
    """A Robot from a mapping with a `dh` key; reference_fk is dh_fk of the same table."""
    dh = data["dh"]
    if not isinstance(dh, dict):
        raise RobotFileError(f"{path}: dh: must be a mapping with 'convention' and 'joints'")
    unknown = set(map(str, dh)) - {"convention", "joints", "base", "tool"}
    if unknown:
        raise RobotFileError(f"{path}: dh: unknown key {_got(sorted(unknown)[0])} (use convention, joints, base, tool)")
    convention = dh.get("convention")
    if not isinstance(convention, str) or convention not in CONVENTIONS:
        raise RobotFileError(f"{path}: dh.convention: must be 'standard' or 'modified', got {_got(convention)}")
    joints = dh.get("joints")
    if not isinstance(joints, list) or not joints:
        raise RobotFileError(f"{path}: dh.joints: must be a non-empty list of rows")
    file_limits.check_count(len(joints), file_limits.MAX_JOINTS, path, "joints in dh.joints")
    names, types, continuous, limits, rows = [], [], [], [], []
    for i, j in enumerate(joints):
        loc = f"dh.joints[{i}]"
        if not isinstance(j, dict):
            raise RobotFileError(f"{path}: {loc}: must be a mapping with a, alpha, d, theta_offset, type")
        bad = set(map(str, j)) - JOINT_KEYS
        if bad:
            raise RobotFileError(
                f"{path}: {loc}: unknown key {_got(sorted(bad)[0])} (use a, alpha, d, theta_offset, ...)"
            )
        offsets = [k for k in ("theta_offset", "theta", "offset") if k in j]
        if len(offsets) > 1:
            raise RobotFileError(f"{path}: {loc}: give only one of {', '.join(offsets)}")
        off_key = offsets[0] if offsets else "theta_offset"
        rows.append([float(numbers(j.get(k, 0.0), path, f"{loc}.{k}", ())) for k in ("a", "alpha", "d", off_key)])
        names.append(file_limits.check_name(j.get("name", f"joint{i + 1}"), path, f"{loc}.name"))
        jt, cont = joint_type(j.get("type", "revolute"), path, f"{loc}.type")
        types.append(jt)
        continuous.append(cont)
        limits.append(limits_entry(j.get("limits"), path, f"{loc}.limits"))
    rows = np.array(rows)
    base = numbers(dh["base"], path, "dh.base", (4, 4)) if "base" in dh else np.eye(4)
    tool = dh_tool(dh.get("tool"), convention, path)
    warnings = [f"{path}: dh.{k}: {p}" for k, M in (("base", base), ("tool", tool)) if (p := se3_problem(M))]
    table = DHTable(convention, rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], types, base, tool)
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused just below, naming the file
        S, M, frames = dh_to_poe(table)
    if not (np.isfinite(S).all() and np.isfinite(frames).all()):
        raise RobotFileError(
            f"{path}: dh.joints: the table's frames overflow (not finite): a length in it is far too large"
        )
    return robot_from_fields(
        path,
        name=file_limits.check_name(data.get("name", path.stem), path, "name"),
        screws=S,
        home=M,
        joint_names=names,
        joint_types=types,
        limits=np.array(limits),
        joint_frames=frames,
        source=file_limits.check_name(data.get("source", ""), path, "source", limit=file_limits.MAX_SOURCE),
        path=str(path),
        warnings=warnings,
        reference_fk=partial(dh_fk, table),  # a partial, not a lambda: the Robot can be pickled
        reference=f"{convention} DH product",
        continuous=continuous,
        link_names=names + ["tool"],
    )


def dh_tool(value, convention: str, path: Path) -> np.ndarray:
    if value is None:
        return np.eye(4)
    if isinstance(value, dict):
        bad = set(map(str, value)) - {"a", "alpha", "d", "theta"}
        if bad:
            raise RobotFileError(f"{path}: dh.tool: unknown key {_got(sorted(bad)[0])} (use a, alpha, d, theta)")
        a, alpha, d, theta = (
            float(numbers(value.get(k, 0.0), path, f"dh.tool.{k}", ())) for k in ("a", "alpha", "d", "theta")
        )
        return dh_matrix(a, alpha, d, theta, convention)
    return numbers(value, path, "dh.tool", (4, 4))
