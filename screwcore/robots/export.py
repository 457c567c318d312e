"""A robot written as a screw list (YAML or JSON), the format load_robot reads back to the same fk.

    name, source, frame: space, home: M (4×4),
    joints: [{name, type: revolute | continuous | prismatic, screw: S_i (ω, v), limits: [lower, upper] | null}]

Numbers are written with Python's shortest round-trip repr, so the file loads back to the same floats. A joint
limited on one side only is written unlimited (null), as a screw list cannot say it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

SUFFIXES = (".yaml", ".yml", ".json")


def screw_list(robot) -> dict:
    """The screw-list mapping of `robot` (plain Python numbers)."""
    joints = []
    for i, name in enumerate(robot.joint_names):
        kind = robot.joint_types[i]
        if kind == "revolute" and robot.continuous[i]:
            kind = "continuous"
        lo, hi = (float(x) for x in robot.limits[i])
        limited = np.isfinite(lo) and np.isfinite(hi) and kind != "continuous"
        joints.append(
            {
                "name": name,
                "type": kind,
                "screw": [float(x) for x in robot.screws[i]],
                "limits": [lo, hi] if limited else None,
            }
        )
    source = f"exported by screwlab from {robot.source or robot.path or robot.name}"
    return {
        "name": robot.name,
        "source": source,
        "frame": "space",
        "home": [[float(x) for x in row] for row in robot.home],
        "joints": joints,
    }


def export_screws(robot, path) -> Path:
    """Write robot as a screw list to `path` (.yaml, .yml or .json); ValueError for another suffix."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise ValueError(f"{path}: export as .yaml, .yml or .json, not {suffix or '(no suffix)'!r}")
    data = screw_list(robot)
    if suffix == ".json":
        text = json.dumps(data, indent=2, ensure_ascii=False) + "\n"
    else:
        import yaml

        text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True, default_flow_style=None, width=120)
    path.write_text(text, encoding="utf-8")
    return path
