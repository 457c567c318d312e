"""Lessons 5, 6, 7 and 9 (exponential and logarithm, POE, adjoint, Jacobian): answers checked against independent
derivations (scipy rotations and matrix exponentials, planar trigonometry, finite differences), not screwcore's
formulas."""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from screwlab.lessons.course import l05_exponential as l5
from screwlab.lessons.course import l06_poe as l6
from screwlab.lessons.course import l07_adjoint as l7
from screwlab.lessons.course import l09_jacobian as l9
from tests.lesson_util import draws as _draws
from tests.lesson_util import hat as _twist_matrix


def _rot(w, theta):
    return Rotation.from_rotvec(np.asarray(w, float) * theta).as_matrix()


def _planar(L, theta):
    """Joint points and tool point of a planar 3R (links along the accumulated angles)."""
    phi = np.cumsum(theta)
    steps = np.stack([L * np.cos(phi), L * np.sin(phi), np.zeros(3)], axis=-1)
    pts = np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    return pts[:3], pts[3]


def test_exponential_answers():
    for p in _draws(l5.RodriguesRotation()):
        np.testing.assert_allclose(l5.RodriguesRotation().answer(p), _rot(p["w"], p["theta"]), atol=1e-12)
    ex = l5.ScrewDisplacement()
    for p in _draws(ex):
        R = _rot(p["s"], p["theta"])
        want = p["q"] - R @ p["q"] + p["h"] * p["theta"] * p["s"]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-12)
        T = expm(_twist_matrix(ex.twist(p)) * p["theta"])
        np.testing.assert_allclose(T[:3, 3], want, atol=1e-9)
    for p in _draws(l5.FirstOrder()):
        w, v = p["V"][:3], p["V"][3:]
        want = p["p"] + p["eps"] * (v + np.cross(w, p["p"]))
        np.testing.assert_allclose(l5.FirstOrder().answer(p), want, atol=1e-12)


def test_the_worked_example_of_lesson_5():
    S = np.array([0, 0, 1, 0, -1, 0.5])
    np.testing.assert_allclose(expm(_twist_matrix(S) * math.pi / 2)[:3, 3], [1, -1, math.pi / 4], atol=1e-12)


def test_poe_answers():
    for p in _draws(l6.PlanarTool()):
        np.testing.assert_allclose(l6.PlanarTool().answer(p), _planar(p["L"], p["theta"])[1], atol=1e-12)
    ex = l6.ScrewFromDH()
    for p in _draws(ex):
        # at q = 0 the arm is bent by the offsets; joint j sits at the end of link j - 1
        o = _planar(p["L"], p["offset"])[0][p["joint"] - 1]
        np.testing.assert_allclose(ex.answer(p), [0, 0, 1, o[1], -o[0], 0], atol=1e-12)
    ex = l6.UR5OneJoint()
    ur5 = {  # Modern Robotics Example 4.5: axis direction and a point on it, by hand
        1: ([0, 0, 1], [0, 0, 0]),
        2: ([0, 1, 0], [0, 0, 0.089]),
        3: ([0, 1, 0], [0.425, 0, 0.089]),
        4: ([0, 1, 0], [0.817, 0, 0.089]),
        5: ([0, 0, -1], [0.817, 0.109, 0]),
        6: ([0, 1, 0], [0.817, 0, -0.006]),
    }
    tool = np.array([0.817, 0.191, -0.006])
    for seed in range(30):
        p = ex.params(np.random.default_rng(seed))
        w, q = (np.array(x, float) for x in ur5[p["joint"]])
        np.testing.assert_allclose(ex.answer(p), q + _rot(w, p["angle"]) @ (tool - q), atol=1e-12)


def test_the_planar_example_of_lesson_6():
    _, tool = _planar(np.ones(3), [math.pi / 2, -math.pi / 2, 0])
    np.testing.assert_allclose(tool, [2, 1, 0], atol=1e-12)
    np.testing.assert_allclose(l6.PlanarTool().answer({"L": np.ones(3), "theta": [math.pi / 2, -math.pi / 2, 0]}), tool)


def test_adjoint_answers():
    ex = l7.ChangeFrame()
    x_b = np.array([0.3, -1.2, 0.7])  # a body point, in {b} coordinates
    for p in _draws(ex):
        T, V_b = p["T"], p["V"]
        R, t = T[:3, :3], T[:3, 3]
        V_s = ex.answer(p)
        # the same point has the same velocity, written in either frame's axes
        v_b = V_b[3:] + np.cross(V_b[:3], x_b)
        x_s = R @ x_b + t
        np.testing.assert_allclose(V_s[3:] + np.cross(V_s[:3], x_s), R @ v_b, atol=1e-12)
        np.testing.assert_allclose(V_s[:3], R @ V_b[:3], atol=1e-12)
    ex = l7.BodyScrew()
    for p in _draws(ex):
        M, B, S = p["M"], ex.answer(p), ex.S(p)
        lhs = M @ expm(_twist_matrix(B) * 0.7) @ np.linalg.inv(M)
        np.testing.assert_allclose(lhs, expm(_twist_matrix(S) * 0.7), atol=1e-9)
    ex = l7.InvariantPitch()
    for p in _draws(ex):
        w, v = p["V"][:3], p["V"][3:]
        assert abs(ex.answer(p) - w @ v / (w @ w)) < 1e-12


def _planar_T(L, theta):
    _, tool = _planar(L, theta)
    T = np.eye(4)
    T[:3, :3] = _rot([0, 0, 1], float(np.sum(theta)))
    T[:3, 3] = tool
    return T


def _vee(X):
    return np.array([X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3]])


def test_jacobian_answers_match_finite_differences():
    dt = 1e-6
    for p in _draws(l9.TwistFromRates()):
        L, th, rates = p["L"], p["theta"], p["rates"]
        dT = (_planar_T(L, th + dt * rates) - _planar_T(L, th - dt * rates)) / (2 * dt)
        V_s = _vee(dT @ np.linalg.inv(_planar_T(L, th)))
        np.testing.assert_allclose(l9.TwistFromRates().answer(p), V_s, atol=1e-6)
        tool_rate = (_planar(L, th + dt * rates)[1] - _planar(L, th - dt * rates)[1]) / (2 * dt)
        np.testing.assert_allclose(l9.ToolVelocity().answer(p), tool_rate, atol=1e-6)
    ex = l9.JacobianColumn()
    for p in _draws(ex):
        q = _planar(p["L"], p["theta"])[0][p["joint"] - 1]  # the joint's current position
        np.testing.assert_allclose(ex.answer(p), [0, 0, 1, q[1], -q[0], 0], atol=1e-12)


def test_the_worked_example_of_lesson_8():
    p = {"L": np.ones(3), "theta": np.array([0, math.pi / 2, 0]), "rates": np.array([0.0, 0.0, 1.0])}
    np.testing.assert_allclose(l9.TwistFromRates().answer(p), [0, 0, 1, 1, -1, 0], atol=1e-12)
    np.testing.assert_allclose(l9.ToolVelocity().answer(p), [-1, 0, 0], atol=1e-12)


def test_the_logarithm_exercises_moved_from_lesson_1_reproduce_the_generating_screw():
    """θ, d and q are the numbers the pose was made from; Sθ exponentiates back (scipy's expm, not screwcore)."""
    from scipy.linalg import expm

    for p in _draws(l5.AngleAndSlide()):
        np.testing.assert_allclose(l5.AngleAndSlide().answer(p), [p["angle"], p["slide"]], atol=1e-9)
        np.testing.assert_allclose(l5.ChaslesAxisPoint().answer(p), p["q"], atol=1e-9)
    ex = l5.ExponentialCoordinates()
    for p in _draws(ex):
        St = ex.answer(p)
        np.testing.assert_allclose(
            expm(_twist_matrix(St)), l5.screw_pose(p["s"], p["q"], p["angle"], p["slide"]), atol=1e-9
        )
        assert 0 < np.linalg.norm(St[:3]) <= math.pi + 1e-12
