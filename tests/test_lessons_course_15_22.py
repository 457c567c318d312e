"""Lessons 15, 19, 20 and 22 (screw systems, grasping, the Stewart platform, interpolation): every exercise answer
and the Stewart lesson's claims about its singularity, checked by independent derivations — exact rational
elimination, sampling, virtual power, scipy's rotations and matrix exponential, quaternion products by hand."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from screwlab.lessons.course import l15_screw_systems as l15
from screwlab.lessons.course import l19_grasping as l19
from screwlab.lessons.course import l20_stewart_platform as l20
from screwlab.lessons.course import l22_interpolation as l22
from tests.lesson_util import draws as _draws
from tests.lesson_util import hat as _hat


def _rank(rows) -> int:
    """The rank of a matrix of small integers by exact Gaussian elimination over the rationals."""
    m = [[Fraction(int(round(x))) for x in row] for row in rows]
    rank, col = 0, 0
    while rank < len(m) and col < len(m[0]):
        pivot = next((i for i in range(rank, len(m)) if m[i][col] != 0), None)
        if pivot is None:
            col += 1
            continue
        m[rank], m[pivot] = m[pivot], m[rank]
        for i in range(len(m)):
            if i != rank and m[i][col] != 0:
                f = m[i][col] / m[rank][col]
                m[i] = [a - f * b for a, b in zip(m[i], m[rank])]
        rank, col = rank + 1, col + 1
    return rank


def _power(V, forces, points) -> float:
    """The power of forces at points on a body moving with the twist V: Σ f·(v + ω × p)."""
    return float(sum(f @ (V[3:] + np.cross(V[:3], p)) for f, p in zip(forces, points)))


# -- lesson 15: screw systems ----------------------------------------------------------------------------------


def test_span_dimension_by_exact_elimination():
    ex = l15.SpanDimension()
    for p in _draws(ex):
        r = _rank(p["S"])
        np.testing.assert_array_equal(ex.answer(p), [r, 6 - r])


def test_principal_pitches_are_the_extremes_of_the_pitch_over_the_family():
    ex = l15.PrincipalPitches()
    phi = np.linspace(0, math.pi, 200001)
    for p in _draws(ex):
        h = p["h1"] * np.cos(phi) ** 2 + p["h2"] * np.sin(phi) ** 2 - p["d"] * np.sin(phi) * np.cos(phi)
        np.testing.assert_allclose(ex.answer(p), [h.min(), h.max()], atol=1e-8)


def test_a_member_of_the_cylindroid():
    ex = l15.CylindroidMember()
    for p in _draws(ex):
        f = math.radians(p["phi"])
        want = [
            p["ha"] * math.cos(f) ** 2 + p["hb"] * math.sin(f) ** 2,
            (p["hb"] - p["ha"]) * math.sin(f) * math.cos(f),
        ]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-12)


# -- lesson 19: grasping ----------------------------------------------------------------------------------------


def test_finger_wrenches_deliver_the_power_of_the_finger_forces():
    """For any twist, the answer's power equals the fingers' forces times the velocities of their points."""
    ex = l19.FingerWrenches()
    rng = np.random.default_rng(19)
    for p in _draws(ex):
        forces = p["alpha"][:, None] * p["n"]
        for V in rng.normal(size=(5, 6)):
            assert ex.answer(p) @ V == pytest.approx(_power(V, forces, p["c"]), abs=1e-9)


def test_the_cone_edge_force_is_at_the_friction_limit():
    ex = l19.ConeEdge()
    rng = np.random.default_rng(20)
    for p in _draws(ex):
        F = ex.answer(p)
        f = F[3:]
        fn = f @ p["n"]
        assert fn == pytest.approx(p["fn"]) and np.linalg.norm(f - fn * p["n"]) == pytest.approx(p["mu"] * fn)
        V = rng.normal(size=6)
        assert F @ V == pytest.approx(_power(V, [f], [p["c"]]), abs=1e-9)


def test_the_grasp_balances_the_loads():
    ex = l19.BalanceLoad()
    rng = np.random.default_rng(21)
    for p in _draws(ex):
        weight, push = np.array([0.0, 0.0, -p["W"]]), p["fe"]
        for V in rng.normal(size=(4, 6)):  # the grasp's power cancels the loads' power on every motion
            total = ex.answer(p) @ V + _power(V, [weight, push], [p["pg"], p["pe"]])
            assert total == pytest.approx(0.0, abs=1e-9)


# -- lesson 20: the Stewart platform ----------------------------------------------------------------------------


def test_leg_length_with_scipy_rotations():
    ex = l20.LegLength()
    for p in _draws(ex):
        R = Rotation.from_euler("z", p["yaw"], degrees=True).as_matrix()
        assert ex.answer(p) == pytest.approx(np.linalg.norm(R @ p["p"] + p["t"] - p["b"]), abs=1e-12)
        assert float(ex.answer(p)).is_integer()  # the integer leg vectors promised to the student


def test_leg_wrench_is_a_unit_force_along_the_leg():
    ex = l20.LegWrench()
    rng = np.random.default_rng(22)
    for p in _draws(ex):
        F = ex.answer(p)
        u = (p["P"] - p["b"]) / np.linalg.norm(p["P"] - p["b"])
        np.testing.assert_allclose(F[3:], u, atol=1e-12)
        for lam in (0.0, 0.5, 1.0):  # a unit force anywhere on the leg's line
            V = rng.normal(size=6)
            assert F @ V == pytest.approx(_power(V, [u], [p["b"] + lam * (p["P"] - p["b"])]), abs=1e-9)


def test_leg_rate_by_differentiating_the_leg_length():
    ex = l20.LegRate()
    h = 1e-6
    for p in _draws(ex):

        def length(t, p=p):
            return np.linalg.norm((expm(_hat(p["V"]) * t) @ np.append(p["P"], 1.0))[:3] - p["b"])

        assert ex.answer(p) == pytest.approx((length(h) - length(-h)) / (2 * h), abs=1e-6)


def test_mobility_by_counting():
    ex = l20.Mobility()
    for p in _draws(ex):
        lam, k = (6, p["k"]) if p["spatial"] else (3, p["k"])
        f = sum((l20.LEG_TYPES if p["spatial"] else l20.PLANAR_LEGS)[p["leg"]])
        assert ex.answer(p) == lam * ((2 + 2 * k) - 1 - 3 * k) + k * f


def _line_matrix(T):
    """(b × u, u) columns from the design's points, written out here."""
    D = l20.DESIGN
    a = D.platform_points @ T[:3, :3].T + T[:3, 3]
    u = (a - D.base_points) / np.linalg.norm(a - D.base_points, axis=1, keepdims=True)
    return np.concatenate([np.cross(D.base_points, u), u], axis=1).T


def _pose(x=0.0, y=0.0, z=1.0, roll=0.0, pitch=0.0, yaw=0.0):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True).as_matrix()
    T[:3, 3] = (x, y, z)
    return T


def test_the_level_platform_is_singular_at_yaw_90_at_every_height_and_offset():
    rng = np.random.default_rng(23)
    for _ in range(30):
        x, y, z = rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(0.6, 1.6)
        for yaw in (90.0, -90.0):
            sv = np.linalg.svd(_line_matrix(_pose(x, y, z, yaw=yaw)), compute_uv=False)
            assert sv[-1] < 1e-12 * sv[0]
        assert np.linalg.svd(_line_matrix(_pose(x, y, z, yaw=60.0)), compute_uv=False)[-1] > 1e-3


def _free_twist(T) -> np.ndarray:
    """The twist V with Lᵀ V = 0 (the last right singular vector)."""
    return np.linalg.svd(_line_matrix(T).T)[2][-1]


def test_the_free_twist_is_vertical_through_the_centre_only_for_a_centred_platform():
    rb, rp_, beta = 1.0, 0.6, math.radians(40.0)
    for z in (0.7, 1.0, 1.4):
        for yaw, sign in ((90.0, -1.0), (-90.0, 1.0)):
            V = _free_twist(_pose(z=z, yaw=yaw))
            w, v = V[:3], V[3:]
            np.testing.assert_allclose(np.cross(w, [0, 0, 1.0]), 0.0, atol=1e-9)  # about the vertical
            np.testing.assert_allclose(np.cross(w, v)[:2] / (w @ w), 0.0, atol=1e-9)  # through the centre
            assert (w @ v) / (w @ w) == pytest.approx(sign * rb * rp_ * math.cos(beta) / z, rel=1e-9)
    V = _free_twist(_pose(x=0.2, yaw=90.0))
    w, v = V[:3], V[3:]
    tilt = math.degrees(math.acos(abs(w[2]) / np.linalg.norm(w)))
    assert tilt == pytest.approx(11.3, abs=0.1) and (w @ v) / (w @ w) == pytest.approx(-0.442, abs=5e-4)


def test_a_roll_of_10_degrees_removes_the_singularity():
    assert np.linalg.det(_line_matrix(_pose(yaw=90.0, roll=10.0))) == pytest.approx(-2.3e-3, abs=1e-4)


# -- lesson 22: interpolation -----------------------------------------------------------------------------------


def test_decoupled_interpolation_moves_the_origin_on_the_chord():
    ex = l22.DecoupledPoint()
    for p in _draws(ex):
        np.testing.assert_allclose(ex.answer(p), (1 - p["s"]) * p["p0"] + p["s"] * p["p1"], atol=1e-12)


def test_sclerp_turns_the_origin_about_the_screw_and_slides_it():
    ex = l22.SclerpPoint()
    for p in _draws(ex):
        s, q = p["s"], p["q"]
        R = Rotation.from_euler("z", s * p["angle"], degrees=True).as_matrix()
        np.testing.assert_allclose(ex.answer(p), q + R @ (0 - q) + s * p["d"] * np.array([0, 0, 1.0]), atol=1e-9)


def _qmul(a, b):
    w1, v1, w2, v2 = a[0], a[1:], b[0], b[1:]
    return np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])


def test_the_dual_quaternion_of_a_pose_by_hand():
    ex = l22.DualQuaternion()
    for p in _draws(ex):
        h = math.radians(p["angle"]) / 2
        r = np.array([math.cos(h), 0.0, 0.0, math.sin(h)])
        d = 0.5 * _qmul(np.concatenate([[0.0], p["p"]]), r)
        np.testing.assert_allclose(ex.answer(p), np.concatenate([r, d]), atol=1e-12)
