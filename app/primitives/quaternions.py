"""Rotation matrices as the unit quaternions (w, x, y, z) viser poses nodes with."""

from __future__ import annotations

import math

import numpy as np


def wxyz(R: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) of rotation matrices (..., 3, 3), as viser wants them: Day's four cases
    ("Converting a Rotation Matrix to a Quaternion"), chosen as viser.transforms.SO3.from_matrix does."""
    R = np.asarray(R, dtype=float)
    if R.size <= 72:  # up to 8 rotations: the same cases in floats, cheaper than the array version
        q = [_wxyz_one(*m) for m in R.reshape(-1, 9).tolist()]
        return np.array(q).reshape(R.shape[:-2] + (4,))
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R.reshape(-1, 9).T
    t = np.array([1 + r00 - r11 - r22, 1 - r00 + r11 - r22, 1 - r00 - r11 + r22, 1 + r00 + r11 + r22])
    q = np.array(  # (case, w x y z, matrix)
        [
            [r21 - r12, t[0], r10 + r01, r02 + r20],
            [r02 - r20, r10 + r01, t[1], r21 + r12],
            [r10 - r01, r02 + r20, r21 + r12, t[2]],
            [t[3], r21 - r12, r02 - r20, r10 - r01],
        ]
    )
    case = np.where(r22 < 0, np.where(r00 > r11, 0, 1), np.where(r00 < -r11, 2, 3))
    k = np.arange(len(case))
    return (q[case, :, k] * (0.5 / np.sqrt(t[case, k]))[:, None]).reshape(R.shape[:-2] + (4,))


def _wxyz_one(r00, r01, r02, r10, r11, r12, r20, r21, r22) -> tuple[float, float, float, float]:
    if r22 < 0:
        if r00 > r11:
            t = 1 + r00 - r11 - r22
            q = (r21 - r12, t, r10 + r01, r02 + r20)
        else:
            t = 1 - r00 + r11 - r22
            q = (r02 - r20, r10 + r01, t, r21 + r12)
    elif r00 < -r11:
        t = 1 - r00 - r11 + r22
        q = (r10 - r01, r02 + r20, r21 + r12, t)
    else:
        t = 1 + r00 + r11 + r22
        q = (t, r21 - r12, r02 - r20, r10 - r01)
    k = 0.5 / math.sqrt(t)
    return (q[0] * k, q[1] * k, q[2] * k, q[3] * k)
