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
singularity.singularity_report(robot, θ) explains a singular configuration the same way at any θ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import tolerances
from ..so3 import log_so3
from .singularity import RANK_TOL, SingularityReport, dependent_groups, explain_group, fmt, singularity_report

TOL = tolerances.LINT
__all__ = [
    "RANK_TOL",
    "TOL",
    "Finding",
    "SingularityReport",
    "dependent_groups",
    "explain_group",
    "lint",
    "lint_robot",
    "pose_error",
    "reference_error",
    "se3_problem",
    "singularity_report",
]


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


def lint_screws(robot) -> list[Finding]:
    out = []
    for name, jt, S in zip(robot.joint_names, robot.joint_types, robot.screws):
        w, v = S[:3], S[3:]
        nw, nv = np.linalg.norm(w), np.linalg.norm(v)
        if nw < TOL and nv < TOL:
            out.append(Finding("error", "zero-screw", name, f"screw {fmt(S)} is zero: the joint moves nothing"))
            continue
        if jt == "revolute":
            if nw < TOL:
                out.append(
                    Finding("error", "omega-unit", name, f"revolute joint with ω = 0 (screw {fmt(S)}; prismatic?)")
                )
                continue
            if abs(nw - 1) > TOL:
                out.append(Finding("error", "omega-unit", name, f"|ω| = {nw:.6g}, must be 1 (ω = {fmt(w)})"))
            h = float(w @ v) / nw**2
            if abs(h) > TOL:
                out.append(
                    Finding(
                        "error",
                        "revolute-pitch",
                        name,
                        f"pitch h = ω·v/|ω|² = {h:.6g} m/rad, must be 0 for a revolute joint "
                        f"(v = {fmt(v)} is not ⟂ ω = {fmt(w)})",
                    )
                )
        elif jt == "prismatic":
            if nw > TOL:
                out.append(
                    Finding("error", "prismatic-omega", name, f"prismatic joint with ω = {fmt(w)} (|ω| = {nw:.6g})")
                )
            elif abs(nv - 1) > TOL:
                out.append(Finding("error", "prismatic-unit", name, f"|v| = {nv:.6g}, must be 1 (v = {fmt(v)})"))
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
        out.append(Finding("error", "home-se3", None, f"{problem} (M = {fmt(robot.home[:3])}...)"))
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
    T, T_ref = np.asarray(T), np.asarray(T_ref)
    dp = np.linalg.norm(T[..., :3, 3] - T_ref[..., :3, 3], axis=-1)
    R = np.swapaxes(T[..., :3, :3], -1, -2) @ T_ref[..., :3, :3]
    return dp, np.linalg.norm(log_so3(R), axis=-1)
