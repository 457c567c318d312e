"""Shared pieces of the lessons: poses built from a few numbers (a translation, a yaw, a yaw and a tilt, a
screw motion), angles written as multiples of π, the planar 3R arm for any link lengths, and the DH tables
beside the POE models."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

import screwcore as sc
from screwcore.robots.dh import DHTable
from screwlab.lessons.latexfmt import vec

Z = np.array([0.0, 0.0, 1.0])
QUARTERS = (0.0, math.pi / 2, -math.pi / 2, math.pi)
UR5_SCALE = 3.0  # the UR5 (under 1 m) is drawn enlarged to be seen beside the 3 m planar arm


def translation(p) -> np.ndarray:
    """The pose with origin p and the space frame's axes."""
    T = np.eye(4)
    T[:3, 3] = p
    return T


def yaw_pose(yaw_deg: float, p) -> np.ndarray:
    """The pose turned by yaw_deg degrees about z, with origin p."""
    T = translation(p)
    T[:3, :3] = sc.exp_so3(np.array([0.0, 0.0, math.radians(yaw_deg)]))
    return T


def yaw_tilt_pose(yaw_deg: float, tilt_deg: float, p) -> np.ndarray:
    """The pose R_z(yaw) R_x(tilt) with origin p (degrees)."""
    yaw, tilt = math.radians(yaw_deg), math.radians(tilt_deg)
    T = translation(p)
    T[:3, :3] = sc.exp_so3(np.array([0.0, 0.0, yaw])) @ sc.exp_so3(np.array([tilt, 0.0, 0.0]))
    return T


def screw_pose(s, q, angle, slide) -> np.ndarray:
    """The pose reached by turning `angle` about the axis (q, s) and sliding `slide` along it."""
    h = slide / angle
    return sc.exp_se3(sc.twist_from_screw(q, s, h, angle))


def angle_tex(theta: float) -> str:
    """θ as LaTeX: 0, \\pi/2, -2\\pi/3, \\pi (a multiple of π/12), else a decimal."""
    f = Fraction(theta / math.pi).limit_denominator(12)
    if abs(float(f) * math.pi - theta) > 1e-9:
        return f"{theta:.4f}".rstrip("0").rstrip(".")
    if f == 0:
        return "0"
    sign = "-" if f < 0 else ""
    n, d = abs(f.numerator), f.denominator
    top = r"\pi" if n == 1 else f"{n}\\pi"
    return sign + (top if d == 1 else f"{top}/{d}")


def sci_tex(x: float) -> str:
    """A small non-negative number as LaTeX: 4.4\\times10^{-16} (0 for exactly 0)."""
    if x == 0:
        return "0"
    m, e = f"{x:.1e}".split("e")
    return f"{m}\\times10^{{{int(e)}}}"


def angles_tex(thetas) -> str:
    return "(" + ", ".join(angle_tex(float(t)) for t in thetas) + ")"


def planar_3r(lengths) -> tuple[np.ndarray, np.ndarray]:
    """(S (3, 6), M) of the planar 3R arm stretched along x at home: joints about z at x = 0, L₁, L₁ + L₂,
    the tool frame (axes parallel to the space frame) at x = L₁ + L₂ + L₃."""
    L = np.asarray(lengths, dtype=float)
    joints = np.stack([[0.0, 0.0, 0.0], [L[0], 0.0, 0.0], [L[0] + L[1], 0.0, 0.0]])
    S = sc.twist_from_screw(joints, Z, 0.0)
    M = np.eye(4)
    M[0, 3] = L.sum()
    return S, M


def planar_3r_text(lengths, theta, screws: bool = False) -> str:
    """The exercises' description of a planar 3R arm at θ (markdown with LaTeX), with its joint screws if asked."""
    listed = ""
    if screws:
        S, _ = planar_3r(lengths)
        listed = f": $S_1 = {vec(S[0])}$, $S_2 = {vec(S[1])}$, $S_3 = {vec(S[2])}$"
    return (
        f"A planar 3R arm with links $\\ell = {vec(lengths)}$ m (joints about $z$, stretched along $x$ at home"
        f"{listed}; the tool frame at the end) stands at $\\theta = {angles_tex(theta)}$."
    )


def planar_3r_dh(lengths) -> DHTable:
    """The same arm as a standard DH table: a_i = L_i, α_i = d_i = θ_i⁰ = 0."""
    L = np.asarray(lengths, dtype=float)
    zero = np.zeros(3)
    return DHTable("standard", L, zero, zero, zero, ["revolute"] * 3, np.eye(4), np.eye(4))


def ur5_dh() -> DHTable:
    """Universal Robots' standard DH table of the UR5 (d₁, a₂, a₃, d₄, d₅, d₆ with α = (π/2, 0, 0, π/2,
    −π/2, 0)) in Modern Robotics' dimensions (Example 4.5), seen from a base turned by π about z: this is
    the shipped POE model assets/robots/ur5.yaml (tests/test_exp_series_dh_frames.py checks it)."""
    h = math.pi / 2
    return DHTable(
        "standard",
        np.array([0.0, -0.425, -0.392, 0.0, 0.0, 0.0]),
        np.array([h, 0.0, 0.0, h, -h, 0.0]),
        np.array([0.089, 0.0, 0.0, 0.109, 0.095, 0.082]),
        np.zeros(6),
        ["revolute"] * 6,
        np.diag([-1.0, -1.0, 1.0, 1.0]),
        np.eye(4),
    )
