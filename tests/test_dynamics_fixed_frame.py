"""screwcore.link_wrenches: the fixed-frame Newton–Euler terms, checked by finite differences and physics.

Independent checks: ṡ_i and Ṗ_i = d/dt (N_i s_i) by central differences along θ(t) = θ0 + θ̇t + ½θ̈t²
(in the fixed frame the momentum's rate is the wrench, W_i = Ṗ_i); at rest the link wrenches are
minus the weights m_i (c_i × g, g); the torques agree with the body-frame recursion (inverse_dynamics).
"""

from __future__ import annotations

import numpy as np
import pytest

import screwcore as sc

CHAINS = {"planar_3r": sc.planar_3r_chain(0.8, 1.5), "ur5": sc.ur5_chain()}


@pytest.mark.parametrize("name", CHAINS)
def test_torques_equal_the_body_frame_recursion(name):
    chain = CHAINS[name]
    rng = np.random.default_rng(3)
    th, dth, ddth = rng.normal(size=(3, 20, chain.dof))
    g, ft = rng.normal(size=(20, 3)), rng.normal(size=(20, 6))
    lw = sc.link_wrenches(chain, th, dth, ddth, g, ft)
    np.testing.assert_allclose(lw.torques, sc.inverse_dynamics(chain, th, dth, ddth, g, ft), atol=1e-10)
    assert lw.wrenches.shape == (20, chain.dof, 6) and lw.inertias.shape == (20, chain.dof, 6, 6)


@pytest.mark.parametrize("name", CHAINS)
def test_accelerations_and_momentum_rates_by_finite_differences(name):
    chain = CHAINS[name]
    rng = np.random.default_rng(4)
    zero = np.zeros(3)
    for _ in range(5):
        th0, dth, ddth = rng.normal(size=(3, chain.dof))
        h = 1e-5

        def at(t, th0=th0, dth=dth, ddth=ddth):
            return sc.link_wrenches(chain, th0 + dth * t + 0.5 * ddth * t * t, dth + ddth * t, ddth, zero)

        now, ahead, behind = at(0.0), at(h), at(-h)
        np.testing.assert_allclose(now.accelerations, (ahead.twists - behind.twists) / (2 * h), atol=1e-6)
        P = lambda lw: np.einsum("...ij,...j->...i", lw.inertias, lw.twists)  # noqa: E731
        np.testing.assert_allclose(now.wrenches, (P(ahead) - P(behind)) / (2 * h), atol=1e-5)
        np.testing.assert_allclose(now.screws, sc.jacobian_space(chain.screws, th0).T, atol=1e-12)


def test_at_rest_each_link_wrench_is_minus_its_weight():
    chain = CHAINS["planar_3r"]
    th, g = np.array([0.4, -1.1, 0.7]), np.array([0.0, -9.81, 0.0])
    lw = sc.link_wrenches(chain, th, np.zeros(3), np.zeros(3), g)
    T = chain.com_frames_at(th)[:3]
    c = np.einsum("kij,kj->ki", T[:, :3, :3], chain.centers_of_mass) + T[:, :3, 3]
    weight = np.concatenate([np.cross(c, chain.masses[:, None] * g), chain.masses[:, None] * g], axis=1)
    np.testing.assert_allclose(lw.wrenches, -weight, atol=1e-12)
    np.testing.assert_allclose(lw.torques, sc.gravity_forces(chain, th, g), atol=1e-12)


def test_in_free_fall_every_transmitted_wrench_is_reciprocal_to_its_joint():
    chain = CHAINS["planar_3r"]
    th, dth, g = np.array([0.3, 1.0, -0.5]), np.array([1.0, -2.0, 0.5]), np.array([0.0, -9.81, 0.0])
    ddth = sc.forward_dynamics(chain, th, dth, np.zeros(3), g)
    lw = sc.link_wrenches(chain, th, dth, ddth, g)
    np.testing.assert_allclose(sc.reciprocal_product(lw.screws, lw.transmitted), 0.0, atol=1e-10)
    assert np.linalg.norm(lw.transmitted[:, 3:], axis=1).min() > 1.0  # the bearings still carry force


def test_bad_input_raises():
    with pytest.raises(ValueError, match="theta"):
        sc.link_wrenches(CHAINS["planar_3r"], [0.0, 0.0], np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="robot"):
        sc.link_wrenches("arm", np.zeros(3), np.zeros(3), np.zeros(3))
