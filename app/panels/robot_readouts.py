"""Markdown text of the robot debug view's panels (numbers in, text out; no screw math here)."""

from __future__ import annotations

import math

import numpy as np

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
        label = f"{i + 1} {name}"
        if i in dependent:
            label = f"**{label} ⚠**"
        rows.append("| " + " | ".join([label, *(formatting.num(float(x)) for x in J[:, i])]) + " |")
    return "\n".join([head, *rows])


def singularity_text(report, sigma_min: float, condition: float) -> str:
    lines = [f"**σ_min(J)** = {formatting.num(sigma_min)} · **condition number** = {formatting.num(condition)}"]
    if report.singular:
        lines.append(
            f"**singular**: rank {report.rank} of {report.full_rank}. {_sentence(report.message)} "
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
        f"**POE vs {reference}** (thin axes: the reference end-effector)  \n"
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
        where = f"joint `{f.joint}`" if f.joint is not None else "robot"
        lines.append(f"- **{f.severity}** · {where} · {f.message} [{f.rule}]")
    for w in warnings:
        lines.append(f"- **warning** · file · {w} [load]")
    if errors:
        lines.append("\nJoints with errors are drawn in red.")
    return "\n".join(lines)


def screw_label(name: str, omega, q, mark: str = "") -> str:
    """The text before 'h = ...' in a joint screw's label: its name, ω and a point q on its axis."""
    return f"{name}  ω = {formatting.vec(np.asarray(omega))}  q = {formatting.vec(np.asarray(q))}{mark}"


def chain_text(robot, state) -> str:
    """A robot at one θ (a screwcore Configuration): its joints, θ, the tool position, σ_min(J_s) and the
    condition number."""
    kinds = ", ".join(sorted(set(robot.joint_types)))
    lines = [
        f"**{robot.name}**: {robot.dof} joints ({kinds})",
        f"**θ** = {formatting.vec(state.theta)}",
        f"**tool position** = {formatting.vec(state.T[:3, 3])} m",
        f"**σ_min(J_s)** = {formatting.num(state.sigma_min)} · **condition** = {formatting.num(state.condition)}"
        + (" · **singular**: the joint screws are dependent" if state.singular else ""),
    ]
    return "  \n".join(lines)
