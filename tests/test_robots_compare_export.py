"""Two models of one robot compared (screwcore.robots.compare), and a robot exported as a screw list
(screwcore.robots.export) that loads back to the same fk. The disagreements are made by hand: an axis turned
by a known angle, a line moved by a known distance, a pitch added, a whole robot moved, a tool offset."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

import screwcore as sc
from screwcore import geometry
from screwcore.robots.compare import compare_robots, joint_differences
from screwcore.robots.export import export_screws
from tests.conftest import UR5_M, UR5_S
from tests.test_robots_loading import ARM3, DATA, random_configs


def ur5(screws=UR5_S, home=UR5_M, **kw) -> sc.Robot:
    n = len(screws)
    return sc.Robot(
        name=kw.pop("name", "ur5"),
        screws=screws,
        home=home,
        joint_names=kw.pop("names", [f"j{i + 1}" for i in range(n)]),
        joint_types=kw.pop("types", ["revolute"] * n),
        limits=kw.pop("limits", np.tile([-math.pi, math.pi], (n, 1))),
        joint_frames=np.tile(np.eye(4), (n + 1, 1, 1)),
        **kw,
    )


def rot(axis, angle) -> np.ndarray:
    return sc.exp_so3(np.asarray(axis, float) / np.linalg.norm(axis) * angle)


def test_identical_models_agree():
    c = compare_robots(ur5(), ur5(name="copy"))
    assert c.agree and not c.disagreeing and c.samples == 200
    assert c.position_error < 1e-12 and "agree" in c.verdict()


@given(st.integers(0, 5), st.floats(1e-4, 3.0))
def test_a_turned_axis_is_found_with_its_angle(k, angle):
    """Joint k's ω turned by `angle` about a direction ⟂ ω, through the same point q: the angle between the axes
    is that angle, the lines still meet (distance 0), and joint k is the one that disagrees."""
    S = UR5_S.copy()
    w, v = S[k, :3], S[k, 3:]
    q = np.cross(w, v)  # the point of the axis nearest the origin (|ω| = 1)
    perp = np.cross(w, [0.3, 0.5, 0.7])
    w2 = rot(perp, angle) @ w
    S[k] = np.concatenate([w2, -np.cross(w2, q)])
    c = compare_robots(ur5(), ur5(S))
    d = c.joints[k]
    assert d.angle == pytest.approx(angle, abs=1e-9) and d.distance < 1e-9
    assert c.disagreeing == [k] and not c.agree and f"joint {k + 1} (j{k + 1}) disagrees" in c.verdict()


@given(st.integers(0, 5), st.floats(1e-4, 1.0))
def test_a_moved_line_is_found_with_its_distance(k, dist):
    S = UR5_S.copy()
    w = S[k, :3]
    n = np.cross(w, [0.3, 0.5, 0.7])
    n /= np.linalg.norm(n)
    S[k, 3:] -= np.cross(w, dist * n)  # the axis moved by dist along n ⟂ ω
    d = joint_differences(ur5(), ur5(S))[k]
    assert d.distance == pytest.approx(dist, rel=1e-9) and d.angle < 1e-12
    assert any("lines" in r for r in d.reasons)


def test_pitch_type_and_joint_count_differences():
    S = UR5_S.copy()
    S[2, 3:] += 0.05 * S[2, :3]  # pitch 0.05
    c = compare_robots(ur5(), ur5(S))
    assert c.joints[2].pitch_b == pytest.approx(0.05) and c.disagreeing == [2]
    P = UR5_S.copy()
    P[5] = [0, 0, 0, 0, 1, 0]
    types = ["revolute"] * 5 + ["prismatic"]
    d = compare_robots(ur5(), ur5(P, types=types)).joints[5]
    assert "types revolute and prismatic" in d.reasons and math.isnan(d.distance)
    short = compare_robots(ur5(), ur5(UR5_S[:5]))
    assert not short.agree and "6 joints" in short.verdict() and "5" in short.verdict()


def test_a_robot_moved_as_a_whole_is_named_as_a_base_offset():
    X = np.eye(4)
    X[:3, :3], X[:3, 3] = rot([0, 0, 1], 0.4), [0.2, -0.1, 0.05]
    moved = ur5(sc.transform_twist(X, UR5_S), X @ UR5_M)
    c = compare_robots(ur5(), moved)
    assert len(c.disagreeing) >= 5 and c.base_offset is not None
    np.testing.assert_allclose(c.base_offset, X, atol=1e-12)
    theta = random_configs(moved, 10)
    np.testing.assert_allclose(moved.fk(theta), X @ ur5().fk(theta), atol=1e-12)  # what the offset means
    assert "constant base offset" in c.verdict() and "22.9°" in c.verdict()


def test_a_different_tool_frame_is_named_as_a_tool_offset():
    Y = np.eye(4)
    Y[:3, 3] = [0, 0, 0.1]
    c = compare_robots(ur5(), ur5(home=UR5_M @ Y))
    assert not c.disagreeing and c.position_error == pytest.approx(0.1)
    np.testing.assert_allclose(c.tool_offset, Y, atol=1e-12)
    assert "constant tool offset (0.1 m, 0°)" in c.verdict()


def test_shipped_panda_dh_and_example_urdf_are_one_arm():
    pytest.importorskip("yourdfpy")
    try:
        urdf = sc.load_robot("example:panda", meshes=False)
    except sc.RobotFileError:
        pytest.skip("example-robot-data not installed")
    c = compare_robots(urdf, sc.load_robot("panda"))
    assert c.agree, c.verdict()
    hand = compare_robots(sc.load_robot("example:panda", tip_link="panda_hand", meshes=False), sc.load_robot("panda"))
    assert not hand.disagreeing and hand.tool_offset is not None
    assert hand.orientation_error == pytest.approx(math.pi / 4, abs=1e-9)  # panda_hand is turned 45° about z


def test_line_helpers_against_closed_forms():
    assert geometry.line_distance([0, 0, 0], [1, 0, 0], [0, 0, 2], [0, 1, 0]) == pytest.approx(2)
    assert geometry.line_distance([0, 0, 0], [1, 0, 0], [5, 3, 4], [-2, 0, 0]) == pytest.approx(5)
    assert geometry.line_angle([1, 0, 0], [-1, 1e-9, 0]) == pytest.approx(math.pi)
    a, b = geometry.clip_line([0.5, 0, 0], [1, 1, 0], [-1, -1, -1], [1, 1, 1])
    np.testing.assert_allclose([a, b], [[-0.5, -1, 0], [1, 0.5, 0]])
    a, b = geometry.clip_line([0, 0, 5], [1, 0, 0], [-1, -1, -1], [1, 1, 1], min_length=0.4)
    np.testing.assert_allclose([a, b], [[-0.2, 0, 5], [0.2, 0, 5]])


# -- export ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("source", ["ur5", "panda", "scara_cobra600", ARM3, DATA / "prismatic.urdf"])
@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_export_loads_back_to_the_same_fk(tmp_path, source, suffix):
    robot = sc.load_robot(source, meshes=False) if str(source).endswith(".urdf") else sc.load_robot(source)
    out = export_screws(robot, tmp_path / f"out{suffix}")
    back = sc.load_robot(out)
    theta = random_configs(robot, 100)
    np.testing.assert_array_equal(back.fk(theta), robot.fk(theta))  # the same floats, so the same fk
    assert back.joint_names == robot.joint_names and back.joint_types == robot.joint_types
    assert back.continuous == robot.continuous
    finite = np.isfinite(robot.limits).all(axis=1)
    np.testing.assert_array_equal(back.limits[finite], robot.limits[finite])
    data = json.loads(out.read_text()) if suffix == ".json" else yaml.safe_load(out.read_text())
    assert set(data) >= {"home", "joints", "name", "frame"} and len(data["joints"]) == robot.dof
    assert {"name", "type", "screw", "limits"} <= set(data["joints"][0])


def test_export_refuses_another_suffix_and_writes_continuous_joints(tmp_path):
    with pytest.raises(ValueError, match=r"\.yaml, \.yml or \.json"):
        export_screws(sc.load_robot("ur5"), tmp_path / "out.txt")
    r = dataclasses.replace(ur5(), continuous=[True] + [False] * 5)
    back = sc.load_robot(export_screws(r, tmp_path / "c.yaml"))
    assert back.continuous[0] and np.isinf(back.limits[0]).all()
