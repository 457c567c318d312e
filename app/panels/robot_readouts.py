"""Markdown text of the robot debug view's panels (numbers in, text out; no screw math here). Every name and
message that can quote a robot file goes through markup.plain."""

from __future__ import annotations

import math

import numpy as np

from ..markup import code, plain
from ..primitives import formatting

REFERENCE_TOL = 1e-6  # a position error (m) or orientation error (rad) above this is a mismatch


def jacobian_table(names, J, dependent=(), body: bool = False) -> str:
    """One row per joint: its column of J (ω, v); rows of dependent joints marked."""
    frame = "J_b (end-effector frame)" if body else "J_s (space frame)"
    head = (
        f"**columns of {frame}**, one row per joint\n\n"
        "| joint | ωx | ωy | ωz | vx | vy | vz |\n|---|---|---|---|---|---|---|"
    )
    rows = []
    for i, name in enumerate(names):
        label = f"{i + 1} {plain(name)}"
        if i in dependent:
            label = f"**{label} ⚠**"
        rows.append("| " + " | ".join([label, *(formatting.num(float(x)) for x in J[:, i])]) + " |")
    return "\n".join([head, *rows])


def singularity_text(report, sigma_min: float, condition: float) -> str:
    lines = [f"**σ_min(J)** = {formatting.num(sigma_min)} · **condition number** = {formatting.num(condition)}"]
    if report.singular:
        lines.append(
            f"**singular**: rank {report.rank} of {report.full_rank}. {plain(_sentence(report.message))} "
            "The dependent joint screws are drawn in yellow."
        )
    else:
        lines.append(f"full rank ({report.rank} of {report.full_rank}): the joint screws are independent here")
    return "  \n".join(lines)


def _sentence(message: str) -> str:
    """The reason part of a singularity_report message, as a sentence."""
    reason = message.split(": ", 1)[-1]
    return reason[:1].upper() + reason[1:] + ("" if reason.endswith(".") else ".")


def reference_text(reference: str, dp: float | None, dr: float | None, note: str = "") -> str:
    """The POE end-effector against the file's own forward kinematics."""
    if dp is None:
        return note
    ok = dp <= REFERENCE_TOL and dr <= REFERENCE_TOL
    verdict = "**match**" if ok else "**MISMATCH**: the POE end-effector frame is off the reference frame"
    return (
        f"**POE vs {plain(reference)}** (thin axes: the reference end-effector)  \n"
        f"position error |Δp| = {dp:.2g} m · orientation error |log(Rᵀ R_ref)| = {dr:.2g} rad "
        f"({math.degrees(dr):.2g}°)  \n{verdict}"
    )


def lint_text(findings, warnings=()) -> str:
    """Every lint finding (severity, joint, the numbers), then the loader's warnings."""
    if not findings and not warnings:
        return "no findings: every joint screw passes the lint"
    errors = sum(f.severity == "error" for f in findings)
    lines = [f"**{errors} error{'s' * (errors != 1)}, {len(findings) - errors + len(warnings)} warnings**"]
    for f in findings:
        where = f"joint {code(f.joint)}" if f.joint is not None else "robot"
        lines.append(f"- **{f.severity}** · {where} · {plain(f.message)} [{f.rule}]")
    for w in warnings:
        lines.append(f"- **warning** · file · {plain(w)} [load]")
    if errors:
        lines.append("\nJoints with errors are drawn in red.")
    return "\n".join(lines)


def chain_text(robot, state) -> str:
    """A robot at one θ (a screwcore Configuration): its joints, θ, the tool position, σ_min(J_s) and the
    condition number."""
    kinds = ", ".join(sorted(set(robot.joint_types)))
    lines = [
        f"**{plain(robot.name)}**: {robot.dof} joints ({kinds})",
        f"**θ** = {formatting.vec(state.theta)}",
        f"**tool position** = {formatting.vec(state.T[:3, 3])} m",
        f"**σ_min(J_s)** = {formatting.num(state.sigma_min)} · **condition** = {formatting.num(state.condition)}"
        + (" · **singular**: the joint screws are dependent" if state.singular else ""),
    ]
    return "  \n".join(lines)


def screw_full_label(name: str, S, q, mark: str = "") -> str:
    """A joint's full label before 'h = …': its name, its screw (ω, v) (a column of J) and a point q on its axis."""
    S = np.asarray(S, dtype=float)
    return f"{name}  ω = {formatting.vec(S[:3])}  v = {formatting.vec(S[3:])}  q = {formatting.vec(q)}{mark}"


def joint_detail(robot, i: int, name: str, theta: float, S, q, pitch: float, body: bool = False) -> str:
    """The selected joint in the panel: type, θ, limits, its screw as a column of J, a point on its axis, pitch."""
    kind = robot.joint_types[i]
    unit = "m" if kind == "prismatic" else "rad"
    lo, hi = (formatting.num(float(x)) for x in robot.limits[i])
    col = "J_b" if body else "J_s"
    S = np.asarray(S, dtype=float)
    return (
        f"**joint {i + 1}: {plain(name)}** ({kind}) · θ = {formatting.num(theta)} {unit} · "
        f"limits [{lo}, {hi}]  \n"
        f"column {i + 1} of {col}: ω = {formatting.vec(S[:3])}, v = {formatting.vec(S[3:])}  \n"
        f"axis point q = {formatting.vec(q)} · pitch h = {formatting.pitch_text(pitch)}"
    )


COMPARE_HEAD = ("#", "joint A", "joint B", "types", "angle (°)", "distance (m)", "pitch A", "pitch B", "verdict")


def _short(kind: str) -> str:
    return {"revolute": "R", "prismatic": "P"}.get(kind, kind)


def comparison_rows(cmp) -> list[tuple[str, ...]]:
    """One row per compared joint (COMPARE_HEAD's columns), for the panel's table and the command line's."""
    rows = []
    for d in cmp.joints:
        rows.append(
            (
                str(d.index + 1),
                d.name_a,
                d.name_b,
                f"{_short(d.type_a)}/{_short(d.type_b)}",
                f"{math.degrees(d.angle):.3g}",
                "—" if math.isnan(d.distance) else f"{d.distance:.3g}",
                formatting.pitch_text(d.pitch_a, ""),
                formatting.pitch_text(d.pitch_b, ""),
                "agree" if d.agree else "DISAGREE: " + ", ".join(d.reasons),
            )
        )
    return rows


def comparison_summary(cmp) -> list[str]:
    """The end-effector errors over the samples, and the verdict."""
    lines = []
    if cmp.samples:
        lines.append(
            f"end-effector over {cmp.samples} random configurations: max |Δp| = {cmp.position_error:.3g} m, "
            f"max rotation {math.degrees(cmp.orientation_error):.3g}°"
        )
    lines.append(f"verdict: {cmp.verdict()}")
    return lines


def comparison_markdown(cmp, name_a: str, name_b: str) -> str:
    """The comparison as a Markdown table (the robots' and joints' names escaped here)."""
    head = (
        f"**A** = {plain(name_a)} ({cmp.dof_a} joints) · **B** = {plain(name_b)} ({cmp.dof_b} joints), "
        f"tolerance {cmp.tol:g}"
    )
    table = ["| " + " | ".join(COMPARE_HEAD) + " |", "|" + "---|" * len(COMPARE_HEAD)]
    for row in comparison_rows(cmp):
        cells = [plain(c) for c in row]
        if not row[-1].startswith("agree"):
            cells[-1] = f"**{cells[-1]}**"
        table.append("| " + " | ".join(cells) + " |")
    summary = "  \n".join(comparison_summary(cmp))
    return f"{head}\n\n" + "\n".join(table) + f"\n\n{summary}"


def comparison_table(cmp) -> str:
    """The comparison as aligned plain text (the command line)."""
    rows = [COMPARE_HEAD, *comparison_rows(cmp)]
    widths = [max(len(r[k]) for r in rows) for k in range(len(COMPARE_HEAD) - 1)]
    lines = [f"A = {cmp.name_a} ({cmp.dof_a} joints), B = {cmp.name_b} ({cmp.dof_b} joints), tolerance {cmp.tol:g}"]
    for r in rows:
        lines.append("  ".join(c.ljust(w) for c, w in zip(r[:-1], widths)) + "  " + r[-1])
    return "\n".join(lines + comparison_summary(cmp))
