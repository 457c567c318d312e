"""Lesson 2: twists V = (ω, v), with v = −ω × q + hω."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, XYZ, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, PointsView, PolylineView, ScrewAxisView, TwistView, palette


class HingeTwist(Exercise):
    key = "hinge"
    title = "The twist of a hinge"
    labels = TWIST

    def params(self, rng):
        s = rp.axis(rng)
        return {"s": s, "q": rp.perpendicular_point(rng, s), "rate": rp.nonzero_int(rng, -4, 4)}

    def prompt(self, p):
        return (
            f"A revolute joint (pitch 0) turns about the axis through $q = {vec(p['q'])}$ along "
            f"$\\hat s = {vec(p['s'])}$ at $\\dot\\theta = {num(p['rate'])}$ rad/s. "
            "Find its twist $V = (\\omega, v)$ in the fixed frame."
        )

    def answer(self, p):
        return sc.twist_from_screw(p["q"], p["s"], 0.0, p["rate"])

    def hint(self, p):
        return r"$\omega = \hat s\,\dot\theta$ and, for pitch zero, $v = -\omega \times q$."

    def solution(self, p):
        w = p["s"] * p["rate"]
        return (
            f"$\\omega = \\hat s\\,\\dot\\theta = {vec(w)}$, $\\omega \\times q = {vec(np.cross(w, p['q']))}$, "
            f"so $v = -\\omega\\times q = {vec(-np.cross(w, p['q']))}$ and $V = {vec(self.answer(p))}$."
        )


class ScrewTwist(Exercise):
    key = "screw"
    title = "A screw joint"
    labels = TWIST

    def params(self, rng):
        s = rp.axis(rng)
        return {
            "s": s,
            "q": rp.perpendicular_point(rng, s),
            "h": rp.choice(rng, [-1.0, -0.5, 0.25, 0.5, 1.0, 2.0]),
            "rate": rp.nonzero_int(rng, -3, 3),
        }

    def prompt(self, p):
        return (
            f"A body screws along the axis through $q = {vec(p['q'])}$ with direction $\\hat s = {vec(p['s'])}$, "
            f"pitch $h = {num(p['h'])}$ m/rad, turning at $\\dot\\theta = {num(p['rate'])}$ rad/s. Find $V$."
        )

    def answer(self, p):
        return sc.twist_from_screw(p["q"], p["s"], p["h"], p["rate"])

    def hint(self, p):
        return r"$v = -\omega \times q + h\,\omega$ with $\omega = \hat s\,\dot\theta$."

    def solution(self, p):
        w = p["s"] * p["rate"]
        return (
            f"$\\omega = {vec(w)}$; $-\\omega\\times q = {vec(-np.cross(w, p['q']))}$ and "
            f"$h\\omega = {vec(p['h'] * w)}$; their sum is $v$, so $V = {vec(self.answer(p))}$."
        )


class AxisPoint(Exercise):
    key = "axis-point"
    title = "Where is the axis?"
    labels = XYZ

    def params(self, rng):
        s = rp.axis(rng)
        q = rp.perpendicular_point(rng, s)
        while not np.any(q):  # an axis through the origin would make the answer 0
            q = rp.perpendicular_point(rng, s)
        return {"V": sc.twist_from_screw(q, s, rp.choice(rng, [0.0, 0.0, 0.5, -1.0]), rp.nonzero_int(rng, -3, 3))}

    def prompt(self, p):
        return (
            f"A body moves with the twist $V = {vec(p['V'])}$. Find the point $q$ of its screw axis "
            "closest to the origin."
        )

    def answer(self, p):
        return sc.screw_axis(p["V"]).point

    def hint(self, p):
        return (
            r"Cross $\omega$ with $v = -\omega\times q + h\omega$: for $q \perp \omega$, "
            r"$\omega \times v = |\omega|^2 q$."
        )

    def solution(self, p):
        w, v = p["V"][:3], p["V"][3:]
        return (
            f"$\\omega \\times v = {vec(np.cross(w, v))}$ and $|\\omega|^2 = {num(w @ w)}$, "
            f"so $q = \\omega\\times v / |\\omega|^2 = {vec(self.answer(p))}$."
        )


class Twists(Lesson):
    id = "twists"
    number = 2
    title = "Twists"
    summary = "A rigid body's velocity as one 6-vector V = (ω, v)."
    needs = ("chasles",)
    exercises = (HingeTwist(), ScrewTwist(), AxisPoint())
    text = r"""
At any instant a moving rigid body has one angular velocity, shared by all its points, while each point
has its own linear velocity. Six numbers say it all.

### One velocity for the whole body

The **twist** of the body is

$$V = (\omega, v) \in \mathbb{R}^6, \qquad v_p = v + \omega\times p ,$$

where $\omega$ (rad/s) is the angular velocity and $v$ is the velocity of the body point passing through
the origin of the fixed frame right now (the body need not reach that far: imagine it does). From the two,
the second formula gives the velocity of the body point at any $p$.

### The twist of a screw

Let the body turn at the rate $\dot\theta$ about an axis through $q$ with unit direction $\hat s$, and slide
along that axis by $h$ metres per radian (the pitch). Then

$$\omega = \hat s\,\dot\theta, \qquad v = -\omega \times q + h\,\omega .$$

The first term of $v$ is the origin carried round the axis: the origin sits at $0 - q$ from the axis
point, so it moves with $\omega\times(0 - q)$. The second term is the slide, the same for every point.

### Example: a hinge

A hinge (pitch $0$) along $z$ through $q = (2, 0, 0)$, turning at 3 rad/s, has $\omega = (0, 0, 3)$ and
$v = -(0, 0, 3)\times(2, 0, 0) = (0, -6, 0)$: the body point at the origin, 2 m from the hinge, moves at
6 m/s towards $-y$. So

$$V = (0, 0, 3,\ 0, -6, 0).$$

### In the scene

The line is the screw axis, coloured by its pitch (blue for a hinge, orange for a right-handed and purple
for a left-handed screw). The red arrow is $\omega$ and the blue arrow $v$, both drawn at the origin; $v$ is
split into $-\omega\times q$ (thin purple) and $h\omega$ (thin orange). The grey curve is the path the origin
point follows over one turn. The controls start at the example.
"""

    def build(self):
        self.az = self.slider("axis azimuth (°)", -180.0, 180.0, 5.0, 0.0)
        self.el = self.slider("axis elevation (°)", -90.0, 90.0, 5.0, 90.0)
        self.qx = self.slider("q_x (m)", -3.0, 3.0, 0.1, 2.0)
        self.qy = self.slider("q_y (m)", -3.0, 3.0, 0.1, 0.0)
        self.rate = self.slider("rate θ̇ (rad/s)", -5.0, 5.0, 0.1, 3.0)
        self.h = self.slider("pitch h (m/rad)", -1.0, 1.0, 0.05, 0.0)
        self.scale = self.slider("arrow scale", 0.05, 1.0, 0.05, 0.3)
        self.values = self.readout()
        self.axis = ScrewAxisView(self.scene, self.name("axis"), length=6.0)
        self.arrows = TwistView(self.scene, self.name("twist"))
        self.parts = ArrowsView(self.scene, self.name("v-parts"), palette.PURPLE, 0.008, 0.025, 0.05)
        self.slide = ArrowsView(self.scene, self.name("v-slide"), palette.ORANGE, 0.008, 0.025, 0.05)
        self.path = PolylineView(self.scene, self.name("path"))
        self.origin = PointsView(self.scene, self.name("origin"))

    def twist(self) -> np.ndarray:
        az, el = math.radians(self.az.value), math.radians(self.el.value)
        s = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        q = np.array([self.qx.value, self.qy.value, 0.0])
        return sc.twist_from_screw(q, s, self.h.value, self.rate.value), q, s

    def update(self):
        V, q, s = self.twist()
        k = self.scale.value
        w, v = V[:3], V[3:]
        self.origin.update(np.zeros((1, 3)))
        moving = bool(np.any(V != 0))
        self.axis.visible = moving
        if moving:
            self.axis.update(sc.screw_axis(V), anchor=q)
            t = np.linspace(0.0, 2 * math.pi / abs(self.rate.value), 97)
            self.path.update(sc.exp_se3(V * t[:, None])[:, :3, 3])
        else:
            self.path.update(np.zeros((2, 3)), visible=False)
        self.arrows.scale = k
        self.arrows.update(V)
        self.parts.update(np.zeros(3), -k * np.cross(w, q))
        self.slide.update(-k * np.cross(w, q), k * self.h.value * w)
        self.show(
            self.values,
            f"$\\omega = {vec(w, 3)}$ rad/s  \n$v = {vec(v, 3)}$ m/s  \n"
            f"$V = {vec(V, 3)}$" + ("" if moving else " (at rest)"),
        )
