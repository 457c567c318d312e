"""Screw lint: each rule fires on a crafted bad file, with the joint and the numbers, and stays silent on a
good one; singularity_report names the dependent joints and the geometric reason."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

import screwcore as sc
from screwcore.robots import lint, lint_robot, reference_error, singularity_report

# A 3R + P arm that is not singular at home (rank 4): z through the origin, y through (0, 0, 0.5),
# x through (0, 0.3, 0.5), and a slide along z. v = -ω × q by hand.
GOOD = {
    "name": "good",
    "home": [[1, 0, 0, 0.2], [0, 1, 0, 0.3], [0, 0, 1, 0.5], [0, 0, 0, 1]],
    "joints": [
        {"name": "j1", "type": "revolute", "screw": [0, 0, 1, 0, 0, 0], "limits": [-3, 3]},
        {"name": "j2", "type": "revolute", "screw": [0, 1, 0, -0.5, 0, 0], "limits": [-2, 2]},
        {"name": "j3", "type": "revolute", "screw": [1, 0, 0, 0, 0.5, -0.3], "limits": [-2, 2]},
        {"name": "j4", "type": "prismatic", "screw": [0, 0, 0, 0, 0, 1], "limits": [0, 0.4]},
    ],
}


def load(tmp_path, data, name="robot.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return sc.load_robot(path)


def variant(**changes):
    """GOOD with joints[i][key] = value for changes 'i_key' = value, or home = value."""
    data = copy.deepcopy(GOOD)
    for k, v in changes.items():
        if k == "home":
            data["home"] = v
        else:
            i, key = k.split("_", 1)
            if v is None:
                data["joints"][int(i)].pop(key)
            else:
                data["joints"][int(i)][key] = v
    return data


def test_good_file_is_silent(tmp_path):
    robot = load(tmp_path, GOOD)
    assert lint(robot) == [] and lint_robot(robot) == []
    assert robot.warnings == []
    assert not singularity_report(robot, np.zeros(4)).singular


CASES = {
    "omega-unit": (variant(**{"0_screw": [0, 0, 2, 0, 0, 0]}), "error", "j1", ["|ω| = 2"]),
    "revolute-pitch": (variant(**{"1_screw": [0, 1, 0, -0.5, 0.1, 0]}), "error", "j2", ["h = ω·v/|ω|² = 0.1", "not ⟂"]),
    "prismatic-omega": (variant(**{"3_screw": [0, 0, 0.5, 0, 0, 1]}), "error", "j4", ["ω = [0. , 0. , 0.5]", "0.5"]),
    "prismatic-unit": (variant(**{"3_screw": [0, 0, 0, 0, 0, 2]}), "error", "j4", ["|v| = 2"]),
    "zero-screw": (variant(**{"2_screw": [0, 0, 0, 0, 0, 0]}), "error", "j3", ["is zero"]),
    "limits-inverted": (variant(**{"1_limits": [1.5, -1.5]}), "error", "j2", ["lower = 1.5 > upper = -1.5 rad"]),
    "limits-missing": (variant(**{"3_limits": None}), "warning", "j4", ["no joint limits", "inf"]),
    "singular-home": (
        variant(**{"2_screw": [0, 0, 1, 0, 0, 0]}),
        "warning",
        None,
        ["joints 1 and 3 (j1, j3)", "same axis", "rank 3 of 4"],
    ),
    "duplicate-name": (variant(**{"2_name": "j1"}), "warning", "j1", ["2 joints share this name"]),
}


@pytest.mark.parametrize("rule", sorted(CASES))
def test_each_rule_fires_alone_on_its_crafted_file(tmp_path, rule):
    data, severity, joint, parts = CASES[rule]
    findings = [f for f in lint(load(tmp_path, data)) if not (rule == "zero-screw" and f.rule == "singular-home")]
    assert [f.rule for f in findings] == [rule], findings  # (a zero screw also makes home singular)
    f = findings[0]
    assert f.severity == severity and f.joint == joint
    for part in parts:
        assert part in f.message, f"{part!r} not in {f.message!r}"
    assert rule in str(f) and severity in str(f)


@pytest.mark.parametrize(
    "home, part",
    [
        ([[1.1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "max |RᵀR − I| = 0.21"),
        ([[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "det R = -1"),
        ([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]], "last row"),
    ],
)
def test_home_not_in_se3_loads_and_is_reported(tmp_path, home, part):
    robot = load(tmp_path, variant(home=home))
    findings = lint(robot)
    assert [f.rule for f in findings if f.severity == "error"] == ["home-se3"]
    assert part in findings[0].message and "M is not in SE(3)" in findings[0].message
    assert len(robot.warnings) == 1 and "home" in robot.warnings[0] and part in robot.warnings[0]
    with pytest.raises(ValueError):
        robot.fk(np.zeros(4))


def test_errors_sort_before_warnings(tmp_path):
    data = variant(**{"0_screw": [0, 0, 2, 0, 0, 0], "3_limits": None})
    assert [f.severity for f in lint(load(tmp_path, data))] == ["error", "warning"]


def test_continuous_joint_has_no_missing_limit_warning(tmp_path):
    robot = load(tmp_path, variant(**{"0_type": "continuous", "0_limits": None}))
    assert lint(robot) == []


@pytest.mark.parametrize("name", sorted(sc.shipped_robots()))
def test_shipped_robots_have_no_lint_errors(name):
    assert [f for f in lint(sc.load_robot(name)) if f.severity == "error"] == []


unit = st.lists(st.floats(-1, 1), min_size=3, max_size=3).map(np.array).filter(lambda w: np.linalg.norm(w) > 0.1)
point = st.lists(st.floats(-1, 1), min_size=3, max_size=3).map(np.array)


@given(w=unit, q=point, h=st.floats(-2, 2))
def test_pitch_rule_measures_the_pitch(tmp_path_factory, w, q, h):
    """S = (ω̂, -ω̂ × q + h ω̂): the rule fires iff |h| > 1e-6 and reports h."""
    w = w / np.linalg.norm(w)
    screw = [float(x) for x in (*w, *(-np.cross(w, q) + h * w))]
    data = {"home": np.eye(4).tolist(), "joints": [{"name": "a", "screw": screw, "limits": [-1, 1]}]}
    findings = [f for f in lint(load(tmp_path_factory.mktemp("p"), data)) if f.rule != "singular-home"]
    if abs(h) > 1e-5:
        assert [f.rule for f in findings] == ["revolute-pitch"]
        reported = float(findings[0].message.split("= ")[2].split(" ")[0])
        assert reported == pytest.approx(h, rel=1e-5, abs=1e-9)
    elif abs(h) < 1e-7:
        assert findings == []


# ---- singularity_report ---------------------------------------------------------------------------------


def ur5():
    return sc.load_robot("ur5")


def matrix_rank(A):
    return np.linalg.matrix_rank(A / np.linalg.norm(A, axis=0), tol=1e-8)


def test_ur5_generic_configuration_is_not_singular():
    rep = singularity_report(ur5(), [0.3, -0.8, 1.1, 0.4, 0.7, -0.2])
    assert not rep.singular and rep.rank == 6 and rep.dependent == [] and "not singular" in rep.message


@given(st.lists(st.floats(0.2, 1.3), min_size=5, max_size=5))
def test_ur5_wrist_singularity_at_theta5_zero(t):
    """θ5 = 0: wrist_1 and wrist_3 axes become parallel to the (always parallel) shoulder_lift and elbow
    axes; four parallel axes span only three twist directions."""
    robot = ur5()
    theta = np.array([t[0], -t[1], t[2], t[3], 0.0, t[4]])
    rep = singularity_report(robot, theta)
    assert rep.singular and rep.rank == 5
    assert rep.groups == [[1, 2, 3, 5]] and rep.dependent == [1, 2, 3, 5]
    assert "wrist_1" in rep.message and "wrist_3" in rep.message and "parallel axes" in rep.message
    J = robot.jacobian(theta)
    assert matrix_rank(J[:, [1, 2, 3, 5]]) == 3
    for drop in range(4):
        keep = [j for k, j in enumerate([1, 2, 3, 5]) if k != drop]
        assert matrix_rank(J[:, keep]) == 3


def test_ur5_elbow_singularity_when_arm_is_straight():
    rep = singularity_report(ur5(), [0.3, -0.8, 0.0, 0.4, 0.7, -0.2])
    assert rep.groups == [[1, 2, 3]]
    assert "parallel axes and lie in one plane" in rep.message and "elbow" in rep.message


def test_panda_home_has_collinear_joints_1_3_5():
    rep = singularity_report(sc.load_robot("panda"), np.zeros(7))
    assert rep.singular and rep.dependent == [0, 2, 4]
    assert "joints 1, 3 and 5" in rep.message and "same axis" in rep.message


def screw_list(tmp_path, screws, types=None):
    n = len(screws)
    joints = [
        {"name": f"s{i + 1}", "type": (types or ["revolute"] * n)[i], "screw": list(map(float, s)), "limits": [-1, 1]}
        for i, s in enumerate(screws)
    ]
    return load(tmp_path, {"home": np.eye(4).tolist(), "joints": joints})


def test_four_axes_through_one_point(tmp_path):
    p = np.array([0.1, 0.2, 0.3])
    dirs = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]) / np.array([[1], [1], [1], [np.sqrt(3)]])
    robot = screw_list(tmp_path, [[*w, *(-np.cross(w, p))] for w in dirs])
    rep = singularity_report(robot, np.zeros(4))
    assert rep.groups == [[0, 1, 2, 3]] and "meeting at one point [0.1, 0.2, 0.3]" in rep.message


def test_parallel_prismatic_joints(tmp_path):
    robot = screw_list(
        tmp_path, [[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0], [0, 0, 0, 1, 0, 0]], ["revolute", "prismatic", "prismatic"]
    )
    rep = singularity_report(robot, np.zeros(3))
    assert rep.groups == [[1, 2]] and "translate along parallel directions" in rep.message


def test_generic_dependency_gives_the_combination(tmp_path):
    """S3 ∝ S1 + S2 with S2 of pitch 0.3 (three dependent zero-pitch lines would be a planar pencil)."""
    s1 = np.array([0, 0, 1, 0, 0, 0.0])
    s2 = np.array([1, 0, 0, 0.3, 0.5, 0.0])
    s3 = (s1 + s2) / np.linalg.norm((s1 + s2)[:3])
    robot = screw_list(tmp_path, [s1, s2, s3])
    rep = singularity_report(robot, np.zeros(3))
    assert rep.groups == [[0, 1, 2]] and "linearly dependent screws" in rep.message and "Ŝ3" in rep.message


# ---- POE against the file's own kinematics --------------------------------------------------------------

DATA = __import__("pathlib").Path(__file__).parent / "data" / "robots"


@pytest.mark.parametrize("source", ["panda", "scara_cobra600", str(DATA / "arm_pkg" / "urdf" / "arm3.urdf")])
def test_reference_error_is_zero_and_a_wrong_screw_shows(source):
    robot = sc.load_robot(source, meshes=False) if source.endswith(".urdf") else sc.load_robot(source)
    theta = np.random.default_rng(3).uniform(-1, 1, (20, robot.dof)) * 0.5
    dp, dr = reference_error(robot, theta)
    assert dp.shape == dr.shape == (20,) and dp.max() < 1e-9 and dr.max() < 1e-9
    assert np.allclose(robot.screws[0, :3], [0, 0, 1])
    robot.screws[0, 3:] += [0.0, 0.02, 0.0]  # joint 1's axis (along z) moved 2 cm in x: still a valid screw
    assert [f for f in lint(robot) if f.severity == "error"] == []  # lint cannot see it ...
    dp, dr = reference_error(robot, theta)  # ... the file's own kinematics does: |Δp| = 2 · 0.02 · |sin(θ1/2)|
    np.testing.assert_allclose(dp, 0.04 * np.abs(np.sin(theta[:, 0] / 2)), atol=1e-9)
    assert dr.max() < 1e-9


def test_reference_error_needs_a_reference():
    with pytest.raises(ValueError, match="no reference"):
        reference_error(sc.load_robot("ur5"), np.zeros(6))


def test_urdf_limit_without_bounds_defaults_to_zero_and_is_reported(tmp_path):
    path = tmp_path / "r.urdf"
    path.write_text(
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
        '<child link="b"/><axis xyz="0 0 1"/><limit effort="1" velocity="1"/></joint></robot>'
    )
    robot = sc.load_robot(path)
    np.testing.assert_array_equal(robot.limits, [[0.0, 0.0]])
    assert [(f.rule, f.joint) for f in lint(robot)] == [("limits-inverted", "j")]
