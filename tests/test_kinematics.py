"""Product-of-exponentials kinematics: fk, Jacobians, ik, manipulability, statics."""

from __future__ import annotations

import math

import modern_robotics as mr
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from screw_strategies import robots, twists, vec

import screwcore as sc
from tests.conftest import UR5_M, UR5_S


def poe(M, S, theta, body=False):
    """The product of exponentials with scipy's matrix exponential, one joint at a time."""
    T = np.eye(4)
    for Si, t in zip(S, theta):
        T = T @ expm(sc.hat(Si) * t)
    return M @ T if body else T @ M


def body_screws(M, S):
    Ad = np.linalg.inv(sc.adjoint(M))
    return S @ Ad.T  # B_i = Ad_{M⁻¹} S_i


# ---------------------------------------------------------------- forward kinematics


def test_ur5_file_has_the_published_numbers(ur5):
    robot = sc.load_robot("ur5")
    M, S = ur5
    np.testing.assert_allclose(robot.home, M, atol=1e-15)
    np.testing.assert_allclose(robot.screws, S, atol=1e-15)


def test_ur5_example_4_5_pose(ur5):
    # Modern Robotics Example 4.5: θ2 = -π/2, θ5 = π/2, the other joints 0
    M, S = ur5
    T = sc.fk_space(M, S, [0, -math.pi / 2, 0, 0, math.pi / 2, 0])
    expected = np.array([[0, -1, 0, 0.095], [1, 0, 0, 0.109], [0, 0, 1, 0.988], [0, 0, 0, 1]])
    np.testing.assert_allclose(T, expected, atol=1e-15)
    np.testing.assert_allclose(sc.fk_body(M, body_screws(M, S), [0, -math.pi / 2, 0, 0, math.pi / 2, 0]), T, atol=1e-15)


def test_fk_at_zero_is_the_home_pose(ur5):
    M, S = ur5
    np.testing.assert_array_equal(sc.fk_space(M, S, np.zeros(6)), M)
    np.testing.assert_array_equal(sc.fk_body(M, body_screws(M, S), np.zeros(6)), M)


@given(robots())
def test_fk_space_is_the_product_of_matrix_exponentials(robot):
    M, S, theta = robot
    np.testing.assert_allclose(sc.fk_space(M, S, theta), poe(M, S, theta), atol=1e-11)


@given(robots())
def test_fk_space_equals_fk_body_with_body_screws(robot):
    M, S, theta = robot
    B = body_screws(M, S)
    np.testing.assert_allclose(sc.fk_body(M, B, theta), sc.fk_space(M, S, theta), atol=1e-11)
    np.testing.assert_allclose(sc.fk_body(M, B, theta), poe(M, B, theta, body=True), atol=1e-11)


@given(robots())
def test_fk_and_jacobians_match_modern_robotics(robot):
    M, S, theta = robot
    theta = np.where(np.abs(theta) < 1e-4, 0.5, theta)  # MR rounds joint angles below 1e-6 to zero
    B = body_screws(M, S)
    np.testing.assert_allclose(sc.fk_space(M, S, theta), mr.FKinSpace(M, S.T, theta), atol=1e-11)
    np.testing.assert_allclose(sc.fk_body(M, B, theta), mr.FKinBody(M, B.T, theta), atol=1e-11)
    np.testing.assert_allclose(sc.jacobian_space(S, theta), mr.JacobianSpace(S.T, theta), atol=1e-11)
    np.testing.assert_allclose(sc.jacobian_body(B, theta), mr.JacobianBody(B.T, theta), atol=1e-11)


# ---------------------------------------------------------------- Jacobians


def _dT(fk, theta, i, h=1e-6):
    e = np.zeros_like(theta)
    e[i] = h
    return (fk(theta + e) - fk(theta - e)) / (2 * h)


@given(robots())
def test_jacobian_columns_are_finite_differences_of_fk(robot):
    M, S, theta = robot
    B = body_screws(M, S)
    T = sc.fk_space(M, S, theta)
    Js, Jb = sc.jacobian_space(S, theta), sc.jacobian_body(B, theta)
    Tinv = np.linalg.inv(T)
    for i in range(S.shape[0]):
        dTs = _dT(lambda th: sc.fk_space(M, S, th), theta, i)
        dTb = _dT(lambda th: sc.fk_body(M, B, th), theta, i)
        np.testing.assert_allclose(Js[:, i], sc.vee(dTs @ Tinv), atol=1e-7)
        np.testing.assert_allclose(Jb[:, i], sc.vee(Tinv @ dTb), atol=1e-7)
    np.testing.assert_allclose(Js, sc.adjoint(T) @ Jb, atol=1e-10)


@given(robots())
def test_fk_jacobian_space_is_fk_space_and_jacobian_space(robot):
    M, S, theta = robot
    T, J = sc.fk_jacobian_space(M, S, theta)
    np.testing.assert_allclose(T, sc.fk_space(M, S, theta), atol=1e-14)
    np.testing.assert_allclose(J, sc.jacobian_space(S, theta), atol=1e-14)


@given(robots())
def test_jacobian_tool_is_the_derivative_of_the_tool_position(robot):
    M, S, theta = robot
    Jt = sc.jacobian_tool(M, S, theta)
    assert Jt.shape == (6, S.shape[0])
    np.testing.assert_allclose(Jt[:3], sc.jacobian_space(S, theta)[:3], atol=1e-14)
    for i in range(S.shape[0]):
        dp = _dT(lambda th: sc.fk_space(M, S, th), theta, i)[:3, 3]
        np.testing.assert_allclose(Jt[3:, i], dp, atol=1e-7)


@given(robots(), st.data())
def test_power_balance(robot, data):
    M, S, theta = robot
    n = S.shape[0]
    B = body_screws(M, S)
    T = sc.fk_space(M, S, theta)
    Js, Jb = sc.jacobian_space(S, theta), sc.jacobian_body(B, theta)
    dtheta, Fb = data.draw(vec(n)), data.draw(twists())
    Fs = sc.transform_wrench(T, Fb)  # the same wrench in space coordinates
    tau = sc.joint_torques(Jb, Fb)
    np.testing.assert_allclose(sc.joint_torques(Js, Fs), tau, atol=1e-9)
    assert np.dot(tau, dtheta) == pytest.approx(sc.reciprocal_product(Js @ dtheta, Fs), abs=1e-9)
    assert np.dot(tau, dtheta) == pytest.approx(sc.reciprocal_product(Jb @ dtheta, Fb), abs=1e-9)


def test_joint_torques_hand_examples():
    # a hinge about z at the origin; 10 N along y pushing at (2, 0, 0): τ = 2 m · 10 N = 20 N·m
    J = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    F = sc.wrench_from_force((0, 10.0, 0), (2.0, 0, 0))
    np.testing.assert_array_equal(sc.joint_torques(J, F), [20.0])
    # a slider along x: the force along x is its joint force, the one along y does nothing
    J = np.array([[0, 0, 0, 1.0, 0, 0]]).T
    np.testing.assert_array_equal(sc.joint_torques(J, sc.wrench_from_force((5.0, 7.0, 0), (1.0, 2.0, 3.0))), [5.0])


# ---------------------------------------------------------------- inverse kinematics


@given(st.integers(0, 2**32 - 1))
@example(seed=4177)  # the start is 0.02 rad from the wrist singularity θ5 = 0 (σ_min(J) = 0.015 at the target)
def test_ik_recovers_poses_that_fk_produced(ur5, seed):
    M, S = ur5
    rng = np.random.default_rng(seed)
    theta = rng.uniform(-math.pi, math.pi, 6)
    start = theta + rng.uniform(-0.1, 0.1, 6)
    T = sc.fk_space(M, S, theta)
    res = sc.ik_space(S, M, T, start)
    assert res.converged and res.error < 1e-9 and 0 < res.iterations < 100
    np.testing.assert_allclose(sc.fk_space(M, S, res.theta), T, atol=1e-9)
    B = body_screws(M, S)
    res = sc.ik_body(B, M, T, start)
    assert res.converged and res.error < 1e-9
    np.testing.assert_allclose(sc.fk_body(M, B, res.theta), T, atol=1e-9)


def test_ik_batches_and_reports_failure(ur5, rng):
    M, S = ur5
    theta = rng.uniform(-math.pi, math.pi, (5, 6))
    T = sc.fk_space(M, S, theta)
    res = sc.ik_space(S, M, T, theta + 0.05)
    assert res.theta.shape == (5, 6) and res.converged.shape == (5,) and res.error.shape == (5,)
    assert res.converged.all()
    np.testing.assert_allclose(sc.fk_space(M, S, res.theta), T, atol=1e-9)
    far = np.eye(4)
    far[:3, 3] = (5.0, 0, 0)  # out of reach
    res = sc.ik_space(S, M, far, np.zeros(6), max_iterations=20)
    assert not res.converged and res.iterations == 20 and res.error > 1.0


# ---------------------------------------------------------------- manipulability


def test_manipulability_hand_example():
    # orthogonal columns of lengths 3, 2, 1: singular values 3, 2, 1
    J = np.zeros((6, 3))
    J[0, 0], J[4, 1], J[5, 2] = 3.0, -2.0, 1.0
    m = sc.manipulability(J)
    np.testing.assert_allclose(m.singular_values, [3, 2, 1], atol=1e-15)
    assert m.yoshikawa == pytest.approx(6.0) and m.condition == pytest.approx(3.0)
    # angular velocities reach ±3 about x; linear ones ±2 along y and ±1 along z
    assert sorted(np.linalg.norm(m.angular_axes, axis=0)) == pytest.approx([0, 0, 3])
    assert sorted(np.linalg.norm(m.linear_axes, axis=0)) == pytest.approx([0, 1, 2])


@given(st.integers(0, 2**32 - 1), st.integers(1, 8))
def test_manipulability_matches_numpy_svd(seed, n):
    J = np.random.default_rng(seed).normal(size=(6, n))
    m = sc.manipulability(J)
    sv = np.linalg.svd(J, compute_uv=False)
    np.testing.assert_allclose(m.singular_values, sv, atol=1e-12)
    assert m.condition == pytest.approx(sv[0] / sv[-1], rel=1e-10)
    for axes, part in ((m.linear_axes, J[3:]), (m.angular_axes, J[:3])):
        np.testing.assert_allclose(axes @ axes.T, part @ part.T, atol=1e-12)  # the ellipsoid x ᵀ(JJᵀ)⁻¹x ≤ 1
        np.testing.assert_allclose(axes.T @ axes, np.diag(np.diag(axes.T @ axes)), atol=1e-12)  # orthogonal axes


@given(st.integers(0, 2**32 - 1))
def test_yoshikawa_is_sqrt_det_JJt_for_the_ur5(ur5, seed):
    M, S = ur5
    J = sc.jacobian_space(S, np.random.default_rng(seed).uniform(-math.pi, math.pi, 6))
    assert sc.manipulability(J).yoshikawa == pytest.approx(math.sqrt(abs(np.linalg.det(J @ J.T))), rel=1e-9, abs=1e-12)


def test_ur5_wrist_singularity_has_infinite_condition(ur5):
    M, S = ur5
    theta = np.array([0.3, -0.5, 0.7, 0.2, 0.0, 1.1])  # θ5 = 0: joints 2, 3, 4 and 6 are parallel
    m = sc.manipulability(sc.jacobian_space(S, theta))
    assert m.condition == math.inf
    assert m.yoshikawa < 1e-12
    theta[4] = 0.4
    assert math.isfinite(sc.manipulability(sc.jacobian_space(S, theta)).condition)


# ---------------------------------------------------------------- batches


def test_kinematics_broadcasts_over_theta(ur5, rng):
    M, S = ur5
    B = body_screws(M, S)
    theta = rng.uniform(-3, 3, (2, 3, 6))
    T = sc.fk_space(M, S, theta)
    J = sc.jacobian_space(S, theta)
    assert T.shape == (2, 3, 4, 4) and J.shape == (2, 3, 6, 6)
    assert sc.fk_body(M, B, theta).shape == (2, 3, 4, 4)
    assert sc.jacobian_body(B, theta).shape == (2, 3, 6, 6)
    assert sc.jacobian_tool(M, S, theta).shape == (2, 3, 6, 6)
    T2, J2 = sc.fk_jacobian_space(M, S, theta)
    np.testing.assert_array_equal(T2, T)
    np.testing.assert_array_equal(J2, J)
    m = sc.manipulability(J)
    assert m.singular_values.shape == (2, 3, 6) and m.condition.shape == (2, 3)
    assert m.linear_axes.shape == (2, 3, 3, 3)
    assert sc.joint_torques(J, rng.normal(size=6)).shape == (2, 3, 6)
    for i in range(2):
        for j in range(3):
            np.testing.assert_allclose(T[i, j], sc.fk_space(M, S, theta[i, j]), atol=1e-15)
            np.testing.assert_allclose(J[i, j], sc.jacobian_space(S, theta[i, j]), atol=1e-15)
            np.testing.assert_allclose(sc.jacobian_body(B, theta)[i, j], sc.jacobian_body(B, theta[i, j]), atol=1e-15)


def test_large_batches_are_processed_in_blocks_with_the_same_results(ur5, rng):
    M, S = ur5
    B = body_screws(M, S)
    theta = rng.uniform(-3, 3, (2500, 6))  # more than one block of configurations
    T, J = sc.fk_space(M, S, theta), sc.jacobian_space(S, theta)
    T2, J2 = sc.fk_jacobian_space(M, S, theta)
    Tb, Jb = sc.fk_body(M, B, theta), sc.jacobian_body(B, theta)
    np.testing.assert_array_equal(T2, T)
    np.testing.assert_array_equal(J2, J)
    for k in (0, 1023, 1024, 2047, 2048, 2499):
        np.testing.assert_allclose(T[k], poe(M, S, theta[k]), atol=1e-12)
        np.testing.assert_allclose(J[k], sc.jacobian_space(S, theta[k]), atol=1e-14)
        np.testing.assert_allclose(Tb[k], T[k], atol=1e-12)
        np.testing.assert_allclose(Jb[k], sc.jacobian_body(B, theta[k]), atol=1e-14)


def test_degenerate_chains_and_batches(ur5):
    M, S = ur5
    none = np.zeros((0, 6))
    np.testing.assert_array_equal(sc.fk_space(M, none, np.zeros(0)), M)
    np.testing.assert_array_equal(sc.fk_body(M, none, np.zeros((2, 0))), np.broadcast_to(M, (2, 4, 4)))
    assert sc.jacobian_space(none, np.zeros((2, 0))).shape == (2, 6, 0)
    np.testing.assert_array_equal(sc.jacobian_space(S[:1], [0.7]), S[:1].T)  # J of one joint is its screw
    np.testing.assert_array_equal(sc.jacobian_body(S[:1], [0.7]), S[:1].T)
    assert sc.fk_space(M, S, np.zeros((0, 6))).shape == (0, 4, 4)
    assert sc.jacobian_space(S, np.zeros((3, 0, 6))).shape == (3, 0, 6, 6)


def test_a_batched_M_broadcasts(ur5, rng):
    M, S = ur5
    Ms = np.stack([M, M @ sc.exp_se3(rng.normal(size=6))])
    theta = rng.uniform(-3, 3, 6)
    T = sc.fk_space(Ms, S, theta)
    assert T.shape == (2, 4, 4)
    np.testing.assert_allclose(T[1], sc.fk_space(Ms[1], S, theta), atol=1e-15)


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (lambda: sc.fk_space(UR5_M, UR5_S[:5].T, np.zeros(5)), ("S", "shape")),
        (lambda: sc.fk_space(UR5_M, UR5_S[None], np.zeros(6)), ("S", "shape")),
        (lambda: sc.fk_space(UR5_M, UR5_S, np.zeros(5)), ("theta", "shape")),
        (lambda: sc.fk_space(UR5_M, UR5_S, [0, 0, np.nan, 0, 0, 0]), ("theta", "non-finite")),
        (lambda: sc.fk_space(UR5_M * 1.01, UR5_S, np.zeros(6)), ("M", "not a rotation")),
        (lambda: sc.fk_space(UR5_M[:3], UR5_S, np.zeros(6)), ("M", "shape")),
        (lambda: sc.fk_body(UR5_M, UR5_S[:, :5], np.zeros(6)), ("B", "shape")),
        (lambda: sc.fk_body(UR5_M, UR5_S, np.full(6, np.inf)), ("theta", "non-finite")),
        (lambda: sc.jacobian_space(UR5_S, np.zeros(7)), ("theta", "shape")),
        (lambda: sc.jacobian_body(np.full((6, 6), np.nan), np.zeros(6)), ("B", "non-finite")),
        (lambda: sc.fk_jacobian_space(UR5_M, UR5_S, np.zeros((3, 2))), ("theta", "shape")),
        (lambda: sc.jacobian_tool(np.eye(3), UR5_S, np.zeros(6)), ("M", "shape")),
        (lambda: sc.ik_space(UR5_S, UR5_M, np.eye(4) * 3, np.zeros(6)), ("T_target", "not a rotation")),
        (lambda: sc.ik_body(UR5_S, UR5_M, np.eye(4), np.zeros(4)), ("theta", "shape")),
        (lambda: sc.manipulability(np.zeros((5, 6))), ("J", "shape")),
        (lambda: sc.manipulability(np.full((6, 6), np.nan)), ("J", "non-finite")),
        (lambda: sc.joint_torques(np.zeros((6, 6)), np.zeros(5)), ("F", "shape")),
        (lambda: sc.joint_torques(np.zeros((3, 6)), np.zeros(6)), ("J", "shape")),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, words):
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value)


@given(robots(max_joints=9), st.integers(0, 2**32 - 1))
@settings(max_examples=25)
def test_large_batches_of_any_chain_equal_one_configuration_at_a_time(robot, seed):
    """From _poe.TAPE_MIN configurations on, the product runs as a recorded tape: the same numbers as the 4 × 4
    products of small batches, for revolute, prismatic and helical joints, space and body forms."""
    from screwcore import _poe

    M, S, _ = robot
    rng = np.random.default_rng(seed)
    N = _poe.TAPE_MIN + int(rng.integers(0, 50))
    theta = rng.uniform(-math.pi, math.pi, (N, len(S)))
    B = body_screws(M, S)
    T, J = sc.fk_jacobian_space(M, S, theta)
    Ts, Js, Tb, Jb = (
        sc.fk_space(M, S, theta),
        sc.jacobian_space(S, theta),
        sc.fk_body(M, B, theta),
        sc.jacobian_body(B, theta),
    )
    np.testing.assert_array_equal(Ts, T)
    np.testing.assert_array_equal(Js, J)
    for k in rng.choice(N, 12, replace=False):
        np.testing.assert_allclose(T[k], poe(M, S, theta[k]), atol=1e-11)
        np.testing.assert_allclose(J[k], sc.jacobian_space(S, theta[k]), atol=1e-12)
        np.testing.assert_allclose(Tb[k], sc.fk_body(M, B, theta[k]), atol=1e-12)
        np.testing.assert_allclose(Jb[k], sc.jacobian_body(B, theta[k]), atol=1e-12)
    assert np.all(T[:, 3] == (0, 0, 0, 1))
