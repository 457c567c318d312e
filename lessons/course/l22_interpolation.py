"""Lesson 22: interpolating poses — ScLERP along the screw versus decoupled rotation and translation."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import Z, screw_pose, translation, yaw_pose, yaw_tilt_pose
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import XYZ, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import FrameView, PolylineView, ScrewAxisView, palette

ANGLES = (90.0, 60.0, 120.0, -90.0, 45.0)
FRACTIONS = (0.25, 0.5, 0.75)
BOX = (0.5, 0.3, 0.2)
SIDE_BY_SIDE = 1.75  # m: half the gap between the two copies of the scene


def _screw_goal(p) -> np.ndarray:
    """T1: a turn by p['angle'] about the z-parallel axis through p['q'] with slide p['d'] along it, from T0 = I."""
    return screw_pose(Z, p["q"], math.radians(p["angle"]), p["d"])


class DecoupledPoint(Exercise):
    key = "decoupled"
    title = "Decoupled interpolation"
    labels = XYZ

    def params(self, rng):
        while True:
            p = {
                "p0": rp.integers(rng, -2, 2),
                "p1": rp.integers(rng, -2, 2, nonzero=True),
                "angle": rp.choice(rng, ANGLES),
                "s": rp.choice(rng, FRACTIONS),
            }
            if not np.allclose(p["p0"], p["p1"]) and np.any(self.answer(p)):  # a still origin: no question
                return p

    def prompt(self, p):
        return (
            f"Interpolate from the pose with origin $p_0 = {vec(p['p0'])}$ (not rotated) to the pose turned by "
            f"{num(p['angle'])}° about $z$ with origin $p_1 = {vec(p['p1'])}$, rotating by slerp and moving the "
            f"origin in a straight line. Where is the frame's origin at $s = {num(p['s'])}$?"
        )

    def answer(self, p):
        return sc.decoupled_interp(translation(p["p0"]), yaw_pose(p["angle"], p["p1"]), p["s"])[:3, 3]

    def hint(self, p):
        return r"Decoupled: $p(s) = (1 - s)\,p_0 + s\,p_1$, whatever the rotation does."

    def solution(self, p):
        return f"$p(s) = {num(1 - p['s'])}\\,{vec(p['p0'])} + {num(p['s'])}\\,{vec(p['p1'])} = {vec(self.answer(p))}$."


class SclerpPoint(Exercise):
    key = "sclerp"
    title = "ScLERP halfway"
    labels = XYZ

    def params(self, rng):
        z = np.array([0.0, 0.0, 1.0])
        while True:
            p = {
                "q": rp.perpendicular_point(rng, z, -2, 2),
                "angle": rp.choice(rng, ANGLES),
                "d": rp.choice(rng, [0.0, 0.0, 1.0, -1.0, 2.0]),
                "s": rp.choice(rng, FRACTIONS),
            }
            if np.any(np.round(self.answer(p), 9)) and not np.allclose(self.answer(p), p["q"]):
                return p

    def prompt(self, p):
        return (
            f"A body frame starts at $T_0 = I$ and ends at $$T_1 = {mat(_screw_goal(p))}.$$ Where is its origin "
            f"at $s = {num(p['s'])}$ of the screw-linear interpolation $T_0\\, e^{{s\\log(T_0^{{-1}}T_1)}}$?"
        )

    def answer(self, p):
        return sc.sclerp(np.eye(4), _screw_goal(p), p["s"])[:3, 3]

    def hint(self, p):
        return (
            r"$T_1$ is a turn by $\theta$ about a vertical axis through some $q$ (find it: $(I - R)q = p_\perp$) "
            r"with a slide $d$ along it. ScLERP does the fraction $s$ of both: the origin goes to "
            r"$q + R_z(s\theta)(0 - q) + s\,d\,\hat z$."
        )

    def solution(self, p):
        return (
            f"The screw: $\\theta = {num(p['angle'])}°$ about the vertical axis through $q = {vec(p['q'])}$ with "
            f"slide $d = {num(p['d'])}$. Turning the origin by ${num(p['s'] * p['angle'])}°$ about that axis and "
            f"sliding ${num(p['s'] * p['d'])}$ gives $p(s) = {vec(self.answer(p))}$."
        )


class DualQuaternion(Exercise):
    key = "dual-quaternion"
    title = "The dual quaternion of a pose"
    labels = ("r_w", "r_x", "r_y", "r_z", "d_w", "d_x", "d_y", "d_z")

    def params(self, rng):
        return {"angle": rp.choice(rng, (90.0, 60.0, -90.0, 120.0, 0.0)), "p": rp.integers(rng, -2, 2, nonzero=True)}

    def prompt(self, p):
        return (
            f"Write the pose $T$ turned by {num(p['angle'])}° about $z$ with origin at $p = {vec(p['p'])}$ as a unit "
            "dual quaternion $Q = r + \\varepsilon d$, with $r = (w, x, y, z)$ scalar first and $w \\ge 0$."
        )

    def answer(self, p):
        return sc.dualquat_from_se3(yaw_pose(p["angle"], p["p"]))

    def hint(self, p):
        return (
            r"$r = (\cos\tfrac\theta2,\ \sin\tfrac\theta2\,\hat z)$ and $d = \tfrac12 (0, p)\, r$ with the quaternion "
            r"product $(a, u)(b, v) = (ab - u\cdot v,\ a v + b u + u\times v)$."
        )

    def solution(self, p):
        Q = self.answer(p)
        return f"$r = {vec(Q[:4])}$ and $d = \\tfrac12(0, p)\\,r = {vec(Q[4:])}$."


class Interpolation(Lesson):
    id = "interpolation"
    number = 22
    title = "Interpolation: ScLERP along the screw"
    summary = "Blending two poses along their screw with dual quaternions, against slerp-plus-lerp."
    needs = ("chasles", "exponential", "adjoint")
    exercises = (DecoupledPoint(), SclerpPoint(), DualQuaternion())
    duration = 4.0
    camera = ((0.5, -6.0, 4.0), (0.0, 0.0, 0.3))
    text = r"""
A robot path, a camera move or a keyframe animation needs poses *between* two given poses $T_0$ and $T_1$. There
are two natural answers, and only one of them depends on nothing but the body.

### Decoupled interpolation

Turn the rotation by slerp and move the frame's origin on the straight line between the two:

$$R(s) = R_0\,e^{s\log(R_0^{\mathsf T}R_1)}, \qquad p(s) = (1 - s)\,p_0 + s\,p_1, \qquad s\in[0, 1].$$

### ScLERP: along the screw

Screw-linear interpolation follows the screw of the displacement ({lesson:chasles}, {lesson:exponential}):

$$T(s) = T_0\,e^{s\log(T_0^{-1}T_1)} .$$

Every point of the body turns about one fixed axis at a steady rate while sliding steadily along it.

### Where they differ

Both turn the body in exactly the same way; they differ in where it goes. Under ScLERP every point follows a helix
about the screw axis. Under decoupled interpolation the frame's origin goes straight, so the result depends on
*where the frame was attached*: put the origin somewhere else on the same body and you get another motion. ScLERP
does not care: interpolating $T_0X$ and $T_1X$ and undoing $X$ gives the same motion for every body-fixed offset
$X$,

$$T_0X\,e^{s\log((T_0X)^{-1}T_1X)}\,X^{-1} = T_0\,e^{s\log(T_0^{-1}T_1)} .$$

The two agree only when the screw axis passes through the frame's origin $p_0$ (or when there is no rotation).

### Dual quaternions

Dual quaternions make ScLERP cheap. A pose $T = (R, p)$ is the unit dual quaternion
$Q = r + \varepsilon\,\tfrac12(0, p)\,r$, with $r$ the unit quaternion of $R$ and $\varepsilon^2 = 0$; products of dual
quaternions compose poses and $Q^*$ inverts one. With $D = Q_0^*Q_1$ (the relative pose, its sign chosen the short
way round),

$$Q(s) = Q_0\,D^{s}, \qquad D^{s} = e^{s\log D}.$$

### Example

$T_0 = I$, and $T_1$ turns by $90°$ about the vertical axis through $q = (1, 0, 0)$, so that the origin ends at
$(1, -1, 0)$. Halfway, ScLERP has turned $45°$ about that axis: the origin is at

$$q + R_z(45°)(0 - q) = (0.2929, -0.7071, 0),$$

on the circle about the axis. Decoupled interpolation puts it at $(0.5, -0.5, 0)$, on the chord, $0.2929$ m away,
with the same orientation.

### In the scene

Orange is ScLERP, blue is decoupled; the grey and green ghosts are $T_0$ and $T_1$. The curves are the paths of
the frame's origin (thick) and of a corner of the box (thin); the red line is ScLERP's screw axis. Tick *play*,
move the goal, then slide the frame's origin along the box: the blue motion changes, the orange one does not.
Choose *side by side* to separate the two.
"""

    T0 = yaw_pose(-30.0, [-1.0, -0.6, 0.0])

    def build(self):
        self.layout = self.dropdown("layout", ("overlaid", "side by side"))
        self.x = self.slider("T₁ x (m)", -2.0, 2.0, 0.1, 1.0)
        self.y = self.slider("T₁ y (m)", -2.0, 2.0, 0.1, 0.6)
        self.z = self.slider("T₁ z (m)", -1.0, 2.0, 0.1, 0.8)
        self.yaw = self.slider("T₁ turn about z (°)", -170.0, 170.0, 5.0, 120.0)
        self.tilt = self.slider("T₁ turn about x (°)", -90.0, 90.0, 5.0, 30.0)
        self.offset = self.slider("frame origin along the box (m)", -1.0, 1.0, 0.05, 0.6)
        self.values = self.readout()
        self.groups = {}
        for key, color in (("sclerp", palette.ORANGE), ("decoupled", palette.BLUE)):
            g = {"root": self.scene.add_frame(self.name(key), show_axes=False)}
            g["start"] = FrameView(
                self.scene, self.name(key, "T0"), axes_length=0.2, box=BOX, box_color=palette.GREY, opacity=0.3
            )
            g["goal"] = FrameView(
                self.scene, self.name(key, "T1"), axes_length=0.2, box=BOX, box_color=palette.GREEN, opacity=0.3
            )
            g["body"] = FrameView(self.scene, self.name(key, "body"), axes_length=0.001, box=BOX, box_color=color)
            g["frame"] = FrameView(self.scene, self.name(key, "frame"), axes_length=0.35)
            g["origin-path"] = PolylineView(self.scene, self.name(key, "origin-path"), color, thickness=4.0)
            g["corner-path"] = PolylineView(self.scene, self.name(key, "corner-path"), color, thickness=1.5)
            self.groups[key] = g
        self.axis = ScrewAxisView(self.scene, self.name("sclerp", "axis"), name="ScLERP screw", length=5.0)
        self.axis.highlight = {0: palette.RED}  # its own colour, the one the text names (not its pitch class)

    def goal_pose(self) -> np.ndarray:
        return yaw_tilt_pose(self.yaw.value, self.tilt.value, (self.x.value, self.y.value, self.z.value))

    def update(self):
        T1 = self.goal_pose()
        X = translation([self.offset.value, 0.0, 0.0])  # the frame, in box coordinates
        X_inv = sc.inv_se3(X)
        F0, F1 = self.T0 @ X, T1 @ X  # the frame's start and goal poses
        ss = np.linspace(0.0, 1.0, 61)
        corner = np.array([0.5 * BOX[0], 0.5 * BOX[1], 0.5 * BOX[2], 1.0])
        side = self.layout.value == "side by side"
        bodies = {}
        for key, interp in (("sclerp", sc.sclerp), ("decoupled", sc.decoupled_interp)):
            g = self.groups[key]
            frames = interp(F0, F1, ss)  # (61, 4, 4) frame poses along the way
            body = interp(F0, F1, self.t) @ X_inv
            bodies[key] = body
            g["root"].position = (0.0, (-1.0 if key == "sclerp" else 1.0) * SIDE_BY_SIDE * side, 0.0)
            g["start"].update(self.T0)
            g["goal"].update(T1)
            g["body"].update(body)
            g["frame"].update(body @ X)
            g["origin-path"].update(frames[:, :3, 3])
            g["corner-path"].update((frames @ X_inv @ corner)[:, :3])
        V, ax = sc.sclerp_axis(self.T0, T1)
        moving = bool(np.any(np.abs(V) > 1e-12))
        self.axis.visible = moving
        if moving:
            self.axis.update(ax, anchor=0.5 * (self.T0[:3, 3] + T1[:3, 3]))
        gap = np.linalg.norm(bodies["sclerp"][:3, 3] - bodies["decoupled"][:3, 3])
        screw = (
            f"ScLERP screw: pitch ${num(ax.pitch, 3)}$ m/rad, angle ${num(ax.magnitude, 3)}$ rad, "
            f"through ${vec(ax.point, 2)}$ along ${vec(ax.direction, 2)}$"
            if moving and not math.isinf(ax.pitch)
            else "a pure translation (or none): both methods agree"
        )
        self.show(
            self.values,
            f"$s = {num(self.t, 3)}$  \n{screw}  \n"
            f"box centres $ {num(gap, 3)}$ m apart at this $s$ (same orientation)  \n"
            f"frame origin at ${num(self.offset.value, 2)}$ m along the box",
        )
