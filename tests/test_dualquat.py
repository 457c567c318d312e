"""Dual quaternions and ScLERP, checked against SE(3) matrices, exp/log and hand-derived motions."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import screwcore as sc

SET = settings(max_examples=100, deadline=None)
twists = arrays(np.float64, 6, elements=st.floats(-2.0, 2.0))


def pose(V):
    """A random pose with rotation angle below π - 0.1 (away from the ambiguous half turn)."""
    V = np.array(V, dtype=float)
    n = np.linalg.norm(V[:3])
    if n > math.pi - 0.1:
        V[:3] *= (math.pi - 0.1) / n
    return sc.exp_se3(V)


def rot_z(theta, p=(0.0, 0.0, 0.0)):
    c, s = math.cos(theta), math.sin(theta)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = p
    return T


@SET
@given(twists)
def test_round_trip(V):
    T = pose(V)
    Q = sc.dualquat_from_se3(T)
    assert np.linalg.norm(Q[:4]) == pytest.approx(1.0)
    assert np.dot(Q[:4], Q[4:]) == pytest.approx(0.0, abs=1e-12)  # unit constraint r·d = 0
    np.testing.assert_allclose(sc.dualquat_to_se3(Q), T, atol=1e-12)
    np.testing.assert_allclose(sc.dualquat_to_se3(-Q), T, atol=1e-12)


def test_hand_values():
    # Rotation by θ about z: r = (cos θ/2, 0, 0, sin θ/2); translation t: d = ½ (0, t) r.
    Q = sc.dualquat_from_se3(rot_z(1.0))
    np.testing.assert_allclose(Q, [math.cos(0.5), 0, 0, math.sin(0.5), 0, 0, 0, 0], atol=1e-15)
    T = np.eye(4)
    T[:3, 3] = (2.0, -4.0, 6.0)
    np.testing.assert_allclose(sc.dualquat_from_se3(T), [1, 0, 0, 0, 0, 1, -2, 3], atol=1e-15)
    # Half turns about each axis (the w = 0 branch of the conversion).
    for k, R in enumerate([np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])]):
        T = np.eye(4)
        T[:3, :3] = R
        r = sc.dualquat_from_se3(T)[:4]
        assert abs(r[k + 1]) == pytest.approx(1.0)


@SET
@given(twists, twists)
def test_product_is_matrix_product(Va, Vb):
    Ta, Tb = pose(Va), pose(Vb)
    Q = sc.dualquat_mul(sc.dualquat_from_se3(Ta), sc.dualquat_from_se3(Tb))
    np.testing.assert_allclose(sc.dualquat_to_se3(Q), Ta @ Tb, atol=1e-11)


@SET
@given(twists)
def test_conjugate_is_inverse(V):
    T = pose(V)
    Q = sc.dualquat_from_se3(T)
    Qc = sc.dualquat_conj(Q)
    np.testing.assert_allclose(sc.dualquat_mul(Q, Qc), [1, 0, 0, 0, 0, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(sc.dualquat_to_se3(Qc), sc.inv_se3(T), atol=1e-12)


@SET
@given(twists, twists, st.floats(0.0, 1.0))
def test_sclerp_equals_exp_log(V0, V1, s):
    T0, T1 = pose(V0), pose(V1)
    rel = sc.inv_se3(T0) @ T1
    if np.linalg.norm(sc.log_so3(rel[:3, :3])) > math.pi - 0.05:
        return  # the half turn has two shortest screws
    expected = T0 @ sc.exp_se3(s * sc.log_se3(rel))
    np.testing.assert_allclose(sc.sclerp(T0, T1, s), expected, atol=1e-10)


def test_sclerp_batched_endpoints_and_constant_axis():
    rng = np.random.default_rng(1)
    T0 = sc.exp_se3(rng.uniform(-1, 1, 6))
    T1 = sc.exp_se3(rng.uniform(-1, 1, 6))
    s = np.linspace(0.0, 1.0, 11)
    Ts = sc.sclerp(T0, T1, s)
    assert Ts.shape == (11, 4, 4)
    np.testing.assert_allclose(Ts[0], T0, atol=1e-12)
    np.testing.assert_allclose(Ts[-1], T1, atol=1e-12)
    np.testing.assert_allclose(Ts, [T0 @ sc.exp_se3(si * sc.log_se3(sc.inv_se3(T0) @ T1)) for si in s], atol=1e-11)
    # One fixed screw: each T(s) T0⁻¹ is exp(s V_s) for the same space twist V_s.
    V_s, axis = sc.sclerp_axis(T0, T1)
    for si, T in zip(s[1:], Ts[1:]):
        np.testing.assert_allclose(sc.log_se3(T @ sc.inv_se3(T0)), si * V_s, atol=1e-10)
    np.testing.assert_allclose(sc.exp_se3(V_s) @ T0, T1, atol=1e-11)
    assert axis.pitch == pytest.approx(sc.pitch(V_s))
    # Batched pairs of poses with a matching batch of s.
    T0b, T1b = np.stack([T0, T1]), np.stack([T1, T0])
    np.testing.assert_allclose(sc.sclerp(T0b, T1b, [0.25, 0.75]), [sc.sclerp(T0, T1, 0.25), sc.sclerp(T1, T0, 0.75)])


def test_sclerp_pure_translation_and_identity():
    T1 = np.eye(4)
    T1[:3, 3] = (1.0, 2.0, 3.0)
    mid = sc.sclerp(np.eye(4), T1, 0.5)
    np.testing.assert_allclose(mid[:3, 3], (0.5, 1.0, 1.5), atol=1e-15)
    np.testing.assert_allclose(mid[:3, :3], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(sc.sclerp(T1, T1, 0.3), T1, atol=1e-15)


def test_decoupled_vs_sclerp():
    # Quarter turn about the vertical line through (1, 0, 0): the origin travels on a circle of radius 1
    # about that line under ScLERP, but on the straight chord under the decoupled interpolation.
    c = np.array([1.0, 0.0, 0.0])
    T1 = rot_z(math.pi / 2, c - rot_z(math.pi / 2)[:3, :3] @ c)  # rotation about the line through c
    s = np.linspace(0, 1, 9)
    Ts, Td = sc.sclerp(np.eye(4), T1, s), sc.decoupled_interp(np.eye(4), T1, s)
    np.testing.assert_allclose(np.linalg.norm(Ts[:, :3, 3] - c, axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(Td[:, :3, 3], s[:, None] * T1[:3, 3], atol=1e-15)
    np.testing.assert_allclose(Ts[:, :3, :3], Td[:, :3, :3], atol=1e-12)  # same rotations
    gap = np.linalg.norm(Ts[4, :3, 3] - Td[4, :3, 3])
    assert gap == pytest.approx(1.0 - math.sqrt(0.5), rel=1e-9)  # circle vs chord midpoint: 1 - cos 45°
    np.testing.assert_allclose(Td[[0, -1]], [np.eye(4), T1], atol=1e-15)


@SET
@given(arrays(np.float64, 3, elements=st.floats(-2, 2)), st.floats(-3, 3), st.floats(0, 1))
def test_decoupled_equals_sclerp_when_axis_through_origin(w, h, s):
    # Screw with axis through the origin of T0 = I (any pitch): the origin slides along the axis linearly.
    n = np.linalg.norm(w)
    if n < 1e-3:
        return
    w = w * min(1.0, (math.pi - 0.1) / n)
    T1 = sc.exp_se3(np.concatenate([w, h * w]))
    np.testing.assert_allclose(sc.decoupled_interp(np.eye(4), T1, s), sc.sclerp(np.eye(4), T1, s), atol=1e-11)


def test_errors():
    with pytest.raises(ValueError, match="T"):
        sc.dualquat_from_se3(np.ones((4, 4)))
    with pytest.raises(ValueError, match="Q"):
        sc.dualquat_to_se3(np.zeros(8))
    with pytest.raises(ValueError, match="Q"):
        sc.dualquat_conj(np.zeros(7))
    with pytest.raises(ValueError, match="s"):
        sc.sclerp(np.eye(4), np.eye(4), np.nan)
    with pytest.raises(ValueError, match="T1"):
        sc.decoupled_interp(np.eye(4), np.zeros((4, 4)), 0.5)
