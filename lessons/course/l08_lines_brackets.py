"""Lesson 8: lines and the bracket — Plücker coordinates, the mutual moment, lines at infinity, the Klein form, and
[X, Y] = ad_X Y as the rate of change of a screw Y carried by the motion of X."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ScrewAxisView

LINE = (r"\hat s_x", r"\hat s_y", r"\hat s_z", r"(q\times\hat s)_x", r"(q\times\hat s)_y", r"(q\times\hat s)_z")
PYTHAGOREAN = ((0, 3, 4), (3, 0, 4), (1, 2, 2), (2, 1, 2), (2, 2, 1), (0, 0, 2), (2, 3, 6), (6, 2, 3))
# unit directions with components a student can multiply by hand
DIRECTIONS = np.array(
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.6, 0.8, 0], [0, 0.6, 0.8], [0.8, 0, 0.6], [-0.6, 0.8, 0], [0, -0.8, 0.6]]
)


def line(point, direction) -> np.ndarray:
    """The unit Plücker coordinates (ŝ, q × ŝ) of the line through `point` along `direction`: a zero-pitch
    unit screw, written like a twist."""
    return sc.twist_from_screw(point, direction, 0.0, 1.0)


def mutual_moment(L1, L2) -> float:
    """L₁ ∘ L₂ = ŝ₁·(q₂ × ŝ₂) + ŝ₂·(q₁ × ŝ₁): the reciprocal product of two lines."""
    return float(sc.reciprocal_product(L1, sc.twist_to_wrench(L2)))


class PluckerLine(Exercise):
    key = "plucker"
    title = "Plücker coordinates of a line"
    labels = LINE
    unit = True

    def params(self, rng):
        while True:
            a = rp.integers(rng, -2, 2, nonzero=True)
            d = np.array(PYTHAGOREAN[rng.integers(len(PYTHAGOREAN))], dtype=float)
            d = rng.permutation(d) * rng.choice([-1.0, 1.0], 3)
            if np.any(np.cross(a, d)):  # a line through the origin has no moment: too easy
                return {"a": a, "b": a + d}

    def prompt(self, p):
        return (
            f"A line passes through $a = {vec(p['a'])}$ and $b = {vec(p['b'])}$ and is directed from $a$ to $b$. "
            r"Write its unit Plücker coordinates $L = (\hat s,\ q\times\hat s)$."
        )

    def answer(self, p):
        return line(p["a"], p["b"] - p["a"])

    def hint(self, p):
        return (
            r"$\hat s = (b - a)/|b - a|$, and any point of the line will do for $q$: the moment $q\times\hat s$ is the "
            r"same for $a$ and for $b$."
        )

    def solution(self, p):
        d = p["b"] - p["a"]
        n = float(np.linalg.norm(d))
        s = d / n
        return (
            f"$b - a = {vec(d)}$ has length ${num(n)}$, so $\\hat s = {vec(s)}$; $a\\times\\hat s = "
            f"{vec(np.cross(p['a'], s))}$ "
            f"(and $b\\times\\hat s$ is the same). $L = {vec(self.answer(p))}$."
        )


class MutualMoment(Exercise):
    key = "mutual-moment"
    title = "The mutual moment of two lines"

    def params(self, rng):
        while True:
            i, j = rng.choice(len(DIRECTIONS), 2, replace=False)
            p = {
                "q1": rp.integers(rng, -2, 2),
                "s1": DIRECTIONS[i] * rng.choice([-1.0, 1.0]),
                "q2": rp.integers(rng, -2, 2),
                "s2": DIRECTIONS[j] * rng.choice([-1.0, 1.0]),
            }
            if abs(self.answer(p)) > 1e-9:  # lines that meet or are parallel: the answer would be 0
                return p

    def prompt(self, p):
        return (
            f"Line 1 passes through $q_1 = {vec(p['q1'])}$ along $\\hat s_1 = {vec(p['s1'])}$, line 2 through "
            f"$q_2 = {vec(p['q2'])}$ along $\\hat s_2 = {vec(p['s2'])}$. Find their mutual moment $L_1\\circ L_2$."
        )

    def answer(self, p):
        return np.float64(mutual_moment(line(p["q1"], p["s1"]), line(p["q2"], p["s2"])))

    def hint(self, p):
        return (
            r"$L_1\circ L_2 = \hat s_1\cdot(q_2\times\hat s_2) + \hat s_2\cdot(q_1\times\hat s_1)$, which is "
            r"$(q_1 - q_2)\cdot(\hat s_1\times\hat s_2)$: only the offset between the lines across both directions "
            r"counts."
        )

    def solution(self, p):
        q1, s1, q2, s2 = p["q1"], p["s1"], p["q2"], p["s2"]
        m1, m2 = np.cross(q1, s1), np.cross(q2, s2)
        return (
            f"$q_1\\times\\hat s_1 = {vec(m1)}$ and $q_2\\times\\hat s_2 = {vec(m2)}$, so $L_1\\circ L_2 = "
            f"{num(s1 @ m2)} + {num(s2 @ m1)} = {num(self.answer(p))}$. Check: $(q_1 - q_2)\\cdot(\\hat "
            f"s_1\\times\\hat s_2) = "
            f"{vec(q1 - q2)}\\cdot{vec(np.cross(s1, s2))}$ gives the same number."
        )


class Bracket(Exercise):
    key = "bracket"
    title = "The bracket of two twists"
    labels = TWIST

    def params(self, rng):
        while True:
            X, Y = rp.integers(rng, -2, 2, 6, nonzero=True), rp.integers(rng, -2, 2, 6, nonzero=True)
            if np.any(sc.ad(X) @ Y):
                return {"X": X, "Y": Y}

    def prompt(self, p):
        return (
            f"Find the bracket $[X, Y] = \\mathrm{{ad}}_X Y$ of the twists $X = {vec(p['X'])}$ and $Y = {vec(p['Y'])}$."
        )

    def answer(self, p):
        return sc.ad(p["X"]) @ p["Y"]

    def hint(self, p):
        return (
            r"$[X, Y] = (\omega_X\times\omega_Y,\ \omega_X\times v_Y - \omega_Y\times v_X)$: the order matters, "
            r"$[Y, X] = -[X, Y]$."
        )

    def solution(self, p):
        wx, vx, wy, vy = p["X"][:3], p["X"][3:], p["Y"][:3], p["Y"][3:]
        return (
            f"$\\omega_X\\times\\omega_Y = {vec(np.cross(wx, wy))}$, $\\omega_X\\times v_Y = {vec(np.cross(wx, vy))}$, "
            f"$\\omega_Y\\times v_X = {vec(np.cross(wy, vx))}$, so $[X, Y] = {vec(self.answer(p))}$."
        )


class LinesAndBrackets(Lesson):
    id = "lines-brackets"
    number = 8
    title = "Lines and the bracket"
    summary = (
        "Lines as zero-pitch screws, their mutual moment, the Klein form, and [X, Y]: how one motion moves a screw."
    )
    needs = ("twists", "pitch", "adjoint")
    exercises = (PluckerLine(), MutualMoment(), Bracket())
    camera = ((4.5, -4.0, 3.0), (0.0, 0.0, 0.5))
    text = r"""
A screw of pitch zero is a line, and the geometry of lines is where screw theory began. Two operations on
screws come from it: the mutual moment of two lines, and the bracket, which says how the motion of one
screw moves another.

### Plücker coordinates of a line

The line through $q$ along the unit direction $\hat s$ is the zero-pitch unit screw

$$L = (\hat s,\ q\times\hat s), \qquad \hat s\cdot(q\times\hat s) = 0 .$$

Any point of the line gives the same second half, the line's moment about the origin: sliding $q$ along
$\hat s$ adds $\hat s\times\hat s = 0$. A multiple $\lambda L$ ($\lambda > 0$) is the same directed line, and
every 6-vector $(\omega, v)$ with $\omega \ne 0$ and $\omega\cdot v = 0$ is a line.

### The mutual moment of two lines

$$L_1\circ L_2 = \hat s_1\cdot(q_2\times\hat s_2) + \hat s_2\cdot(q_1\times\hat s_1) = -d\sin\alpha ,$$

where $d = (q_2 - q_1)\cdot\hat n$ is the distance between the lines along their common normal
$\hat n = \hat s_1\times\hat s_2/|\hat s_1\times\hat s_2|$ and $\alpha$ the angle from $\hat s_1$ to $\hat s_2$ about
$\hat n$. It vanishes exactly when the two lines meet or are parallel. Written with the halves of the two
screws it is the symmetric pairing $\omega_1\cdot v_2 + v_1\cdot\omega_2$, and it does not change when both
lines are moved by the same displacement ($\mathrm{Ad}_T$ keeps it).

### Lines at infinity

Move a line away, parallel to itself, to a distance $R$, and divide its coordinates by $R$ (the same line):
as $R\to\infty$ the direction half dies and what is left is

$$L_\infty = (0,\ \hat v),$$

a line at infinity. It is the screw of a pure translation ({lesson:pitch}), and its mutual moment with an
ordinary line, $\hat v\cdot\hat s$, vanishes when the translation is across that line.

### The Klein form and the pitch

Two quadratic forms live on screws: the Klein form $\langle V, V\rangle = 2\,\omega\cdot v$, the mutual moment of
a screw with itself, and the Killing form $\omega\cdot\omega$. Their ratio is the pitch:

$$h = \frac{\tfrac12\langle V, V\rangle}{\omega\cdot\omega} = \frac{\omega\cdot v}{\omega\cdot\omega} .$$

Lines are the screws with $\langle V, V\rangle = 0$ (pitch 0, the Klein quadric); translations are those with
$\omega\cdot\omega = 0$ (pitch $\infty$). Both forms are unchanged by a change of frame, which is why the pitch
is ({lesson:adjoint}).

### The bracket: one screw moved by another

Let a body move with the twist $X$ for a time $t$; a screw $Y$ fixed to the body is carried to
$Y(t) = \mathrm{Ad}_{e^{[X]t}}Y$ ({lesson:adjoint}). Its rate of change is the **bracket**:

$$\frac{d}{dt}\,\mathrm{Ad}_{e^{[X]t}}Y = [X, Y(t)], \qquad [X, Y] = \mathrm{ad}_X Y, \qquad
\mathrm{ad}_X = \begin{bmatrix} \lbrack\omega_X\rbrack & 0 \\ \lbrack v_X\rbrack & \lbrack\omega_X\rbrack
\end{bmatrix}.$$

So $[X, Y] = (\omega_X\times\omega_Y,\ \omega_X\times v_Y - \omega_Y\times v_X)$, and in matrix form
$[X][Y] - [Y][X]$. It is antisymmetric, $[Y, X] = -[X, Y]$, and zero for two screws on one axis. Two lines
at distance $d$ and angle $\alpha$ have for bracket a screw on their common normal, of pitch $d\cot\alpha$.

### In the scene

The screw $X$ lies on the $x$ axis; $Y$ starts at height $d$ above it, turned by $\alpha$. Drag *motion of X*:
$X$'s motion carries $Y$ round to $Y(t)$, and the third screw is its rate of change $[X, Y(t)]$, drawn with
its pitch. Set both pitches to 0 to see two lines: their bracket sits on the common normal (the vertical
through the origin, at $t = 0$). The readout compares the bracket with a finite difference of $Y(t)$ and
shows that the mutual moment $X\circ Y(t)$ stays the same all along the motion.
"""

    def build(self):
        self.hx = self.slider("X: pitch (m/rad)", -1.0, 1.0, 0.05, 0.0)
        self.d = self.slider("Y: distance d above X (m)", 0.0, 2.0, 0.1, 1.0)
        self.alpha = self.slider("Y: angle α from X (°)", 0.0, 180.0, 5.0, 60.0)
        self.hy = self.slider("Y: pitch (m/rad)", -1.0, 1.0, 0.05, 0.0)
        self.motion = self.slider("motion of X: t (rad)", -180.0, 180.0, 5.0, 0.0, hint="how far X's motion carries Y")
        self.show_bracket = self.checkbox("show [X, Y(t)]", True)
        self.values = self.readout()
        self.x_axis = ScrewAxisView(self.scene, self.name("X"), name="X", length=6.0, arrow_length=0.5)
        self.y0 = ScrewAxisView(self.scene, self.name("Y0"), name="Y", length=4.0, arrow_length=0.4, thickness=0.006)
        self.y_axis = ScrewAxisView(self.scene, self.name("Y"), name="Y(t)", length=4.0, arrow_length=0.5)
        self.bracket = ScrewAxisView(
            self.scene, self.name("bracket"), name="[X, Y(t)]", length=2.5, arrow_length=0.6, thickness=0.025
        )

    def screws(self) -> tuple[np.ndarray, np.ndarray]:
        a = math.radians(self.alpha.value)
        X = sc.twist_from_screw([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], self.hx.value, 1.0)
        Y = sc.twist_from_screw([0.0, 0.0, self.d.value], [math.cos(a), math.sin(a), 0.0], self.hy.value, 1.0)
        return X, Y

    def update(self):
        X, Y = self.screws()
        t = math.radians(self.motion.value)
        Yt = sc.transform_twist(sc.exp_se3(X * t), Y)
        B = sc.ad(X) @ Yt
        eps = 1e-6
        fd = (sc.transform_twist(sc.exp_se3(X * (t + eps)), Y) - sc.transform_twist(sc.exp_se3(X * (t - eps)), Y)) / (
            2 * eps
        )
        self.x_axis.update(sc.screw_axis(X), anchor=(0.0, 0.0, 0.0))
        self.y0.update(sc.screw_axis(Y), anchor=(0.0, 0.0, self.d.value))
        self.y_axis.update(sc.screw_axis(Yt), anchor=(0.0, 0.0, 0.0))
        moving = bool(np.linalg.norm(B) > 1e-9)
        self.bracket.visible = bool(self.show_bracket.value) and moving
        if moving:
            self.bracket.update(sc.screw_axis(B), anchor=(0.0, 0.0, 0.0))
        a = math.radians(self.alpha.value)
        klein = lambda V: 2 * float(V[:3] @ V[3:])  # noqa: E731
        bracket = f"$[X, Y(t)] = {vec(B, 3)}$, pitch ${num(sc.pitch(B), 3)}$" if moving else "$[X, Y(t)] = 0$"
        self.show(
            self.values,
            f"$X = {vec(X, 3)}$, $Y(t) = {vec(Yt, 3)}$  \n"
            f"{bracket}  \n"
            f"finite difference $\\dot Y(t) = {vec(fd, 3)}$  \n"
            f"mutual moment $X\\circ Y(t) = {num(mutual_moment(X, Yt), 4)}$ (at $t = 0$: "
            f"${num(mutual_moment(X, Y), 4)}$; for two lines $-d\\sin\\alpha = {num(-self.d.value * math.sin(a), 4)}$) "
            f" \n"
            f"Klein forms $\\langle X, X\\rangle = {num(klein(X), 3)}$, $\\langle Y, Y\\rangle = {num(klein(Yt), 3)}$",
        )
