"""A robot at one configuration θ, computed in few numpy calls (what a viewer needs on every slider move).

link_frames_at(robot, θ) = robot.frames(θ): frame k (k < n) is exp([S_1]θ_1)⋯exp([S_{k+1}]θ_{k+1}) F_k
(F = robot.link_frames), and the last is fk(θ). All n prefix products come from one batched fk_space over
the rows of L ∘ θ, L the lower-triangular matrix of ones (row k keeps θ_1..θ_{k+1}; exp(0) = I).

tool_jacobian(J_s, T) = jacobian_tool(M, S, θ) from J_s(θ) and T(θ) = fk(θ): rows (ω_i, v_i − p × ω_i),
p the tool origin, i.e. each column moved to p by Ad of the translation by −p.
"""

from __future__ import annotations

import numpy as np

from .._checks import as_array
from ..kinematics import fk_space
from ..screws import transform_twist

_I4 = np.eye(4)


def link_frames_at(robot, theta) -> np.ndarray:
    """Poses (n + 1, 4, 4) of robot.link_frames at one θ (n,): the same as robot.frames(θ)."""
    n = robot.dof
    theta = as_array(theta, "theta", (n,))
    if theta.ndim != 1:
        raise ValueError(f"theta must have shape ({n},) (one configuration), got {theta.shape}")
    if n == 0:
        return robot.home[None].copy()
    prefixes = fk_space(_I4, robot.screws, np.tril(np.ones((n, n))) * theta)  # (n, 4, 4)
    frames = np.empty((n + 1, 4, 4))
    np.matmul(prefixes, robot.link_frames[:n], out=frames[:n])
    frames[n] = prefixes[n - 1] @ robot.home
    return frames


def tool_jacobian(J_s, T) -> np.ndarray:
    """(6, n) rows ω and the velocity of the tool origin p = T[:3, 3] (space axes) from J_s (6, n)."""
    J_s = as_array(J_s, "J_s", (6, None))
    T = as_array(T, "T", (4, 4))
    if J_s.ndim != 2 or T.ndim != 2:
        raise ValueError(f"J_s must be (6, n) and T (4, 4), got {J_s.shape} and {T.shape}")
    shift = _I4.copy()
    shift[:3, 3] = -T[:3, 3]
    return transform_twist(shift, J_s.T).T
