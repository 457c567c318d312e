"""Helpers shared by the lessons' answer tests, written independently of screwcore: parameter draws, the skew
matrix, the 4×4 matrix of a twist and the adjoint of a pose."""

from __future__ import annotations

import numpy as np

SEEDS = range(12)


def draws(ex, seeds=SEEDS):
    """The exercise's parameters for each seed."""
    for seed in seeds:
        yield ex.params(np.random.default_rng(seed))


def skew(w) -> np.ndarray:
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]], dtype=float)


def hat(V) -> np.ndarray:
    """[V] = [[[ω], v], [0, 0]]."""
    X = np.zeros((4, 4))
    X[:3, :3], X[:3, 3] = skew(V[:3]), V[3:]
    return X


def adjoint(T) -> np.ndarray:
    """Ad_T = [[R, 0], [[p]R, R]]."""
    R, p = T[:3, :3], T[:3, 3]
    A = np.zeros((6, 6))
    A[:3, :3] = A[3:, 3:] = R
    A[3:, :3] = skew(p) @ R
    return A
