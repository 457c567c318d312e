"""screwcore.geometry: the placement formulas the app draws with, checked by independent derivations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import screwcore as sc
from screwcore import geometry
from tests.screw_strategies import rotations, unit3, vec


@given(vec(3), unit3())
def test_axis_frame_is_a_pose_with_z_along_the_direction(p, d):
    T = geometry.axis_frame(p, d * 3.0)
    R = T[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.linalg.det(R) == pytest.approx(1.0)
    assert np.allclose(R[:, 2], d, atol=1e-12) and np.allclose(T[:3, 3], p)


def test_axis_frame_of_z_is_the_identity_and_batches():
    assert np.allclose(geometry.axis_frame([0, 0, 0], [0, 0, 2]), np.eye(4))
    T = geometry.axis_frame(np.zeros((4, 3)), np.eye(3)[[0, 1, 2, 0]])
    assert T.shape == (4, 4, 4) and np.allclose(T[:, :3, 2], np.eye(3)[[0, 1, 2, 0]])
    with pytest.raises(ValueError, match="direction"):
        geometry.axis_frame([0, 0, 0], [0, 0, 0])


@given(vec(3), unit3(), vec(3))
def test_nearest_axis_point_is_on_the_axis_and_perpendicular(p, d, r):
    n = geometry.nearest_axis_point(p, d, r)
    assert np.linalg.norm(np.cross(n - p, d)) < 1e-9
    assert abs(np.dot(r - n, d)) < 1e-9


@given(vec(3), unit3(), st.integers(2, 6), st.floats(0.1, 3.0))
def test_axis_grid_is_centred_and_symmetric_under_quarter_turns(p, d, n, extent):
    g = geometry.axis_grid(p, d, extent, n)
    assert g.shape == (n**3, 3)
    assert np.allclose(g.mean(axis=0), p, atol=1e-9)
    Rq = sc.exp_so3(d * math.pi / 2)
    turned = (g - p) @ Rq.T + p
    dist = np.linalg.norm(turned[:, None] - g[None], axis=-1).min(axis=1)
    assert dist.max() < 1e-9
    # an even n keeps every point off the axis
    if n % 2 == 0:
        assert np.linalg.norm(np.cross(g - p, d), axis=-1).min() > 1e-6


def test_axis_grid_rejects_bad_sizes():
    for n, e in ((0, 1.0), (2.5, 1.0), (3, 0.0), (3, math.nan)):
        with pytest.raises(ValueError):
            geometry.axis_grid([0, 0, 0], [0, 0, 1], e, n)


@given(st.floats(-1.0, 1.0), st.floats(0.1, 2.0), st.floats(-6, 6))
def test_screw_path_is_the_closed_form_helix(h, r, theta):
    # about z through (1, 0, 0): the point (1 + r, 0, 0) goes to (1 + r cos θ, r sin θ, hθ)
    S = sc.twist_from_screw([1, 0, 0], [0, 0, 1], h)
    ((x, y, z),) = geometry.screw_path(S, [1 + r, 0, 0], [theta])
    assert np.allclose([x, y, z], [1 + r * math.cos(theta), r * math.sin(theta), h * theta], atol=1e-9)


def test_screw_path_of_a_translation_is_a_line():
    S = np.array([0, 0, 0, 0, 2.0, 0])
    path = geometry.screw_path(S, [1, 1, 1], [0, 0.5, 1])
    assert np.allclose(path, [[1, 1, 1], [1, 2, 1], [1, 3, 1]])


@given(vec(3).filter(lambda f: np.linalg.norm(f) > 1e-2), vec(3), st.floats(-3, 3))
def test_wrench_axis_recovers_line_of_action_and_pitch(f, q, h):
    # a force f on the line through q plus the couple h·f (a wrench of pitch h about that line)
    F = sc.wrench_from_force(f, q, h * f)
    ax = geometry.wrench_axis(F)
    assert ax.pitch == pytest.approx(h, abs=1e-9)
    assert np.allclose(ax.direction, f / np.linalg.norm(f), atol=1e-9)
    assert np.linalg.norm(np.cross(ax.point - q, f)) < 1e-8 * max(1.0, np.linalg.norm(f))
    assert ax.magnitude == pytest.approx(np.linalg.norm(f))


def test_wrench_axis_of_a_pure_couple_and_zero():
    ax = geometry.wrench_axis([0, 0, 2.0, 0, 0, 0])
    assert math.isinf(ax.pitch) and np.allclose(ax.direction, [0, 0, 1]) and ax.magnitude == 2.0
    with pytest.raises(ValueError, match="zero wrench"):
        geometry.wrench_axis(np.zeros(6))


@given(vec(6, 1.0), st.integers(0, 10**6))
def test_twist_from_rates_matches_a_finite_difference_of_fk(rates, seed):
    robot = sc.load_robot("ur5")
    theta = np.random.default_rng(seed).uniform(-3, 3, 6)
    V = geometry.twist_from_rates(robot.jacobian(theta), rates)
    eps = 1e-6
    Tp, Tm = robot.fk(theta + eps * rates), robot.fk(theta - eps * rates)
    Vhat = (Tp - Tm) / (2 * eps) @ sc.inv_se3(robot.fk(theta))
    assert np.allclose(V[:3], [Vhat[2, 1], Vhat[0, 2], Vhat[1, 0]], atol=1e-6)
    assert np.allclose(V[3:], Vhat[:3, 3], atol=1e-6)


@given(rotations(), vec(3, 2.0).map(np.abs))
def test_ellipsoid_pose_rebuilds_the_axes(R, radii):
    A = R * radii  # columns: semi-axis vectors
    Rp, r = geometry.ellipsoid_pose(A)
    assert np.allclose(r, radii, atol=1e-9)
    assert np.linalg.det(Rp) == pytest.approx(1.0) and np.allclose(Rp.T @ Rp, np.eye(3), atol=1e-9)
    assert np.allclose((Rp * r) @ (Rp * r).T, A @ A.T, atol=1e-9)  # the same ellipsoid


@given(rotations(), vec(3), vec(3))
def test_to_frame_inverts_the_pose(R, t, p):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    assert np.allclose(R @ geometry.to_frame(T, p) + t, p, atol=1e-9)


@given(vec(6), vec(3), st.sampled_from([2, 3, 5]), st.floats(0.1, 3.0))
def test_helical_field_is_v_plus_omega_cross_p_on_the_axis_grid(V, near, n, extent):
    if np.linalg.norm(V) < 1e-3:
        return
    f = geometry.helical_field(V, near, extent, n)
    axis = sc.screw_axis(V)
    centre = geometry.nearest_axis_point(axis.point, axis.direction, near)
    grid = geometry.axis_grid(centre, axis.direction, extent, n)
    expected = sc.point_velocity(V, grid)  # v + ω × p, by screws.point_velocity
    speed = np.linalg.norm(expected, axis=-1)
    keep = speed > 1e-9 * speed.max()
    assert np.allclose(f.points, grid[keep], atol=1e-12)
    assert np.allclose(f.velocities, expected[keep], atol=1e-12)
    assert np.allclose(f.speed, speed[keep], atol=1e-12)
    assert f.axis.pitch == axis.pitch or (math.isinf(f.axis.pitch) and math.isinf(axis.pitch))


def test_helical_field_leaves_out_the_still_points_of_a_rotation():
    V = np.array([0.0, 0.0, 3.0, 0.0, -6.0, 0.0])  # the hinge about z through (2, 0, 0)
    f = geometry.helical_field(V, (2.0, 0.0, 0.0), 1.0, 3)  # odd n: the middle column lies on the axis
    assert len(f.points) == 27 - 3
    assert np.all(np.linalg.norm(f.points[:, :2] - [2.0, 0.0], axis=-1) > 0.5)
    with pytest.raises(ValueError, match="one twist"):
        geometry.helical_field(np.zeros((2, 6)) + 1.0, (0, 0, 0), 1.0, 3)


@given(vec(6))
def test_screw_axis_of_one_twist_equals_its_batched_value_bit_for_bit(V):
    if np.abs(V).max() < 1e-100:  # |ω|² and |v|² underflow to 0: the zero twist to both paths
        return
    for W in (V, V * np.array([0, 0, 0, 1, 1, 1.0]) + np.array([1e-14, 0, 0, 0, 0, 0])):
        one, batch = sc.screw_axis(W), sc.screw_axis(W[None])
        for a, b in zip(one, batch):
            assert np.array_equal(np.ravel(a), np.ravel(b))


@given(vec(3), vec(3))
def test_segment_poses_turn_z_onto_the_segment(a, b):
    from tests.scene_util import quat_matrix

    middle, q, length = geometry.segment_poses(a[None], b[None])
    assert np.allclose(middle[0], (a + b) / 2) and np.isclose(length[0], np.linalg.norm(b - a))
    assert np.isclose(np.linalg.norm(q[0]), 1.0)
    R = quat_matrix(q[0])
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(R), 1.0)
    if length[0] > 1e-9:
        assert np.allclose(R @ [0, 0, 1], (b - a) / length[0], atol=1e-9)


def test_segment_poses_of_the_degenerate_directions():
    z = np.zeros(3)
    _, q, length = geometry.segment_poses(np.array([z, z, z]), np.array([z, [0, 0, -2.0], [0, 0, 3.0]]))
    assert np.allclose(q, [[1, 0, 0, 0], [0, 1, 0, 0], [1, 0, 0, 0]]) and np.allclose(length, [0, 2, 3])


@pytest.mark.parametrize("tilt", [1e-3, 1e-6, 3e-8, 1e-12])
def test_segment_poses_near_the_antiparallel_direction(tilt):
    """A segment a hair's breadth from −z is turned onto itself, not snapped onto −z (a half turn about x
    would miss it by `tilt`)."""
    from tests.scene_util import quat_matrix

    d = np.array([math.sin(tilt), 0.0, -math.cos(tilt)])
    _, q, length = geometry.segment_poses(np.zeros((1, 3)), d[None])
    assert np.allclose(quat_matrix(q[0]) @ [0, 0, 1], d, atol=1e-15, rtol=0)
