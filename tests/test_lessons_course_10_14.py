"""Lessons 10, 12–14 (singularities, wrenches, power and reciprocity, statics): answers checked against independent
derivations — hand formulas, finite differences of forward kinematics, virtual work — not screwcore's own."""

from __future__ import annotations

import math

import numpy as np
import pytest

import screwcore as sc
from screwcore.robots import singularity_report
from screwlab.lessons.course import l10_singularities as l10
from screwlab.lessons.course import l12_wrenches as l12
from screwlab.lessons.course import l13_power_reciprocity as l13
from screwlab.lessons.course import l14_statics as l14

SEEDS = range(10)
UR5 = sc.load_robot("ur5")


def _draws(ex):
    for seed in SEEDS:
        yield ex.params(np.random.default_rng(seed))


def _planar_points(L, theta):
    """Joint positions and tool position of the planar 3R by plane trigonometry."""
    a = np.cumsum(theta)
    q1 = np.zeros(2)
    q2 = q1 + L[0] * np.array([math.cos(a[0]), math.sin(a[0])])
    q3 = q2 + L[1] * np.array([math.cos(a[1]), math.sin(a[1])])
    p = q3 + L[2] * np.array([math.cos(a[2]), math.sin(a[2])])
    return np.stack([q1, q2, q3]), p


def _planar_fk(L):
    """θ ↦ a pose whose position is the planar 3R's tool position (plane trigonometry, not screwcore)."""

    def fk(theta):
        T = np.eye(4)
        T[:2, 3] = _planar_points(L, theta)[1]
        return T

    return fk


def _fd_position(fk, theta, i, eps=1e-6):
    d = np.zeros(len(theta))
    d[i] = eps
    return (fk(theta + d)[:3, 3] - fk(theta - d)[:3, 3]) / (2 * eps)


# -- lesson 10 -----------------------------------------------------------------------------------


def test_the_ur5_poses_are_singular_where_the_lesson_says():
    for name, (robot, pose) in l10.POSES.items():
        if robot != "UR5":
            continue
        rep = singularity_report(UR5, np.radians(pose))
        assert rep.singular == ("singularity" in name), (name, rep.message)
    wrist = singularity_report(UR5, np.radians(l10.POSES["UR5: wrist singularity (θ5 = 0)"][1]))
    assert set(wrist.dependent) >= {1, 2, 3, 5}
    elbow = singularity_report(UR5, np.radians(l10.POSES["UR5: elbow singularity (θ3 = 0)"][1]))
    assert set(elbow.dependent) >= {1, 2, 3}


def test_the_shoulder_pose_puts_the_wrist_point_in_the_plane_of_axis_1():
    theta = np.radians(l10.POSES["UR5: shoulder singularity"][1])
    J = UR5.jacobian(theta)
    axes = sc.screw_axis(J.T)
    # the wrist point: where axes 5 and 6 meet (closest points of the two lines)
    d5, d6, q5, q6 = axes.direction[4], axes.direction[5], axes.point[4], axes.point[5]
    A = np.stack([d5, -d6], axis=1)
    s, t = np.linalg.lstsq(A, q6 - q5, rcond=None)[0]
    w5, w6 = q5 + s * d5, q6 + t * d6
    np.testing.assert_allclose(w5, w6, atol=1e-12)
    assert abs(w5[0]) < 1e-12  # θ1 = 0: the plane through the z axis spanned by z and y is x = 0
    # a force along y through the wrist point is reciprocal to all six joint screws
    F = sc.wrench_from_force([0.0, 1.0, 0.0], w5)
    np.testing.assert_allclose(J.T @ F, 0.0, atol=1e-12)
    # and a degree away it is not singular any more
    theta[1] += math.radians(1.0)
    assert not singularity_report(UR5, theta).singular


def test_self_motion_rates_leave_the_tool_still():
    ex = l10.SelfMotion()
    for p in _draws(ex):
        r = ex.answer(p)
        assert r[0] == 1.0
        eps = 1e-5
        fk = _planar_fk(p["L"])
        Tp, Tm = fk(p["theta"] + eps * r), fk(p["theta"] - eps * r)
        np.testing.assert_allclose((Tp - Tm) / (2 * eps), 0.0, atol=1e-6)  # the tool origin stands still
        assert abs(r.sum()) < 1e-9  # and its angle θ1 + θ2 + θ3 does not change
        # hand formula: joints at s = 0, L1, L1 ± L2 on the line
        L1, L2 = p["L"][:2]
        want = (1, -1 - L1 / L2, L1 / L2) if abs(p["theta"][1]) < 1e-9 else (1, (L1 - L2) / L2, -L1 / L2)
        np.testing.assert_allclose(r, want, atol=1e-9)


def test_the_ellipse_area_is_the_cauchy_binet_sum_and_the_lessons_example():
    ex = l10.EllipseArea()
    example = {"L": np.ones(3), "theta": np.array([0.0, math.pi / 2, 0.0])}
    assert ex.answer(example) == pytest.approx(math.sqrt(5))
    for p in _draws(ex):
        q, tool = _planar_points(p["L"], p["theta"])
        r = tool - q
        minors = [r[i, 0] * r[j, 1] - r[i, 1] * r[j, 0] for i, j in ((0, 1), (0, 2), (1, 2))]
        assert ex.answer(p) == pytest.approx(math.sqrt(sum(x * x for x in minors)), abs=1e-9)


def test_opposite_rates_on_parallel_wrist_axes_translate_the_tool():
    ex = l10.WristTranslation()
    for p in _draws(ex):
        V = ex.answer(p)
        i, j = p["pair"]
        rates = np.zeros(6)
        rates[[i, j]] = p["rate"], -p["rate"]
        # finite difference of the tool pose along the rates: the tool's velocity and no rotation
        eps = 1e-6
        Tp, Tm = UR5.fk(p["theta"] + eps * rates), UR5.fk(p["theta"] - eps * rates)
        dT = (Tp - Tm) / (2 * eps)
        T = UR5.fk(p["theta"])
        np.testing.assert_allclose(dT[:3, :3], 0.0, atol=1e-6)
        np.testing.assert_allclose(V[:3], 0.0, atol=1e-12)
        np.testing.assert_allclose(V[3:] + np.cross(V[:3], T[:3, 3]), dT[:3, 3], atol=1e-6)
        assert np.linalg.norm(V[3:]) > 0.05


# -- lesson 12 -----------------------------------------------------------------------------------


def test_the_issue_example_force_has_moment_minus_ten_about_z():
    ex = l12.ForceWrench()
    p = {"f": np.array([10.0, 0.0, 0.0]), "q": np.array([0.0, 1.0, 0.0])}
    np.testing.assert_allclose(ex.answer(p), [0, 0, -10, 10, 0, 0], atol=1e-12)
    assert ex.check("(0, 0, -10, 10, 0, 0)", p).correct
    assert not ex.check("(0, 0, 10, 10, 0, 0)", p).correct


def test_force_wrench_moment_is_the_same_for_every_point_of_the_line():
    ex = l12.ForceWrench()
    for p in _draws(ex):
        F = ex.answer(p)
        f, q = p["f"], p["q"]
        for s in (-2.0, 0.5, 3.0):
            qq = q + s * f
            m = np.array([qq[1] * f[2] - qq[2] * f[1], qq[2] * f[0] - qq[0] * f[2], qq[0] * f[1] - qq[1] * f[0]])
            np.testing.assert_allclose(F, np.concatenate([m, f]), atol=1e-12)


def test_pitch_and_central_axis_by_hand():
    for p in _draws(l12.WrenchPitch()):
        m, f = p["F"][:3], p["F"][3:]
        assert l12.WrenchPitch().answer(p) == pytest.approx(float(m @ f) / float(f @ f))
    for p in _draws(l12.CentralAxis()):
        m, f = p["F"][:3], p["F"][3:]
        r0 = l12.CentralAxis().answer(p)
        assert abs(r0 @ f) < 1e-12  # the point nearest the origin is perpendicular to the axis
        moment = m - np.cross(r0, f)
        np.testing.assert_allclose(np.cross(moment, f), 0.0, atol=1e-12)  # parallel to f on the axis
        # and smallest there: moving off the axis perpendicular to f only adds moment
        off = np.cross(f, [1.0, 2.0, 3.0])
        assert np.linalg.norm(m - np.cross(r0 + 0.3 * off, f)) > np.linalg.norm(moment)


# -- lesson 13 -----------------------------------------------------------------------------------


def test_power_is_the_force_times_the_velocity_of_its_point():
    ex = l13.PowerOfAForce()
    for p in _draws(ex):
        # rotation about the axis through q along d at the rate: the point's velocity ω × (x − q)
        v_point = p["rate"] * np.cross(p["d"], p["p"] - p["q"])
        assert ex.answer(p) == pytest.approx(float(p["f"] @ v_point), abs=1e-12)


def test_reciprocal_pitch_and_constraint_moment():
    ex = l13.ReciprocalPitch()
    for p in _draws(ex):
        h = ex.answer(p)
        d = p["d"]
        assert h == pytest.approx(-float(d @ p["m"]) / float(d @ p["f"]))
        V = sc.twist_from_screw(np.zeros(3), d, h)
        assert abs(sc.reciprocal_product(V, np.concatenate([p["m"], p["f"]]))) < 1e-12
    ex = l13.ConstraintWrench()
    for p in _draws(ex):
        a, b = p["q"][:2]
        f = p["f"]
        assert ex.answer(p) == pytest.approx(a * f[1] - b * f[0])


def test_joint_constraint_systems_have_the_expected_sizes():
    sizes = {kind: len(sc.reciprocal_wrenches(l13._joint_twists(kind))) for kind in l13.JOINTS}
    assert list(sizes.values()) == [5, 5, 5, 4]
    hinge = l13._joint_twists("revolute (pitch 0)")
    # a force meeting the hinge axis, one parallel to it, and a perpendicular couple are all carried
    for F in (
        sc.wrench_from_force([0.0, 3.0, 1.0], l13.JOINT_POINT + [0.0, 0.0, 2.0]),
        sc.wrench_from_force([0.0, 0.0, 1.0], [4.0, -1.0, 0.0]),
        np.array([1.0, -2.0, 0.0, 0.0, 0.0, 0.0]),
    ):
        assert abs(sc.reciprocal_product(hinge[0], F)) < 1e-12


# -- lesson 14 -----------------------------------------------------------------------------------


def test_tip_force_torques_by_virtual_work():
    ex = l14.TipForceTorques()
    example = {"L": np.ones(3), "theta": np.array([0.0, math.pi / 2, 0.0]), "f": np.array([1.0, 0.0, 0.0])}
    np.testing.assert_allclose(ex.answer(example), [-2, -2, -1], atol=1e-12)
    example["f"] = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(ex.answer(example), [1, 0, 0], atol=1e-12)
    for p in _draws(ex):
        fk = _planar_fk(p["L"])
        want = [p["f"] @ _fd_position(fk, p["theta"], i) for i in range(3)]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-6)


def test_payload_torques_are_the_gradient_of_the_payload_height():
    ex = l14.PayloadTorques()
    for p in _draws(ex):
        weight = p["mass"] * l14.G
        want = [weight * _fd_position(UR5.fk, p["theta"], i)[2] for i in (1, 2, 3)]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-6)


def test_the_wrench_from_torques_gives_back_the_torques():
    ex = l14.WrenchFromTorques()
    for p in _draws(ex):
        c_z, f_x, f_y = ex.answer(p)
        fk = _planar_fk(p["L"])
        f = np.array([f_x, f_y, 0.0])
        # virtual work: τ_i = f · ∂p/∂θ_i + c_z ∂φ/∂θ_i with φ = θ1 + θ2 + θ3 the tool's angle
        tau = [f @ _fd_position(fk, p["theta"], i) + c_z for i in range(3)]
        np.testing.assert_allclose(tau, p["tau"], atol=1e-6)
