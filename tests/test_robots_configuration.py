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
