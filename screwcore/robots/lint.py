"""Screw lint: what is wrong with a robot's joint screws, said in words with the numbers.

Rules (tolerance TOL on each quantity):
  omega-unit       revolute: |ω| = 1
  revolute-pitch   revolute: pitch h = ω·v / |ω|² = 0 (v ⟂ ω)
  prismatic-omega  prismatic: ω = 0
  prismatic-unit   prismatic: |v| = 1
  home-se3         M ∈ SE(3): RᵀR = I, det R = +1, last row (0, 0, 0, 1)
  limits-inverted  lower ≤ upper (equal: a joint that cannot move, a warning)
  limits-missing   finite limits (a continuous revolute joint is exempt)
  singular-home    the home Jacobian J(0) = [S_1 ⋯ S_n] has rank min(6, n); otherwise the joints whose
                   screws are dependent (minimal dependent sets of columns) are named, with the reason.
singularity_report(robot, θ) explains a singular configuration the same way at any θ.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from ..so3 import _cross

TOL = 1e-6
RANK_TOL = 1e-8


@dataclass(frozen=True)
class Finding:
    severity: str  # "error" or "warning"
    rule: str
    joint: str | None  # the joint's name, or None for the whole robot
    message: str

    def __str__(self) -> str:
        where = f"joint {self.joint!r}: " if self.joint is not None else ""
        return f"{self.severity}: {where}{self.message} [{self.rule}]"


def se3_problem(T) -> str | None:
    """None if T (4, 4) is in SE(3) to TOL, else what is wrong, with the numbers."""
    T = np.asarray(T, dtype=np.float64)
    R = T[:3, :3]
    problems = []
    orth = np.abs(R.T @ R - np.eye(3)).max()
    if orth > TOL:
        problems.append(f"rotation block not orthonormal (max |RᵀR − I| = {orth:.3g})")
    det = np.linalg.det(R)
    if det < 0:
        problems.append(f"det R = {det:.3g} (a reflection)")
    bottom = np.abs(T[3] - (0, 0, 0, 1)).max()
    if bottom > TOL:
        problems.append(f"last row is {np.array2string(T[3], precision=4)}, not (0, 0, 0, 1)")
    return "M is not in SE(3): " + "; ".join(problems) if problems else None


def _fmt(x) -> str:
    return np.array2string(np.asarray(x, dtype=float), precision=4, suppress_small=True, separator=", ")


def lint_screws(robot) -> list[Finding]:
    out = []
    for name, jt, S in zip(robot.joint_names, robot.joint_types, robot.screws):
        w, v = S[:3], S[3:]
        nw, nv = np.linalg.norm(w), np.linalg.norm(v)
        if nw < TOL and nv < TOL:
            out.append(Finding("error", "zero-screw", name, f"screw {_fmt(S)} is zero: the joint moves nothing"))
            continue
        if jt == "revolute":
            if nw < TOL:
                out.append(
                    Finding("error", "omega-unit", name, f"revolute joint with ω = 0 (screw {_fmt(S)}; prismatic?)")
                )
                continue
            if abs(nw - 1) > TOL:
                out.append(Finding("error", "omega-unit", name, f"|ω| = {nw:.6g}, must be 1 (ω = {_fmt(w)})"))
            h = float(w @ v) / nw**2
            if abs(h) > TOL:
                out.append(
                    Finding(
                        "error",
                        "revolute-pitch",
                        name,
                        f"pitch h = ω·v/|ω|² = {h:.6g} m/rad, must be 0 for a revolute joint "
                        f"(v = {_fmt(v)} is not ⟂ ω = {_fmt(w)})",
                    )
                )
        elif jt == "prismatic":
            if nw > TOL:
                out.append(
                    Finding("error", "prismatic-omega", name, f"prismatic joint with ω = {_fmt(w)} (|ω| = {nw:.6g})")
                )
            elif abs(nv - 1) > TOL:
                out.append(Finding("error", "prismatic-unit", name, f"|v| = {nv:.6g}, must be 1 (v = {_fmt(v)})"))
    return out


def lint_limits(robot) -> list[Finding]:
    out = []
    for name, jt, cont, (lo, hi) in zip(robot.joint_names, robot.joint_types, robot.continuous, robot.limits):
        unit = "rad" if jt == "revolute" else "m"
        if not (np.isfinite(lo) and np.isfinite(hi)):
            if not cont:
                msg = f"no joint limits (lower = {lo:g}, upper = {hi:g} {unit})"
                out.append(Finding("warning", "limits-missing", name, msg))
        elif lo > hi:
            msg = f"limits inverted: lower = {lo:.6g} > upper = {hi:.6g} {unit}"
            out.append(Finding("error", "limits-inverted", name, msg))
        elif lo == hi:
            msg = f"lower = upper = {lo:.6g} {unit}: the joint cannot move"
            out.append(Finding("warning", "limits-inverted", name, msg))
    return out


def lint(robot) -> list[Finding]:
    """Every finding for a Robot: errors first, then warnings."""
    out = lint_screws(robot)
    problem = se3_problem(robot.home)
    if problem:
        out.append(Finding("error", "home-se3", None, f"{problem} (M = {_fmt(robot.home[:3])}...)"))
    out += lint_limits(robot)
    names = robot.joint_names
    for dup in sorted({n for n in names if names.count(n) > 1}):
        out.append(Finding("warning", "duplicate-name", dup, f"{names.count(dup)} joints share this name"))
    rep = singularity_report(robot, np.zeros(robot.dof))
    if rep.singular:
        out.append(Finding("warning", "singular-home", None, f"home configuration θ = 0 is singular: {rep.message}"))
    return sorted(out, key=lambda f: f.severity != "error")


lint_robot = lint


def reference_error(robot, theta) -> tuple[np.ndarray, np.ndarray]:
    """(position error |p − p_ref| in m, orientation error |log(Rᵀ R_ref)| in rad) between robot.fk(θ) and
    robot.reference_fk(θ), over θ's batch; ValueError if the robot has no reference_fk."""
    if robot.reference_fk is None:
        raise ValueError(f"robot {robot.name!r} has no reference forward kinematics")
    return pose_error(robot.fk(theta), robot.reference_fk(theta))


def pose_error(T, T_ref) -> tuple[np.ndarray, np.ndarray]:
    """(|p − p_ref| in m, |log(Rᵀ R_ref)| in rad) between poses T and T_ref (..., 4, 4)."""
    from ..so3 import log_so3

    T, T_ref = np.asarray(T), np.asarray(T_ref)
    dp = np.linalg.norm(T[..., :3, 3] - T_ref[..., :3, 3], axis=-1)
    R = np.swapaxes(T[..., :3, :3], -1, -2) @ T_ref[..., :3, :3]
    return dp, np.linalg.norm(log_so3(R), axis=-1)


@dataclass(frozen=True)
class SingularityReport:
    """rank of J(θ) (of full_rank = min(6, n)); groups: minimal sets of dependent joints (0-based);
    dependent: their union, sorted; message: a sentence saying which joints and why."""

    singular: bool
    rank: int
    full_rank: int
    sigma_min: float
    groups: list
    dependent: list
    message: str


def _rank(A: np.ndarray, tol: float) -> int:
    if A.shape[1] == 0:
        return 0
    s = np.linalg.svd(A, compute_uv=False)
    return int((s > tol).sum())


def _unit_columns(J: np.ndarray, tol: float) -> tuple[np.ndarray, list[int]]:
    """J with every column scaled to unit length, and the indices of the columns shorter than tol (left as
    they are: zero twists)."""
    norms = np.linalg.norm(J, axis=0)
    short = norms < tol
    return J / np.where(short, 1.0, norms), np.flatnonzero(short).tolist()


def dependent_groups(J: np.ndarray, tol: float = RANK_TOL, max_joints: int = 12) -> list[list[int]]:
    """Minimal linearly dependent sets of columns of J (6, n) (columns scaled to unit length first).
    For n > max_joints, the support of the null space (or of the rank-deficient part) as one group."""
    Jn, zero = _unit_columns(J, tol)
    n = J.shape[1]
    if n > max_joints:
        _, s, vt = np.linalg.svd(Jn)
        null = vt[int((s > tol).sum()) :]
        return [sorted(set(np.nonzero(np.abs(null).max(axis=0) > 1e-6)[0].tolist()))] if len(null) else []
    groups = [[i] for i in zero]
    rank_all = _rank(Jn, tol)
    for k in range(2, min(n, rank_all + 1) + 1):
        for c in combinations([i for i in range(n) if i not in zero], k):
            if any(set(g) <= set(c) for g in groups):
                continue
            if _rank(Jn[:, c], tol) < k:
                groups.append(list(c))
    return groups


def _label(robot, idx) -> str:
    nums = [str(i + 1) for i in idx]
    names = [robot.joint_names[i] for i in idx]
    joined = nums[0] if len(nums) == 1 else ", ".join(nums[:-1]) + " and " + nums[-1]
    return f"joint{'s' if len(idx) > 1 else ''} {joined} ({', '.join(names)})"


def _lines(cols: np.ndarray):
    """directions (k, 3) and points (k, 3) of zero-pitch twists (ω ≠ 0)."""
    w, v = cols[:3].T, cols[3:].T
    nw = np.linalg.norm(w, axis=1, keepdims=True)
    d = w / nw
    q = _cross(w, v) / nw**2
    return d, q


def _common_point(d, q, tol):
    """A point on every line, or None: least squares over Σ (I − d dᵀ)(x − q) = 0."""
    P = np.eye(3)[None] - d[:, :, None] * d[:, None, :]
    A, b = P.sum(0), np.einsum("kij,kj->i", P, q)
    x = np.linalg.lstsq(A, b, rcond=None)[0]
    res = np.linalg.norm(np.einsum("kij,kj->ki", P, x[None] - q), axis=1).max()
    return x if res < tol and np.linalg.matrix_rank(A, tol) == 3 else None


def _common_plane(d, q, tol) -> bool:
    """True if every line lies in one plane."""
    pts = np.concatenate([q, q + d])
    centred = pts - pts.mean(0)
    s = np.linalg.svd(centred, compute_uv=False)
    return bool(s[-1] < tol * max(1.0, s[0]))


def explain_group(robot, J: np.ndarray, group: list[int], tol: float = 1e-6) -> str:
    """Why the screws J[:, group] (a minimal dependent set) are dependent, in words."""
    cols = J[:, group]
    who = _label(robot, group)
    k = len(group)
    if k == 1:
        return f"{who} contributes a zero twist"
    w = cols[:3]
    rot = np.linalg.norm(w, axis=0) > tol
    if not rot.any():
        shape = "parallel" if k == 2 else "coplanar" if k == 3 else "dependent"
        return f"{who} translate along {shape} directions"
    if rot.all():
        pitches = np.einsum("ik,ik->k", w, cols[3:]) / np.einsum("ik,ik->k", w, w)
        if np.abs(pitches).max() < tol:
            d, q = _lines(cols)
            parallel = np.abs(_cross(d[0], d)).max() < tol
            plane = _common_plane(d, q, tol)
            point = None if parallel else _common_point(d, q, tol)
            if k == 2:
                return f"{who} have the same axis (collinear)"
            if parallel and (k == 4 or plane):
                where = " and lie in one plane" if k == 3 else ""
                return f"{who} have parallel axes{where}; they give only {k - 1} independent twists"
            if point is not None:
                where = " and lie in one plane" if k == 3 else ""
                return f"{who} have axes meeting at one point {_fmt(point)}{where}"
            if plane:
                return f"{who} have axes lying in one plane"
    coeff = np.linalg.svd(cols / np.linalg.norm(cols, axis=0))[2][-1]
    combo = " + ".join(f"{c:.3g}·Ŝ{i + 1}" for c, i in zip(coeff, group))
    return f"{who} have linearly dependent screws ({combo} = 0, Ŝ = S/|S|)"


def _explanations(robot, J, groups) -> list[str]:
    """explain_group for each group, with dependent pairs (collinear axes) merged into one sentence per axis."""
    pairs = [g for g in groups if len(g) == 2]
    merged: list[set] = []
    for g in pairs:
        hit = [m for m in merged if m & set(g)]
        for m in hit:
            merged.remove(m)
        merged.append(set(g).union(*hit))
    out = []
    for m in merged:
        idx = sorted(m)
        text = explain_group(robot, J, idx[:2])
        out.append(text.replace(_label(robot, idx[:2]), _label(robot, idx)) if len(idx) > 2 else text)
    return out + [explain_group(robot, J, g) for g in groups if len(g) != 2]


def singularity_report(robot, theta, tol: float = RANK_TOL) -> SingularityReport:
    """Which joint screws are dependent at θ and why: rank of J_s(θ), minimal dependent groups, a sentence."""
    from .singularity import singularity_report_from_jacobian

    theta = np.asarray(theta, dtype=np.float64).reshape(robot.dof)
    return singularity_report_from_jacobian(robot, robot.jacobian(theta), tol)
