"""A robot at one configuration θ, computed in few numpy calls (what a viewer needs on every slider move).

tool_jacobian(J_s, T) = jacobian_tool(M, S, θ) from J_s(θ) and T(θ) = fk(θ): rows (ω_i, v_i − p × ω_i),
p the tool origin, i.e. each column moved to p by Ad of the translation by −p.

configuration(robot, θ): what a viewer redraws on every slider move, from one pass over the joint
exponentials E_i = exp([S_i]θ_i): the prefixes P_k = E_1⋯E_k give frame k = P_{k+1} F_k (F =
robot.joint_frames; robot.joint_frames_at(θ)), T = P_n M and the columns Ad_{P_{i-1}} S_i of J_s; then the
singular values of J_s, its rank and the one singular verdict, and the tool's linear-velocity ellipsoid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .. import _core, _poe
from .._checks import as_array
from ..geometry import nearest_axis_point
from ..kinematics import Manipulability, condition_number, manipulability
from ..screws import ScrewAxis, screw_axis, transform_twist

_I4 = np.eye(4)


def tool_jacobian(J_s, T) -> np.ndarray:
    """(6, n) rows ω and the velocity of the tool origin p = T[:3, 3] (space axes) from J_s (6, n)."""
    J_s = as_array(J_s, "J_s", (6, None))
    T = as_array(T, "T", (4, 4))
    if J_s.ndim != 2 or T.ndim != 2:
        raise ValueError(f"J_s must be (6, n) and T (4, 4), got {J_s.shape} and {T.shape}")
    shift = _I4.copy()
    shift[:3, 3] = -T[:3, 3]
    return transform_twist(shift, J_s.T).T


@dataclass(eq=False)
class Configuration:
    """A robot at one θ: everything a viewer redraws on a slider move, computed once.

    theta (n,); motions (n, 4, 4): E_i = exp([S_i]θ_i), so frame k's pose relative to the motion of the
    joints before it is E_k (frames nest: P_k = P_{k-1} E_k); frames (n + 1, 4, 4) = robot.joint_frames_at(θ);
    T = fk(θ); J_s (6, n); J_b (6, n) = Ad_{T⁻¹} J_s when asked for (body=True), else None;
    singular_values (min(6, n),) of J_s, descending; rank of J_s with unit-length columns and the one
    verdict singular = rank < min(6, n) (kinematics.is_singular, tolerances.SINGULAR); condition
    = σ_max/σ_min, inf when singular; ellipsoid = (R, radii): the ellipsoid {J_v θ̇ : |θ̇| ≤ 1} of the tool
    origin's velocity, J_v the rows 3–5 of tool_jacobian(J_s, T), with R a rotation (det +1) whose columns
    are its semi-axis directions in ascending order of the radii (= geometry.ellipsoid_pose(
    manipulability(J_tool).linear_axes)). Computed when first read: axes (screw_axis of the columns of
    J_s) and tool (manipulability of tool_jacobian(J_s, T): both velocity ellipsoids at the tool)."""

    theta: np.ndarray
    motions: np.ndarray
    frames: np.ndarray
    T: np.ndarray
    J_s: np.ndarray
    J_b: np.ndarray | None
    singular_values: np.ndarray
    rank: int
    singular: bool
    condition: float
    ellipsoid: tuple[np.ndarray, np.ndarray]

    @property
    def sigma_min(self) -> float:
        """The smallest singular value of J_s (0 for a robot without joints)."""
        return float(self.singular_values[-1]) if len(self.singular_values) else 0.0

    @cached_property
    def axes(self) -> ScrewAxis:
        """screw_axis of the columns of J_s: the joint screws' axes now."""
        return screw_axis(self.J_s.T)

    @cached_property
    def tool(self) -> Manipulability:
        """manipulability of tool_jacobian(J_s, T): the velocity ellipsoids at the tool origin."""
        return manipulability(tool_jacobian(self.J_s, self.T))


def configuration(robot, theta, body: bool = False) -> Configuration:
    """Configuration of `robot` at one θ (n,), in few numpy calls; J_b too when body=True."""
    n = robot.dof
    theta = as_array(theta, "theta", (n,))
    if theta.ndim != 1:
        raise ValueError(f"theta must have shape ({n},) (one configuration), got {theta.shape}")
    if n == 0:
        home = robot.home.copy()
        none = np.zeros((6, 0))
        return Configuration(
            theta, np.zeros((0, 4, 4)), home[None], home, none, none if body else None, np.zeros(0), 0, False,
            math.inf, (np.eye(3), np.zeros(3)),
        )  # fmt: skip
    table = _poe.screws(robot.screws, "screws")
    E = _poe.exps(table, theta[None], n)  # (n, 1, 4, 4)
    P = _poe.prefixes(E, n + 1)[:, 0]  # P[k] = E_1⋯E_k, P[0] = I
    frames = np.empty((n + 1, 4, 4))
    np.matmul(P[1:], robot.joint_frames[:n], out=frames[:n])
    frames[n] = P[n] @ robot.home
    J = np.empty((1, 6, n))
    _poe.columns(table, P[:n, None], J)
    J = J[0]
    T = frames[n]
    J_v = J[3:] - _core.cross(T[:3, 3], J[:3].T).T  # rows 3–5 of tool_jacobian(J, T): v_i − p × ω_i
    lam, R = np.linalg.eigh(J_v @ J_v.T)
    if np.linalg.det(R) < 0:
        R[:, 0] = -R[:, 0]
    sv = np.linalg.svd(J, compute_uv=False)
    rank = int(_core.column_rank(J))
    singular = rank < min(6, n)
    J_b = None
    if body:
        Rt, p = _core.inverse_rp(T[:3, :3], T[:3, 3])
        J_b = _core.apply_adjoint(Rt, p, J.T).T
    cond = float(condition_number(sv, singular))
    return Configuration(
        theta, E[:, 0], frames, T, J, J_b, sv, rank, singular, cond, (R, np.sqrt(np.maximum(lam, 0.0)))
    )


def axis_points(robot) -> np.ndarray:
    """(n, 3): for each joint i, the point of its home axis nearest the origin of joint frame i (that origin
    itself for a pure translation), in joint frame i's coordinates. joint_frames_at(θ)[i] maps it to the point of
    S_i(θ)'s axis nearest that frame's origin at θ: the motion carrying frame i carries the axis too."""
    n = robot.dof
    if n == 0:
        return np.zeros((0, 3))
    F = robot.joint_frames[:n]
    origin = F[:, :3, 3]
    axes = screw_axis(robot.screws)
    turning = ~np.isinf(axes.pitch)
    q = origin.copy()
    q[turning] = nearest_axis_point(axes.point[turning], axes.direction[turning], origin[turning])
    return np.einsum("nji,nj->ni", F[:, :3, :3], q - origin)  # Rᵀ(q − o)
