"""Lesson 7: the adjoint — one screw seen from two frames; space and body screws; V_a = Ad_T_ab V_b."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import FrameView, ScrewAxisView

TURNS = (math.pi / 2, -math.pi / 2, math.pi)


def random_pose(rng, lo: int = -2, hi: int = 2) -> np.ndarray:
    """A pose with a quarter or half turn about a coordinate axis and an integer translation."""
    T = np.eye(4)
    T[:3, :3] = np.round(sc.exp_so3(rp.axis(rng) * rp.choice(rng, TURNS)))  # exact: entries 0, ±1
    T[:3, 3] = rp.integers(rng, lo, hi, nonzero=True)
    return T


def planar_pose(rng) -> np.ndarray:
    """A pose turned by a multiple of π/2 about z, with an integer translation in the plane."""
    T = np.eye(4)
    T[:3, :3] = np.round(sc.exp_so3([0.0, 0.0, rp.choice(rng, (0.0,) + TURNS)]))
    T[:2, 3] = rp.integers(rng, -3, 3, 2, nonzero=True)
    return T


class ChangeFrame(Exercise):
    key = "change-frame"
    title = "A twist in another frame"
    labels = TWIST

    def params(self, rng):
        return {"T": random_pose(rng), "V": rp.integers(rng, -2, 2, 6, nonzero=True)}

    def prompt(self, p):
        return (
            f"The frame $\\{{b\\}}$ is at $$T_{{sb}} = {mat(p['T'])}$$ in $\\{{s\\}}$. A body moves with the twist "
            f"$V_b = {vec(p['V'])}$ in $\\{{b\\}}$ coordinates. Find the same twist in $\\{{s\\}}$ coordinates."
        )

    def answer(self, p):
        return sc.transform_twist(p["T"], p["V"])

    def hint(self, p):
        return (
            r"$V_s = \mathrm{Ad}_{T_{sb}} V_b$: $\omega_s = R\,\omega_b$ and $v_s = p \times (R\,\omega_b) + R\,v_b$."
        )

    def solution(self, p):
        R, t = p["T"][:3, :3], p["T"][:3, 3]
        Rw, Rv = R @ p["V"][:3], R @ p["V"][3:]
        return (
            f"$R\\omega_b = {vec(Rw)}$, $p\\times R\\omega_b = {vec(np.cross(t, Rw))}$, $Rv_b = {vec(Rv)}$, so "
            f"$V_s = {vec(self.answer(p))}$."
        )


class BodyScrew(Exercise):
    key = "body-screw"
    title = "A space screw as a body screw"
    labels = TWIST
    unit = True

    def params(self, rng):
        s = rp.axis(rng)
        return {"M": planar_pose(rng), "s": s, "q": rp.perpendicular_point(rng, s, -2, 2)}

    def S(self, p) -> np.ndarray:
        return sc.twist_from_screw(p["q"], p["s"], 0.0)

    def prompt(self, p):
        return (
            f"A robot's tool frame at home is $$M = {mat(p['M'])}.$$ One of its joints has the space screw "
            f"$S = {vec(self.S(p))}$ (a hinge). Find the same joint's body screw $B$, in tool-frame coordinates."
        )

    def answer(self, p):
        return sc.transform_twist(sc.inv_se3(p["M"]), self.S(p))

    def hint(self, p):
        return (
            r"$B = \mathrm{Ad}_{M^{-1}} S$, with $M^{-1} = (R^{\mathsf T}, -R^{\mathsf T}p)$. Or directly: "
            r"the axis direction in tool coordinates is $R^{\mathsf T}\hat\omega$, a point on it is "
            r"$R^{\mathsf T}(q - p)$, and $B = (\hat\omega_b, -\hat\omega_b\times q_b)$."
        )

    def solution(self, p):
        R, t = p["M"][:3, :3], p["M"][:3, 3]
        wb, qb = R.T @ p["s"], R.T @ (p["q"] - t)
        return (
            f"In the tool frame the axis runs along $\\hat\\omega_b = {vec(wb)}$ through $q_b = {vec(qb)}$, so "
            f"$B = {vec(self.answer(p))}$."
        )


class InvariantPitch(Exercise):
    key = "pitch-invariant"
    title = "What the frame does not change"

    def params(self, rng):
        while True:
            w, v = rp.integers(rng, -2, 2, nonzero=True), rp.integers(rng, -2, 2)
            if w @ v != 0:  # a pitch of 0 would be a guess away
                return {"T": random_pose(rng), "V": np.concatenate([w, v])}

    def prompt(self, p):
        return (
            f"A twist is $V_s = {vec(p['V'])}$ in $\\{{s\\}}$, and the frame $\\{{b\\}}$ is at "
            f"$$T_{{sb}} = {mat(p['T'])}.$$ What is the pitch (m/rad) of the same twist written in $\\{{b\\}}$ "
            "coordinates, $V_b = \\mathrm{Ad}_{T_{bs}} V_s$?"
        )

    def answer(self, p):
        return np.float64(sc.pitch(sc.transform_twist(sc.inv_se3(p["T"]), p["V"])))

    def hint(self, p):
        return (
            r"The pitch belongs to the screw, not to the frame: with $\omega_b = R^{\mathsf T}\omega_s$ and "
            r"$v_b = R^{\mathsf T}(v_s - p\times\omega_s)$, $\omega_b\cdot v_b = \omega_s\cdot v_s$."
        )

    def solution(self, p):
        w, v = p["V"][:3], p["V"][3:]
        return (
            f"$h = \\omega\\cdot v / \\omega\\cdot\\omega = {num(w @ v)} / {num(w @ w)} = {num(self.answer(p))}$ "
            "m/rad, in either frame ($T_{sb}$ is not needed)."
        )


class Adjoint(Lesson):
    id = "adjoint"
    number = 7
    title = "The adjoint: one screw, two frames"
    summary = "V_a = Ad_T_ab V_b rewrites a twist in another frame; space screws S_i and body screws B_i = Ad_M⁻¹ S_i."
    needs = ("twists", "velocity-field", "poe")
    exercises = (ChangeFrame(), BodyScrew(), InvariantPitch())
    text = r"""
A twist is a physical thing, a screw axis with a rate; its six numbers depend on the frame they are written
in, because $v$ is the velocity of the body point at that frame's origin. The adjoint converts them.

### One screw, two sets of numbers

If frame $\{b\}$ sits at $T_{ab} = (R, p)$ in frame $\{a\}$, the same twist has the coordinates

$$V_a = \mathrm{Ad}_{T_{ab}} V_b, \qquad
\mathrm{Ad}_{T} = \begin{bmatrix} R & 0 \\ \lbrack p\rbrack R & R \end{bmatrix}, \qquad
\omega_a = R\,\omega_b,\quad v_a = p\times R\,\omega_b + R\,v_b .$$

$R$ turns the vectors into $\{a\}$'s axes, and $p\times\omega_a$ moves the reference point from $\{b\}$'s
origin to $\{a\}$'s ({lesson:velocity-field}: $v_p = v + \omega\times p$). The inverse is
$\mathrm{Ad}_{T_{ab}}^{-1} = \mathrm{Ad}_{T_{ba}}$, and in matrix form $[V_a] = T_{ab}[V_b]T_{ab}^{-1}$.

### Example

Let $\{b\}$ be at $p = (2, 0, 0)$, turned by $90°$ about $z$, and take a hinge along $\{b\}$'s $z$ axis
through its origin at 1 rad/s, $V_b = (0, 0, 1, 0, 0, 0)$. In $\{s\}$, $\omega_s = (0, 0, 1)$ and
$v_s = (2, 0, 0)\times(0, 0, 1) = (0, -2, 0)$:

$$V_s = (0, 0, 1,\ 0, -2, 0),$$

the hinge through $(2, 0, 0)$ of {lesson:twists}.

### What does not change

The axis itself (the same line in space), the magnitude $|\omega|$ and the pitch:

$$h_a = \frac{R\omega_b\cdot(p\times R\omega_b + Rv_b)}{|\omega_b|^2} = \frac{\omega_b\cdot v_b}{|\omega_b|^2} = h_b .$$

### Space and body screws

The POE of {lesson:poe} writes the joint screws in the space frame. They can as well be written in the
tool frame at home, $B_i = \mathrm{Ad}_{M^{-1}} S_i$, and then

$$T(\theta) = M\,e^{[B_1]\theta_1}\cdots e^{[B_n]\theta_n},$$

because $M e^{[B]\theta} M^{-1} = e^{[\mathrm{Ad}_M B]\theta} = e^{[S]\theta}$: move every $M$ to the front. For
the planar 3R ($M$ the translation by $(3, 0, 0)$) the tool sees its joints 3, 2 and 1 m behind it:
$B_1 = (0, 0, 1, 0, 3, 0)$, $B_2 = (0, 0, 1, 0, 2, 0)$, $B_3 = (0, 0, 1, 0, 1, 0)$.

### Carrying a screw along

The adjoint also *moves* screws. If a body carrying the screw $S$ (say, the axis of a joint mounted on it)
is displaced by $T$, the screw it carries becomes

$$S' = \mathrm{Ad}_T\,S ,$$

the same numbers as "$S$ written in a frame at $T$", read in the fixed frame.

### In the scene

The thin line (coloured by pitch, as everywhere) is a screw drawn from its $\{s\}$ coordinates $V_s$; move
the frame $\{b\}$ with the sliders. The readout gives $V_b = \mathrm{Ad}_{T_{bs}}V_s$: its numbers change, but
drawn inside $\{b\}$ (the thick line, a child of $\{b\}$ in the scene) it lands on the same line, with the same
pitch. Tick *misread* to draw $V_b$'s numbers as if they were $\{s\}$ coordinates: a different screw, unless
$\{b\} = \{s\}$.
"""

    def build(self):
        self.qx = self.slider("screw: axis point x (m)", -2.0, 2.0, 0.1, 1.0)
        self.az = self.slider("screw: axis azimuth (°)", -180.0, 180.0, 5.0, 90.0)
        self.el = self.slider("screw: axis elevation (°)", -90.0, 90.0, 5.0, 30.0)
        self.h = self.slider("screw: pitch h (m/rad)", -1.0, 1.0, 0.05, 0.3)
        self.bx = self.slider("{b}: x (m)", -3.0, 3.0, 0.1, -1.5)
        self.by = self.slider("{b}: y (m)", -3.0, 3.0, 0.1, -1.0)
        self.bz = self.slider("{b}: z (m)", -2.0, 2.0, 0.1, 0.5)
        self.yaw = self.slider("{b}: turn about z (°)", -180.0, 180.0, 5.0, 60.0)
        self.tilt = self.slider("{b}: turn about x (°)", -180.0, 180.0, 5.0, 20.0)
        self.misread = self.checkbox("misread V_b as {s} coordinates", False)
        self.values = self.readout()
        self.axis_s = ScrewAxisView(self.scene, self.name("axis_s"), name="V_s", length=7.0, arrow_length=0.5)
        self.frame_b = FrameView(self.scene, self.name("b"), "{b}", axes_length=0.5)
        self.axis_b = ScrewAxisView(
            self.scene, self.name("b", "axis_b"), name="V_b drawn in {b}", length=5.0, arrow_length=0.7, thickness=0.03
        )
        self.wrong = ScrewAxisView(self.scene, self.name("misread"), name="V_b read in {s}", length=7.0)

    def update(self):
        az, el = math.radians(self.az.value), math.radians(self.el.value)
        s = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        V_s = sc.twist_from_screw([self.qx.value, 0.0, 0.0], s, self.h.value, 1.0)
        yaw, tilt = math.radians(self.yaw.value), math.radians(self.tilt.value)
        T_sb = np.eye(4)
        T_sb[:3, :3] = sc.exp_so3([0.0, 0.0, yaw]) @ sc.exp_so3([tilt, 0.0, 0.0])
        T_sb[:3, 3] = (self.bx.value, self.by.value, self.bz.value)
        V_b = sc.transform_twist(sc.inv_se3(T_sb), V_s)
        self.axis_s.update(sc.screw_axis(V_s), anchor=(0.0, 0.0, 0.0))
        self.frame_b.update(T_sb)
        self.axis_b.update(sc.screw_axis(V_b), anchor=(0.0, 0.0, 0.0))
        self.wrong.visible = bool(self.misread.value)
        self.wrong.update(sc.screw_axis(V_b), anchor=(0.0, 0.0, 0.0))
        self.show(
            self.values,
            f"$T_{{sb}} = {mat(T_sb, 2)}$  \n"
            f"$V_s = {vec(V_s, 2)}$, pitch ${num(sc.pitch(V_s), 3)}$  \n"
            f"$V_b = \\mathrm{{Ad}}_{{T_{{bs}}}}V_s = {vec(V_b, 2)}$, pitch ${num(sc.pitch(V_b), 3)}$  \n"
            f"$|\\omega_s| = {num(np.linalg.norm(V_s[:3]), 3)}$, $|\\omega_b| = {num(np.linalg.norm(V_b[:3]), 3)}$",
        )
