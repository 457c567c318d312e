"""Untrusted robot files are read with bounded work: size, nesting, alias expansion, joint and screw counts and
URDF element counts are checked before the expensive step, and each refusal is one RobotFileError line that
names the file and the limit. Numbers follow one ASCII grammar; overflow and non-finite values are refused with
the file's name. Each hostile file is loaded in a child process with a time and memory limit (tests/limited.py),
so code without the bounds fails here instead of hanging the suite."""

from __future__ import annotations

import json

import numpy as np
import pytest

import screwcore as sc
from screwcore.robots import RobotFileError
from tests.limited import load_in_child

HOME = "home: [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
ONE_JOINT = "joints: [{name: j1, screw: [0,0,1,0,0,0]}]\n"
MAX_JOINTS = 64  # the limit on joints and screws
BIG_FILE = 11_000_000  # bytes: over every size limit of a robot file


def refused(outcome, *words):
    """The child answered in time with a one-line RobotFileError containing every word."""
    assert not outcome.timed_out, f"no answer in {outcome.seconds:.0f} s: the work is not bounded"
    assert not outcome.ok, "the hostile file loaded"
    assert outcome.type == "RobotFileError", f"{outcome.type}: {outcome.message[:300]}"
    assert "\n" not in outcome.message
    for w in words:
        assert w in outcome.message, outcome.message
    return outcome.message


def laughs(levels: int = 9, width: int = 9, leaf: str = "lol") -> str:
    """A YAML 'billion laughs': each anchor is a list of `width` aliases of the previous one."""
    lines = [f"l0: &l0 [{', '.join([leaf] * width)}]"]
    for i in range(1, levels):
        lines.append(f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * width)}]")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("where", ["name", "home"])
def test_yaml_alias_bomb_is_refused_quickly(tmp_path, where):
    text = laughs(leaf="lol" if where == "name" else "0") + (
        f"name: *l8\n{HOME}{ONE_JOINT}" if where == "name" else f"home: *l8\n{ONE_JOINT}"
    )
    assert len(text) < 1000
    path = tmp_path / "bomb.yaml"
    path.write_text(text)
    refused(load_in_child(path, timeout=30, memory=1 << 30), str(path), "alias")


def test_yaml_alias_cycle_is_a_clear_error(tmp_path):
    path = tmp_path / "cycle.yaml"
    path.write_text(f"home: &h [*h]\n{ONE_JOINT}")
    refused(load_in_child(path), str(path), "alias", "line 1")


@pytest.mark.parametrize("depth", [950, 100_000])
def test_deep_json_is_a_clear_error(tmp_path, depth):
    path = tmp_path / "deep.json"
    path.write_text('{"home": ' + "[" * depth + "]" * depth + ', "joints": []}')
    refused(load_in_child(path), str(path), "nest")


def test_deep_yaml_is_a_clear_error(tmp_path):
    path = tmp_path / "deep.yaml"
    path.write_text("home: " + "[" * 5000 + "]" * 5000 + "\n")
    refused(load_in_child(path), str(path), "nest")


def screw_list(n: int) -> dict:
    return {
        "home": np.eye(4).tolist(),
        "joints": [{"name": f"j{i}", "screw": [0, 0, 1, 0, 0, 0]} for i in range(n)],
    }


@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_screw_lists_are_limited_to_max_joints(tmp_path, suffix):
    ok = tmp_path / f"ok{suffix}"
    ok.write_text(json.dumps(screw_list(MAX_JOINTS)))  # JSON is YAML too
    assert sc.load_robot(ok).dof == MAX_JOINTS
    many = tmp_path / f"many{suffix}"
    many.write_text(json.dumps(screw_list(10_000)))
    refused(load_in_child(many), str(many), f"{MAX_JOINTS}", "joints")
    arrays = tmp_path / f"arrays{suffix}"
    arrays.write_text(json.dumps({"home": np.eye(4).tolist(), "S": [[0, 0, 1, 0, 0, 0]] * (MAX_JOINTS + 1)}))
    refused(load_in_child(arrays), str(arrays), f"{MAX_JOINTS}")


def test_dh_tables_are_limited_to_max_joints(tmp_path):
    path = tmp_path / "dh.json"
    path.write_text(json.dumps({"dh": {"convention": "standard", "joints": [{"a": 0.1}] * (MAX_JOINTS + 1)}}))
    refused(load_in_child(path), str(path), f"{MAX_JOINTS}")


def chain_urdf(n: int, extra: str = "") -> str:
    parts = ['<?xml version="1.0"?>', '<robot name="r">', '<link name="l0"/>']
    for i in range(n):
        parts.append(
            f'<link name="l{i + 1}"/><joint name="j{i}" type="revolute"><parent link="l{i}"/>'
            f'<child link="l{i + 1}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        )
    return "\n".join([*parts, extra, "</robot>"])


def test_a_thousand_joint_urdf_is_refused_before_the_expensive_step(tmp_path):
    path = tmp_path / "long.urdf"
    path.write_text(chain_urdf(1000))
    refused(load_in_child(path, timeout=30), str(path), "joint")


def test_a_urdf_chain_is_limited_to_max_joints(tmp_path):
    path = tmp_path / "chain.urdf"
    path.write_text(chain_urdf(MAX_JOINTS + 1))
    refused(load_in_child(path), str(path), f"{MAX_JOINTS}", "movable")
    path.write_text(chain_urdf(MAX_JOINTS))
    assert sc.load_robot(path).dof == MAX_JOINTS


def test_a_large_file_is_refused_before_it_is_parsed(tmp_path):
    path = tmp_path / "big.yaml"
    with open(path, "w") as f:
        f.write(HOME + ONE_JOINT + "# padding\n" * (BIG_FILE // 10))
    refused(load_in_child(path), str(path), "bytes")


def test_names_longer_than_the_limit_are_refused(tmp_path):
    path = tmp_path / "name.yaml"
    path.write_text(f"name: {'x' * 100}\n{HOME}{ONE_JOINT}")
    assert sc.load_robot(path).name == "x" * 100
    path.write_text(f"name: {'x' * 100_000}\n{HOME}{ONE_JOINT}")
    with pytest.raises(RobotFileError, match="name.*characters"):
        sc.load_robot(path)
    path.write_text(f"name: [a, b]\n{HOME}{ONE_JOINT}")
    with pytest.raises(RobotFileError, match="name"):
        sc.load_robot(path)
    long_joint = chain_urdf(1).replace('name="j0"', f'name="{"j" * 100_000}"')
    urdf = tmp_path / "name.urdf"
    urdf.write_text(long_joint)
    with pytest.raises(RobotFileError, match="name.*characters"):
        sc.load_robot(urdf)


OVERFLOWS = {  # a file whose numbers overflow once multiplied, and the start of its refusal after the path
    "huge.yaml": ("dh:\n  convention: standard\n  joints:\n    - {a: 1.0e+308}\n    - {a: 1.0e+308}\n", "dh.joints:"),
    "far.urdf": (chain_urdf(3).replace('xyz="0 0 0.1"', 'xyz="0 0 1e308"'), "line"),
}


@pytest.mark.parametrize("name", sorted(OVERFLOWS))
def test_a_file_whose_numbers_overflow_is_refused_naming_the_file_and_element(tmp_path, name):
    text, where = OVERFLOWS[name]
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(RobotFileError) as e:
        sc.load_robot(path)
    assert str(e.value).startswith(f"{path}: {where}") and "overflow" in str(e.value)


def test_a_huge_urdf_axis_normalises_to_a_unit_screw(tmp_path):
    path = tmp_path / "axis.urdf"
    path.write_text(chain_urdf(1).replace('<axis xyz="0 0 1"/>', '<axis xyz="1e308 0 0"/>'))
    robot = sc.load_robot(path)
    assert np.allclose(robot.screws[0, :3], [1.0, 0.0, 0.0])
    assert any("normalized" in w for w in robot.warnings)


@pytest.mark.parametrize("value", ["inf", "-inf", "Infinity", "1e999"])
def test_a_non_finite_urdf_limit_is_refused(tmp_path, value):
    path = tmp_path / "limit.urdf"
    path.write_text(chain_urdf(1).replace('lower="-1"', f'lower="{value}"'))
    with pytest.raises(RobotFileError, match="lower") as e:
        sc.load_robot(path)
    assert str(path) in str(e.value) and "line" in str(e.value)


@pytest.mark.parametrize("text", ["٣", "１", "1_0", "0x10", "٣.5", "nan"])
def test_numbers_in_urdf_files_are_ascii_decimals(tmp_path, text):
    path = tmp_path / "digits.urdf"
    path.write_text(chain_urdf(1).replace('xyz="0 0 0.1"', f'xyz="{text} 0 0.1"'))
    with pytest.raises(RobotFileError, match="origin"):
        sc.load_robot(path)


@pytest.mark.parametrize("text", ["٣", "１", "٣.5"])
def test_unicode_digits_are_not_numbers_in_yaml_or_json(tmp_path, text):
    for suffix in (".yaml", ".json"):
        path = tmp_path / f"digits{suffix}"
        path.write_text(
            json.dumps({**screw_list(1), "home": [[1, 0, 0, text], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})
        )
        with pytest.raises(RobotFileError, match="home"):
            sc.load_robot(path)
    yaml_path = tmp_path / "digits.yaml"
    yaml_path.write_text(f"{HOME}joints: [{{name: j1, screw: [0,0,1,0,{text},0]}}]\n")
    with pytest.raises(RobotFileError, match="screw"):
        sc.load_robot(yaml_path)


def test_parser_errors_do_not_quote_the_file(tmp_path):
    path = tmp_path / "secret.yaml"
    path.write_text(f"{HOME}{ONE_JOINT}password: [hunter2\n")
    with pytest.raises(RobotFileError) as e:
        sc.load_robot(path)
    assert "hunter2" not in str(e.value) and "line" in str(e.value)
    path = tmp_path / "secret.json"
    path.write_text('{"password": "hunter2" "x": 1}')
    with pytest.raises(RobotFileError) as e:
        sc.load_robot(path)
    assert "hunter2" not in str(e.value) and "line 1" in str(e.value)


XXE = """<?xml version="1.0"?>
<!DOCTYPE robot [<!ENTITY secret SYSTEM "file://{path}">]>
<robot name="&secret;"><link name="a"/><link name="b"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>
"""


def test_urdf_entities_and_dtds_are_not_read(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("hunter2")
    path = tmp_path / "xxe.urdf"
    path.write_text(XXE.format(path=secret))
    with pytest.raises(RobotFileError, match="DOCTYPE") as e:
        sc.load_robot(path)
    assert "hunter2" not in str(e.value)
    bomb = '<!DOCTYPE robot [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>'
    path.write_text(chain_urdf(1).replace('<?xml version="1.0"?>', '<?xml version="1.0"?>' + bomb))
    refused(load_in_child(path), str(path), "DOCTYPE")
