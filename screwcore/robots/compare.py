"""Two models of one robot compared: do a DH table and a vendor's URDF describe the same arm?

Joint i of A against joint i of B, from their home screws S_i (base frames taken as they are): the angle
between the axes (between ω's, or between v's for two prismatic joints), the distance between the axis lines
(none for a prismatic joint, whose screw has no line), the pitches and the types. A joint disagrees when
one of them differs by more than `tol` (rad, m, m/rad). Then the end-effector poses T_A(θ) and T_B(θ) over
random configurations θ (uniform within both models' limits; ±π rad or ±0.5 m where unlimited): the largest
position and orientation errors. When screws disagree, the offset X = M_B M_A⁻¹ is tried: if S_B = Ad_X S_A
for every joint, B is A moved as a whole (T_B(θ) = X T_A(θ)); when the screws agree but the poses do not, a
constant tool offset Y with T_B(θ) = T_A(θ) Y is looked for. Either is reported with its size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import tolerances
from ..geometry import line_angle, line_distance
from ..screws import screw_axis, transform_twist
from ..se3 import inv_se3
from .lint import pose_error

TOL = tolerances.COMPARE  # rad, m and m/rad: a larger difference is a disagreement
SAMPLES = 200
UNLIMITED = {"revolute": math.pi, "prismatic": 0.5}


@dataclass(frozen=True)
class JointDifference:
    """Joint `index` (0-based) of A against the same joint of B."""

    index: int
    name_a: str
    name_b: str
    type_a: str
    type_b: str
    angle: float  # rad between the axis directions, in [0, π]
    distance: float  # m between the axis lines (nan when a joint is prismatic)
    pitch_a: float
    pitch_b: float
    tol: float = TOL

    @property
    def pitch_difference(self) -> float:
        if math.isinf(self.pitch_a) and math.isinf(self.pitch_b):
            return 0.0
        return abs(self.pitch_a - self.pitch_b)

    @property
    def reasons(self) -> list[str]:
        """What disagrees, in words (empty when the joints agree)."""
        out = []
        if self.type_a != self.type_b:
            out.append(f"types {self.type_a} and {self.type_b}")
        if self.angle > self.tol:
            out.append(f"axes {math.degrees(self.angle):.3g}° apart")
        if not math.isnan(self.distance) and self.distance > self.tol:
            out.append(f"lines {self.distance:.3g} m apart")
        if self.pitch_difference > self.tol:
            out.append(f"pitches {self.pitch_a:.3g} and {self.pitch_b:.3g}")
        return out

    @property
    def agree(self) -> bool:
        return not self.reasons


@dataclass(frozen=True)
class Comparison:
    """compare_robots(a, b): per-joint differences, the end-effector errors and a verdict."""

    name_a: str
    name_b: str
    dof_a: int
    dof_b: int
    joints: list = field(default_factory=list)
    position_error: float = math.nan  # max |p_A − p_B| (m) over the samples
    orientation_error: float = math.nan  # max |log(R_Aᵀ R_B)| (rad)
    samples: int = 0
    base_offset: np.ndarray | None = None  # X with S_B = Ad_X S_A for every joint, when the screws need one
    tool_offset: np.ndarray | None = None  # Y with T_B(θ) = T_A(θ) Y at every sample, when the screws agree
    tol: float = TOL

    @property
    def disagreeing(self) -> list[int]:
        """0-based indices of the joints that disagree."""
        return [d.index for d in self.joints if not d.agree]

    @property
    def poses_agree(self) -> bool:
        return self.position_error <= self.tol and self.orientation_error <= self.tol

    @property
    def agree(self) -> bool:
        return self.dof_a == self.dof_b and not self.disagreeing and self.poses_agree

    def verdict(self) -> str:
        """One sentence: whether the models agree, and which joints do not."""
        if self.dof_a != self.dof_b:
            return f"the models differ: {self.name_a} has {self.dof_a} joints, {self.name_b} has {self.dof_b}"
        bad = self.disagreeing
        parts = []
        if bad:
            named = ", ".join(f"{i + 1} ({self.joints[i].name_a})" for i in bad)
            parts.append(f"joint{'s' * (len(bad) > 1)} {named} disagree{'s' * (len(bad) == 1)}")
            if self.base_offset is not None:
                parts.append(f"but every screw agrees after a constant base offset ({offset_text(self.base_offset)})")
        if not self.poses_agree:
            where = f"the end-effector poses differ (max |Δp| = {self.position_error:.3g} m, "
            where += f"max rotation {math.degrees(self.orientation_error):.3g}°)"
            if self.tool_offset is not None:
                where += f", by a constant tool offset ({offset_text(self.tool_offset)})"
            parts.append(where)
        if not parts:
            return f"the models agree to {self.tol:g}: every joint screw and the end-effector pose"
        return "; ".join(parts)


def offset_text(X) -> str:
    """|translation| and rotation angle of a rigid offset."""
    dp, dr = pose_error(np.eye(4), X)
    return f"{float(dp):.3g} m, {math.degrees(float(dr)):.3g}°"


def _axes(robot):
    ax = screw_axis(robot.screws)
    pitch = np.asarray(ax.pitch, dtype=float).reshape(-1)
    return np.asarray(ax.point).reshape(-1, 3), np.asarray(ax.direction).reshape(-1, 3), pitch


def joint_differences(a, b, tol: float = TOL) -> list[JointDifference]:
    """JointDifference for the joints 1..min(n_A, n_B), from the home screws."""
    n = min(a.dof, b.dof)
    if n == 0:
        return []
    pa, da, ha = _axes(a)
    pb, db, hb = _axes(b)
    angle = line_angle(da[:n], db[:n])
    lines = ~(np.isinf(ha[:n]) | np.isinf(hb[:n]))
    dist = np.full(n, math.nan)
    if lines.any():
        dist[lines] = line_distance(pa[:n][lines], da[:n][lines], pb[:n][lines], db[:n][lines])
    return [
        JointDifference(
            i,
            a.joint_names[i],
            b.joint_names[i],
            a.joint_types[i],
            b.joint_types[i],
            float(angle[i]),
            float(dist[i]),
            float(ha[i]),
            float(hb[i]),
            tol,
        )
        for i in range(n)
    ]


def sample_configurations(a, b, samples: int, seed: int = 0) -> np.ndarray:
    """(samples, n) configurations uniform within both models' limits (UNLIMITED where a side is unlimited)."""
    n = a.dof
    lo, hi = np.empty(n), np.empty(n)
    for i in range(n):
        r = UNLIMITED.get(a.joint_types[i], math.pi)
        lo[i] = max(a.limits[i, 0], b.limits[i, 0], -r)
        hi[i] = min(a.limits[i, 1], b.limits[i, 1], r)
        if lo[i] > hi[i]:  # the ranges do not overlap: sample A's
            lo[i], hi[i] = max(a.limits[i, 0], -r), min(a.limits[i, 1], r)
    rng = np.random.default_rng(seed)
    theta = rng.uniform(lo, hi, size=(samples, n))
    theta[0] = np.clip(0.0, lo, hi)
    return theta


def _constant(Xs: np.ndarray, tol: float) -> np.ndarray | None:
    """Xs[0] when every X of the batch equals it to tol (and it is not the identity), else None."""
    dp, dr = pose_error(Xs, np.broadcast_to(Xs[0], Xs.shape))
    if float(np.max(dp)) > tol or float(np.max(dr)) > tol:
        return None
    idp, idr = pose_error(np.eye(4), Xs[0])
    return None if float(idp) <= tol and float(idr) <= tol else Xs[0].copy()


def base_offset(a, b, tol: float = TOL) -> np.ndarray | None:
    """X = M_B M_A⁻¹ when S_B,i = Ad_X S_A,i for every joint (then T_B(θ) = X T_A(θ)), else None."""
    if a.dof != b.dof or a.dof == 0:
        return None
    X = b.home @ inv_se3(a.home)
    moved = transform_twist(X, a.screws)
    return X if np.abs(moved - b.screws).max() <= tol else None


def compare_robots(a, b, *, tol: float = TOL, samples: int = SAMPLES, seed: int = 0) -> Comparison:
    """Compare robot models a and b of one robot (see the module docstring)."""
    joints = joint_differences(a, b, tol)
    if a.dof != b.dof:
        return Comparison(a.name, b.name, a.dof, b.dof, joints, tol=tol)
    theta = sample_configurations(a, b, samples, seed)
    Ta, Tb = a.fk(theta), b.fk(theta)
    dp, dr = pose_error(Ta, Tb)
    cmp = dict(position_error=float(np.max(dp)), orientation_error=float(np.max(dr)), samples=len(theta))
    disagree = any(not d.agree for d in joints)
    X = base_offset(a, b, tol) if disagree else None
    Y = None
    if not disagree and (cmp["position_error"] > tol or cmp["orientation_error"] > tol):
        Y = _constant(np.linalg.solve(Ta, Tb), tol)
    return Comparison(a.name, b.name, a.dof, b.dof, joints, base_offset=X, tool_offset=Y, tol=tol, **cmp)
