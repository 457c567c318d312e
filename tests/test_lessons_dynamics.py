"""Lessons 16–17 (rigid-body and chain dynamics): answers against derivations written here by hand.

Spatial inertia by the parallel-axis theorem, momentum as (I_c ω + c × l, m v_c), the wrench in a centre-of-mass
frame as (I ω̇ + ω × Iω, m(v̇ + ω × v)); for the planar 3R arm, rod centres and joints by trigonometry,
gravity torques as moments of the weights, M_ij = Σ_{k≥max(i,j)} (m r_ik·r_jk + mL²/12), and the kinetic
energy from centre-of-mass velocities by finite differences. The scenes: the fixed-frame momentum's rate
equals the wrench drawn, and the falling arm keeps its energy (without damping) or loses it (with).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from screwlab.lessons.course import l16_rigid_body_dynamics as l16
from screwlab.lessons.course import l17_chain_dynamics as l17

DRAWS = 25
G = 9.81


def _draws(ex, seed=0):
    rng = np.random.default_rng(seed)
    return [ex.params(rng) for _ in range(DRAWS)]


def test_inertia_about_the_origin_is_the_parallel_axis_theorem():
    ex = l16.InertiaAboutOrigin()
    for p in _draws(ex):
        c = p["c"]
        want = np.diag(p["I"]) + p["m"] * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-12)


def test_momentum_is_spin_plus_moment_of_linear_momentum():
    ex = l16.Momentum()
    for p in _draws(ex):
        w, v, c, m = p["V"][:3], p["V"][3:], p["c"], p["m"]
        l = m * (v + np.cross(w, c))
        J = np.diag(p["I"]) @ w + np.cross(c, l)
        np.testing.assert_allclose(ex.answer(p), np.concatenate([J, l]), atol=1e-12)


def test_wrench_in_a_centre_of_mass_frame_is_euler_plus_newton():
    ex = l16.GyroscopicWrench()
    for p in _draws(ex):
        I, w, v, m = np.diag(p["I"]), p["w"], p["v"], p["m"]
        dw, dv = p["dV"][:3], p["dV"][3:]
        want = np.concatenate([I @ dw + np.cross(w, I @ w), m * (dv + np.cross(w, v))])
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-12)


def test_lesson_16_example_numbers():
    I = l16.box_inertia(3.0, (0.4, 0.2, 0.2))
    np.testing.assert_allclose(np.diag(I), [0.02, 0.05, 0.05], atol=1e-12)
    w = np.array([2.0, 0.0, 2.0])
    np.testing.assert_allclose(np.cross(w, I @ w), [0.0, -0.12, 0.0], atol=1e-12)


def _rods(p):
    """Joint positions x_j and rod centres c_k (3, 2) of the planar arm, by trigonometry."""
    L, phi = p["L"], np.cumsum(np.radians(p["theta"]))
    u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    joints = np.concatenate([np.zeros((1, 2)), np.cumsum(L * u, axis=0)[:2]])
    return joints, joints + 0.5 * L * u


def _mass_matrix(p):
    joints, centres = _rods(p)
    m, L = p["m"], p["L"]
    M = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            for k in range(max(i, j), 3):
                M[i, j] += m * np.dot(centres[k] - joints[i], centres[k] - joints[j]) + m * L * L / 12
    return M


def test_gravity_torques_are_the_moments_of_the_weights_beyond_each_joint():
    ex = l17.GravityTorque()
    for p in _draws(ex):
        joints, centres = _rods(p)
        want = [p["m"] * G * sum(centres[k, 0] - joints[j, 0] for k in range(j, 3)) for j in range(3)]
        np.testing.assert_allclose(ex.answer(p), want, atol=1e-9)


def test_mass_matrix_entry_by_the_rod_formula():
    ex = l17.MassMatrixEntry()
    for p in _draws(ex):
        np.testing.assert_allclose(ex.answer(p), _mass_matrix(p)[p["i"], p["j"]], atol=1e-9)


def test_kinetic_energy_from_centre_velocities_by_finite_differences():
    ex = l17.KineticEnergy()
    for p in _draws(ex):
        h, dth = 1e-6, p["dtheta"]

        def centres(s, p=p, dth=dth):
            return _rods({**p, "theta": p["theta"] + np.degrees(s * dth)})[1]

        v = (centres(h) - centres(-h)) / (2 * h)
        spin = np.cumsum(dth)
        K = 0.5 * p["m"] * (v * v).sum() + 0.5 * p["m"] * p["L"] ** 2 / 12 * (spin * spin).sum()
        assert ex.answer(p) == pytest.approx(K, rel=1e-6, abs=1e-6)
        assert ex.answer(p) == pytest.approx(0.5 * dth @ _mass_matrix(p) @ dth, rel=1e-9, abs=1e-9)


def test_lesson_17_example_numbers():
    p = {"L": 1.0, "m": 1.0, "theta": np.zeros(3)}
    np.testing.assert_allclose(l17.GravityTorque().answer(p), [44.145, 19.62, 4.905], atol=1e-9)
    M = _mass_matrix(p)
    assert M[2, 2] == pytest.approx(1 / 3) and M[0, 0] == pytest.approx(9.0)


def test_scene_16_wrench_is_the_rate_of_the_fixed_frame_momentum(server):
    lesson = l16.RigidBodyDynamics(server.scene, server.gui, root="/t14")
    try:
        lesson.tilt.value, lesson.offset.value = 35.0, 0.25
        for t in (0.1, 0.37, 0.8):
            h = 1e-6
            lesson.t = t + h
            ahead = lesson.state()["P"]
            lesson.t = t - h
            behind = lesson.state()["P"]
            lesson.t = t
            s = lesson.state()
            rate = (ahead - behind) / (2 * h) * float(lesson.spin.value) / (2 * math.pi)  # dφ/dt = ω
            np.testing.assert_allclose(s["W"], rate, atol=1e-5)
            np.testing.assert_allclose(s["W_from_b"], s["W"], atol=1e-10)
    finally:
        lesson.close()


def test_scene_17_energy_is_kept_without_damping_and_lost_with_it(server):
    lesson = l17.ChainDynamics(server.scene, server.gui, root="/t15")
    try:
        lesson.set_time(1.5 / l17.T_END)
        E = lesson.energy.sum(axis=1)
        assert len(E) == 151 and np.abs(E - E[0]).max() < 0.05
        lesson.damping.value = 1.0
        lesson.set_time(1.5 / l17.T_END)
        E = lesson.energy.sum(axis=1)
        assert E[-1] < E[0] - 1.0 and np.all(np.diff(E) < 1e-6)
    finally:
        lesson.close()
