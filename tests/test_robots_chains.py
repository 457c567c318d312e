"""Which chain of a tree: the default tip is the arm's flange, not a gripper's finger (screwcore.robots.chains),
tested on every robot of example-robot-data and on small trees built here; another chain of the same file is
taken without reading the file or its meshes again."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import screwcore as sc
from screwcore.robots import chains, example_robots
from screwcore.robots.urdf import MOVABLE, UrdfFile, path_joints, refused
from tests.test_robots_loading import ARM3, assert_fk_matches_reference, needs_examples

GRIPPER_WORD = re.compile(r"finger|gripper|jaw|thumb|knuckle|claw", re.I)

# The flange each arm of example-robot-data ends at, as its maker names it (the issue: panda → panda_hand or
# panda_link8, ur5 → tool0 or ee_link).
FLANGES = {
    "panda": {"panda_link8", "panda_hand"},
    "panda_collision": {"panda_link8", "panda_hand"},
    "ur3": {"tool0", "ee_link"},
    "ur5": {"tool0", "ee_link"},
    "ur10": {"tool0", "ee_link"},
    "ur5_gripper": {"tool0", "ee_link"},
    "ur3_gripper": {"tool0", "ee_link"},
    "kinova": {"j2s6s200_end_effector"},
    "xarm7": {"link_eef"},
    "z1": {"link06"},
    "b1-z1": {"link06"},
    "tiago": {"arm_tool_link"},
    "tiago_no_hand": {"arm_tool_link", "wrist_ft_tool_link"},
    "talos_left_arm": {"wrist_left_ft_tool_link", "arm_left_7_link"},
    "baxter": {"left_hand_link", "right_hand_link", "left_hand", "right_hand"},
    "pr2": {"r_wrist_roll_link", "l_wrist_roll_link", "r_gripper_palm_link", "l_gripper_palm_link"},
}


def default_chain(path: Path):
    f = UrdfFile(path)
    tip = f.default_tip()
    return f, tip, path_joints(f.parent_joint, f.root, tip)


@needs_examples
@pytest.mark.parametrize("name", sorted(FLANGES))
def test_example_arms_end_at_their_flange(name):
    path = example_robots()[name]
    f, tip, chain = default_chain(path)
    assert tip in FLANGES[name], f"{name}: default tip {tip}"
    robot = sc.load_robot(f"example:{name}", meshes=False)
    assert robot.tip_link == tip and robot.base_link == f.root
    assert_fk_matches_reference(robot, 20)


@needs_examples
def test_no_example_robot_default_chain_holds_a_gripper_joint_or_ends_on_a_finger():
    """Over all of example-robot-data: the default chain has no mimic joint and no joint named like a gripper's,
    and it moves whenever the file has a movable joint the rule allows; for a robot with a gripper the chain
    is no longer than before the gripper (a finger is never the tip)."""
    for name, path in example_robots().items():
        f, tip, chain = default_chain(path)
        arm_joints = [j for j in f.joints if j.type in MOVABLE and not j.mimic and not GRIPPER_WORD.search(j.name)]
        if chain is None or not arm_joints:
            continue  # a gripper alone (finger_edu): its fingers are the robot
        movable = [j for j in chain if j.type in MOVABLE]
        assert not any(j.mimic for j in chain), (name, tip)
        assert not any(GRIPPER_WORD.search(j.name) for j in movable), (name, [j.name for j in movable])
        assert not re.search(r"finger|jaw|claw", tip, re.I), (name, tip)


@dataclass
class E:
    name: str
    child: str
    kind: str = "revolute"
    mimic: str | None = None


def tip_of(edges: dict[str, list[E]], base: str = "base") -> str:
    links = [base] + [e.child for es in edges.values() for e in es]
    children = {n: edges.get(n, []) for n in links}
    return chains.default_tip(
        base,
        links,
        children,
        moving=lambda e: int(e.kind in MOVABLE),
        refused=lambda e: "mimic" if e.mimic else (e.kind if e.kind in ("floating", "planar") else None),
    )


def arm(n: int, prefix: str = "l", parent: str = "base") -> dict[str, list[E]]:
    out, p = {}, parent
    for i in range(1, n + 1):
        out[p] = [E(f"{prefix}j{i}", f"{prefix}{i}")]
        p = f"{prefix}{i}"
    return out


def test_rule_two_fingers_make_a_hand_and_the_tip_is_the_link_it_is_mounted_on():
    t = arm(6)
    t["l6"] = [E("flange_fix", "mount", "fixed")]
    t["mount"] = [E("hand_fix", "palm", "fixed")]
    t["palm"] = [E("a", "f1"), E("b", "f2")]  # two moving branches, shorter than the arm: fingers
    assert tip_of(t) == "mount"


def test_rule_a_torso_whose_arms_are_longer_than_it_is_not_a_hand():
    t = arm(2, "t")
    t.update(arm(7, "l", "t2"))
    t["t2"] += arm(7, "r", "t2")["t2"]
    t.update({k: v for k, v in arm(7, "r", "t2").items() if k != "t2"})
    tip = tip_of(t)
    assert tip in ("l7", "r7")


def test_rule_legs_from_the_base_are_not_a_hand():
    t = {"base": [E("fl", "fl1"), E("fr", "fr1")], "fl1": [E("fl2", "fl_foot")], "fr1": [E("fr2", "fr_foot")]}
    assert tip_of(t) == "fl_foot"


def test_rule_a_single_gripper_joint_by_name_and_a_flange_by_name():
    t = arm(5)
    t["l5"] = [E("jaw_joint", "moving_jaw"), E("tool_fix", "sensor", "fixed")]
    t["sensor"] = [E("fix", "tool0", "fixed"), E("fix2", "deeper", "fixed")]
    t["deeper"] = [E("fix3", "deepest", "fixed")]
    assert tip_of(t) == "l5"  # the jaw hangs from the arm's last link: that link is the hand and the tip
    t["l5"] = [E("tool_fix", "sensor", "fixed")]
    assert tip_of(t) == "tool0"  # a tool flange by name, before the deepest link
    t["sensor"] = [E("fix2", "deeper", "fixed")]
    assert tip_of(t) == "deepest"


def test_rule_a_mimic_finger_marks_a_hand():
    t = arm(3)
    t["l3"] = [E("mount", "m", "fixed")]
    t["m"] = [E("f1", "finger_a", "prismatic"), E("f2", "finger_b", "prismatic", mimic="f1")]
    assert tip_of(t) == "l3"


def test_refused_joints_are_avoided_and_taken_only_when_nothing_else_moves():
    t = {"base": [E("float", "body", "floating")], "body": [E("j", "arm")]}
    assert tip_of(t) == "arm"  # no chain moves without the floating joint: the one through it (then refused)
    ok = {"base": [E("float", "body", "floating"), E("j0", "side")]}
    assert tip_of(ok) == "side"
    assert refused(type("J", (), {"mimic": None, "type": "floating"})()) == "a floating joint"


def test_rechain_takes_another_chain_without_reading_any_file(monkeypatch):
    robot = sc.load_robot(ARM3)
    assert robot.meshes and robot.tree is not None
    import trimesh

    import screwcore.robots.urdf as urdf

    def no_reading(*_, **__):
        raise AssertionError("a file was read again")

    monkeypatch.setattr(trimesh, "load", no_reading)
    monkeypatch.setattr(urdf.Parser, "parse", no_reading)
    shorter = robot.rechain("link1", "link3")
    assert shorter.joint_names == ["elbow", "wrist"] and shorter.base_link == "link1"
    assert shorter.meshes and sum(len(v) for v in shorter.meshes.values()) > 0
    assert_fk_matches_reference(shorter, 20)
    back = shorter.rechain(robot.base_link, robot.tip_link)
    np.testing.assert_allclose(back.screws, robot.screws, atol=0)
    with pytest.raises(sc.RobotFileError, match="no such link"):
        robot.rechain(tip_link="nowhere")
    with pytest.raises(sc.RobotFileError, match="not read from a tree"):
        sc.load_robot("ur5").rechain(tip_link="x")
