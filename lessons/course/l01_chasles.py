"""Lesson 1: Chasles–Mozzi — every rigid displacement is one screw motion."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import angle_tex, screw_pose, translation, yaw_tilt_pose
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import XYZ, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import FrameView, PolylineView, ScrewAxisView

ANGLES = (math.pi / 2, math.pi / 3, 2 * math.pi / 3, math.pi / 4, math.pi / 6)
TURNS_DEG = (30.0, 45.0, 60.0, 90.0, 120.0, 135.0)  # below 180°: a half turn has no sign of pitch
SLIDES = (0.25, 0.5, 1.0, 1.5, 2.0, -0.5, -1.0)
# integer vectors of integer length: directions a student can make unit by hand
PYTHAGOREAN = ((0, 3, 4), (3, 0, 4), (1, 2, 2), (2, 1, 2), (2, 2, 1), (2, 3, 6), (6, 2, 3), (4, 4, 7), (2, 6, 9))


def _pose_params(rng) -> dict:
    """A screw motion: the axis along ±x, ±y or ±z through an integer point q, an angle and a slide."""
    s = rp.axis(rng)
    return {
        "s": s,
        "q": rp.perpendicular_point(rng, s, -2, 2),
        "angle": rp.choice(rng, ANGLES),
        "slide": rp.choice(rng, [-1.0, -0.5, 0.5, 1.0, 2.0]),
    }


class PitchOfAMotion(Exercise):
    key = "pitch"
    title = "The pitch of a screw motion"
    per_radian = (0,)

    def params(self, rng):
        return {"deg": rp.choice(rng, TURNS_DEG), "slide": rp.choice(rng, SLIDES)}

    def prompt(self, p):
        return (
            f"A body turns by ${num(p['deg'])}°$ about a fixed line and, in the same motion, slides "
            f"${num(p['slide'])}$ m along it (a positive slide goes the way the turn's axis points). What is the "
            "pitch $h$ of this screw motion, in metres per radian?"
        )

    def answer(self, p):
        T = screw_pose(np.array([0.0, 0.0, 1.0]), np.zeros(3), math.radians(p["deg"]), p["slide"])
        return np.float64(sc.pitch(sc.log_se3(T)))

    def hint(self, p):
        return r"The pitch is the slide per radian turned, $h = d/\theta$, with $\theta$ in radians ($180° = \pi$)."

    def solution(self, p):
        theta = math.radians(p["deg"])
        return (
            f"$\\theta = {num(p['deg'])}° = {angle_tex(theta)} = {num(theta)}$ rad and $d = {num(p['slide'])}$ m, so "
            f"$h = d/\\theta = {num(p['slide'])}/{num(theta)} = {num(self.answer(p))}$ m/rad."
        )


class WhereAPointGoes(Exercise):
    key = "where-a-point-goes"
    title = "Where the screw takes a point"
    labels = XYZ

    def params(self, rng):
        while True:
            p = _pose_params(rng)
            p["angle"] = rp.choice(rng, (math.pi / 2, -math.pi / 2, math.pi))
            p["a"] = rp.integers(rng, -1, 2, nonzero=True)
            a1 = self.answer(p)
            if not (np.allclose(a1, p["a"]) or np.allclose(a1, p["q"]) or not np.any(np.round(a1, 9))):
                return p

    def pose(self, p) -> np.ndarray:
        return screw_pose(p["s"], p["q"], p["angle"], p["slide"])

    def prompt(self, p):
        turn = {90.0: "a quarter turn (90°)", -90.0: "a quarter turn back (−90°)", 180.0: "a half turn (180°)"}
        return (
            f"A body turns by {turn[round(math.degrees(p['angle']))]} about the line through $q = {vec(p['q'])}$ "
            f"along $\\hat\\omega = {vec(p['s'])}$ (right-hand rule) and slides ${num(p['slide'])}$ m along "
            f"$\\hat\\omega$. Where does its point at $a = {vec(p['a'])}$ end up?"
        )

    def answer(self, p):
        return (self.pose(p) @ np.append(p["a"], 1.0))[:3]

    def hint(self, p):
        return (
            r"Split $a - q$ into the part along $\hat\omega$, which only slides, and the part across the axis, "
            r"which turns in the plane perpendicular to $\hat\omega$ (a quarter turn takes $u$ to "
            r"$\hat\omega\times u$). Add $q$ and the slide $d\,\hat\omega$ back."
        )

    def solution(self, p):
        s, r = p["s"], p["a"] - p["q"]
        along, across = (r @ s) * s, r - (r @ s) * s
        turned = (self.pose(p)[:3, :3] @ across).round(12) + 0.0
        return (
            f"$a - q = {vec(r)}$: along the axis ${vec(along)}$, across it ${vec(across)}$, which the turn takes "
            f"to ${vec(turned)}$. So $a' = q + {vec(along)} + {vec(turned)} + {num(p['slide'])}\\,\\hat\\omega = "
            f"{vec(self.answer(p))}$."
        )


class TranslationAxis(Exercise):
    key = "translation-direction"
    title = "A translation as a screw"
    labels = (r"\hat s_x", r"\hat s_y", r"\hat s_z")
    unit = True

    def params(self, rng):
        d = np.array(PYTHAGOREAN[rng.integers(len(PYTHAGOREAN))], dtype=float)
        d = rng.permutation(d) * rng.choice([-1.0, 1.0], 3)
        return {"p": d}

    def prompt(self, p):
        return (
            f"A body moves without turning: every one of its points moves by ${vec(p['p'])}$ m. As a screw motion "
            "it has pitch $h = \\infty$ and its axis is only a direction. Which unit vector $\\hat s$ is it?"
        )

    def answer(self, p):
        return sc.screw_axis(sc.log_se3(translation(p["p"]))).direction

    def hint(self, p):
        return r"The slide is the whole displacement: $\hat s$ points along it and has length 1."

    def solution(self, p):
        n = float(np.linalg.norm(p["p"]))
        return (
            f"$|{vec(p['p'])}| = \\sqrt{{{num(n * n)}}} = {num(n)}$, so $\\hat s = {vec(p['p'])}/{num(n)} = "
            f"{vec(self.answer(p))}$, and the slide is $d = {num(n)}$ m."
        )


class Chasles(Lesson):
    id = "chasles"
    number = 1
    title = "Chasles–Mozzi: every displacement is a screw"
    summary = "Any move of a rigid body from one pose to another is one turn about, and slide along, one axis."
    prerequisites = "vectors, the dot and cross products, and rotation matrices"
    exercises = (PitchOfAMotion(), WhereAPointGoes(), TranslationAxis())
    duration = 4.0
    text = r"""
Put a rigid body somewhere, then move it somewhere else, by any route you like. The theorem of Chasles
and Mozzi says that the same final pose can always be reached by one simple motion: a **screw motion**,
turning about one fixed line while sliding along that same line.

### The theorem

Every rigid displacement is a turn by an angle $\theta$ about a line, the **screw axis**, together with a
slide by a distance $d$ along it. Their ratio is the **pitch** of the screw:

$$h = \frac{d}{\theta} \quad \text{(metres per radian)}.$$

The route the body really took does not matter: only where it started and where it ended.

### Poses

A pose says where a body is and how it is turned. It is written as one $4\times4$ matrix, with the
rotation $R$ of the body's axes and the position $p$ of its origin:

$$T = \begin{bmatrix} R & p \\ 0 & 1 \end{bmatrix}.$$

The body starts at $T_0$ and ends at $T_1$. Somewhere there is a line that the displacement only slides
along itself, and finding it is the whole content of the theorem.

### Why there is an axis

Euler's theorem gives the direction: a rotation of the axes, $R_1R_0^{\mathsf T}$, always turns about one
direction $\hat\omega$ by one angle $\theta$. Every body point then moves by the same amount along
$\hat\omega$, since the turn does not change the component along its own axis. That common amount is the
slide, and any point of the body gives it:

$$d = \hat\omega\cdot(a_1 - a_0) \quad \text{for every body point } a.$$

What is left of each point's motion lies across $\hat\omega$, and there a turn by $\theta$ about a
well-placed parallel line does it all: that line is the screw axis. Points on it only slide along it;
every other point follows a piece of a helix around it.

### Two special cases

$$d = 0:\ \text{a pure rotation},\ h = 0; \qquad \theta = 0:\ \text{a pure translation},\ h = \infty .$$

A pure translation has no axis in the plain sense: its "axis" keeps only a direction, that of the
displacement, as if the line had gone off to infinity. A pure rotation is a hinge.

### In the scene

The frames $T_0$ and $T_1$ (set $T_1$ with the sliders) and the orange box walking along the screw from
one to the other (tick *play* or drag *time*). The line is the screw axis, coloured by its pitch class as in
every scene (the Conventions page lists the colours); a pure translation is drawn as a direction only.
The grey curve is the helix the box's origin traces. Try $T_1$ with no turn, then with no slide along the
axis.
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
            what = (
                f"a pure translation: $\\theta = 0$, slide $d = {num(ax.magnitude, 3)}$ m along "
                f"${vec(ax.direction, 2)}$, $h = \\infty$"
            )
        else:
            what = (
                f"turn $\\theta = {num(theta, 3)}$ rad $= {num(math.degrees(theta), 1)}°$, slide "
                f"$d = {num(ax.pitch * theta, 3)}$ m, pitch $h = d/\\theta = {num(ax.pitch, 3)}$ m/rad  \n"
                f"axis through ${vec(ax.point, 2)}$ along $\\hat\\omega = {vec(ax.direction, 2)}$"
            )
        self.show(self.values, what)
