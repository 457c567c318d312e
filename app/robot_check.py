"""`screwlab robot PATH --check`: load a robot file, print the screw lint findings; `screwlab robot A --compare B
--check`: print the per-joint comparison of two models of one robot.

Exit status: 0 when there are no errors (warnings allowed) or the models agree, 1 when lint finds errors or
the models differ beyond the tolerance, 2 when a file cannot be loaded (one line on stderr, never a traceback).
"""

from __future__ import annotations

import sys

import screwcore as sc
from screwcore.robots import lint


def check_robot(
    path_or_name: str,
    base_link: str | None = None,
    tip_link: str | None = None,
    out=None,
    err=None,
    xacro_args: dict | None = None,
) -> int:
    out = out or sys.stdout
    err = err or sys.stderr
    try:
        robot = sc.load_robot(path_or_name, base_link=base_link, tip_link=tip_link, xacro_args=xacro_args)
    except Exception as exc:  # a RobotFileError normally; anything else is still one line, not a traceback
        msg = " ".join(str(exc).split()) or type(exc).__name__
        print(f"screwlab: cannot load robot {path_or_name!r}: {msg}", file=err)
        return 2
    findings = lint(robot)
    kinds = ", ".join(f"{robot.joint_types.count(t)} {t}" for t in ("revolute", "prismatic") if t in robot.joint_types)
    print(f"{robot.path}: {robot.name}: {robot.dof} joints ({kinds or 'none'})", file=out)
    for w in robot.warnings:
        print(f"warning: {w} [load]", file=out)
    for f in findings:
        print(str(f), file=out)
    errors = sum(f.severity == "error" for f in findings)
    warnings = len(findings) - errors + len(robot.warnings)
    print(f"{errors} error{'s' * (errors != 1)}, {warnings} warning{'s' * (warnings != 1)}", file=out)
    return 1 if errors else 0


def compare_check(a: sc.Robot, b: sc.Robot, tol: float | None = None, out=None) -> int:
    """Print compare_robots(a, b)'s table; 1 when the models differ beyond tol."""
    from screwcore.robots.compare import TOL, compare_robots

    from .panels.robot_readouts import comparison_table

    cmp = compare_robots(a, b, tol=TOL if tol is None else tol)
    print(comparison_table(cmp), file=out or sys.stdout)
    return 0 if cmp.agree else 1
