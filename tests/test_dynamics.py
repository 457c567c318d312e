"""Dynamics in screw form, checked against derivations written here from scratch.

The reference for a chain is the fixed-frame form of Newton–Euler: link i has fixed-frame twist
s_i = Σ_{k≤i} S_k(θ) θ̇_k and inertia N_i = Ad_{T_i⁻¹}ᵀ G_i Ad_{T_i⁻¹}; its momentum changes as
N_i ṡ_i + {s_i, N_i s_i}; the joint screws S_j(θ) are reciprocal to the reaction wrenches, so
τ_j = Σ_{i≥j} S_j(θ)ᵀ (N_i ṡ_i + {s_i, N_i s_i} - W_gravity,i) + S_j(θ)ᵀ W_tip. Poses and Jacobians
come from screwcore's kinematics, ṡ_i from finite differences along a trajectory, and the cross
products are written out; nothing here reuses the dynamics module's own arithmetic.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from screw_strategies import joint_screws, quat_matrix, vec

import screwcore as sc

G0 = np.array([0.0, 0.0, -9.81])

# --- random chains -------------------------------------------------------------------------------


def _rotation(rng):
    q = rng.normal(size=4)
    return quat_matrix(q / np.linalg.norm(q))


def _transform(rng, reach=0.6):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = _rotation(rng), rng.uniform(-reach, reach, 3)
    return T


def _box_inertia(rng):
    """(m, I_c) of a solid box with random sides, turned by a random rotation."""
    m = rng.uniform(0.5, 3.0)
    a, b, c = rng.uniform(0.05, 0.5, 3)
    R = _rotation(rng)
    return m, R @ np.diag(m / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])) @ R.T


def _g_com(m, Ic):
    G = np.zeros((6, 6))
    G[:3, :3], G[3:, 3:] = Ic, m * np.eye(3)
    return G


class RandomChain:
    """Slist, Mlist, Glist and, for the reference, the pose X_i of each link's c.o.m. frame in its
    frame {i} (identity for Modern Robotics' c.o.m.-frame Glist; G_i = Ad_{X_i⁻¹}ᵀ G_com Ad_{X_i⁻¹})."""

    def __init__(self, S, seed, offset_frames):
        rng = np.random.default_rng(seed)
        n = len(S)
        self.S, self.n = S, n
        self.Mlist = np.stack([_transform(rng) for _ in range(n + 1)])
        self.masses, self.G, self.X = [], [], []
        for _ in range(n):
            m, Ic = _box_inertia(rng)
            X = _transform(rng, 0.2) if offset_frames else np.eye(4)
            A = sc.adjoint(sc.inv_se3(X))
            self.masses.append(m)
            self.X.append(X)
            self.G.append(A.T @ _g_com(m, Ic) @ A)
        self.G = np.stack(self.G)
        self.chain = sc.Robot.from_mr(S, self.Mlist, self.G)

    def link_poses(self, theta):
        """T_i(θ) = exp([S_1]θ_1)⋯exp([S_i]θ_i) M_{0,i} for i = 1..n, from fk_space."""
        out, M0i = [], np.eye(4)
        for i in range(self.n):
            M0i = M0i @ self.Mlist[i]
            out.append(sc.fk_space(M0i, self.S[: i + 1], theta[: i + 1]))
        return out

    def fixed_inertias(self, theta):
        Ads = [sc.adjoint(sc.inv_se3(T)) for T in self.link_poses(theta)]
        return [A.T @ G @ A for A, G in zip(Ads, self.G)]

    def link_twists(self, theta, dtheta):
        J = sc.jacobian_space(self.S, theta)
        return [J[:, : i + 1] @ dtheta[: i + 1] for i in range(self.n)]

    def coms(self, theta):
        return [(T @ X)[:3, 3] for T, X in zip(self.link_poses(theta), self.X)]

    def end_effector(self, theta):
        return sc.fk_space(np.linalg.multi_dot(list(self.Mlist)), self.S, theta)


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _momentum_rate(N, s, ds):
    """N ṡ + {s, N s} with {(ω, v), (J, l)} = (ω × J + v × l, ω × l), written out."""
    P = N @ s
    w, v, J, l = s[:3], s[3:], P[:3], P[3:]
    return N @ ds + np.concatenate([_cross(w, J) + _cross(v, l), _cross(w, l)])


def reference_torques(rc: RandomChain, theta, dtheta, ddtheta, g, f_tip, h=1e-5):
    """τ_j = Σ_{i≥j} S_j(θ)ᵀ (N_i ṡ_i + {s_i, N_i s_i} - W_g,i) + S_j(θ)ᵀ Ad_{T_ee⁻¹}ᵀ f_tip."""

    def twists_at(t):
        return rc.link_twists(theta + t * dtheta + 0.5 * t * t * ddtheta, dtheta + t * ddtheta)

    ds = [(a - b) / (2 * h) for a, b in zip(twists_at(h), twists_at(-h))]
    s = rc.link_twists(theta, dtheta)
    N = rc.fixed_inertias(theta)
    J = sc.jacobian_space(rc.S, theta)
    W = [
        _momentum_rate(Ni, si, dsi) - np.concatenate([_cross(c, m * g), m * g])
        for Ni, si, dsi, c, m in zip(N, s, ds, rc.coms(theta), rc.masses)
    ]
    W[-1] = W[-1] + sc.adjoint(sc.inv_se3(rc.end_effector(theta))).T @ f_tip
    return np.array([J[:, j] @ sum(W[j:]) for j in range(rc.n)])


@st.composite
def random_chains(draw, max_joints=5, offset_frames=None):
    S = draw(joint_screws(max_joints))
    S = S * np.array(draw(st.lists(st.sampled_from([1.0, 1.0, 0.5, 2.0]), min_size=len(S), max_size=len(S))))[:, None]
    offset = draw(st.booleans()) if offset_frames is None else offset_frames
    return RandomChain(S, draw(st.integers(0, 2**32 - 1)), offset)


def _state(draw, n):
    return draw(vec(n, math.pi)), draw(vec(n, 2.0)), draw(vec(n, 3.0))


def _well_conditioned(rc, theta):
    return np.linalg.cond(sc.jacobian_space(rc.S, theta)) < 1e4


# --- one rigid body ------------------------------------------------------------------------------


@given(st.integers(0, 2**32 - 1))
def test_spatial_inertia_is_the_momentum_of_a_cloud_of_point_masses(seed):
    rng = np.random.default_rng(seed)
    pts, ms = rng.uniform(-1, 1, (7, 3)), rng.uniform(0.1, 2.0, 7)
    m = ms.sum()
    c = (ms[:, None] * pts).sum(0) / m
    r = pts - c
    Ic = sum(mk * (rk @ rk * np.eye(3) - np.outer(rk, rk)) for mk, rk in zip(ms, r))
    N = sc.spatial_inertia(m, Ic, c)
    w, v = rng.normal(size=(2, 3))
    vel = [v + _cross(w, p) for p in pts]  # velocity of each point; v is that of the point at the origin
    J = sum(mk * _cross(p, vk) for mk, p, vk in zip(ms, pts, vel))
    lin = sum(mk * vk for mk, vk in zip(ms, vel))
    np.testing.assert_allclose(N @ np.concatenate([w, v]), np.concatenate([J, lin]), atol=1e-12)
    np.testing.assert_allclose(sc.momentum(N, np.concatenate([w, v])), np.concatenate([J, lin]), atol=1e-12)


@given(st.integers(0, 2**32 - 1))
def test_spatial_inertia_parallel_axis_and_adjoint_forms(seed):
    rng = np.random.default_rng(seed)
    m, Ic = _box_inertia(rng)
    c = rng.uniform(-1, 1, 3)
    N = sc.spatial_inertia(m, Ic, c)
    # parallel-axis theorem: the inertia about the origin is I_c + m(|c|² 1 - c cᵀ)
    np.testing.assert_allclose(N[:3, :3], Ic + m * (c @ c * np.eye(3) - np.outer(c, c)), atol=1e-12)
    np.testing.assert_allclose(N[3:, 3:], m * np.eye(3))
    np.testing.assert_allclose(N, N.T)
    # the c.o.m. frame {c} with axes R_c at c: N = Ad_{T_bc⁻¹}ᵀ G Ad_{T_bc⁻¹} with G = [[R_cᵀ I_c R_c, 0], [0, m·1]]
    Rc = _rotation(rng)
    T_bc = np.eye(4)
    T_bc[:3, :3], T_bc[:3, 3] = Rc, c
    A = sc.adjoint(sc.inv_se3(T_bc))
    np.testing.assert_allclose(N, A.T @ _g_com(m, Rc.T @ Ic @ Rc) @ A, atol=1e-12)


def test_spatial_inertia_batches_and_rejects_bad_input():
    N = sc.spatial_inertia([1.0, 2.0], np.eye(3), [[0, 0, 0], [1, 0, 0]])
    assert N.shape == (2, 6, 6)
    np.testing.assert_allclose(N[1, :3, :3], np.diag([1.0, 3.0, 3.0]))
    with pytest.raises(ValueError, match="mass"):
        sc.spatial_inertia(0.0, np.eye(3))
    with pytest.raises(ValueError, match="inertia_com"):
        sc.spatial_inertia(1.0, [[1, 2, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="com"):
        sc.spatial_inertia(1.0, np.eye(3), [0, 0])


@given(vec(6), vec(6))
def test_coadjoint_bracket_is_minus_ad_transpose(V, P):
    np.testing.assert_allclose(sc.coadjoint_bracket(V, P), -sc.ad(V).T @ P, atol=1e-12)
    w, v, J, l = V[:3], V[3:], P[:3], P[3:]
    np.testing.assert_allclose(
        sc.coadjoint_bracket(V, P), np.concatenate([_cross(w, J) + _cross(v, l), _cross(w, l)]), atol=1e-12
    )


@given(st.integers(0, 2**32 - 1))
def test_body_wrench_is_the_rate_of_change_of_momentum_in_the_fixed_frame(seed):
    """A body moving along T(t) = exp([X]t²/2 + [Y]t) T0: W = d/dt (N_s(t) s(t)), by finite differences."""
    rng = np.random.default_rng(seed)
    T0, X, Y = _transform(rng), rng.normal(size=6), rng.normal(size=6)
    m, Ic = _box_inertia(rng)
    G = _g_com(m, Ic)

    def pose(t):
        return sc.exp_se3(X * t * t / 2 + Y * t) @ T0

    def twist(t, h=1e-5):  # s = (Ṫ T⁻¹)∨
        return sc.vee((pose(t + h) - pose(t - h)) / (2 * h) @ sc.inv_se3(pose(t)))

    def inertia(t):
        A = sc.adjoint(sc.inv_se3(pose(t)))
        return A.T @ G @ A

    t, h = rng.uniform(-1, 1), 1e-4
    dP = (inertia(t + h) @ twist(t + h) - inertia(t - h) @ twist(t - h)) / (2 * h)
    ds = (twist(t + h) - twist(t - h)) / (2 * h)
    np.testing.assert_allclose(sc.body_wrench(inertia(t), twist(t), ds), dP, rtol=1e-5, atol=1e-5)


# --- chains --------------------------------------------------------------------------------------


@given(random_chains(), st.data())
def test_inverse_dynamics_equals_the_reciprocity_derivation(rc, data):
    theta, dtheta, ddtheta = _state(data.draw, rc.n)
    g = data.draw(st.sampled_from([G0, np.array([1.0, -2.0, 3.0])]))
    f_tip = data.draw(vec(6, 2.0))
    tau = sc.inverse_dynamics(rc.chain, theta, dtheta, ddtheta, g, f_tip)
    np.testing.assert_allclose(tau, reference_torques(rc, theta, dtheta, ddtheta, g, f_tip), rtol=1e-6, atol=1e-6)
    # a batch runs on arrays rather than floats: same numbers
    batch = sc.inverse_dynamics(rc.chain, np.stack([theta] * 4), dtheta, ddtheta, g, f_tip)
    np.testing.assert_allclose(batch, np.broadcast_to(tau, batch.shape), rtol=1e-12, atol=1e-12)


@given(random_chains(), st.data())
def test_forward_dynamics_inverts_inverse_dynamics(rc, data):
    theta, dtheta, tau = _state(data.draw, rc.n)
    assume(_well_conditioned(rc, theta))
    f_tip = data.draw(st.sampled_from([None, np.array([0.1, -0.2, 0.3, 1.0, 2.0, -1.0])]))
    ddtheta = sc.forward_dynamics(rc.chain, theta, dtheta, tau, G0, f_tip)
    np.testing.assert_allclose(sc.inverse_dynamics(rc.chain, theta, dtheta, ddtheta, G0, f_tip), tau, atol=1e-8)
    batch = sc.forward_dynamics(rc.chain, np.stack([theta] * 4), dtheta, tau, G0, f_tip)
    np.testing.assert_allclose(batch, np.broadcast_to(ddtheta, batch.shape), rtol=1e-9, atol=1e-9)


@given(random_chains(), st.data())
def test_mass_matrix_is_symmetric_positive_definite_and_sums_link_inertias(rc, data):
    theta = data.draw(vec(rc.n, math.pi))
    assume(_well_conditioned(rc, theta))
    M = sc.mass_matrix(rc.chain, theta)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M).min() > 0
    J = sc.jacobian_space(rc.S, theta)
    ref = sum(
        np.pad(J[:, : i + 1], ((0, 0), (0, rc.n - i - 1))).T @ Ni @ np.pad(J[:, : i + 1], ((0, 0), (0, rc.n - i - 1)))
        for i, Ni in enumerate(rc.fixed_inertias(theta))
    )
    np.testing.assert_allclose(M, ref, atol=1e-10)
    np.testing.assert_allclose(sc.mass_matrix(rc.chain, np.stack([theta] * 4)), np.broadcast_to(M, (4,) + M.shape))


@given(random_chains(), st.data())
def test_gravity_forces_are_the_gradient_of_potential_energy(rc, data):
    theta = data.draw(vec(rc.n, math.pi))

    def U(q):
        return -sum(m * G0 @ c for m, c in zip(rc.masses, rc.coms(q)))

    h = 1e-6
    grad = [(U(theta + h * e) - U(theta - h * e)) / (2 * h) for e in np.eye(rc.n)]
    np.testing.assert_allclose(sc.gravity_forces(rc.chain, theta, G0), grad, atol=1e-6)
    np.testing.assert_allclose(sc.potential_energy(rc.chain, theta, G0), U(theta), atol=1e-12)


@given(random_chains(), st.data())
def test_coriolis_forces_from_the_mass_matrix(rc, data):
    """c = Ṁ θ̇ - ½ ∂(θ̇ᵀ M θ̇)/∂θ (Christoffel form), with Ṁ and the gradient by finite differences."""
    theta, dtheta, _ = _state(data.draw, rc.n)
    h = 1e-6

    def M(q):
        return sc.mass_matrix(rc.chain, q)

    dM = (M(theta + h * dtheta) - M(theta - h * dtheta)) / (2 * h)
    grad = np.array([dtheta @ (M(theta + h * e) - M(theta - h * e)) @ dtheta / (2 * h) for e in np.eye(rc.n)])
    np.testing.assert_allclose(sc.coriolis_forces(rc.chain, theta, dtheta), dM @ dtheta - 0.5 * grad, atol=1e-6)


@given(random_chains(), st.data())
def test_kinetic_energy_and_end_effector_forces(rc, data):
    theta, dtheta, _ = _state(data.draw, rc.n)
    f_tip = data.draw(vec(6, 2.0))
    ke = 0.5 * sum(s @ N @ s for s, N in zip(rc.link_twists(theta, dtheta), rc.fixed_inertias(theta)))
    np.testing.assert_allclose(sc.kinetic_energy(rc.chain, theta, dtheta), ke, rtol=1e-10, atol=1e-12)
    M = np.linalg.multi_dot(list(rc.Mlist))
    B = sc.transform_twist(sc.inv_se3(M), rc.S)
    np.testing.assert_allclose(
        sc.end_effector_forces(rc.chain, theta, f_tip), sc.jacobian_body(B, theta).T @ f_tip, atol=1e-10
    )


@settings(max_examples=10)
@given(random_chains(max_joints=4))
def test_free_motion_without_gravity_conserves_kinetic_energy(rc):
    rng = np.random.default_rng(0)
    theta0, dtheta0 = rng.uniform(-1, 1, (2, rc.n))
    assume(_well_conditioned(rc, theta0))
    traj = sc.simulate(rc.chain, theta0, dtheta0, np.zeros(rc.n), 2e-3, 150, gravity=(0, 0, 0))
    ke = [0.5 * sum(s @ N @ s for s, N in zip(rc.link_twists(q, dq), rc.fixed_inertias(q))) for q, dq in
          zip(traj.theta[::30], traj.dtheta[::30])]  # fmt: skip
    np.testing.assert_allclose(ke, ke[0], rtol=1e-6)
    assert traj.theta.shape == (151, rc.n) and traj.t[-1] == pytest.approx(0.3)


def test_total_energy_is_conserved_with_gravity():
    chain = sc.ur5_chain()
    traj = sc.simulate(chain, [0.1, -1.0, 1.2, 0.3, -0.5, 0.2], [0.5, 0.0, -0.3, 1.0, 0.0, 2.0], np.zeros(6), 1e-3, 500)
    E = sc.kinetic_energy(chain, traj.theta, traj.dtheta) + sc.potential_energy(chain, traj.theta)
    np.testing.assert_allclose(E, E[0], atol=1e-6 * max(1.0, abs(E[0])))


def test_simulate_accepts_a_torque_law_and_batches():
    """Computed torque τ = M(θ)(K_p e - K_d θ̇) + c + g makes θ̈ = K_p e - K_d θ̇: it settles at the set point."""
    chain = sc.planar_3r_chain()
    g = (0.0, -9.81, 0.0)
    goal = np.array([0.5, -0.3, 0.2])

    def law(t, q, dq):
        a = 25.0 * (goal - q) - 10.0 * dq
        return (
            np.einsum("...ij,...j->...i", sc.mass_matrix(chain, q), a)
            + sc.coriolis_forces(chain, q, dq)
            + sc.gravity_forces(chain, q, g)
        )

    traj = sc.simulate(chain, np.zeros((2, 3)), np.zeros(3), law, 1e-2, 300, gravity=g)
    assert traj.theta.shape == (301, 2, 3) and traj.dtheta.shape == (301, 2, 3)
    np.testing.assert_allclose(traj.theta[-1], np.broadcast_to(goal, (2, 3)), atol=1e-4)
    # the closed loop is linear: e(t) = e(0) (1 + 5t) exp(-5t), up to RK4's error
    t = traj.t[100]
    np.testing.assert_allclose(goal - traj.theta[100, 0], goal * (1 + 5 * t) * np.exp(-5 * t), atol=1e-6)


def test_pendulum_period():
    """One uniform rod swinging about one end: small-oscillation period 2π √(I_pivot / (m g d))."""
    L, m = 0.8, 1.5
    Mlist = np.stack([np.eye(4)] * 2)
    Mlist[0, 0, 3], Mlist[1, 0, 3] = L / 2, L / 2
    G = np.diag([0.0, m * L * L / 12, m * L * L / 12, m, m, m])
    chain = sc.Robot.from_mr([[0, 0, 1, 0, 0, 0]], Mlist, [G])
    g = (0.0, -9.81, 0.0)
    period = 2 * np.pi * np.sqrt((m * L * L / 3) / (m * 9.81 * L / 2))
    dt = period / 400
    # start at rest, slightly off the bottom (θ = -π/2 hangs the rod along -y)
    traj = sc.simulate(chain, [-np.pi / 2 + 1e-3], [0.0], [0.0], dt, 400, gravity=g)
    np.testing.assert_allclose(traj.theta[-1, 0], -np.pi / 2 + 1e-3, atol=1e-6)
    np.testing.assert_allclose(traj.theta[200, 0], -np.pi / 2 - 1e-3, atol=1e-6)


# --- hand-computed examples ------------------------------------------------------------------------


def test_planar_3r_hand_computed_at_the_straight_pose():
    """Rods of 1 m, 1 kg: about a joint at distance d from a rod's middle, I = 1/12 + d·d' (d, d' to the two joints)."""
    chain = sc.planar_3r_chain()
    M = sc.mass_matrix(chain, np.zeros(3))
    ref = np.array(
        [
            [
                1 / 3 + (1 / 12 + 1.5**2) + (1 / 12 + 2.5**2),
                (1 / 12 + 1.5 * 0.5) + (1 / 12 + 2.5 * 1.5),
                1 / 12 + 2.5 * 0.5,
            ],
            [0, 1 / 3 + (1 / 12 + 1.5**2), 1 / 12 + 1.5 * 0.5],
            [0, 0, 1 / 3],
        ]
    )
    ref = np.triu(ref) + np.triu(ref, 1).T
    np.testing.assert_allclose(M, ref, atol=1e-12)
    # holding the straight arm against gravity along -y: τ_j = g Σ_k (x_k - x_j)
    np.testing.assert_allclose(sc.gravity_forces(chain, np.zeros(3), (0, -9.81, 0)), 9.81 * np.array([4.5, 2.0, 0.5]))
    assert np.allclose(sc.gravity_forces(chain, np.zeros(3)), 0)  # gravity along the joint axes does nothing
    # the end-effector pushes its environment with 1 N along y: τ_j = distance from joint j to the tip
    np.testing.assert_allclose(sc.end_effector_forces(chain, np.zeros(3), [0, 0, 0, 0, 1, 0]), [3.0, 2.0, 1.0])
    # spinning the straight arm at ω about joint 1: joint torques hold each link on its circle, c = 0
    np.testing.assert_allclose(sc.coriolis_forces(chain, np.zeros(3), [2.0, 0, 0]), 0, atol=1e-12)


def test_planar_2r_centripetal_torque():
    """Second link of a 2R arm, first joint spinning at ω, second straight: τ_2 = 0; bent at 90°:
    τ_2 = m ω² (l1 · d2) sin 90° = ½ m l1 l2 ω² (the centripetal pull seen from joint 2)."""
    chain = sc.Robot.from_mr(
        [[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]],
        [np.eye(4) + np.pad([[0, 0, 0, x]], ((0, 3), (0, 0))) for x in (0.5, 1.0, 0.5)],
        [np.diag([0, 1 / 12, 1 / 12, 1, 1, 1])] * 2,
    )
    w = 3.0
    c = sc.coriolis_forces(chain, [0.0, np.pi / 2], [w, 0.0])
    np.testing.assert_allclose(c[1], 0.5 * w * w, atol=1e-12)


def test_ur5_parameters():
    chain = sc.ur5_chain()
    np.testing.assert_allclose(chain.masses, [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879])
    # rotation joints of zero pitch, and the same kinematics as Example 4.5 (rounded numbers) to 2 mm
    S = chain.screws
    np.testing.assert_allclose(np.linalg.norm(S[:, :3], axis=1), 1.0)
    np.testing.assert_allclose(np.einsum("ij,ij->i", S[:, :3], S[:, 3:]), 0.0, atol=1e-15)
    from conftest import UR5_M, UR5_S

    theta = np.random.default_rng(5).uniform(-np.pi, np.pi, (20, 6))
    T = chain.com_frames_at(theta)[:, -1]
    T_ex = sc.fk_space(UR5_M, UR5_S, theta)
    assert np.abs(T[..., :3, 3] - T_ex[..., :3, 3]).max() < 2e-3
    assert np.abs(T[..., :3, :3] - T_ex[..., :3, :3]).max() < 1e-12
    np.testing.assert_allclose(T, sc.fk_space(chain.home, S, theta), atol=1e-12)


# --- batches, small and large, and bad input -----------------------------------------------------------


@pytest.mark.parametrize("N", [1, 2, 3, 40])
def test_batches_agree_with_one_configuration_at_a_time(N):
    chain = sc.ur5_chain()
    rng = np.random.default_rng(N)
    th, dth, ddth = rng.normal(size=(3, N, 6))
    g = rng.normal(size=(N, 3))
    ft = rng.normal(size=6)
    tau = sc.inverse_dynamics(chain, th, dth, ddth, g, ft)
    M = sc.mass_matrix(chain, th)
    fd = sc.forward_dynamics(chain, th, dth, tau, g, ft)
    for k in range(N):
        np.testing.assert_allclose(tau[k], sc.inverse_dynamics(chain, th[k], dth[k], ddth[k], g[k], ft), atol=1e-10)
        np.testing.assert_allclose(M[k], sc.mass_matrix(chain, th[k]), atol=1e-12)
    np.testing.assert_allclose(fd, ddth, atol=1e-8)


def test_broadcast_shapes():
    chain = sc.ur5_chain()
    th = np.zeros((4, 1, 6))
    dth = np.ones((3, 6))
    assert sc.inverse_dynamics(chain, th, dth, np.zeros(6)).shape == (4, 3, 6)
    assert sc.mass_matrix(chain, th).shape == (4, 1, 6, 6)
    assert sc.forward_dynamics(chain, th, dth, np.zeros(6)).shape == (4, 3, 6)
    assert sc.gravity_forces(chain, np.zeros(6)).shape == (6,)
    assert sc.kinetic_energy(chain, th, dth).shape == (4, 3)
    assert sc.potential_energy(chain, th).shape == (4, 1)
    assert sc.coriolis_forces(chain, np.zeros((0, 6)), np.zeros(6)).shape == (0, 6)


def test_gravity_forces_hold_the_ur5_still():
    """τ = g(θ) holds the UR5 still; without gravity the same τ accelerates it by θ̈ = M⁻¹τ."""
    chain = sc.ur5_chain()
    th = np.array([0.0, np.pi / 6, np.pi / 4, np.pi / 3, np.pi / 2, 2 * np.pi / 3])
    hold = sc.gravity_forces(chain, th)
    np.testing.assert_allclose(sc.forward_dynamics(chain, th, np.zeros(6), hold), 0, atol=1e-10)
    np.testing.assert_allclose(sc.forward_dynamics(chain, th, np.zeros(6), hold, gravity=(0, 0, 0)),
                               np.linalg.solve(sc.mass_matrix(chain, th), hold), atol=1e-10)  # fmt: skip


def test_bad_input():
    chain = sc.ur5_chain()
    G = chain.link_inertias
    with pytest.raises(ValueError, match="screws"):
        sc.Robot.from_mr(np.zeros((2, 5)), chain.mlist[:3], G[:2])
    with pytest.raises(ValueError, match="mlist"):
        sc.Robot.from_mr(chain.screws, chain.mlist[:6], G)
    with pytest.raises(ValueError, match="link_inertias"):
        sc.Robot.from_mr(chain.screws, chain.mlist, G[:5])
    bad = G.copy()
    bad[2, 0, 1] = 1.0
    with pytest.raises(ValueError, match=r"link_inertias\[2\] is not symmetric"):
        sc.Robot.from_mr(chain.screws, chain.mlist, bad)
    bad = G.copy()
    bad[1, 3, 3] = -1.0
    with pytest.raises(ValueError, match=r"link_inertias\[1\] is not positive"):
        sc.Robot.from_mr(chain.screws, chain.mlist, bad)
    with pytest.raises(ValueError, match="theta"):
        sc.inverse_dynamics(chain, np.zeros(5), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="dtheta"):
        sc.inverse_dynamics(chain, np.zeros(6), [np.nan] * 6, np.zeros(6))
    with pytest.raises(ValueError, match="gravity"):
        sc.gravity_forces(chain, np.zeros(6), gravity=(0, 0))
    with pytest.raises(ValueError, match="f_tip"):
        sc.end_effector_forces(chain, np.zeros(6), np.zeros(3))
    with pytest.raises(ValueError, match="robot"):
        sc.mass_matrix("ur5", np.zeros(6))
    with pytest.raises(ValueError, match="dt"):
        sc.simulate(chain, np.zeros(6), np.zeros(6), np.zeros(6), 0.0, 10)
    with pytest.raises(ValueError, match="steps"):
        sc.simulate(chain, np.zeros(6), np.zeros(6), np.zeros(6), 0.01, 2.5)
    with pytest.raises(ValueError, match=r"tau\(t, theta, dtheta\)"):
        sc.simulate(chain, np.zeros(6), np.zeros(6), lambda t, q, dq: np.zeros(5), 0.01, 2)
    # two joints on one axis and a first link with no inertia about it: M is singular, forward dynamics says so
    G = [np.diag([1, 1, 0, 1, 1, 1.0]), np.eye(6)]
    twin = sc.Robot.from_mr([[0, 0, 1, 0, 0, 0]] * 2, np.stack([np.eye(4)] * 3), G)
    with pytest.raises(ValueError, match="positive definite"):
        sc.forward_dynamics(twin, np.zeros(2), np.zeros(2), np.zeros(2))


# --- the independent Modern Robotics code library ---------------------------------------------------


@given(random_chains(max_joints=6), st.data())
@settings(max_examples=30)
def test_agrees_with_the_modern_robotics_library(rc, data):
    mr = pytest.importorskip("modern_robotics")
    # uniform random states: MR's MatrixExp6 treats rotations below 1e-6 rad as none, so no tiny angles
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    theta, dtheta, ddtheta = rng.uniform(-np.pi, np.pi, (3, rc.n))
    f_tip = rng.normal(size=6)
    args = (list(rc.Mlist), list(rc.G), rc.S.T)
    np.testing.assert_allclose(
        sc.inverse_dynamics(rc.chain, theta, dtheta, ddtheta, G0, f_tip),
        mr.InverseDynamics(theta, dtheta, ddtheta, G0, f_tip, *args),
        atol=1e-9,
    )
    np.testing.assert_allclose(sc.mass_matrix(rc.chain, theta), mr.MassMatrix(theta, *args), atol=1e-10)
    np.testing.assert_allclose(
        sc.coriolis_forces(rc.chain, theta, dtheta), mr.VelQuadraticForces(theta, dtheta, *args), atol=1e-10
    )
    np.testing.assert_allclose(sc.gravity_forces(rc.chain, theta, G0), mr.GravityForces(theta, G0, *args), atol=1e-9)
    np.testing.assert_allclose(
        sc.end_effector_forces(rc.chain, theta, f_tip), mr.EndEffectorForces(theta, f_tip, *args), atol=1e-10
    )


# --- one robot model: kinematics always, inertias for dynamics ------------------------------------------


@given(random_chains(max_joints=6), vec(6, math.pi))
def test_robot_from_mr_holds_the_lists_and_poses_its_frames(rc, theta):
    robot = rc.chain
    theta = theta[: rc.n]
    np.testing.assert_allclose(robot.mlist, rc.Mlist, atol=1e-12)
    np.testing.assert_allclose(robot.link_inertias, rc.G, atol=0)
    com = robot.com_frames_at(theta)
    assert com.shape == (rc.n + 1, 4, 4)
    for T, ref in zip(com[:-1], rc.link_poses(theta)):
        np.testing.assert_allclose(T, ref, atol=1e-12)
    np.testing.assert_allclose(com[-1], rc.end_effector(theta), atol=1e-12)
    np.testing.assert_allclose(robot.joint_frames_at(theta)[-1], com[-1], atol=1e-12)
    np.testing.assert_allclose(robot.fk(theta), rc.end_effector(theta), atol=1e-12)
    assert robot.joint_types == ["prismatic" if not S[:3].any() else "revolute" for S in rc.S]


def test_a_robot_without_inertias_says_what_dynamics_needs():
    robot = sc.load_robot("ur5")
    assert not robot.has_inertias
    with pytest.raises(ValueError, match="no inertias"):
        sc.inverse_dynamics(robot, np.zeros(6), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="no inertias"):
        robot.com_frames_at(np.zeros(6))
    with pytest.raises(ValueError, match="together"):
        sc.Robot("x", robot.screws, robot.home, robot.joint_names, robot.joint_types, robot.limits,
                 robot.joint_frames, link_inertias=sc.ur5_chain().link_inertias)  # fmt: skip


@given(random_chains(max_joints=6), st.integers(0, 2**32 - 1), st.sampled_from(["none", "one", "batch"]))
@settings(max_examples=30)
def test_batches_run_as_tapes_agree_with_one_configuration_at_a_time(rc, seed, inputs):
    """Batches of 3 or more run the kernels as recorded tapes, a separate recording per pattern of inputs
    (which are zero, constant or batched); single configurations run them on floats."""
    rng = np.random.default_rng(seed)
    N = int(rng.integers(3, 9))
    th, dth, ddth = rng.uniform(-3, 3, (3, N, rc.n))
    g = {"none": (0.0, 0.0, 0.0), "one": rng.normal(size=3), "batch": rng.normal(size=(N, 3))}[inputs]
    ft = {"none": None, "one": rng.normal(size=6), "batch": rng.normal(size=(N, 6))}[inputs]
    tau = sc.inverse_dynamics(rc.chain, th, dth, ddth, g, ft)
    M = sc.mass_matrix(rc.chain, th)
    ke = sc.kinetic_energy(rc.chain, th, dth)
    for k in range(N):
        gk = g[k] if inputs == "batch" else g
        fk = ft[k] if inputs == "batch" else ft
        np.testing.assert_allclose(tau[k], sc.inverse_dynamics(rc.chain, th[k], dth[k], ddth[k], gk, fk), atol=1e-9)
        np.testing.assert_allclose(M[k], sc.mass_matrix(rc.chain, th[k]), atol=1e-10)
        assert ke[k] == pytest.approx(0.5 * dth[k] @ M[k] @ dth[k], rel=1e-9, abs=1e-12)
