"""style.wxyz: quaternions of rotation matrices, checked against viser.transforms and by rebuilding R."""

from __future__ import annotations

import numpy as np
import pytest
import viser.transforms as vtf
from hypothesis import given
from hypothesis import strategies as st

from screwlab.primitives import style
from tests.screw_strategies import quat_matrix as matrix

unit_quaternion = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3)


@given(st.lists(unit_quaternion, min_size=1, max_size=20))
def test_wxyz_rebuilds_the_matrix_and_matches_viser(qs):
    q = np.array(qs) / np.linalg.norm(qs, axis=1, keepdims=True)
    R = np.array([matrix(v) for v in q])
    got = style.wxyz(R)
    assert got.shape == (len(q), 4)
    assert np.allclose(np.linalg.norm(got, axis=1), 1.0)
    assert np.allclose([matrix(v) for v in got], R, atol=1e-12)
    assert np.allclose(got, vtf.SO3.from_matrix(R).wxyz, atol=1e-12)
    # up to 8 matrices take a float path, more the array path: the same numbers
    many = style.wxyz(np.concatenate([R] * 9))
    assert np.array_equal(many[: len(q)], np.array([style.wxyz(r) for r in R]))


def test_wxyz_half_turns_identity_and_shapes():
    for R in (np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])):
        q = style.wxyz(R)
        assert q.shape == (4,) and np.allclose(matrix(q), R)
    assert style.wxyz(np.tile(np.eye(3), (2, 3, 1, 1))).shape == (2, 3, 4)


def test_assigner_poses_like_the_viser_setters(server):
    """put(handle, "position"/"wxyz", v) stores v on the node as the setter would, and leaves it alone for a
    change np.allclose calls equal (as the setter does)."""
    frame = server.scene.add_frame("/f")
    put = style.Assigner()
    put(frame, "position", np.array([1.0, 2.0, 3.0]))
    put(frame, "wxyz", (0.0, 1.0, 0.0, 0.0))
    assert np.allclose(frame.position, (1, 2, 3)) and np.allclose(frame.wxyz, (0, 1, 0, 0))
    put(frame, "position", np.array([1.0, 2.0, 3.0 + 1e-9]))
    assert frame.position[2] == 3.0
    put(frame, "position", (1.0, 2.0, 3.5))
    assert np.allclose(frame.position, (1, 2, 3.5))
    frame.remove()
    with pytest.raises(RuntimeError):  # a removed node: viser's own setter and its error
        put(frame, "position", (0.0, 0.0, 0.0))
