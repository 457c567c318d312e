"""exp_se3_series (partial sums of the exponential series) and dh_frames (the DH frames along a chain)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from screw_strategies import vec

import screwcore as sc
from screwcore.robots.dh import DHTable, dh_fk, dh_frames


@settings(max_examples=60, deadline=None)
@given(vec(6, 2.0))
def test_series_converges_to_the_exponential(V):
    np.testing.assert_allclose(sc.exp_se3_series(V, 40), expm(sc.hat(V)), atol=1e-9)


@given(vec(6))
def test_first_terms(V):
    np.testing.assert_array_equal(sc.exp_se3_series(V, 0), np.eye(4))
    np.testing.assert_allclose(sc.exp_se3_series(V, 1), np.eye(4) + sc.hat(V), atol=1e-15)
    X = sc.hat(V)
    np.testing.assert_allclose(sc.exp_se3_series(V, 2), np.eye(4) + X + X @ X / 2, atol=1e-12)


def test_first_order_error_is_second_order():
    V = np.array([0.3, -0.5, 0.8, 1.0, 2.0, -1.0])
    X = sc.hat(V)
    for eps in (1e-2, 1e-3):
        err = sc.exp_se3_series(eps * V, 1) - sc.exp_se3(eps * V)
        np.testing.assert_allclose(err / eps**2, -X @ X / 2, atol=5 * eps)


def test_series_broadcasts_and_checks_terms():
    V = np.arange(12.0).reshape(2, 6) / 10
    out = sc.exp_se3_series(V, 3)
    assert out.shape == (2, 4, 4)
    np.testing.assert_allclose(out[1], sc.exp_se3_series(V[1], 3))
    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="terms"):
            sc.exp_se3_series(V, bad)


def planar_2r(l1=2.0, l2=1.5):
    return DHTable(
        "standard", np.array([l1, l2]), np.zeros(2), np.zeros(2), np.zeros(2), ["revolute"] * 2, np.eye(4), np.eye(4)
    )


@given(st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi))
def test_dh_frames_of_a_planar_2r_by_hand(a, b):
    F = dh_frames(planar_2r(), [a, b])
    assert F.shape == (3, 4, 4)
    np.testing.assert_allclose(F[0], np.eye(4), atol=1e-15)
    np.testing.assert_allclose(F[1, :3, 3], [2 * math.cos(a), 2 * math.sin(a), 0], atol=1e-12)
    elbow = np.array([2 * math.cos(a), 2 * math.sin(a), 0])
    np.testing.assert_allclose(F[2, :3, 3], elbow + 1.5 * np.array([math.cos(a + b), math.sin(a + b), 0]), atol=1e-12)
    np.testing.assert_allclose(F[2, :3, :3], sc.exp_so3([0, 0, a + b]), atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(vec(6, 3.0))
def test_ur5_dh_table_matches_its_poe_model(q):
    """Universal Robots' standard DH table for the UR5 with Modern Robotics' dimensions (Example 4.5),
    seen from a base turned by π about z, is the shipped POE model; dh_frames ends at dh_fk."""
    table = DHTable(
        "standard",
        np.array([0, -0.425, -0.392, 0, 0, 0]),
        np.array([math.pi / 2, 0, 0, math.pi / 2, -math.pi / 2, 0]),
        np.array([0.089, 0, 0, 0.109, 0.095, 0.082]),
        np.zeros(6),
        ["revolute"] * 6,
        np.diag([-1.0, -1.0, 1.0, 1.0]),
        np.eye(4),
    )
    F = dh_frames(table, q)
    np.testing.assert_allclose(F[-1] @ table.tool, dh_fk(table, q), atol=1e-12)
    np.testing.assert_allclose(F[-1], sc.load_robot("ur5").fk(q), atol=1e-9)
    batch = dh_frames(table, np.stack([q, -q]))
    np.testing.assert_allclose(batch[0], F, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(vec(6, 3.0), st.floats(0.2, 5.0))
def test_scaled_robot_is_the_same_arm_k_times_larger(q, k):
    ur5 = sc.load_robot("ur5")
    big = ur5.scaled(k)
    T, Tk = ur5.fk(q), big.fk(q)
    np.testing.assert_allclose(Tk[:3, :3], T[:3, :3], atol=1e-9)
    np.testing.assert_allclose(Tk[:3, 3], k * T[:3, 3], atol=1e-9)
    np.testing.assert_allclose(big.joint_frames_at(q)[..., :3, 3], k * ur5.joint_frames_at(q)[..., :3, 3], atol=1e-9)


def test_scaled_prismatic_joint_slides_k_times_further():
    S = [[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0]]  # a hinge at the origin, then a slide along x
    M = np.eye(4)
    M[0, 3] = 1.0
    frames = np.tile(np.eye(4), (3, 1, 1))
    frames[2] = M
    arm = sc.Robot("RP", S, M, ["r", "p"], ["revolute", "prismatic"], [[-3, 3], [0, 0.5]], frames)
    big = arm.scaled(2.0)
    np.testing.assert_allclose(big.limits[1], [0, 1.0])
    T = big.fk([math.pi / 2, 0.6])  # the slide of 0.6 is 0.3 on the original
    np.testing.assert_allclose(T[:3, 3], [0, 2 * (1 + 0.3), 0], atol=1e-12)
    for bad in (0, -1.0, math.inf, "2"):
        with pytest.raises(ValueError, match="factor"):
            arm.scaled(bad)
