"""quaternions.wxyz: quaternions of rotation matrices, checked against viser.transforms and by rebuilding R."""

from __future__ import annotations

import numpy as np
import viser.transforms as vtf
from hypothesis import given
from hypothesis import strategies as st

from screwlab.primitives import quaternions
from tests.screw_strategies import quat_matrix as matrix

unit_quaternion = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3)


@given(st.lists(unit_quaternion, min_size=1, max_size=20))
def test_wxyz_rebuilds_the_matrix_and_matches_viser(qs):
    q = np.array(qs) / np.linalg.norm(qs, axis=1, keepdims=True)
    R = np.array([matrix(v) for v in q])
    got = quaternions.wxyz(R)
    assert got.shape == (len(q), 4)
    assert np.allclose(np.linalg.norm(got, axis=1), 1.0)
    assert np.allclose([matrix(v) for v in got], R, atol=1e-12)
    assert np.allclose(got, vtf.SO3.from_matrix(R).wxyz, atol=1e-12)
    # up to 8 matrices take a float path, more the array path: the same numbers
    many = quaternions.wxyz(np.concatenate([R] * 9))
    assert np.array_equal(many[: len(q)], np.array([quaternions.wxyz(r) for r in R]))


def test_wxyz_half_turns_identity_and_shapes():
    for R in (np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])):
        q = quaternions.wxyz(R)
        assert q.shape == (4,) and np.allclose(matrix(q), R)
    assert quaternions.wxyz(np.tile(np.eye(3), (2, 3, 1, 1))).shape == (2, 3, 4)
