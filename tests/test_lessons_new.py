"""The four new lessons of issue 17 (lines and the bracket, inverse kinematics, Newton–Euler step by step,
closed chains): every exercise answer and every claim of the text checked by an independent derivation —
closest points of lines, scipy's matrix exponential, finite differences, plane geometry, Euler–Lagrange."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from screwlab.lessons.course import l08_lines_brackets as l8
from tests.lesson_util import adjoint as _adjoint
from tests.lesson_util import draws as _draws
from tests.lesson_util import hat as _hat


def _common_normal(q1, s1, q2, s2):
    """(d, α, foot on line 1): distance along n̂ = ŝ₁×ŝ₂/|ŝ₁×ŝ₂| and the angle from ŝ₁ to ŝ₂ about n̂,
    from the closest points of the two lines (least squares)."""
    ts = np.linalg.lstsq(np.stack([s1, -s2], axis=1), q2 - q1, rcond=None)[0]
    a, b = q1 + ts[0] * s1, q2 + ts[1] * s2
    n = np.cross(s1, s2)
    n /= np.linalg.norm(n)
    alpha = math.atan2(np.cross(s1, s2) @ n, s1 @ s2)
    return (b - a) @ n, alpha, a


# -- lesson 8: lines and the bracket ---------------------------------------------------------------------------


def test_plucker_coordinates_of_the_line_through_two_points():
    ex = l8.PluckerLine()
    for p in _draws(ex):
        L = ex.answer(p)
        s, m = L[:3], L[3:]
        d = p["b"] - p["a"]
        np.testing.assert_allclose(s, d / np.linalg.norm(d), atol=1e-12)
        for lam in (0.0, 1.0, -2.5, 0.3):  # any point of the line gives the same moment
            np.testing.assert_allclose(np.cross(p["a"] + lam * d, s), m, atol=1e-12)
        assert abs(s @ m) < 1e-12  # the Klein quadric: pitch 0


def test_the_mutual_moment_is_minus_d_sin_alpha_along_the_common_normal():
    ex = l8.MutualMoment()
    for p in _draws(ex):
        d, alpha, _ = _common_normal(p["q1"], p["s1"], p["q2"], p["s2"])
        assert ex.answer(p) == pytest.approx(-d * math.sin(alpha), abs=1e-12)


def test_the_bracket_is_the_rate_of_a_screw_carried_by_a_motion():
    """d/dt Ad_{exp(tX)} Y at t = 0, by central differences of scipy's expm and a hand-written adjoint."""
    ex = l8.Bracket()
    eps = 1e-6
    for p in _draws(ex):
        X, Y = p["X"], p["Y"]
        fd = (_adjoint(expm(_hat(X) * eps)) @ Y - _adjoint(expm(_hat(X) * -eps)) @ Y) / (2 * eps)
        np.testing.assert_allclose(ex.answer(p), fd, atol=1e-6)
        # and as the matrix commutator [X][Y] − [Y][X]
        C = _hat(X) @ _hat(Y) - _hat(Y) @ _hat(X)
        np.testing.assert_allclose(ex.answer(p), np.concatenate([[C[2, 1], C[0, 2], C[1, 0]], C[:3, 3]]), atol=1e-12)


def test_the_bracket_of_two_lines_lies_on_their_common_normal_with_pitch_d_cot_alpha():
    rng = np.random.default_rng(8)
    for _ in range(50):
        q1, q2 = rng.normal(size=3), rng.normal(size=3)
        s1, s2 = (v / np.linalg.norm(v) for v in rng.normal(size=(2, 3)))
        L1, L2 = l8.line(q1, s1), l8.line(q2, s2)
        B = l8.sc.ad(L1) @ L2
        d, alpha, foot = _common_normal(q1, s1, q2, s2)
        w, v = B[:3], B[3:]
        h = (w @ v) / (w @ w)
        assert h == pytest.approx(d / math.tan(alpha), rel=1e-9, abs=1e-9)
        # the axis of B passes through the foot of the common normal, along it
        np.testing.assert_allclose(
            np.cross(w / np.linalg.norm(w), np.cross(s1, s2) / np.linalg.norm(np.cross(s1, s2))), 0.0, atol=1e-9
        )
        vq = v + np.cross(w, foot)  # the velocity of the foot point: along the axis only
        np.testing.assert_allclose(np.cross(vq, w), 0.0, atol=1e-9)


def test_the_mutual_moment_stays_the_same_along_the_motion_of_x(server):
    lesson = l8.LinesAndBrackets(server.scene, server.gui, root="/test/l8-moment")
    try:
        X, Y = lesson.screws()
        for t in np.linspace(-3, 3, 13):
            Yt = _adjoint(expm(_hat(X) * t)) @ Y
            assert l8.mutual_moment(X, Yt) == pytest.approx(l8.mutual_moment(X, Y), abs=1e-12)
    finally:
        lesson.close()


# -- lesson 11: inverse kinematics -----------------------------------------------------------------------------

from screwlab.lessons.course import l11_inverse_kinematics as l11  # noqa: E402


def _planar_pose(L, theta):
    """The planar 3R's tool pose by plane trigonometry (not screwcore)."""
    phi = np.cumsum(theta)
    T = np.eye(4)
    T[:2, :2] = [[math.cos(phi[-1]), -math.sin(phi[-1])], [math.sin(phi[-1]), math.cos(phi[-1])]]
    T[0, 3] = float(np.sum(L * np.cos(phi)))
    T[1, 3] = float(np.sum(L * np.sin(phi)))
    return T


def _vee(X):
    return np.array([X[2, 1], X[0, 2], X[1, 0], *X[:3, 3]])


def _space_jacobian_fd(L, theta, eps=1e-6):
    """Columns V_s,i with [V_s,i] = (∂T/∂θ_i) T⁻¹, by central differences."""
    T = _planar_pose(L, theta)
    cols = []
    for i in range(3):
        d = np.zeros(3)
        d[i] = eps
        dT = (_planar_pose(L, theta + d) - _planar_pose(L, theta - d)) / (2 * eps)
        cols.append(_vee(dT @ np.linalg.inv(T)))
    return np.array(cols).T


def test_the_error_twist_exponentiates_to_the_remaining_displacement():
    ex = l11.ErrorTwist()
    for p in _draws(ex):
        T = _planar_pose(p["L"], p["theta"])
        T_d = T.copy()
        T_d[:3, 3] += p["d"]
        np.testing.assert_allclose(expm(_hat(ex.answer(p))), np.linalg.inv(T) @ T_d, atol=1e-9)


def test_the_newton_step_solves_the_linearised_kinematics():
    ex = l11.NewtonStep()
    for p in _draws(ex):
        J = _space_jacobian_fd(p["L"], p["theta"])
        np.testing.assert_allclose(J @ ex.answer(p), p["V"], atol=1e-6)


def test_the_null_space_rates_keep_the_tool_origin_still_and_turn_the_tool():
    ex = l11.NullSpaceRates()
    eps = 1e-6
    for p in _draws(ex):
        rates = ex.answer(p)
        a, b = _planar_pose(p["L"], p["theta"] + eps * rates), _planar_pose(p["L"], p["theta"] - eps * rates)
        np.testing.assert_allclose((a[:3, 3] - b[:3, 3]) / (2 * eps), 0.0, atol=1e-6)
        assert abs(rates.sum()) > 1e-6  # the tool still turns
        assert rates[0] == 1.0


def test_newton_converges_quadratically_on_a_reachable_target():
    for key, (name, _, start, targets) in l11.ROBOTS.items():
        robot = l11.sc.load_robot(name)
        T_d = robot.fk(np.array(targets["reachable"][0]))
        for solver in l11.SOLVERS[:2]:
            thetas, errors = l11.iterates(robot, solver, T_d, np.array(start), damping=0.0)
            assert errors[-1] < 1e-9, (key, solver, errors)
            tail = [(a, b) for a, b in zip(errors, errors[1:]) if 1e-7 < a < 1e-2]
            assert tail and all(b <= 50 * a * a for a, b in tail), (key, solver, errors)
            # the last iterate really puts the tool on the target (forward kinematics, not the solver's error)
            np.testing.assert_allclose(robot.fk(thetas[-1]), T_d, atol=1e-8)


def test_the_arm_follows_a_dragged_target_from_where_it_stands(server):
    lesson = l11.InverseKinematics(server.scene, server.gui, root="/test/l11-drag")
    try:
        lesson.set_time(0.5)
        here = lesson.current()
        m = lesson.models["planar 3R"]
        handle = m["drag"]
        handle.position = (1.0, 1.5, 0.0)
        lesson.dragged("planar 3R", handle)
        assert lesson.t == 0.0
        np.testing.assert_allclose(lesson.current(), here)  # iteration 0 is where the arm stood
        lesson.set_time(1.0)
        np.testing.assert_allclose(m["robot"].fk(lesson.current())[:3, 3], [1.0, 1.5, 0.0], atol=1e-8)
    finally:
        lesson.close()


# -- lesson 18: Newton–Euler, step by step ---------------------------------------------------------------------

from screwlab.lessons.course import l18_newton_euler as l18  # noqa: E402


def _rod_points(theta, L=1.0):
    """Joints (3, 2) and rod centres (3, 2) of the planar arm of uniform rods, by trigonometry."""
    phi = np.cumsum(theta)
    u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    joints = np.concatenate([np.zeros((1, 2)), np.cumsum(L * u, axis=0)[:2]])
    return joints, joints + 0.5 * L * u


def _lagrangian(theta, dtheta, m, g, L=1.0):
    """K − U of three uniform rods (y up): centre velocities by differentiating the trigonometry by hand."""
    phi, dphi = np.cumsum(theta), np.cumsum(dtheta)
    du = dphi[:, None] * np.stack([-np.sin(phi), np.cos(phi)], axis=1)  # d/dt of (cos φ_i, sin φ_i)
    v = np.cumsum(L * du, axis=0) - 0.5 * L * du  # centre k: Σ_{i<k} L u_i + ½ L u_k
    K = 0.5 * m * (v * v).sum() + 0.5 * m * L * L / 12 * (dphi * dphi).sum()
    U = m * g * _rod_points(theta, L)[1][:, 1].sum()
    return K - U


def _euler_lagrange(theta, dtheta, ddtheta, m, g):
    """τ = d/dt ∂L/∂θ̇ − ∂L/∂θ by central differences (the time derivative along θ̈ and θ̇)."""
    e = 1e-5

    def dL_ddot(th, dth):
        out = np.zeros(3)
        for i in range(3):
            d = np.zeros(3)
            d[i] = e
            out[i] = (_lagrangian(th, dth + d, m, g) - _lagrangian(th, dth - d, m, g)) / (2 * e)
        return out

    dt = 1e-4
    ddt = (
        dL_ddot(theta + dt * dtheta, dtheta + dt * ddtheta) - dL_ddot(theta - dt * dtheta, dtheta - dt * ddtheta)
    ) / (2 * dt)
    dth = np.zeros(3)
    for i in range(3):
        d = np.zeros(3)
        d[i] = e
        dth[i] = (_lagrangian(theta + d, dtheta, m, g) - _lagrangian(theta - d, dtheta, m, g)) / (2 * e)
    return ddt - dth


def test_the_passes_give_the_torques_of_euler_lagrange():
    rng = np.random.default_rng(18)
    for _ in range(6):
        th, dth, ddth = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
        m = float(rng.choice([1.0, 2.0]))
        P = l18.passes(l18.sc.planar_3r_chain(1.0, m), th, dth, ddth, (0.0, -9.81, 0.0))
        np.testing.assert_allclose(P.torques, _euler_lagrange(th, dth, ddth, m, 9.81), atol=2e-4)


@pytest.mark.parametrize("make", ["planar_3r_chain", "ur5_chain"])
def test_the_passes_agree_with_inverse_dynamics_and_the_reciprocity_sum(make):
    chain = getattr(l18.sc, make)()
    rng = np.random.default_rng(5)
    n = chain.dof
    for _ in range(10):
        th, dth, ddth, g = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.normal(size=3)
        P = l18.passes(chain, th, dth, ddth, g)
        np.testing.assert_allclose(P.torques, l18.sc.inverse_dynamics(chain, th, dth, ddth, g), atol=1e-9)
        W = l18.sc.link_wrenches(chain, th, dth, ddth, g)
        np.testing.assert_allclose(P.transmitted, W.transmitted, atol=1e-9)
        # unrolled, the backward pass is the sum over the links beyond each joint
        np.testing.assert_allclose(P.transmitted[0], P.link_wrenches.sum(axis=0), atol=1e-9)


def test_the_forward_term_is_the_rate_of_link_2s_twist():
    """s₂ by hand: link 2 turns at θ̇₁ + θ̇₂ about joint 2, which moves with θ̇₁ ẑ × q₂; ṡ₂ by central
    differences in time along θ(t) = θ + θ̇t + ½θ̈t²."""
    ex = l18.ForwardTerm()

    def s2(th, dth):
        q2 = np.append(_rod_points(th)[0][1], 0.0)
        w = (dth[0] + dth[1]) * np.array([0.0, 0.0, 1.0])
        u = np.cross([0.0, 0.0, dth[0]], q2)  # the velocity of joint 2
        return np.concatenate([w, u - np.cross(w, q2)])  # v: the velocity of the body point at the origin

    h = 1e-6
    for p in _draws(ex):
        th, dth, ddth = p["theta"], p["dtheta"], p["ddtheta"]
        plus = s2(th + h * dth + 0.5 * h * h * ddth, dth + h * ddth)
        minus = s2(th - h * dth + 0.5 * h * h * ddth, dth - h * ddth)
        np.testing.assert_allclose(ex.answer(p), (plus - minus) / (2 * h), atol=1e-6)


def test_the_backward_term_is_the_weight_of_rods_2_and_3():
    ex = l18.BackwardTerm()
    for p in _draws(ex):
        _, centres = _rod_points(p["theta"])
        w = p["m"] * l18.HAND_G
        want = [0.0, 0.0, w * (centres[1, 0] + centres[2, 0]), 0.0, 2 * w, 0.0]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-9)


def test_stepping_reveals_the_forward_then_the_backward_pass(server):
    lesson = l18.NewtonEuler(server.scene, server.gui, root="/test/l18-steps")
    try:
        m = lesson.models["planar 3R"]
        seen = []
        for _ in range(lesson.steps()):
            lesson.step_button.value = True  # a click
            seen.append(([v.visible for v in m["twists"]], [v.visible for v in m["wrenches"]]))
        assert seen[0] == ([True, False, False], [False] * 3)
        assert seen[2] == ([True] * 3, [False] * 3)
        assert seen[3] == ([True] * 3, [False, False, True])
        assert seen[-1] == ([True] * 3, [True] * 3)
        assert "inverse" in lesson.values.content  # the comparison at the end
        lesson.playing.value = True  # (no thread without animate=True: advance is called by hand)
        lesson.time_slider.value = 0.95
        lesson.advance(5.0)
        assert lesson.time_slider.value == 1.0 and not lesson.playing.value  # play runs the passes once
    finally:
        lesson.close()


# -- lesson 21: closed chains ----------------------------------------------------------------------------------

from screwlab.lessons.course import l21_closed_chains as l21  # noqa: E402


def _legs_by_hand(T):
    return np.linalg.norm(l21.DESIGN.platform_points @ T[:3, :3].T + T[:3, 3] - l21.DESIGN.base_points, axis=1)


def test_one_newton_step_lifts_the_level_platform_by_the_hand_formula():
    ex = l21.StewartHeightStep()
    d = l21.DESIGN.platform_points - l21.DESIGN.base_points
    rho = np.linalg.norm(d[:, :2], axis=1)
    np.testing.assert_allclose(rho, rho[0], atol=1e-12)  # every leg runs the same way sideways
    for p in _draws(ex):
        l0 = math.hypot(rho[0], p["z0"])
        assert ex.answer(p) == pytest.approx(p["z0"] + (p["target"] - l0) * l0 / p["z0"], abs=1e-12)
        T1 = l21.stewart_newton(np.full(6, p["target"]), l21.translation([0.0, 0.0, p["z0"]]))
        np.testing.assert_allclose(T1[:3, :3], np.eye(3), atol=1e-12)  # by symmetry: a pure lift
        np.testing.assert_allclose(T1[:2, 3], 0.0, atol=1e-12)


def test_newton_on_the_leg_lengths_finds_the_true_pose():
    for x, z, yaw in ((0.1, 1.2, 25.0), (-0.2, 0.8, -40.0), (0.0, 1.0, 0.0)):
        T_true = l21.yaw_pose(yaw, (x, 0.0, z))
        Ts = l21.stewart_iterates(_legs_by_hand(T_true), l21.yaw_pose(0.0, (0.0, 0.0, 1.0)))
        np.testing.assert_allclose(Ts[-1], T_true, atol=1e-9)
        errors = [np.abs(_legs_by_hand(T) - _legs_by_hand(T_true)).max() for T in Ts]
        assert errors[-1] < 1e-12 and errors[3] <= errors[1] ** 1.5  # faster than linear


def test_the_four_bar_rates_by_plane_kinematics():
    """v_B = ω₁ ẑ × (B − A); v_C from the coupler (ω_c about B) and from the rocker (ω_r about D) must agree."""
    ex = l21.FourBarRates()
    z = np.array([0.0, 0.0, 1.0])
    for p in _draws(ex):
        A, B, C, D = p["points"]
        vB = np.cross(z, B - A)
        # vB + ω_c ẑ×(C − B) = ω_r ẑ×(C − D): two equations in (ω_c, ω_r)
        M = np.stack([np.cross(z, C - B)[:2], -np.cross(z, C - D)[:2]], axis=1)
        wc, wr = np.linalg.solve(M, -vB[:2])
        np.testing.assert_allclose(ex.answer(p), [wc - 1.0, wr - wc, -wr], atol=1e-9)


def test_the_loop_closes_with_the_links_at_their_lengths():
    for deg in (-150.0, -60.0, 0.0, 45.0, 120.0, 179.0):
        theta = l21.close_loop(math.radians(deg))
        pts = l21.sc.screw_axis(l21.sc.jacobian_space(l21.LOOP, theta).T).point
        A, B, C, D = pts
        np.testing.assert_allclose(
            [np.linalg.norm(B - A), np.linalg.norm(C - B), np.linalg.norm(D - C), np.linalg.norm(A - D)],
            [l21.CRANK, l21.COUPLER, l21.ROCKER, l21.GROUND],
            atol=1e-9,
        )
        assert math.atan2(B[1], B[0]) == pytest.approx(math.remainder(l21.HOME_CRANK + math.radians(deg), 2 * math.pi))
        assert C[1] > 0  # the same (upper) assembly all the way round
        rates = l21.loop_rates(theta)
        np.testing.assert_allclose(l21.sc.jacobian_space(l21.LOOP, theta) @ rates, 0.0, atol=1e-9)


@pytest.mark.parametrize("key", ["planar 3R", "UR5"])
def test_the_arm_drawn_is_the_chain_computed(server, key):
    """The picture's joints are the computed chain's, enlarged by the drawing scale (the UR5 of the numbers,
    with Modern Robotics' inertias, is not the rounded UR5 of Example 4.5 in assets/)."""
    lesson = l18.NewtonEuler(server.scene, server.gui, root=f"/test/l18-drawn-{key.replace(' ', '_')}")
    try:
        m = lesson.models[key]
        theta = np.random.default_rng(3).uniform(-2, 2, m["chain"].dof)
        drawn = m["view"].update(theta).frames[:, :3, 3]
        computed = m["chain"].joint_frames_at(theta)[..., :3, 3]
        np.testing.assert_allclose(drawn, m["scale"] * computed, atol=1e-12)
    finally:
        lesson.close()
