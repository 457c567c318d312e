"""A robot at one configuration θ, computed in few numpy calls (what a viewer needs on every slider move).

tool_jacobian(J_s, T) = jacobian_tool(M, S, θ) from J_s(θ) and T(θ) = fk(θ): rows (ω_i, v_i − p × ω_i),
p the tool origin, i.e. each column moved to p by Ad of the translation by −p.

configuration(robot, θ): what a viewer redraws on every slider move, from one pass over the joint
exponentials E_i = exp([S_i]θ_i): the prefixes P_k = E_1⋯E_k give frame k = P_{k+1} F_k (F =
robot.link_frames; robot.frames(θ)), T = P_n M and the columns Ad_{P_{i-1}} S_i of J_s; then the singular
values of J_s and the tool's linear-velocity ellipsoid.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._checks import as_array
from ..geometry import nearest_axis_point
from ..kinematics import _columns, _exps, _prefixes, _screws
from ..screws import screw_axis, transform_twist
from ..so3 import _cross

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


class Configuration(NamedTuple):
    """A robot at one θ. motions (n, 4, 4): E_i = exp([S_i]θ_i), so frame k's pose relative to the
    motion of the joints before it is E_k (frames nest: P_k = P_{k-1} E_k); frames (n + 1, 4, 4) =
    robot.frames(θ); T = fk(θ); J_s (6, n); singular_values (min(6, n),) of J_s, descending;
    ellipsoid = (R, radii): the ellipsoid {J_v θ̇ : |θ̇| ≤ 1} of the tool origin's velocity, J_v the rows
    3–5 of tool_jacobian(J_s, T), with R a rotation (det +1) whose columns are its semi-axis directions
    in ascending order of the radii (= geometry.ellipsoid_pose(manipulability(J_tool).linear_axes))."""

    motions: np.ndarray
    frames: np.ndarray
    T: np.ndarray
    J_s: np.ndarray
    singular_values: np.ndarray
    ellipsoid: tuple[np.ndarray, np.ndarray]


def configuration(robot, theta) -> Configuration:
    """Configuration of `robot` at one θ (n,), in few numpy calls."""
    n = robot.dof
    theta = as_array(theta, "theta", (n,))
    if theta.ndim != 1:
        raise ValueError(f"theta must have shape ({n},) (one configuration), got {theta.shape}")
    if n == 0:
        home = robot.home.copy()
        empty = (np.zeros((0, 4, 4)), home[None], home, np.zeros((6, 0)), np.zeros(0))
        return Configuration(*empty, (np.eye(3), np.zeros(3)))
    table = _screws(robot.screws, "screws")
    E = _exps(table, theta[None], n)  # (n, 1, 4, 4)
    P = _prefixes(E, n + 1)[:, 0]  # P[k] = E_1⋯E_k, P[0] = I
    frames = np.empty((n + 1, 4, 4))
    np.matmul(P[1:], robot.link_frames[:n], out=frames[:n])
    frames[n] = P[n] @ robot.home
    J = np.empty((1, 6, n))
    _columns(table, P[:n, None], J)
    J = J[0]
    T = frames[n]
    J_v = J[3:] - _cross(T[:3, 3], J[:3].T).T  # rows 3–5 of tool_jacobian(J, T): v_i − p × ω_i
    lam, R = np.linalg.eigh(J_v @ J_v.T)
    if np.linalg.det(R) < 0:
        R[:, 0] = -R[:, 0]
    sv = np.linalg.svd(J, compute_uv=False)
    return Configuration(E[:, 0], frames, T, J, sv, (R, np.sqrt(np.maximum(lam, 0.0))))


def axis_points(robot) -> np.ndarray:
    """(n, 3): for each joint i, the point of its home axis nearest the origin of link frame i (that origin
    itself for a pure translation), in link frame i's coordinates. frames(θ)[i] maps it to the point of
    S_i(θ)'s axis nearest that frame's origin at θ: the motion carrying frame i carries the axis too."""
    n = robot.dof
    if n == 0:
        return np.zeros((0, 3))
    F = robot.link_frames[:n]
    origin = F[:, :3, 3]
    axes = screw_axis(robot.screws)
    turning = ~np.isinf(axes.pitch)
    q = origin.copy()
    q[turning] = nearest_axis_point(axes.point[turning], axes.direction[turning], origin[turning])
    return np.einsum("nji,nj->ni", F[:, :3, :3], q - origin)  # Rᵀ(q − o)
