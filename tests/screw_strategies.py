"""Hypothesis strategies for screw-theory tests: vectors, rotations, transforms, twists, robots."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

SPECIAL_ANGLES = (0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.1 - 1e-9, 0.1, 0.1 + 1e-9, math.pi - 1e-9, math.pi)


def vec(n: int = 3, bound: float = 5.0):
    return arrays(np.float64, n, elements=st.floats(-bound, bound, allow_subnormal=False, width=64))


def unit3():
    return vec(3, 1.0).filter(lambda v: np.linalg.norm(v) > 1e-3).map(lambda v: v / np.linalg.norm(v))


def angles():
    """Angles in [0, π], with the special values of the exp/log branches drawn often."""
    return st.one_of(st.sampled_from(SPECIAL_ANGLES), st.floats(0.0, math.pi))


def quat_matrix(q) -> np.ndarray:
    """R of a unit quaternion (w, x, y, z), written out (an independent construction from Rodrigues)."""
    w, x, y, z = np.asarray(q, dtype=float)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotations():
    """Rotation matrices from unit quaternions."""
    return vec(4, 1.0).filter(lambda q: np.linalg.norm(q) > 1e-2).map(lambda q: quat_matrix(q / np.linalg.norm(q)))


def transforms():
    return st.builds(_compose, rotations(), vec(3))


def _compose(R, p):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def twists(bound: float = 5.0):
    return vec(6, bound)


def exp_coordinates():
    """Exponential coordinates V = (θ ŝ, v) with θ = |ω| ∈ [0, π) (special angles included)."""
    return st.builds(
        lambda s, t, v: np.concatenate([s * t, v]), unit3(), angles().filter(lambda t: t < math.pi), vec(3)
    )


def joint_screws(max_joints: int = 6):
    """(n, 6) screws: revolute (unit ω, any pitch up to ±0.5) and prismatic (ω = 0, unit v) joints."""

    def screw(kind, s, q, h):
        if kind == "P":
            return np.concatenate([np.zeros(3), s])
        return np.concatenate([s, -np.cross(s, q) + h * s])

    one = st.builds(screw, st.sampled_from("RRRP"), unit3(), vec(3, 1.0), st.sampled_from([0.0, 0.0, 0.1, -0.5]))
    return st.lists(one, min_size=1, max_size=max_joints).map(np.array)


def robots(max_joints: int = 6):
    """(M, S, theta) for a random serial chain."""
    return joint_screws(max_joints).flatmap(lambda S: st.tuples(transforms(), st.just(S), vec(S.shape[0], math.pi)))
