"""Lesson 1: Chasles–Mozzi — every rigid displacement is one screw motion."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import screw_pose, yaw_tilt_pose
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, XYZ, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import FrameView, PolylineView, ScrewAxisView

ANGLES = (math.pi / 2, math.pi / 3, 2 * math.pi / 3, math.pi / 4, math.pi / 6)


def _pose_params(rng) -> dict:
    s = rp.axis(rng)
    return {
        "s": s,
        "q": rp.perpendicular_point(rng, s, -2, 2),
        "angle": rp.choice(rng, ANGLES),
        "slide": rp.choice(rng, [-1.0, -0.5, 0.5, 1.0, 2.0]),
    }


def _given(p) -> str:
    return (
        f"The body frame moves from $T_0 = I$ to $$T_1 = {mat(screw_pose(p['s'], p['q'], p['angle'], p['slide']))}.$$"
    )


class AngleAndSlide(Exercise):
    key = "angle-slide"
    title = "Angle and slide"
    labels = (r"\theta", "d")

    def params(self, rng):
        return _pose_params(rng)

    def prompt(self, p):
        return (
            _given(p) + " As one screw motion it turns by $\\theta \\in (0, \\pi]$ about an axis and slides $d$ along "
            "it, in the axis direction $\\hat\\omega$ that makes $\\theta$ positive. Find $(\\theta, d)$ "
            "($\\theta$ in radians; `pi/3` is accepted)."
        )

    def answer(self, p):
        S_theta = sc.log_se3(screw_pose(p["s"], p["q"], p["angle"], p["slide"]))
        theta = np.linalg.norm(S_theta[:3])
        return np.array([theta, S_theta[:3] @ S_theta[3:] / theta])

    def hint(self, p):
        return (
            r"$\operatorname{tr} R = 1 + 2\cos\theta$ gives $\theta$; the axis direction $\hat\omega$ is the "
            r"rotation axis of $R$; the slide is the part of the translation along it: $d = \hat\omega \cdot p$."
        )

    def solution(self, p):
        theta, d = self.answer(p)
        return (
            f"$\\cos\\theta = (\\operatorname{{tr}}R - 1)/2 = {num(math.cos(theta))}$, so $\\theta = {num(theta)}$; "
            f"the axis direction is $\\hat\\omega = {vec(p['s'])}$ and $d = \\hat\\omega\\cdot p = {num(d)}$: "
            f"$(\\theta, d) = ({num(theta)}, {num(d)})$."
        )


class ChaslesAxisPoint(Exercise):
    key = "axis-point"
    title = "The axis of the displacement"
    labels = XYZ

    def params(self, rng):
        return _pose_params(rng)

    def prompt(self, p):
        return _given(p) + " Find the point of its screw axis closest to the origin."

    def answer(self, p):
        return sc.screw_axis(sc.log_se3(screw_pose(p["s"], p["q"], p["angle"], p["slide"]))).point

    def hint(self, p):
        return (
            r"The axis points $q$ are moved only along the axis: $Rq + p = q + d\hat\omega$. Write $p_\perp$ "
            r"for the part of $p$ perpendicular to $\hat\omega$ and solve $(I - R)\,q = p_\perp$ with "
            r"$q \perp \hat\omega$."
        )

    def solution(self, p):
        return (
            f"With $\\hat\\omega = {vec(p['s'])}$, solving $(I - R)q = p_\\perp$ in the plane perpendicular to "
            f"$\\hat\\omega$ gives $q = {vec(self.answer(p))}$."
        )


class ExponentialCoordinates(Exercise):
    key = "log"
    title = "Exponential coordinates"
    labels = TWIST

    def params(self, rng):
        p = _pose_params(rng)
        p["slide"] = 0.0 if rng.random() < 0.5 else p["slide"]
        return p

    def prompt(self, p):
        return (
            _given(p) + " Find its exponential coordinates $S\\theta = (\\hat\\omega\\theta, v\\theta)$, "
            "the vector with $T_1 = e^{[S]\\theta}$ and $\\theta \\in (0, \\pi]$."
        )

    def answer(self, p):
        return sc.log_se3(screw_pose(p["s"], p["q"], p["angle"], p["slide"]))

    def hint(self, p):
        return (
            r"Find $\theta$, $\hat\omega$, the slide $d$ and the axis point $q$ first (the other exercises); "
            r"then $S = (\hat\omega, -\hat\omega\times q + h\hat\omega)$ with $h = d/\theta$."
        )

    def solution(self, p):
        return f"$S\\theta = {vec(self.answer(p))}$ (check: $e^{{[S]\\theta}} = T_1$)."


class Chasles(Lesson):
    id = "chasles"
    number = 1
    title = "Chasles–Mozzi: every displacement is a screw"
    summary = "Any move of a rigid body from one pose to another is one turn about, and slide along, one axis."
    exercises = (AngleAndSlide(), ChaslesAxisPoint(), ExponentialCoordinates())
    duration = 4.0
    text = r"""
Place a rigid body somewhere, then somewhere else. However the move was really made, the same
final pose is reached by one single **screw motion**: turning by an angle $\theta$ about one
fixed line (the screw axis) while sliding along that same line by a distance $d$. This is the
theorem of Chasles and Mozzi. The ratio $h = d/\theta$ is the **pitch** of the screw.

Poses are $4\times4$ matrices $T = \begin{bmatrix} R & p \\ 0 & 1 \end{bmatrix}$. The move from
$T_0$ to $T_1$, seen in the starting frame, is $T_0^{-1}T_1$, and its matrix logarithm gives the
screw:

$$T_0^{-1} T_1 = e^{[S]\theta}, \qquad S\theta = \log\left(T_0^{-1}T_1\right) = (\hat\omega\theta,\ v\theta).$$

Here $\hat\omega$ is the unit direction of the axis, $\theta = |\hat\omega\theta|$ the angle and
$h = \hat\omega\cdot v$ the pitch. Walking along the screw is then
$T(t) = T_0\, e^{[S]\theta t}$ for $t$ from $0$ to $1$: each point of the body follows a helix
about the axis, and points on the axis slide straight along it.

Two special cases: if $R_0 = R_1$ the move is a pure translation, the angle is $0$ and the pitch
is infinite (the axis has gone off to infinity; lesson 3); if the move has no slide ($d = 0$),
it is a pure rotation about the axis, pitch $0$.

**In the scene:** the frames $T_0$ and $T_1$ (set $T_1$ with the sliders); the orange box walks
along the screw from one to the other (press *play* or drag *time*). The line is the screw axis,
coloured by its pitch (blue: zero, orange: positive, purple: negative; a pure translation shows
as a green arrow, a direction only), and the grey curve is the helix traced by the box's origin.
"""

    T0 = sc.exp_se3(np.array([0.0, 0.0, -0.5, -1.0, -0.5, 0.0]))

    def build(self):
        self.x = self.slider("T₁ x (m)", -2.0, 2.0, 0.1, 1.0)
        self.y = self.slider("T₁ y (m)", -2.0, 2.0, 0.1, 1.0)
        self.z = self.slider("T₁ z (m)", -2.0, 2.0, 0.1, 1.0)
        self.yaw = self.slider("T₁ turn about z (°)", -180.0, 180.0, 5.0, 90.0)
        self.tilt = self.slider("T₁ turn about x (°)", -180.0, 180.0, 5.0, 30.0)
        self.values = self.readout()
        self.start = FrameView(self.scene, self.name("T0"), "T₀", axes_length=0.4)
        self.goal = FrameView(self.scene, self.name("T1"), "T₁", axes_length=0.4)
        self.body = FrameView(self.scene, self.name("T"), axes_length=0.3, box=(0.4, 0.25, 0.15))
        self.axis = ScrewAxisView(self.scene, self.name("axis"), length=8.0)
        self.path = PolylineView(self.scene, self.name("path"))
        self.start.update(self.T0)

    def goal_pose(self) -> np.ndarray:
        return yaw_tilt_pose(self.yaw.value, self.tilt.value, (self.x.value, self.y.value, self.z.value))

    def update(self):
        T1 = self.goal_pose()
        S_theta = sc.log_se3(sc.inv_se3(self.T0) @ T1)
        ts = np.linspace(0.0, 1.0, 81)
        poses = self.T0 @ sc.exp_se3(ts[:, None] * S_theta)
        self.goal.update(T1)
        self.body.update(self.T0 @ sc.exp_se3(self.t * S_theta))
        self.path.update(poses[:, :3, 3])
        self.axis.visible = bool(np.any(S_theta))
        if not np.any(S_theta):
            self.show(self.values, "$T_1 = T_0$: no displacement, no axis.")
            return
        V_space = sc.transform_twist(self.T0, S_theta)  # the same screw, in fixed-frame coordinates
        ax = sc.screw_axis(V_space)
        theta = float(np.linalg.norm(S_theta[:3]))
        self.axis.update(ax, anchor=self.T0[:3, 3])
        if math.isinf(ax.pitch):
            what = f"pure translation by $d = {num(ax.magnitude, 3)}$ m: $\\theta = 0$, $h = \\infty$"
        else:
            what = (
                f"$\\theta = {num(theta, 3)}$ rad, $d = h\\theta = {num(ax.pitch * theta, 3)}$ m, "
                f"$h = {num(ax.pitch, 3)}$ m/rad  \naxis through ${vec(ax.point, 2)}$ along ${vec(ax.direction, 2)}$"
            )
        self.show(self.values, f"$\\log(T_0^{{-1}}T_1) = {vec(S_theta, 3)}$  \n{what}")
