"""Lessons 1–4: the answers, checked against independent derivations (not screwcore's own formulas)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import screwcore as sc
from screwlab.lessons.course import l01_chasles as l1
from screwlab.lessons.course import l02_twists as l2
from screwlab.lessons.course import l03_pitch as l3
from screwlab.lessons.course import l04_velocity_field as l4
from screwlab.lessons.latexfmt import typed

SEEDS = range(10)


def _draws(ex):
    for seed in SEEDS:
        yield ex.params(np.random.default_rng(seed))


def test_the_hinge_example_of_the_issue():
    """Hinge about z through (2, 0, 0) at 3 rad/s: the body point at the origin moves at (0, -6, 0) m/s."""
    p = {"s": np.array([0.0, 0.0, 1.0]), "q": np.array([2.0, 0.0, 0.0]), "rate": 3.0}
    np.testing.assert_allclose(l2.HingeTwist().answer(p), [0, 0, 3, 0, -6, 0], atol=1e-12)
    assert l2.HingeTwist().check("(0, 0, 3, 0, -6, 0)", p).correct


def _numeric_velocity(T_of_t, point, dt=1e-6):
    p = np.append(point, 1.0)
    return ((T_of_t(dt) @ p - T_of_t(-dt) @ p) / (2 * dt))[:3]


def test_hinge_and_screw_twists_match_finite_differences():
    """Rotate about the axis (Rodrigues about q) and slide: the origin's velocity is v."""
    for ex in (l2.HingeTwist(), l2.ScrewTwist()):
        for p in _draws(ex):
            s, q, rate, h = p["s"], p["q"], p["rate"], p.get("h", 0.0)

            def T(t, s=s, q=q, rate=rate, h=h):
                R = sc.exp_so3(s * rate * t)
                M = np.eye(4)
                M[:3, :3], M[:3, 3] = R, q - R @ q + s * h * rate * t
                return M

            V = ex.answer(p)
            np.testing.assert_allclose(V[:3], s * rate, atol=1e-12)
            np.testing.assert_allclose(V[3:], _numeric_velocity(T, np.zeros(3)), atol=1e-6)


def test_axis_point_is_on_the_axis_and_closest_to_the_origin():
    ex = l2.AxisPoint()
    for p in _draws(ex):
        q, V = ex.answer(p), p["V"]
        w = V[:3]
        vq = V[3:] + np.cross(w, q)  # velocity of the body point at q
        np.testing.assert_allclose(np.cross(vq, w), 0.0, atol=1e-9)  # only slides along the axis
        assert abs(q @ w) < 1e-9


def test_chasles_pitch_is_the_slide_per_radian():
    ex = l1.PitchOfAMotion()
    for p in _draws(ex):
        assert ex.answer(p) == pytest.approx(p["slide"] / (p["deg"] * math.pi / 180), abs=1e-12)
        assert ex.check(f"{p['slide']}/({p['deg']} deg)", p).correct  # as a student may type it


def test_chasles_point_turns_about_the_axis_and_slides():
    """Rotate a − q about the axis with scipy's rotation vectors (not screwcore), add q and the slide."""
    from scipy.spatial.transform import Rotation

    ex = l1.WhereAPointGoes()
    for p in _draws(ex):
        R = Rotation.from_rotvec(p["s"] * p["angle"]).as_matrix()
        want = p["q"] + R @ (p["a"] - p["q"]) + p["slide"] * p["s"]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-12)
        # the slide is the same for every body point: the along-axis component of its displacement
        assert (ex.answer(p) - p["a"]) @ p["s"] == pytest.approx(p["slide"], abs=1e-12)


def test_chasles_translation_axis_is_the_unit_displacement():
    ex = l1.TranslationAxis()
    for p in _draws(ex):
        d = p["p"]
        np.testing.assert_allclose(ex.answer(p), d / math.sqrt(d @ d), atol=1e-12)
        assert ex.check(typed(d), p).kind == "not-unit"


def test_chasles_scene_screw_carries_T0_to_T1():
    lesson_cls = l1.Chasles
    T0 = lesson_cls.T0
    T1 = sc.exp_se3(np.array([0.3, -0.2, 0.9, 1.0, 0.5, -0.7]))
    S_theta = sc.log_se3(sc.inv_se3(T0) @ T1)
    np.testing.assert_allclose(T0 @ sc.exp_se3(S_theta), T1, atol=1e-9)


def test_pitch_answers():
    ex = l3.PitchOfTwist()
    seen_inf = False
    for seed in range(40):
        p = ex.params(np.random.default_rng(seed))
        w, v = p["V"][:3], p["V"][3:]
        h = ex.answer(p)
        if not np.any(w):
            assert math.isinf(h)
            seen_inf = True
            assert ex.check("inf", p).correct and ex.check("-inf", p).correct  # ∞ has no sign
        else:
            assert h == pytest.approx(float(w @ v) / float(w @ w))
    assert seen_inf, "the pitch exercise should sometimes be a translation"
    adv = l3.AdvancePerTurn()
    for p in _draws(adv):
        # move one full turn with the se(3) exponential and measure the slide of an axis point
        V = p["V"]
        w = V[:3]
        q = np.cross(w, V[3:]) / (w @ w)
        T = sc.exp_se3(V * (2 * math.pi / np.linalg.norm(w)))
        d = (T[:3, :3] @ q + T[:3, 3] - q) @ (w / np.linalg.norm(w))
        assert adv.answer(p) == pytest.approx(d, abs=1e-9)


def test_split_along_the_axis():
    ex = l3.AlongAxisPart()
    for p in _draws(ex):
        par = ex.answer(p)
        np.testing.assert_allclose(np.cross(par, p["w"]), 0.0, atol=1e-12)
        assert (p["v"] - par) @ p["w"] == pytest.approx(0.0, abs=1e-12)


def test_velocity_field_answers():
    pv = l4.PointVelocity()
    for p in _draws(pv):
        V = p["V"]
        got = _numeric_velocity(lambda t, V=V: sc.exp_se3(V * t), p["p"])
        np.testing.assert_allclose(pv.answer(p), got, atol=1e-6)
    sp = l4.SpeedAtDistance()
    for p in _draws(sp):
        assert sp.answer(p) == pytest.approx(abs(p["rate"]) * math.hypot(p["h"], p["r"]))
    og = l4.OriginFromPoint()
    for p in _draws(og):
        v = og.answer(p)
        np.testing.assert_allclose(v + np.cross(p["w"], p["p"]), p["vP"], atol=1e-12)


def test_velocity_field_is_helicoidal():
    """Rotating a sample point about the axis rotates its velocity the same way (the lesson's claim)."""
    V = sc.twist_from_screw([1.0, -0.5, 0.0], [0.0, 0.6, 0.8], 0.3, 1.7)
    ax = sc.screw_axis(V)
    R = sc.exp_so3(ax.direction * 0.9)
    p = np.array([0.4, 2.0, -1.0])
    p_rot = ax.point + R @ (p - ax.point)
    np.testing.assert_allclose(sc.point_velocity(V, p_rot), R @ sc.point_velocity(V, p), atol=1e-12)


def test_the_rate_slider_of_lesson_4_is_a_signed_theta_dot(server):
    lesson = l4.VelocityField(server.scene, server.gui, root="/test/l4-rate")
    try:
        assert "θ̇" in lesson.rate.label and "|ω|" not in lesson.rate.label and lesson.rate.min < 0 < lesson.rate.max
    finally:
        lesson.close()
