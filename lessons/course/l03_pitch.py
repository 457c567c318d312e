"""Lesson 3: pitch — zero, finite and infinite; translations as rotations about lines at infinity."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, PointsView, PolylineView, ScrewAxisView, palette


def _twist(rng, translation_chance: float = 0.0) -> np.ndarray:
    s = rp.axis(rng)
    if rng.random() < translation_chance:
        return np.concatenate([np.zeros(3), rp.integers(rng, -3, 3, nonzero=True)])
    q = rp.perpendicular_point(rng, s)
    h = rp.choice(rng, [0.5, -0.5, 1.0, 2.0, -2.0, 0.25, -0.25])  # never 0: the question asks for a slide
    return sc.twist_from_screw(q, s, h, rp.nonzero_int(rng, -3, 3))


class PitchOfTwist(Exercise):
    key = "pitch"
    title = "The pitch of a twist"
    per_radian = (0,)
    unsigned_infinity = True  # ∞ has no sign

    def params(self, rng):
        return {"V": _twist(rng, translation_chance=0.2)}

    def prompt(self, p):
        return f"Find the pitch $h$ (m/rad) of the twist $V = {vec(p['V'])}$. Type `inf` if it is infinite."

    def answer(self, p):
        return np.float64(sc.pitch(p["V"]))

    def hint(self, p):
        return (
            r"$h = \omega^{\mathsf T} v / \omega^{\mathsf T}\omega$; "
            r"when $\omega = 0$ (and $v \ne 0$) the pitch is infinite."
        )

    def solution(self, p):
        w, v = p["V"][:3], p["V"][3:]
        if not np.any(w):
            return r"$\omega = 0$ and $v \ne 0$: a pure translation, $h = \infty$."
        return (
            f"$\\omega^{{\\mathsf T}}v = {num(w @ v)}$, $\\omega^{{\\mathsf T}}\\omega = {num(w @ w)}$, "
            f"so $h = {num(self.answer(p))}$."
        )


class AdvancePerTurn(Exercise):
    key = "advance"
    title = "Advance per turn"
    per_turn = (0,)

    def params(self, rng):
        return {"V": _twist(rng)}

    def prompt(self, p):
        return (
            f"A body moves with the constant twist $V = {vec(p['V'])}$. How far (m) does a point on the screw "
            "axis travel while the body makes one full turn? Give a signed distance along $\\omega$."
        )

    def answer(self, p):
        return np.float64(2 * math.pi * sc.pitch(p["V"]))

    def hint(self, p):
        return r"Points on the axis move only along it, at $h\,|\omega|$; one turn takes $2\pi/|\omega|$ seconds."

    def solution(self, p):
        h = sc.pitch(p["V"])
        return f"$h = {num(h)}$ m/rad, so one turn ($2\\pi$ rad) advances $2\\pi h = {num(self.answer(p))}$ m."


class AlongAxisPart(Exercise):
    key = "split"
    title = "Slide and swirl"
    labels = ("v_{\\parallel x}", "v_{\\parallel y}", "v_{\\parallel z}")

    def params(self, rng):
        s = rp.axis(rng) + rp.choice(rng, [0.0, 1.0]) * rp.axis(rng)
        if not np.any(s):
            s = np.array([0.0, 0.0, 1.0])
        w = s * rp.nonzero_int(rng, -2, 2)
        v = rp.integers(rng, -3, 3, nonzero=True)
        while w @ v == 0 or w @ v == w @ w or not np.any(np.cross(w, v)):  # answer 0, ω or v: no question
            v = rp.integers(rng, -3, 3, nonzero=True)
        return {"w": w, "v": v}

    def prompt(self, p):
        return (
            f"For $V = (\\omega, v)$ with $\\omega = {vec(p['w'])}$ and $v = {vec(p['v'])}$, find the part "
            "$v_\\parallel$ of $v$ along the axis (the slide $h\\omega$); the rest, $v - v_\\parallel$, is "
            "$-\\omega\\times q$."
        )

    def answer(self, p):
        V = np.concatenate([p["w"], p["v"]])
        return sc.pitch(V) * p["w"]

    def hint(self, p):
        return (
            r"$v_\parallel = h\,\omega$ with $h = \omega^{\mathsf T}v/\omega^{\mathsf T}\omega$: "
            r"the projection of $v$ on $\omega$."
        )

    def solution(self, p):
        w, v = p["w"], p["v"]
        return (
            f"$h = {num(w @ v)}/{num(w @ w)} = {num((w @ v) / (w @ w))}$, "
            f"so $v_\\parallel = h\\omega = {vec(self.answer(p))}$."
        )


class Pitch(Lesson):
    id = "pitch"
    number = 3
    title = "Pitch: zero, finite, infinite"
    summary = "How far a screw slides per radian; translations as turns about a line at infinity."
    needs = ("chasles", "twists")
    exercises = (PitchOfTwist(), AdvancePerTurn(), AlongAxisPart())
    text = r"""
Every twist $V = (\omega, v)$ with $\omega \ne 0$ is a turn about an axis together with a slide along it
({lesson:twists}). How much slide per turn is the pitch, and a translation is the case where it is
infinite.

### Slide and swirl

Split $v$ into its part along $\omega$ and the rest. The part along $\omega$ is the slide, $h\omega$, and it
defines the **pitch**

$$h = \frac{\omega^{\mathsf T} v}{\omega^{\mathsf T}\omega} \quad \text{(metres per radian)}.$$

The rest, $v - h\omega = -\omega\times q$, is the swirl about the axis through $q$.

### Three kinds of screw

$$h = 0:\ \text{a turn}, \qquad 0 < |h| < \infty:\ \text{a screw}, \qquad \omega = 0,\ v \ne 0:\ h = \infty .$$

A turn (a hinge) leaves the points of its axis still. A screw moves them along the axis at $h|\omega|$, and
every other point along a helix that advances $2\pi h$ per full turn; positive $h$ is a right-handed screw.
A pure translation has $\omega^{\mathsf T}\omega = 0$, and we say its pitch is infinite. An infinite pitch
has no sign: $+\infty$ and $-\infty$ are the same pitch.

### Why infinite

Turn about an axis at distance $R$ from the origin at the rate $|\omega| = u/R$: the origin moves at the
speed $u$. Now let $R$ grow while $u$ stays fixed,

$$|\omega| = \frac{u}{R} \to 0 \quad \text{as } R \to \infty :$$

the circles the points follow flatten into parallel straight lines, and in the limit the motion is a
translation with velocity $v$. A translation is a turn about a line at infinity; its twist is $(0, v)$ and its
"axis" keeps only a direction, that of $v$. Or keep the slide $h\omega$ fixed and let $\omega$ shrink: then
$h = |h\omega|/|\omega|$ grows without bound. Either way, a translation is where $h \to \infty$ ends.

### In the scene

The origin's velocity is held at $u = 1$ m/s along $y$, plus the slide. Move *1/R* towards 0 to push the axis
away: its colour tells the pitch class (blue zero, orange or purple finite, green infinite, and then only its
direction is drawn). The grey curves are the paths of a row of body points and the blue arrows their
velocities: watch the paths straighten as the axis leaves, and set the pitch to see them become helices.
"""

    def build(self):
        self.kappa = self.slider("1/R: axis closeness (1/m)", 0.0, 2.0, 0.05, 1.0)
        self.h = self.slider("pitch h (m/rad)", -1.0, 1.0, 0.05, 0.0)
        self.duration_s = self.slider("path duration (s)", 0.5, 8.0, 0.5, 4.0)
        self.values = self.readout()
        self.axis = ScrewAxisView(self.scene, self.name("axis"), length=6.0)
        self.paths = PolylineView(self.scene, self.name("paths"))
        self.points = PointsView(self.scene, self.name("points"))
        self.vel = ArrowsView(self.scene, self.name("velocities"), palette.BLUE, 0.015, 0.04, 0.08)

    def twist(self) -> np.ndarray:
        """Origin velocity (0, 1, 0) m/s from a turn about the z-parallel axis through (-R, 0, 0),
        plus the slide hω; for 1/R = 0 the translation (0, 0, 0, 0, 1, 0)."""
        k = self.kappa.value
        if k == 0:
            return np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
        return sc.twist_from_screw(np.array([-1.0 / k, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]), self.h.value, k)

    def update(self):
        V = self.twist()
        ax = sc.screw_axis(V)
        body = np.stack([np.linspace(-1.0, 1.0, 5), np.zeros(5), np.zeros(5)], axis=1)
        t = np.linspace(0.0, self.duration_s.value, 60)
        T = sc.exp_se3(V * t[:, None])  # (60, 4, 4)
        paths = np.einsum("tij,nj->nti", T[:, :3, :3], body) + T[None, :, :3, 3]
        self.paths.update(paths)
        self.points.update(body)
        self.vel.update(body, sc.point_velocity(V, body))
        self.axis.update(ax, anchor=np.zeros(3))
        if math.isinf(ax.pitch):
            self.show(self.values, f"$V = {vec(V, 3)}$: $\\omega = 0$, so $h = \\infty$ — a translation.")
        else:
            self.show(
                self.values,
                f"$V = {vec(V, 3)}$, axis at $R = {num(1 / self.kappa.value, 3)}$ m  \n"
                f"$h = \\omega^{{\\mathsf T}}v/\\omega^{{\\mathsf T}}\\omega = {num(ax.pitch, 3)}$ m/rad",
            )
