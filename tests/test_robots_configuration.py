"""configuration and tool_jacobian: the same as Robot.frames, fk, jacobian and jacobian_tool, and the tool Jacobian's
linear rows give the tool origin's velocity by central differences of fk."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import screwcore as sc
from screwcore.robots import configuration as config
from screwcore.robots.configuration import tool_jacobian

ROBOTS = {name: sc.load_robot(name) for name in ("ur5", "panda", "planar_3r", "scara_cobra600")}


def configuration(robot):
    return st.lists(st.floats(-3.0, 3.0, allow_nan=False), min_size=robot.dof, max_size=robot.dof).map(np.array)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@given(data=st.data())
def test_configuration_frames_equal_robot_frames(name, data):
    robot = ROBOTS[name]
    theta = data.draw(configuration(robot))
    frames = config.configuration(robot, theta).frames
    assert frames.shape == (robot.dof + 1, 4, 4)
    assert np.allclose(frames, robot.joint_frames_at(theta), atol=1e-12)
    assert np.allclose(frames[-1], robot.fk(theta), atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@given(data=st.data())
def test_tool_jacobian_equals_jacobian_tool_and_finite_differences(name, data):
    robot = ROBOTS[name]
    theta = data.draw(configuration(robot))
    rates = data.draw(configuration(robot)) / 3.0
    T, J_s = robot.fk_jacobian(theta)
    J = tool_jacobian(J_s, T)
    assert np.allclose(J, sc.jacobian_tool(robot.home, robot.screws, theta), atol=1e-12)
    h = 1e-6
    p_dot = (robot.fk(theta + h * rates)[:3, 3] - robot.fk(theta - h * rates)[:3, 3]) / (2 * h)
    assert np.allclose(J[3:] @ rates, p_dot, atol=1e-6)
    assert np.allclose(J[:3], J_s[:3])


def test_zero_joint_robot_and_bad_shapes():
    M = np.eye(4)
    M[:3, 3] = (0.1, 0.2, 0.3)
    fixed = sc.Robot(
        name="fixed",
        screws=np.zeros((0, 6)),
        home=M,
        joint_names=[],
        joint_types=[],
        limits=np.zeros((0, 2)),
        joint_frames=M[None],
    )
    assert np.array_equal(config.configuration(fixed, np.zeros(0)).frames, M[None])
    robot = ROBOTS["ur5"]
    with pytest.raises(ValueError, match="theta"):
        config.configuration(robot, np.zeros(5))
    with pytest.raises(ValueError, match="one configuration"):
        config.configuration(robot, np.zeros((2, 6)))
    with pytest.raises(ValueError, match="J_s"):
        tool_jacobian(np.zeros((5, 6)), np.eye(4))


@pytest.mark.parametrize("name", sorted(ROBOTS))
@given(data=st.data())
def test_configuration_equals_the_separate_functions(name, data):
    robot = ROBOTS[name]
    theta = data.draw(configuration(robot))
    c = config.configuration(robot, theta)
    assert np.allclose(c.motions, sc.exp_se3(robot.screws * theta[:, None]), atol=1e-12)
    assert np.allclose(c.frames, robot.joint_frames_at(theta), atol=1e-12)
    assert np.allclose(c.T, robot.fk(theta), atol=1e-12)
    assert np.allclose(c.J_s, robot.jacobian(theta), atol=1e-12)
    assert np.allclose(c.singular_values, np.linalg.svd(robot.jacobian(theta), compute_uv=False), atol=1e-12)
    # nesting: frame k's pose is the product of the motions of joints 1..k+1 times its home pose
    P = np.eye(4)
    for k in range(robot.dof):
        P = P @ c.motions[k]
        assert np.allclose(P @ robot.joint_frames[k], c.frames[k], atol=1e-12)
    R, radii = c.ellipsoid
    J_tool = sc.jacobian_tool(robot.home, robot.screws, theta)
    J_v = J_tool[3:]
    assert np.allclose(R @ np.diag(radii**2) @ R.T, J_v @ J_v.T, atol=1e-10)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.linalg.det(R) > 0
    assert np.all(np.diff(radii) >= 0)
    lengths = np.sort(np.linalg.norm(sc.manipulability(J_tool).linear_axes, axis=-2))
    assert np.allclose(radii, lengths, atol=1e-9)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@given(data=st.data())
def test_axis_points_follow_the_joint_frames_onto_the_current_axes(name, data):
    from screwcore import geometry

    robot = ROBOTS[name]
    theta = data.draw(configuration(robot))
    local = config.axis_points(robot)
    frames = robot.joint_frames_at(theta)
    J = robot.jacobian(theta)
    for i in range(robot.dof):
        q = frames[i, :3, :3] @ local[i] + frames[i, :3, 3]
        ax = sc.screw_axis(J[:, i])
        origin = frames[i, :3, 3]
        if np.isinf(ax.pitch):
            assert np.allclose(q, origin, atol=1e-12)
        else:  # on the current axis, and the nearest such point to the frame origin
            assert np.allclose(q, geometry.nearest_axis_point(ax.point, ax.direction, origin), atol=1e-9)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@given(data=st.data())
def test_one_singular_verdict_for_every_readout(name, data):
    """configuration, manipulability, singularity_report and is_singular say the same about one pose, and
    J_b is Ad_{T⁻¹} J_s (= jacobian_body with the body screws)."""
    from screwcore.robots import singularity_report

    robot = ROBOTS[name]
    theta = data.draw(configuration(robot))
    if data.draw(st.booleans()):  # often exactly at a home-like pose, where shipped arms are singular
        theta = np.where(np.arange(robot.dof) % 2 == 0, 0.0, theta)
    c = config.configuration(robot, theta, body=True)
    m = sc.manipulability(c.J_s)
    report = singularity_report(robot, theta)
    assert c.singular == bool(m.singular) == report.singular == bool(sc.kinematics.is_singular(c.J_s))
    assert c.rank == int(m.rank) == report.rank
    assert (c.condition == np.inf) == c.singular and (m.condition == np.inf) == c.singular
    if not c.singular:
        assert c.condition == pytest.approx(c.singular_values[0] / c.singular_values[-1])
    assert np.allclose(c.J_b, sc.jacobian_body(robot.body_screws, theta), atol=1e-12)
    assert config.configuration(robot, theta).J_b is None


@given(st.integers(0, 2**32 - 1), st.integers(1, 8), st.integers(0, 7))
def test_the_singular_rule_does_not_depend_on_column_lengths(seed, n, dependent):
    """Scaling a column of J by any factor in [1e-6, 1e6] leaves the rank and the verdict alone; making a
    column a combination of two others drops the rank by one exactly when J had full column rank."""
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(6, n))
    base = int(sc.kinematics.jacobian_rank(J))
    assert base == min(6, n)
    scaled = J * 10.0 ** rng.uniform(-6, 6, n)
    assert int(sc.kinematics.jacobian_rank(scaled)) == base
    if n >= 3:
        k = dependent % n
        others = [i for i in range(n) if i != k][:2]
        J[:, k] = J[:, others] @ rng.uniform(0.5, 2.0, 2)
        assert int(sc.kinematics.jacobian_rank(J)) == min(6, n - 1)
        assert bool(sc.kinematics.is_singular(J)) == (n <= 6)


def test_wrist_singularity_verdict_and_its_neighbourhood():
    """The UR5 at θ5 = 0 (joints 2, 3, 4, 6 parallel) is singular for every readout; 1e-3 rad away it is not."""
    robot = ROBOTS["ur5"]
    theta = np.array([0.3, -0.5, 0.7, 0.2, 0.0, 1.1])
    c = config.configuration(robot, theta)
    assert c.singular and c.rank == 5 and c.condition == np.inf
    theta[4] = 1e-3
    c = config.configuration(robot, theta)
    assert not c.singular and c.rank == 6 and np.isfinite(c.condition)
