"""Bad robot files: every case raises RobotFileError (a ValueError) with a one-line message naming the
file and the element; the CLI prints one line and exits 2, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import screwcore as sc
from screwcore.robots import example_data
from screwlab.cli import main

DATA = Path(__file__).parent / "data" / "robots"

LINK = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def urdf(body: str) -> str:
    return f'<?xml version="1.0"?>\n<robot name="bad">\n{body}\n</robot>\n'


ARM = '<link name="base"/><link name="arm"/>\n'
J1 = '<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>'
BAD_URDF = {
    "malformed_xml": ("<robot name='x'><link name='a'></robot>", ["malformed XML", "line"]),
    "not_robot": ('<?xml version="1.0"?><model name="x"/>', ["<model>", "expected <robot>"]),
    "unknown_joint_type": (
        urdf(ARM + '<joint name="j1" type="ball"><parent link="base"/><child link="arm"/></joint>'),
        ["joint 'j1'", "unknown joint type 'ball'", "line 4"],
    ),
    "non_numeric_origin": (
        urdf(
            ARM + '<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>'
            f'<origin xyz="0 a 0"/><axis xyz="0 0 1"/>{LINK}</joint>'
        ),
        ["joint 'j1'", 'xyz="0 a 0"', "origin"],
    ),
    "non_numeric_limit": (
        urdf(
            ARM + '<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>'
            '<axis xyz="0 0 1"/><limit lower="low" upper="1" effort="1" velocity="1"/></joint>'
        ),
        ["joint 'j1'", 'lower="low"'],
    ),
    "nan_limit": (
        urdf(ARM + f'{J1}<axis xyz="0 0 1"/><limit lower="nan" upper="1" effort="1" velocity="1"/></joint>'),
        ["joint 'j1'", 'lower="nan"'],
    ),
    "short_axis": (
        urdf(ARM + f'{J1}<axis xyz="0 1"/>{LINK}</joint>'),
        ["joint 'j1'", "axis", "3 finite numbers"],
    ),
    "zero_axis": (
        urdf(ARM + f'{J1}<axis xyz="0 0 0"/>{LINK}</joint>'),
        ["joint 'j1'", "zero"],
    ),
    "unknown_link": (
        urdf(ARM + '<joint name="j1" type="fixed"><parent link="base"/><child link="hand"/></joint>'),
        ["joint 'j1'", "'hand'", "names no link"],
    ),
    "missing_parent": (
        urdf(ARM + '<joint name="j1" type="fixed"><child link="arm"/></joint>'),
        ["joint 'j1'", "missing <parent"],
    ),
    "duplicate_link": (urdf('<link name="a"/><link name="a"/>'), ["link 'a' defined twice"]),
    "no_links": (urdf(""), ["no <link> elements"]),
    "box_without_size": (
        urdf('<link name="a"><visual><geometry><box/></geometry></visual></link>'),
        ["link 'a'", "<box size"],
    ),
}
FIXTURE_ERRORS = {
    "two_roots.urdf": ({}, ["several root links", "'base_a'", "'base_b'"]),
    "loop.urdf": ({}, ["loop", "link 'c'", "joint 'jc2'", "joint 'jc1'"]),
    "cycle.urdf": ({}, ["loop", "'p'", "'q'", "cycle"]),
    "mimic.urdf": ({"tip_link": "finger2"}, ["joint 'finger2_joint'", "mimic", "tip_link"]),
    "floating.urdf": ({}, ["joint 'free'", "floating joint", "base_link below it (e.g. 'body')"]),
    "planar.urdf": ({}, ["joint 'glide'", "planar joint"]),
    "prismatic.urdf": ({"tip_link": "nowhere"}, ["tip_link 'nowhere'", "no such link"]),
}
HOME = "home: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
BAD_MAPPINGS = {
    "malformed.yaml": ("joints: [1, 2\nhome: 3\n", ["malformed YAML", "line"]),
    "malformed.json": ('{"joints": [1, 2,]}', ["malformed JSON", "line 1"]),
    "list.yaml": ("- 1\n- 2\n", ["top level must be a mapping"]),
    "no_joints.yaml": (HOME, ["no 'joints'"]),
    "no_home.yaml": ("joints: [{screw: [0, 0, 1, 0, 0, 0]}]\n", ["missing 'home'"]),
    "unknown_type.yaml": (
        HOME + "joints: [{type: helical, screw: [0, 0, 1, 0, 0, 0.1]}]\n",
        ["joints[0].type", "helical"],
    ),
    "non_numeric_screw.yaml": (HOME + "joints: [{screw: [0, 0, one, 0, 0, 0]}]\n", ["joints[0].screw[2]", "'one'"]),
    "bool_screw.json": (
        '{"home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "joints": [{"screw": [0,0,true,0,0,0]}]}',
        ["joints[0].screw[2]", "True"],
    ),
    "short_screw.yaml": (HOME + "joints: [{screw: [0, 0, 1]}]\n", ["joints[0].screw", "shape (6,)"]),
    "ragged_home.yaml": (
        "home: [[1, 0], [0, 1, 0]]\njoints: [{screw: [0, 0, 1, 0, 0, 0]}]\n",
        ["home", "rows of different lengths"],
    ),
    "bad_limits.yaml": (
        HOME + "joints: [{screw: [0, 0, 1, 0, 0, 0], limits: [low, 1]}]\n",
        ["joints[0].limits[0]", "'low'"],
    ),
    "S_and_B.yaml": (HOME + "S: [[0, 0, 1, 0, 0, 0]]\nB: [[0, 0, 1, 0, 0, 0]]\n", ["either 'S'", "'B'"]),
    "names_count.yaml": (HOME + "S: [[0, 0, 1, 0, 0, 0]]\njoint_names: [a, b]\n", ["joint_names", "1 entries"]),
    "dh_convention.yaml": ("dh: {convention: craig, joints: [{a: 1}]}\n", ["dh.convention", "'craig'"]),
    "dh_non_numeric.yaml": (
        "dh: {convention: standard, joints: [{a: 1, alpha: pi/2}]}\n",
        ["dh.joints[0].alpha", "'pi/2'"],
    ),
    "dh_unknown_key.yaml": ("dh: {convention: standard, joints: [{a: 1, alpah: 0.5}]}\n", ["dh.joints[0]", "'alpah'"]),
    "dh_type.yaml": ("dh: {convention: modified, joints: [{a: 1, type: screw}]}\n", ["dh.joints[0].type", "'screw'"]),
    "dh_no_joints.yaml": ("dh: {convention: modified}\n", ["dh.joints"]),
    "huge.yaml": (
        HOME + "joints: [{screw: [0, 0, 1, 0, 0, 1" + "0" * 400 + "]}]\n",
        ["joints[0].screw[5]", "too large"],
    ),
    "robot.txt": ("hello", ["unknown robot file type '.txt'"]),
}


def assert_one_line_error(exc: pytest.ExceptionInfo, path: Path, parts: list[str]):
    msg = str(exc.value)
    assert isinstance(exc.value, ValueError)
    assert "\n" not in msg
    assert str(path) in msg or path.name in msg
    for part in parts:
        assert part in msg, f"{part!r} not in {msg!r}"


@pytest.mark.parametrize("case", sorted(BAD_URDF))
def test_bad_urdf(tmp_path, case):
    text, parts = BAD_URDF[case]
    path = tmp_path / f"{case}.urdf"
    path.write_text(text)
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path)
    assert_one_line_error(exc, path, parts)


@pytest.mark.parametrize("name", sorted(FIXTURE_ERRORS))
def test_refused_urdf_fixtures(name):
    kwargs, parts = FIXTURE_ERRORS[name]
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(DATA / name, **kwargs)
    assert_one_line_error(exc, DATA / name, parts)


@pytest.mark.parametrize("name", sorted(BAD_MAPPINGS))
def test_bad_yaml_json(tmp_path, name):
    text, parts = BAD_MAPPINGS[name]
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path)
    assert_one_line_error(exc, path, parts)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(tmp_path / "nope.urdf")
    assert_one_line_error(exc, tmp_path / "nope.urdf", ["no such file", "ur5"])
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(tmp_path)
    assert_one_line_error(exc, tmp_path, ["is a directory"])


def test_tip_not_below_base():
    path = DATA / "prismatic.urdf"
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path, base_link="hand", tip_link="finger")
    assert_one_line_error(exc, path, ["tip_link 'finger' is not below base_link 'hand'"])


def test_base_and_tip_only_for_trees_of_links():
    with pytest.raises(sc.RobotFileError, match="URDF, xacro and MJCF files only"):
        sc.load_robot("ur5", tip_link="x")


def test_not_utf8(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_bytes(b"home: \xff\xfe\n")
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path)
    assert_one_line_error(exc, path, ["not UTF-8"])


# ---- the CLI: screwlab robot PATH --check ----------------------------------------------------------------


def run_check(capsys, *args):
    code = main(["robot", *map(str, args), "--check"])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


@pytest.mark.parametrize("name", sorted(sc.shipped_robots()))
def test_check_shipped_robots_exit_0(capsys, name):
    code, out, err = run_check(capsys, name)
    assert code == 0 and err == ""
    assert "0 errors" in out


def test_check_lint_error_exits_1(tmp_path, capsys):
    path = tmp_path / "bent.yaml"
    path.write_text(HOME + "joints: [{name: bent, screw: [0, 0, 2, 0, 0, 0], limits: [-1, 1]}]\n")
    code, out, err = run_check(capsys, path)
    assert code == 1
    assert "error: joint 'bent': |ω| = 2" in out and "1 error" in out


@pytest.mark.parametrize("case", ["malformed_xml", "unknown_joint_type", "non_numeric_origin"])
def test_check_load_error_is_one_line_and_exit_2(tmp_path, capsys, case):
    path = tmp_path / f"{case}.urdf"
    path.write_text(BAD_URDF[case][0])
    code, out, err = run_check(capsys, path)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and path.name in err


def test_check_missing_file_exit_2(capsys, tmp_path):
    code, out, err = run_check(capsys, tmp_path / "absent.urdf")
    assert code == 2 and "absent.urdf" in err and len(err.strip().splitlines()) == 1


def test_check_urdf_with_base_and_tip(capsys):
    code = main(["robot", str(DATA / "prismatic.urdf"), "--check", "--tip-link", "finger"])
    out, _ = capsys.readouterr()
    assert code == 0 and "(base → finger): 2 joints (1 revolute, 1 prismatic)" in out


def test_check_reports_loader_warnings(capsys):
    code, out, _ = run_check(capsys, DATA / "arm_pkg" / "urdf" / "arm3.urdf")
    assert code == 0 and "warning: " in out and "link 'link3': mesh 'package://arm_pkg/meshes/missing.stl'" in out
    assert "[load]" in out


def test_check_example_without_package(capsys, monkeypatch):
    monkeypatch.setattr(example_data, "example_data_dir", lambda: None)
    code, out, err = run_check(capsys, "example:ur5")
    assert code == 2 and "pip install example-robot-data" in err


SOURCES = {
    ".urdf": (DATA / "prismatic.urdf").read_text(),
    ".yaml": sc.shipped_robots()["scara_cobra600"].read_text(),
    ".json": '{"home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], '
    '"joints": [{"screw": [0,0,1,0,0,0], "limits": [-1,1]}]}',
}
edit = st.tuples(
    st.floats(0, 1, exclude_max=True),
    st.sampled_from(["delete", "replace", "insert"]),
    st.sampled_from(list(' <>/="0.-e1x:,[]{}\n')),
)


@settings(max_examples=150)
@given(suffix=st.sampled_from(sorted(SOURCES)), edits=st.lists(edit, min_size=1, max_size=4))
def test_corrupted_files_give_robot_file_errors_only(tmp_path_factory, suffix, edits):
    """Random edits of good files either still load (and lint) or raise RobotFileError: nothing else."""
    text = list(SOURCES[suffix])
    for where, op, ch in edits:
        i = int(where * len(text))
        if op == "delete":
            del text[i]
        elif op == "replace":
            text[i] = ch
        else:
            text.insert(i, ch)
    path = tmp_path_factory.mktemp("fuzz") / f"robot{suffix}"
    path.write_text("".join(text))
    try:
        robot = sc.load_robot(path, meshes=False)
    except sc.RobotFileError as exc:
        assert "\n" not in str(exc) and path.name in str(exc)
    else:
        sc.robots.lint(robot)
