"""Lesson 5: the exponential map exp([S]θ) — Rodrigues' formula, small angles, finite screw displacements."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import angle_tex
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import XYZ, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import FrameView, PolylineView, ScrewAxisView, palette

ANGLES = (math.pi / 2, math.pi, math.pi / 3, -math.pi / 2, 2 * math.pi / 3)
# unit axes with hand-friendly components (3-4-5 triangles and the coordinate axes)
UNIT_AXES = np.array(
    [[0, 0, 1], [1, 0, 0], [0, -1, 0], [0.6, 0.8, 0], [0, 0.6, -0.8], [-0.8, 0, 0.6], [0.8, -0.6, 0]], dtype=float
)
PITCHES = (0.0, 0.5, 1.0, -0.5, 2.0)
BOX = (0.6, 0.4, 0.25)
SERIES = ("exact", "1 term: I + [S]θ", "2 terms", "3 terms", "5 terms", "10 terms")


def box_edges(dims) -> np.ndarray:
    """The 12 edges (12, 2, 3) of a box of the given size centred at the origin (drawing data)."""
    half = np.asarray(dims, dtype=float) / 2
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float) * half
    pairs = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    return np.stack([corners[[a, b]] for a, b in pairs])


EDGES = box_edges(BOX)


class RodriguesRotation(Exercise):
    key = "rodrigues"
    title = "Rodrigues' formula"

    def params(self, rng):
        return {"w": UNIT_AXES[rng.integers(len(UNIT_AXES))].copy(), "theta": rp.choice(rng, ANGLES)}

    def prompt(self, p):
        return (
            f"Find the rotation $R = e^{{[\\hat\\omega]\\theta}}$ about the unit axis $\\hat\\omega = {vec(p['w'])}$ "
            f"by $\\theta = {angle_tex(p['theta'])}$. Type the $3\\times3$ matrix row by row, e.g. "
            "`[1 0 0; 0 1 0; 0 0 1]`."
        )

    def answer(self, p):
        return sc.exp_so3(p["w"] * p["theta"])

    def hint(self, p):
        return (
            r"$R = I + \sin\theta\,[\hat\omega] + (1 - \cos\theta)\,[\hat\omega]^2$, and for a unit "
            r"$\hat\omega$: $[\hat\omega]^2 = \hat\omega\hat\omega^{\mathsf T} - I$."
        )

    def solution(self, p):
        w, th = p["w"], p["theta"]
        return (
            f"$[\\hat\\omega] = {mat(sc.skew(w))}$, $\\sin\\theta = {num(math.sin(th))}$, "
            f"$1 - \\cos\\theta = {num(1 - math.cos(th))}$, "
            f"$[\\hat\\omega]^2 = {mat(sc.skew(w) @ sc.skew(w))}$, so $$R = {mat(self.answer(p))}.$$"
        )


class ScrewDisplacement(Exercise):
    key = "screw-displacement"
    title = "Where the screw takes the origin"
    labels = XYZ

    def params(self, rng):
        s = rp.axis(rng)
        return {
            "s": s,
            "q": rp.perpendicular_point(rng, s, -2, 2),
            "h": rp.choice(rng, PITCHES),
            "theta": rp.choice(rng, ANGLES),
        }

    def twist(self, p) -> np.ndarray:
        return sc.twist_from_screw(p["q"], p["s"], p["h"], 1.0)

    def prompt(self, p):
        return (
            f"A body frame, at first the space frame, is screwed by $\\theta = {angle_tex(p['theta'])}$ about the "
            f"axis through $q = {vec(p['q'])}$ along $\\hat\\omega = {vec(p['s'])}$ with pitch $h = {num(p['h'])}$ "
            "m/rad. Find the position $p$ of its origin afterwards (the last column of $e^{[S]\\theta}$)."
        )

    def answer(self, p):
        return sc.exp_se3(self.twist(p) * p["theta"])[:3, 3]

    def hint(self, p):
        return (
            r"$p = (I - R)\,q + h\theta\,\hat\omega$ with $R = e^{[\hat\omega]\theta}$: the origin swings about "
            r"the axis and slides $h\theta$ along it."
        )

    def solution(self, p):
        R = sc.exp_so3(p["s"] * p["theta"])
        return (
            f"$R = {mat(R)}$, $Rq = {vec(R @ p['q'])}$, $h\\theta\\hat\\omega = {vec(p['h'] * p['theta'] * p['s'])}$, "
            f"so $p = q - Rq + h\\theta\\hat\\omega = {vec(self.answer(p))}$."
        )


class FirstOrder(Exercise):
    key = "first-order"
    title = "A small motion to first order"
    labels = XYZ

    def params(self, rng):
        return {
            "V": rp.integers(rng, -2, 2, 6, nonzero=True),
            "p": rp.integers(rng, -2, 2, nonzero=True),
            "eps": rp.choice(rng, [0.1, 0.05, 0.2]),
        }

    def prompt(self, p):
        return (
            f"A body moves with exponential coordinates $S\\theta = \\varepsilon V$, $V = {vec(p['V'])}$, "
            f"$\\varepsilon = {num(p['eps'])}$. Using the first-order approximation "
            f"$e^{{[V]\\varepsilon}} \\approx I + [V]\\varepsilon$, where does its point at $p = {vec(p['p'])}$ go?"
        )

    def answer(self, p):
        T1 = sc.exp_se3_series(p["V"] * p["eps"], 1)
        return T1[:3, :3] @ p["p"] + T1[:3, 3]

    def hint(self, p):
        return (
            r"$(I + [V]\varepsilon)\,p = p + \varepsilon\,(\omega\times p + v)$: the point moves by $\varepsilon$ "
            r"times its velocity $v_P = v + \omega\times p$ (lesson 4)."
        )

    def solution(self, p):
        w, v = p["V"][:3], p["V"][3:]
        vP = sc.point_velocity(p["V"], p["p"])
        exact = sc.exp_se3(p["V"] * p["eps"])
        return (
            f"$v_P = v + \\omega\\times p = {vec(v)} + {vec(np.cross(w, p['p']))} = {vec(vP)}$, so "
            f"$p' \\approx p + \\varepsilon v_P = {vec(self.answer(p))}$. (The exact exponential gives "
            f"${vec(exact[:3, :3] @ p['p'] + exact[:3, 3])}$: the difference is of order $\\varepsilon^2$.)"
        )


class Exponential(Lesson):
    id = "exponential"
    number = 5
    title = "The exponential map"
    summary = "exp([S]θ) turns a screw and an angle into a pose: Rodrigues' formula, small angles, finite screws."
    exercises = (RodriguesRotation(), ScrewDisplacement(), FirstOrder())
    camera = ((4.0, -5.0, 3.5), (0.5, 0.0, 0.5))
    text = r"""
A unit screw $S = (\omega, v)$ (with $|\omega| = 1$, or $\omega = 0$ and $|v| = 1$ for a translation)
followed for an angle $\theta$ moves a body from the space frame to the pose

$$T = e^{[S]\theta} = I + [S]\theta + \frac{([S]\theta)^2}{2!} + \frac{([S]\theta)^3}{3!} + \cdots,$$

$$[S] = \begin{bmatrix} \lbrack\omega\rbrack & v \\ 0 & 0 \end{bmatrix},$$

where $[\omega]$ is the skew matrix with $[\omega]x = \omega\times x$. This is the matrix exponential;
lesson 1 used its inverse, the logarithm. Moving along the screw from a pose $T_0$ instead gives
$e^{[S]\theta}\,T_0$ (the screw in space coordinates) or $T_0\,e^{[S]\theta}$ (in body coordinates).

**Rodrigues' formula.** For a unit $\omega$, $[\omega]^3 = -[\omega]$, so the powers repeat and the
series collapses into sines and cosines:

$$e^{[\omega]\theta} = I + \sin\theta\,[\omega] + (1 - \cos\theta)\,[\omega]^2 ,$$

$$e^{[S]\theta} = \begin{bmatrix} e^{[\omega]\theta} & G(\theta)\,v \\ 0 & 1 \end{bmatrix},$$

$$G(\theta) = I\theta + (1 - \cos\theta)[\omega] + (\theta - \sin\theta)[\omega]^2 .$$

For a translation ($\omega = 0$) all powers past the first vanish: $e^{[S]\theta}$ has $R = I$ and
$p = v\theta$.

**Finite screw displacements.** For the screw through $q$ along $\hat\omega$ with pitch $h$, so
$v = -\hat\omega\times q + h\hat\omega$, the translation simplifies to

$$p = G(\theta)\,v = (I - R)\,q + h\theta\,\hat\omega .$$

Example: the hinge along $z$ through $q = (1, 0, 0)$, $S = (0, 0, 1, 0, -1, 0)$, turned by
$\theta = \pi/2$: $R$ turns $x$ into $y$, $Rq = (0, 1, 0)$, and the origin goes to
$p = q - Rq = (1, -1, 0)$ (it swings a quarter turn about the axis, which is 1 m away). With pitch
$h = 0.5$ m/rad it also rises $h\theta = 0.785$ m along $z$.

**Small angles.** To first order, $e^{[S]\theta} \approx I + [S]\theta$: a point $p$ moves to
$p + \theta\,(v + \omega\times p)$, that is $\theta$ times its velocity for the twist $S$. A twist is
an infinitesimal screw displacement. The error is of order $\theta^2$, and $I + [\omega]\theta$ is
not even a rotation: it stretches vectors perpendicular to $\omega$ by $\sqrt{1 + \theta^2}$.

**In the scene:** the orange box and its frame sit at $e^{[S]\theta}$; at $\theta = 0$ they are the
space frame. The blue line is the screw axis, the grey curve the helix of the box's origin. The thin
outline is the box moved by the partial sum of the series instead (choose how many terms): with one
term it drifts off and swells as $\theta$ grows, with more terms it closes on the exact box. Try a
small $\theta$ with one term, then a half turn; set the pitch to 0 for a pure rotation.
"""

    def build(self):
        self.az = self.slider("axis azimuth (°)", -180.0, 180.0, 5.0, 0.0)
        self.el = self.slider("axis elevation (°)", -90.0, 90.0, 5.0, 90.0)
        self.qx = self.slider("axis point x (m)", -2.0, 2.0, 0.1, 1.0)
        self.qy = self.slider("axis point y (m)", -2.0, 2.0, 0.1, 0.0)
        self.h = self.slider("pitch h (m/rad)", -0.5, 0.5, 0.05, 0.2)
        self.theta = self.slider("angle θ (rad)", -2 * math.pi, 2 * math.pi, 0.01, math.pi / 2)
        self.series = self.dropdown("outline: series", SERIES, SERIES[1])
        self.values = self.readout()
        self.axis = ScrewAxisView(self.scene, self.name("axis"), name="S", length=6.0, arrow_length=0.6)
        self.frame = FrameView(self.scene, self.name("body"), "T = exp([S]θ)", axes_length=0.45)
        self.scene.add_box(self.name("body", "box"), palette.ORANGE, dimensions=BOX, opacity=0.85)
        self.outline = PolylineView(self.scene, self.name("series"), palette.PURPLE, thickness=2.0)
        self.path = PolylineView(self.scene, self.name("path"))

    def update(self):
        az, el = math.radians(self.az.value), math.radians(self.el.value)
        s = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        q = np.array([self.qx.value, self.qy.value, 0.0])
        S = sc.twist_from_screw(q, s, self.h.value, 1.0)
        theta = float(self.theta.value)
        T = sc.exp_se3(S * theta)
        self.axis.update(sc.screw_axis(S), anchor=q)
        self.frame.update(T)
        ts = np.linspace(0.0, theta, 121) if theta else np.zeros(2)
        self.path.update(geometry.screw_path(S, np.zeros(3), ts))
        terms = self.series.value
        shown = terms != "exact"
        Tk = T if not shown else sc.exp_se3_series(S * theta, int(terms.split()[0]))
        self.outline.update(EDGES @ Tk[:3, :3].T + Tk[:3, 3], visible=shown)
        R, p = T[:3, :3], T[:3, 3]
        text = (
            f"$S = {vec(S, 3)}$, $\\theta = {num(theta, 3)}$ rad  \n"
            f"$R = e^{{[\\omega]\\theta}} = {mat(R, 3)}$  \n"
            f"$p = (I - R)q + h\\theta\\hat\\omega = {vec(p, 3)}$"
        )
        if shown:
            Rk = Tk[:3, :3]
            text += (
                f"  \nseries ({terms}): $|T_k - T| = {num(np.linalg.norm(Tk - T), 4)}$, "
                f"$|R_k^{{\\mathsf T}}R_k - I| = {num(np.linalg.norm(Rk.T @ Rk - np.eye(3)), 4)}$"
            )
        self.show(self.values, text)
