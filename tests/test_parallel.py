"""Stewart–Gough platform and mobility, against hand-derived geometry, statics and finite differences."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import screwcore as sc

SET = settings(max_examples=60, deadline=None)
RB, RP, AB, AP, H = 1.0, 0.6, math.radians(10), math.radians(12), 0.9
SP = sc.stewart_platform(RB, RP, AB, AP, H)
B, P = SP.base_points, SP.platform_points


def turned(psi, height=H):
    T = np.eye(4)
    T[:2, :2] = [[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]]
    T[2, 3] = height
    return T


def test_design_and_home_lengths():
    np.testing.assert_allclose(np.linalg.norm(B[:, :2], axis=1), RB)
    np.testing.assert_allclose(np.linalg.norm(P[:, :2], axis=1), RP)
    np.testing.assert_allclose(B[:, 2], 0)
    # At home each leg spans the angle 60° - AB - AP in plan (law of cosines) and the height H.
    beta = math.pi / 3 - AB - AP
    expected = math.sqrt(RB**2 + RP**2 - 2 * RB * RP * math.cos(beta) + H**2)
    np.testing.assert_allclose(sc.leg_lengths(B, P, SP.home), expected, rtol=1e-14)
    assert abs(sc.singularity_measure(B, P, SP.home).determinant) > 1e-2


def test_batched_inverse_kinematics():
    rng = np.random.default_rng(3)
    Ts = SP.home @ sc.exp_se3(rng.uniform(-0.2, 0.2, (5, 6)))
    L = sc.leg_lengths(B, P, Ts)
    assert L.shape == (5, 6)
    for T, l in zip(Ts, L):
        ends = (T[:3, :3] @ P.T).T + T[:3, 3]
        np.testing.assert_allclose(l, np.linalg.norm(ends - B, axis=1), rtol=1e-14)
    legs = sc.stewart_legs(B, P, Ts)
    assert legs.start.shape == legs.end.shape == legs.directions.shape == (5, 6, 3)
    np.testing.assert_allclose(legs.start + legs.lengths[..., None] * legs.directions, legs.end, atol=1e-14)
    np.testing.assert_allclose(sc.line_matrix(B, P, Ts)[2], sc.line_matrix(B, P, Ts[2]))


@SET
@given(arrays(np.float64, 6, elements=st.floats(-0.3, 0.3)), arrays(np.float64, 6, elements=st.floats(-1, 1)))
def test_leg_rates_are_line_matrix_transpose(V_pose, V):
    # l̇ = Lᵀ V for the spatial twist V (T(t) = exp(t[V]) T), by central differences.
    T = sc.exp_se3(V_pose) @ SP.home
    e = 1e-6
    fd = (sc.leg_lengths(B, P, sc.exp_se3(e * V) @ T) - sc.leg_lengths(B, P, sc.exp_se3(-e * V) @ T)) / (2 * e)
    np.testing.assert_allclose(sc.line_matrix(B, P, T).T @ V, fd, atol=1e-7)


@SET
@given(arrays(np.float64, 6, elements=st.floats(-0.3, 0.3)), arrays(np.float64, 6, elements=st.floats(-10, 10)))
def test_actuator_forces_statics(V_pose, F):
    T = sc.exp_se3(V_pose) @ SP.home
    f = sc.actuator_forces(B, P, T, F)
    legs = sc.stewart_legs(B, P, T)
    # Sum of the leg forces, each applied at its platform end along its leg, is the wrench F.
    total = sum(sc.wrench_from_force(fi * u, end) for fi, u, end in zip(f, legs.directions, legs.end))
    np.testing.assert_allclose(total, F, atol=1e-9 * (1 + np.abs(f).max()))


def test_symmetric_load_at_home():
    # A weight W hanging at the platform centre: by symmetry all legs carry the same push W / (6 u_z).
    W = 60.0
    f = sc.actuator_forces(B, P, SP.home, -sc.wrench_from_force([0, 0, -W], [0, 0, H]))
    uz = H / sc.leg_lengths(B, P, SP.home)[0]
    np.testing.assert_allclose(f, W / (6 * uz), rtol=1e-12)
    batch = sc.actuator_forces(B, P, np.stack([SP.home, SP.home]), np.zeros((2, 6)))
    assert batch.shape == (2, 6)


@pytest.mark.parametrize("psi", [math.pi / 2, -math.pi / 2])
@pytest.mark.parametrize("height", [0.5, 0.9, 1.6])
def test_fichter_singularity(psi, height):
    # Under the vertical screw V = (ẑ, λẑ) leg i has rate l̇_i·l_i = (b_i × R p_i)_z + λ·height
    # = RB·RP·sin(ψ ± β) + λ·height, β = 60° - AB - AP, the sign alternating between the two legs of a
    # pair. At ψ = ±90° both are ±RB·RP·cos β, so λ below makes every rate zero.
    T = turned(psi, height)
    lam = -math.sin(psi) * RB * RP * math.cos(math.pi / 3 - AB - AP) / height
    V = np.array([0, 0, 1.0, 0, 0, lam])
    L = sc.line_matrix(B, P, T)
    np.testing.assert_allclose(L.T @ V, 0, atol=1e-14)
    m = sc.singularity_measure(B, P, T)
    assert abs(m.determinant) < 1e-14
    assert m.condition > 1e12


def test_approaching_singularity():
    psi = np.radians([0, 30, 60, 80, 89, 89.9])
    m = sc.singularity_measure(B, P, np.stack([turned(p) for p in psi]))
    assert np.all(np.diff(m.condition) > 0)
    assert np.all(np.diff(np.abs(m.determinant)) < 0)
    # Resisting a pure torque about the vertical axis needs ever larger leg forces.
    F = [0, 0, 1.0, 0, 0, 0]
    peak = [np.abs(sc.actuator_forces(B, P, turned(p), F)).max() for p in psi]
    assert np.all(np.diff(peak) > 0)
    assert peak[-1] > 50 * peak[0]


def test_mobility():
    # Stewart platform with U-P-S legs: 14 links (ground, platform, 2 per leg), 18 joints.
    assert sc.mobility(14, [2, 1, 3] * 6) == 6
    assert sc.mobility(14, [3, 1, 3] * 6) == 12  # S-P-S legs: six idle leg spins counted as well
    assert sc.mobility(4, [1, 1, 1, 1], spatial=False) == 1  # planar four-bar
    assert sc.mobility(4, [1, 1, 1]) == 3  # 3R serial arm
    assert sc.mobility(4, [1, 1, 1], spatial=False) == 3
    assert sc.mobility(5, [1] * 5, spatial=False) == 2  # planar five-bar


def test_errors():
    with pytest.raises(ValueError, match="base_points"):
        sc.leg_lengths(np.zeros((5, 3)), P, SP.home)
    with pytest.raises(ValueError, match="T"):
        sc.leg_lengths(B, P, np.zeros((4, 4)))
    with pytest.raises(ValueError, match="wrench"):
        sc.actuator_forces(B, P, SP.home, np.zeros(5))
    with pytest.raises(ValueError, match="zero length"):
        sc.leg_lengths(B, B, np.eye(4))
    with pytest.raises(ValueError, match="base_radius"):
        sc.stewart_platform(base_radius=-1)
    with pytest.raises(ValueError, match="platform_angle"):
        sc.stewart_platform(platform_angle=2.0)
    with pytest.raises(ValueError, match="length"):
        sc.singularity_measure(B, P, SP.home, length=0)
    with pytest.raises(ValueError, match="n_links"):
        sc.mobility(0, [1])
    with pytest.raises(ValueError, match="joint_freedoms"):
        sc.mobility(4, [1, 7, 1])
    with pytest.raises(ValueError, match="joint_freedoms"):
        sc.mobility(4, [1, 4], spatial=False)
