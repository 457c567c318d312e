"""Screw geometry: pitch and axis, twists from axes, point velocities, wrenches, reciprocity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.linalg import expm
from screw_strategies import transforms, twists, unit3, vec

import screwcore as sc
from screwcore import geometry

# ---------------------------------------------------------------- the worked examples


def test_hinge_about_z_through_2_0_0():
    S = sc.twist_from_screw(point=(2.0, 0, 0), direction=(0, 0, 1.0), pitch=0.0)
    np.testing.assert_array_equal(S, (0, 0, 1, 0, -2, 0))
    V = sc.twist_from_screw((2.0, 0, 0), (0, 0, 1.0), 0.0, magnitude=3.0)
    np.testing.assert_array_equal(V, (0, 0, 3, 0, -6, 0))
    v0 = sc.point_velocity(V, (0.0, 0, 0))
    np.testing.assert_array_equal(v0, (0, -6, 0))
    assert np.linalg.norm(v0) == 3.0 * 2.0  # |ω| times the distance to the axis
    axis = sc.screw_axis(V)
    np.testing.assert_array_equal(axis.point, (2, 0, 0))
    np.testing.assert_array_equal(axis.direction, (0, 0, 1))
    assert axis.pitch == 0.0 and axis.magnitude == 3.0
    assert sc.pitch(V) == 0.0


def test_force_10_0_0_at_0_1_0():
    F = sc.wrench_from_force((10.0, 0, 0), (0, 1.0, 0))
    np.testing.assert_array_equal(F, (0, 0, -10, 10, 0, 0))
    F2 = sc.wrench_from_force((10.0, 0, 0), (0, 1.0, 0), couple=(0, 0, 4.0))
    np.testing.assert_array_equal(F2, (0, 0, -6, 10, 0, 0))


def test_pure_translation_has_infinite_pitch():
    V = np.array([0, 0, 0, 0, 3.0, 4.0])
    assert sc.pitch(V) == math.inf and isinstance(sc.pitch(V), float)
    axis = sc.screw_axis(V)
    np.testing.assert_array_equal(axis.direction, (0, 0.6, 0.8))
    np.testing.assert_array_equal(axis.point, 0.0)
    assert axis.pitch == math.inf and axis.magnitude == 5.0
    np.testing.assert_array_equal(sc.twist_from_screw((1.0, 2, 3), (0, 3.0, 4), math.inf, 5.0), V)


def test_a_screw_with_pitch():
    # axis along x through (0, 1, 0), pitch 0.5 m/rad, 2 rad/s: ω = (2,0,0), v = -ω×q + hω = (1, 0, -2)
    V = sc.twist_from_screw((0, 1.0, 0), (1.0, 0, 0), 0.5, 2.0)
    np.testing.assert_allclose(V, (2, 0, 0, 1, 0, -2), atol=0)
    assert sc.pitch(V) == 0.5


# ---------------------------------------------------------------- screw_axis <-> twist_from_screw


@given(unit3(), vec(), st.one_of(st.just(0.0), st.floats(-3, 3), st.just(math.inf)), st.floats(0.01, 10))
def test_twist_from_screw_and_screw_axis_invert_each_other(s, q, h, mag):
    V = sc.twist_from_screw(q, 2.5 * s, h, mag)
    axis = sc.screw_axis(V)
    np.testing.assert_allclose(axis.direction, s, atol=1e-12)
    assert axis.magnitude == pytest.approx(mag, rel=1e-12)
    if math.isinf(h):
        assert axis.pitch == math.inf
        np.testing.assert_array_equal(axis.point, 0.0)
    else:
        assert axis.pitch == pytest.approx(h, abs=1e-12)
        closest = q - np.dot(q, s) * s  # the axis point nearest the origin
        np.testing.assert_allclose(axis.point, closest, atol=1e-12)
    np.testing.assert_allclose(
        sc.twist_from_screw(axis.point, axis.direction, axis.pitch, axis.magnitude), V, atol=1e-11
    )


@given(twists().filter(lambda V: np.linalg.norm(V) > 1e-3))
def test_every_twist_is_a_screw(V):
    axis = sc.screw_axis(V)
    np.testing.assert_allclose(sc.twist_from_screw(*axis), V, atol=1e-11)
    if np.isfinite(axis.pitch):
        # points on the axis move along it: v_q = h ω
        np.testing.assert_allclose(sc.point_velocity(V, axis.point), axis.pitch * V[:3], atol=1e-11)


# ---------------------------------------------------------------- point velocity and wrenches


@given(twists(), vec())
def test_point_velocity_is_the_derivative_of_the_motion(V, p):
    h = 1e-6
    P = np.append(p, 1.0)
    fd = ((expm(sc.hat(V) * h) @ P - expm(-sc.hat(V) * h) @ P) / (2 * h))[:3]
    np.testing.assert_allclose(sc.point_velocity(V, p), fd, atol=1e-7)
    np.testing.assert_allclose(sc.point_velocity(V, p), (sc.hat(V) @ P)[:3], atol=1e-12)


@given(twists(), vec(), vec(), vec())
def test_power_of_a_force_is_force_times_point_velocity(V, f, q, c):
    F = sc.wrench_from_force(f, q, couple=c)
    power = np.dot(f, sc.point_velocity(V, q)) + np.dot(c, V[:3])
    assert sc.reciprocal_product(V, F) == pytest.approx(power, abs=1e-10)


def test_force_couple_of_a_worked_example():
    # 10 N along x through (0, 1, 0) plus 4 N·m about z: F = (0, 0, -6, 10, 0, 0); seen from (0, 1, 0)
    # it is that force and that couple, from the origin the force and the whole moment
    f, c = sc.force_couple((0, 0, -6.0, 10, 0, 0), (0, 1.0, 0))
    np.testing.assert_array_equal(f, (10, 0, 0))
    np.testing.assert_array_equal(c, (0, 0, 4))
    f, c = sc.force_couple((0, 0, -6.0, 10, 0, 0), (0, 0, 0))
    np.testing.assert_array_equal(c, (0, 0, -6))


@given(twists(), vec())
def test_force_couple_rebuilds_the_wrench_and_is_a_pure_pitch_couple_on_the_axis(F, q):
    f, c = sc.force_couple(F, q)
    np.testing.assert_allclose(sc.wrench_from_force(f, q, c), F, atol=1e-10)
    if np.linalg.norm(F[3:]) > 1e-3:
        axis = geometry.wrench_axis(F)
        f, c = sc.force_couple(F, axis.point)
        np.testing.assert_allclose(c, axis.pitch * f, atol=1e-8 * (1 + np.abs(F).max() ** 2))


@given(transforms(), twists(), twists())
def test_reciprocal_product_is_frame_invariant(T, V, F):
    Va, Fa = sc.transform_twist(T, V), sc.transform_wrench(T, F)
    assert sc.reciprocal_product(Va, Fa) == pytest.approx(sc.reciprocal_product(V, F), abs=1e-10)
    np.testing.assert_allclose(Va, sc.adjoint(T) @ V, atol=1e-12)
    np.testing.assert_allclose(Fa, np.linalg.inv(sc.adjoint(T)).T @ F, atol=1e-10)


@given(transforms(), vec(), vec())
def test_transform_wrench_moves_the_force(T, f, q):
    # a force f at q, seen from frame b, is the force R f at T q in frame a
    R, p = T[:3, :3], T[:3, 3]
    Fa = sc.transform_wrench(T, sc.wrench_from_force(f, q))
    np.testing.assert_allclose(Fa, sc.wrench_from_force(R @ f, R @ q + p), atol=1e-11)


# ---------------------------------------------------------------- reciprocal screw systems


def test_reciprocal_basis_of_a_revolute_joint():
    S = np.array([[0, 0, 1.0, 0, 0, 0]])  # hinge about z through the origin
    basis = sc.reciprocal_basis(S)
    assert basis.shape == (5, 6)
    # forces through the axis and couples perpendicular to it do no work on the hinge
    for F in ([0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 0], sc.wrench_from_force((0, 1, 0), (0, 0, 5))):
        F = np.asarray(F, dtype=float)
        np.testing.assert_allclose(basis.T @ (basis @ F), F, atol=1e-12)  # F lies in the span
    # a couple about z does work on it
    assert np.linalg.norm(basis @ np.array([0, 0, 1.0, 0, 0, 0])) < 1e-12


@given(st.integers(1, 6), st.integers(0, 2**32 - 1))
def test_reciprocal_basis_properties(k, seed):
    S = np.random.default_rng(seed).normal(size=(k, 6))
    basis = sc.reciprocal_basis(S)
    assert basis.shape == (6 - k, 6)
    np.testing.assert_allclose(S @ basis.T, 0.0, atol=1e-10)
    np.testing.assert_allclose(basis @ basis.T, np.eye(6 - k), atol=1e-12)


def test_reciprocal_basis_of_dependent_screws_and_of_none():
    S = np.array([[0, 0, 1.0, 0, 0, 0], [0, 0, 2.0, 0, 0, 0]])
    assert sc.reciprocal_basis(S).shape == (5, 6)
    np.testing.assert_array_equal(sc.reciprocal_basis(np.zeros((0, 6))), np.eye(6))


# ---------------------------------------------------------------- batches


def test_screw_functions_broadcast(rng):
    V = rng.normal(size=(5, 6))
    V[2, :3] = 0.0  # a pure translation inside the batch
    h = sc.pitch(V)
    assert h.shape == (5,) and h[2] == math.inf and np.isfinite(np.delete(h, 2)).all()
    axis = sc.screw_axis(V)
    assert axis.point.shape == (5, 3) and axis.direction.shape == (5, 3)
    assert axis.pitch.shape == (5,) and axis.magnitude.shape == (5,)
    for i in range(5):
        one = sc.screw_axis(V[i])
        np.testing.assert_allclose(axis.point[i], one.point, atol=1e-15)
        assert axis.pitch[i] == one.pitch
    np.testing.assert_allclose(sc.twist_from_screw(*axis), V, atol=1e-12)
    pts = rng.normal(size=(7, 5, 3))
    assert sc.point_velocity(V, pts).shape == (7, 5, 3)
    assert sc.point_velocity(V[0], pts).shape == (7, 5, 3)
    assert sc.wrench_from_force(rng.normal(size=(4, 3)), np.zeros(3)).shape == (4, 6)
    assert sc.wrench_from_force(np.ones(3), rng.normal(size=(4, 3))).shape == (4, 6)
    assert sc.reciprocal_product(V, V[0]).shape == (5,)
    assert isinstance(sc.reciprocal_product(V[0], V[1]), float)
    T = sc.exp_se3(rng.normal(size=(3, 1, 6)))
    assert sc.transform_twist(T, V).shape == (3, 5, 6)
    assert sc.transform_wrench(T, V).shape == (3, 5, 6)
    tw = sc.twist_from_screw(rng.normal(size=(4, 3)), (0, 0, 1), np.array([0.0, 1.0, math.inf, -2.0]))
    assert tw.shape == (4, 6)
    np.testing.assert_array_equal(tw[2], (0, 0, 0, 0, 0, 1))


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (lambda: sc.pitch(np.zeros(6)), ("V", "zero twist")),
        (lambda: sc.screw_axis(np.zeros(6)), ("V", "zero twist")),
        (lambda: sc.screw_axis(np.array([[1.0, 0, 0, 0, 0, 0], [0] * 6])), ("V", "zero twist")),
        (lambda: sc.pitch([1, 2, 3]), ("V", "shape")),
        (lambda: sc.screw_axis([0, 0, np.nan, 0, 0, 1]), ("V", "non-finite")),
        (lambda: sc.twist_from_screw((0, 0, 0), (0, 0, 0), 0.0), ("direction", "non-zero")),
        (lambda: sc.twist_from_screw((0, 0), (0, 0, 1), 0.0), ("point", "shape")),
        (lambda: sc.twist_from_screw((0, 0, 0), (0, 0, 1), math.nan), ("pitch", "nan")),
        (lambda: sc.twist_from_screw((0, 0, 0), (0, 0, 1), 0.0, math.inf), ("magnitude", "non-finite")),
        (lambda: sc.point_velocity(np.zeros(6), np.zeros(2)), ("points", "shape")),
        (lambda: sc.point_velocity(np.zeros(5), np.zeros(3)), ("V", "shape")),
        (lambda: sc.wrench_from_force((1, 0), (0, 0, 0)), ("force", "shape")),
        (lambda: sc.wrench_from_force((1, 0, 0), (0, math.inf, 0)), ("point", "non-finite")),
        (lambda: sc.wrench_from_force((1, 0, 0), (0, 0, 0), couple=(1, 2)), ("couple", "shape")),
        (lambda: sc.reciprocal_product(np.zeros(6), np.zeros(3)), ("F", "shape")),
        (lambda: sc.transform_twist(np.eye(4) * 2, np.zeros(6)), ("T_ab", "not a rotation")),
        (lambda: sc.transform_twist(np.eye(4), np.zeros(4)), ("V_b", "shape")),
        (lambda: sc.transform_wrench(np.eye(3), np.zeros(6)), ("T_ab", "shape")),
        (lambda: sc.transform_wrench(np.eye(4), [np.nan] * 6), ("F_b", "non-finite")),
        (lambda: sc.reciprocal_basis(np.zeros((2, 5))), ("screws", "shape")),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, words):
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value)
