"""so(3)/SO(3) and se(3)/SE(3): hat/vee, exp/log (exact near 0 and at π), inverse, Ad and ad."""

from __future__ import annotations

import math

import modern_robotics as mr
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.linalg import expm
from scipy.spatial.transform import Rotation
from screw_strategies import SPECIAL_ANGLES, angles, exp_coordinates, rotations, transforms, twists, unit3, vec

import screwcore as sc


def inv(T):
    return np.linalg.inv(T)


# ---------------------------------------------------------------- skew, hat, vee


@given(vec(), vec())
def test_skew_is_the_cross_product(w, p):
    np.testing.assert_allclose(sc.skew(w) @ p, np.cross(w, p), atol=1e-12)
    np.testing.assert_array_equal(sc.skew(w), -sc.skew(w).T)
    np.testing.assert_array_equal(sc.unskew(sc.skew(w)), w)


@given(twists())
def test_hat_vee_invert_each_other(V):
    X = sc.hat(V)
    np.testing.assert_array_equal(X[:3, :3], sc.skew(V[:3]))
    np.testing.assert_array_equal(X[:3, 3], V[3:])
    np.testing.assert_array_equal(X[3], 0.0)
    np.testing.assert_array_equal(sc.vee(X), V)


# ---------------------------------------------------------------- exp and log on SO(3)


@given(unit3(), angles())
def test_exp_so3_matches_scipy_rotvec(s, t):
    R = sc.exp_so3(s * t)
    np.testing.assert_allclose(R, Rotation.from_rotvec(s * t).as_matrix(), atol=1e-14)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)


@given(rotations())
def test_exp_log_so3_round_trip(R):
    w = sc.log_so3(R)
    assert np.linalg.norm(w) <= math.pi + 1e-15
    np.testing.assert_allclose(sc.exp_so3(w), R, atol=1e-12)


@given(unit3(), angles().filter(lambda t: t < math.pi - 1e-6))
def test_log_so3_recovers_the_rotation_vector(s, t):
    np.testing.assert_allclose(sc.log_so3(sc.exp_so3(s * t)), s * t, atol=1e-12)


@given(unit3())
def test_log_so3_at_pi_gives_one_axis_with_its_largest_component_positive(s):
    R_plus = Rotation.from_rotvec(math.pi * s).as_matrix()  # 2ssᵀ - I, up to rounding
    R_minus = Rotation.from_rotvec(-math.pi * s).as_matrix()
    w = sc.log_so3(R_plus)
    assert np.linalg.norm(w) == pytest.approx(math.pi, abs=1e-12)
    np.testing.assert_allclose(sc.log_so3(R_minus), w, atol=1e-12)  # the same answer for ±s
    sign = 1.0 if np.allclose(w, math.pi * s, atol=1e-9) else -1.0
    np.testing.assert_allclose(w, sign * math.pi * s, atol=1e-12)
    mags = np.sort(np.abs(w))
    if mags[2] - mags[1] > 1e-9:  # a unique largest component: it is the positive one
        assert w[np.argmax(np.abs(w))] > 0
    np.testing.assert_allclose(sc.exp_so3(w), R_plus, atol=1e-12)


def test_log_so3_at_pi_about_coordinate_axes():
    for k in range(3):
        e = np.eye(3)[k]
        R = 2 * np.outer(e, e) - np.eye(3)
        np.testing.assert_array_equal(sc.log_so3(R), math.pi * e)


# ---------------------------------------------------------------- exp and log on SE(3)


@given(exp_coordinates())
def test_exp_se3_matches_the_matrix_exponential(V):
    np.testing.assert_allclose(sc.exp_se3(V), expm(sc.hat(V)), atol=1e-12)


@given(exp_coordinates().filter(lambda V: not 0 < np.linalg.norm(V[:3]) < 1e-5))
def test_exp_se3_matches_modern_robotics(V):  # MR rounds angles below 1e-6 to zero
    np.testing.assert_allclose(sc.exp_se3(V), mr.MatrixExp6(sc.hat(V)), atol=1e-12)


@given(transforms())
def test_exp_log_se3_round_trip_and_modern_robotics(T):
    V = sc.log_se3(T)
    assert np.linalg.norm(V[:3]) <= math.pi + 1e-15
    np.testing.assert_allclose(sc.exp_se3(V), T, atol=1e-12)
    # MR's log is ambiguous in sign near π, and below ~1e-8 rad its acos input (tr R − 1)/2 rounds to 1, where it
    # returns no rotation at all (a 1e-9 rad turn came back as 0): compare only where MR's own log is exact
    if 1e-7 < np.linalg.norm(V[:3]) < math.pi - 1e-3:
        np.testing.assert_allclose(sc.vee(mr.MatrixLog6(T)), V, atol=1e-9)


@given(exp_coordinates().filter(lambda V: np.linalg.norm(V[:3]) < math.pi - 1e-6))
def test_log_se3_recovers_exponential_coordinates(V):
    np.testing.assert_allclose(sc.log_se3(sc.exp_se3(V)), V, atol=1e-11)


@pytest.mark.parametrize("theta", [0.0, 1e-9, 1e-6, math.pi - 1e-9, math.pi])
def test_exp_of_log_is_exact_at_the_hard_angles(theta, rng):
    for _ in range(50):
        s = rng.normal(size=3)
        s /= np.linalg.norm(s)
        T = np.eye(4)
        T[:3, :3] = Rotation.from_rotvec(theta * s).as_matrix()
        T[:3, 3] = rng.uniform(-3, 3, 3)
        V = sc.log_se3(T)
        assert np.linalg.norm(V[:3]) == pytest.approx(theta, abs=1e-12)
        np.testing.assert_allclose(sc.exp_se3(V), T, atol=1e-12, rtol=0)


def test_log_se3_at_pi_uses_the_so3_sign_convention():
    T = np.eye(4)
    T[:3, :3] = np.diag([-1.0, 1.0, -1.0])  # π about y
    T[:3, 3] = (1.0, 2.0, 3.0)
    V = sc.log_se3(T)
    np.testing.assert_allclose(V[:3], (0.0, math.pi, 0.0), atol=0)
    np.testing.assert_allclose(sc.exp_se3(V), T, atol=1e-12)


def test_pure_translation():
    V = np.array([0, 0, 0, 1.0, -2.0, 3.0])
    T = sc.exp_se3(V)
    np.testing.assert_array_equal(T[:3, :3], np.eye(3))
    np.testing.assert_array_equal(T[:3, 3], V[3:])
    np.testing.assert_array_equal(sc.log_se3(T), V)


def _closed_form_exp(V):
    """exp([V]) with the textbook closed forms in plain floating point (accurate away from θ = 0)."""
    w, v = V[:3], V[3:]
    t = np.linalg.norm(w)
    W = sc.skew(w)
    A, B, C = math.sin(t) / t, (1 - math.cos(t)) / t**2, (t - math.sin(t)) / t**3
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + A * W + B * W @ W
    T[:3, 3] = (np.eye(3) + B * W + C * W @ W) @ v
    return T


@pytest.mark.parametrize("theta", [0.1 - 1e-6, 0.1 - 1e-12, 0.1, 0.1 + 1e-12, 0.1 + 1e-6])
def test_taylor_branches_agree_with_closed_forms_across_the_switch(theta, rng):
    for _ in range(20):
        s = rng.normal(size=3)
        s /= np.linalg.norm(s)
        V = np.concatenate([theta * s, rng.uniform(-3, 3, 3)])
        T = sc.exp_se3(V)
        np.testing.assert_allclose(T, _closed_form_exp(V), atol=2e-14, rtol=0)
        np.testing.assert_allclose(T, expm(sc.hat(V)), atol=2e-14, rtol=0)
        np.testing.assert_allclose(sc.log_se3(T), V, atol=1e-13, rtol=0)


@pytest.mark.parametrize("theta", [1e-12, 1e-9, 1e-6, 1e-3])
def test_exp_se3_near_zero_matches_the_matrix_exponential(theta, rng):
    for _ in range(20):
        s = rng.normal(size=3)
        V = np.concatenate([theta * s / np.linalg.norm(s), rng.uniform(-3, 3, 3)])
        np.testing.assert_allclose(sc.exp_se3(V), expm(sc.hat(V)), atol=1e-15, rtol=0)
        np.testing.assert_allclose(sc.log_se3(sc.exp_se3(V)), V, atol=1e-14, rtol=0)


# ---------------------------------------------------------------- inverse, Ad, ad


@given(transforms())
def test_inv_se3(T):
    np.testing.assert_allclose(sc.inv_se3(T) @ T, np.eye(4), atol=1e-13)
    np.testing.assert_allclose(sc.inv_se3(T), inv(T), atol=1e-12)


@given(transforms(), transforms())
def test_adjoint_is_a_homomorphism(T1, T2):
    np.testing.assert_allclose(sc.adjoint(T1 @ T2), sc.adjoint(T1) @ sc.adjoint(T2), atol=1e-12)
    np.testing.assert_allclose(sc.adjoint(sc.inv_se3(T1)), np.linalg.inv(sc.adjoint(T1)), atol=1e-11)


@given(transforms(), twists())
def test_adjoint_conjugates_the_matrix_twist(T, V):
    np.testing.assert_allclose(sc.hat(sc.adjoint(T) @ V), T @ sc.hat(V) @ inv(T), atol=1e-11)
    np.testing.assert_allclose(sc.adjoint(T), mr.Adjoint(T), atol=1e-15)


@given(twists(), twists())
def test_ad_is_the_matrix_commutator(V1, V2):
    X1, X2 = sc.hat(V1), sc.hat(V2)
    np.testing.assert_allclose(sc.ad(V1) @ V2, sc.vee(X1 @ X2 - X2 @ X1), atol=1e-12)
    np.testing.assert_allclose(sc.ad(V1) @ V1, 0.0, atol=1e-12)
    np.testing.assert_allclose(sc.ad(V1), mr.ad(V1), atol=0)


@given(exp_coordinates())
def test_ad_is_the_derivative_of_adjoint(V):
    h = 1e-6
    dAd = (sc.adjoint(sc.exp_se3(h * V)) - sc.adjoint(sc.exp_se3(-h * V))) / (2 * h)
    np.testing.assert_allclose(dAd, sc.ad(V), atol=1e-7)


# ---------------------------------------------------------------- batches


def test_batches_broadcast_and_equal_the_single_results(rng):
    w = rng.normal(size=(4, 5, 3))
    V = rng.normal(size=(4, 5, 6))
    assert sc.skew(w).shape == (4, 5, 3, 3)
    assert sc.unskew(sc.skew(w)).shape == (4, 5, 3)
    R = sc.exp_so3(w)
    assert R.shape == (4, 5, 3, 3)
    assert sc.log_so3(R).shape == (4, 5, 3)
    T = sc.exp_se3(V)
    assert T.shape == (4, 5, 4, 4)
    assert sc.hat(V).shape == (4, 5, 4, 4) and sc.vee(sc.hat(V)).shape == (4, 5, 6)
    assert sc.log_se3(T).shape == (4, 5, 6)
    assert sc.inv_se3(T).shape == (4, 5, 4, 4)
    assert sc.adjoint(T).shape == (4, 5, 6, 6)
    assert sc.ad(V).shape == (4, 5, 6, 6)
    for i in range(4):
        for j in range(5):
            np.testing.assert_array_equal(R[i, j], sc.exp_so3(w[i, j]))
            np.testing.assert_array_equal(T[i, j], sc.exp_se3(V[i, j]))
            np.testing.assert_allclose(sc.log_se3(T)[i, j], sc.log_se3(T[i, j]), atol=1e-15)
            np.testing.assert_allclose(sc.log_so3(R)[i, j], sc.log_so3(R[i, j]), atol=1e-15)
            np.testing.assert_array_equal(sc.adjoint(T)[i, j], sc.adjoint(T[i, j]))


def test_batch_with_every_branch_at_once(rng):
    thetas = np.array(SPECIAL_ANGLES + (0.5, 2.0, 3.0))
    s = rng.normal(size=(thetas.size, 3))
    s /= np.linalg.norm(s, axis=1, keepdims=True)
    V = np.concatenate([s * thetas[:, None], rng.uniform(-2, 2, (thetas.size, 3))], axis=1)
    T = sc.exp_se3(V)
    for k in range(thetas.size):
        np.testing.assert_allclose(T[k], expm(sc.hat(V[k])), atol=1e-12)
    np.testing.assert_allclose(sc.exp_se3(sc.log_se3(T)), T, atol=1e-12)


def test_empty_batches(rng):
    assert sc.exp_se3(np.zeros((0, 6))).shape == (0, 4, 4)
    assert sc.log_se3(np.zeros((0, 4, 4))).shape == (0, 6)
    assert sc.exp_so3(np.zeros((0, 3))).shape == (0, 3, 3)


# ---------------------------------------------------------------- bad input


def _rot_scaled(f):
    R = np.eye(3) * f
    return R


@pytest.mark.parametrize(
    ("fn", "arg", "words"),
    [
        (sc.skew, [1.0, 2.0], ("w", "shape")),
        (sc.skew, [1.0, np.nan, 2.0], ("w", "non-finite")),
        (sc.unskew, np.eye(4), ("W", "shape")),
        (sc.exp_so3, [np.inf, 0, 0], ("w", "non-finite")),
        (sc.exp_so3, "abc", ("w", "numeric")),
        (sc.log_so3, np.eye(3) * (1 + 2e-6), ("R", "not a rotation")),
        (sc.log_so3, np.diag([1.0, 1.0, -1.0]), ("R", "reflection")),
        (sc.log_so3, np.ones((3, 4)), ("R", "shape")),
        (sc.hat, np.zeros(5), ("V", "shape")),
        (sc.vee, np.zeros((3, 3)), ("X", "shape")),
        (sc.exp_se3, [0, 0, np.nan, 0, 0, 0], ("V", "non-finite")),
        (sc.exp_se3, np.zeros((6, 5)), ("V", "shape")),
        (sc.log_se3, np.diag([1.0, 1.0, 1.0 + 1e-5, 1.0]), ("T", "not a rotation")),
        (sc.log_se3, np.eye(3), ("T", "shape")),
        (sc.log_se3, np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]), ("T", "last row")),
        (sc.log_se3, np.full((4, 4), np.inf), ("T", "non-finite")),
        (sc.inv_se3, np.diag([2.0, 1.0, 1.0, 1.0]), ("T", "not a rotation")),
        (sc.adjoint, np.zeros((4, 3)), ("T", "shape")),
        (sc.ad, [1, 2, 3], ("V", "shape")),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(fn, arg, words):
    with pytest.raises(ValueError) as info:
        fn(arg)
    for word in words:
        assert word in str(info.value)


def test_bad_rotation_in_a_batch_is_caught():
    R = np.tile(np.eye(3), (10, 1, 1))
    R[7, 0, 1] = 1e-5
    with pytest.raises(ValueError, match="R"):
        sc.log_so3(R)


@given(rotations(), st.floats(-1, 1).map(lambda x: x * 4e-7))
def test_rotations_within_tolerance_are_accepted(R, eps):
    R2 = R + eps * np.eye(3)  # |RᵀR - I| ≤ 2|eps| + eps² < 1e-6
    w = sc.log_so3(R2)
    assert np.all(np.isfinite(w))
