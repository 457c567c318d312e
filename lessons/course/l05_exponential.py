"""Lesson 5: the exponential map exp([S]θ) and its inverse — Rodrigues' formula, finite screw displacements, the
logarithm of a pose (lesson 1's screw, computed), small angles."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import angle_tex, screw_pose
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, XYZ, mat, num, vec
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
        q = rp.perpendicular_point(rng, s, -2, 2)
        h = rp.choice(rng, PITCHES)
        if not np.any(q) and h == 0:  # a hinge through the origin leaves the origin where it is
            h = 0.5
        return {"s": s, "q": q, "h": h, "theta": rp.choice(rng, ANGLES)}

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
        while True:
            V, p = rp.integers(rng, -2, 2, 6, nonzero=True), rp.integers(rng, -2, 2, nonzero=True)
            if np.any(sc.point_velocity(V, p)):  # a point at rest would not move at all
                return {"V": V, "p": p, "eps": rp.choice(rng, [0.1, 0.05, 0.2])}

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
            r"times its velocity $v_p = v + \omega\times p$ ({lesson:velocity-field})."
        )

    def solution(self, p):
        w, v = p["V"][:3], p["V"][3:]
        vP = sc.point_velocity(p["V"], p["p"])
        exact = sc.exp_se3(p["V"] * p["eps"])
        return (
            f"$v_p = v + \\omega\\times p = {vec(v)} + {vec(np.cross(w, p['p']))} = {vec(vP)}$, so "
            f"$p' \\approx p + \\varepsilon v_p = {vec(self.answer(p))}$. (The exact exponential gives "
            f"${vec(exact[:3, :3] @ p['p'] + exact[:3, 3])}$: the difference is of order $\\varepsilon^2$.)"
        )


LOG_ANGLES = (math.pi / 2, math.pi / 3, 2 * math.pi / 3, math.pi / 4, math.pi / 6)


def _pose_params(rng) -> dict:
    """A screw motion from T₀ = I: the axis along ±x, ±y or ±z through an integer point q ≠ 0, an angle in
    (0, π) and a slide."""
    s = rp.axis(rng)
    q = rp.perpendicular_point(rng, s, -2, 2)
    while not np.any(q):
        q = rp.perpendicular_point(rng, s, -2, 2)
    return {
        "s": s,
        "q": q,
        "angle": rp.choice(rng, LOG_ANGLES),
        "slide": rp.choice(rng, [-1.0, -0.5, 0.5, 1.0, 2.0]),
    }


def _pose(p) -> np.ndarray:
    return screw_pose(p["s"], p["q"], p["angle"], p["slide"])


def _given(p) -> str:
    return f"A body frame moves from $T_0 = I$ to $$T_1 = {mat(_pose(p))}.$$"


def _angle_axis_working(p) -> str:
    """θ from the trace, ω̂ from the skew part of R (θ ∈ (0, π)), as LaTeX."""
    R = _pose(p)[:3, :3]
    tr = float(np.trace(R))
    theta = math.acos(max(-1.0, min(1.0, (tr - 1) / 2)))
    w = sc.unskew((R - R.T) / (2 * math.sin(theta)))
    return (
        f"$\\operatorname{{tr}}R = {num(tr)}$, so "
        f"$\\cos\\theta = (\\operatorname{{tr}}R - 1)/2 = {num(math.cos(theta))}$ and "
        f"$\\theta = {angle_tex(theta)} = {num(theta)}$; $(R - R^{{\\mathsf T}})/(2\\sin\\theta) = "
        f"{mat(sc.skew(w))}$ is $[\\hat\\omega]$ with $\\hat\\omega = {vec(w)}$"
    )


class AngleAndSlide(Exercise):
    key = "angle-slide"
    title = "Angle and slide of a displacement"
    labels = (r"\theta", "d")
    angles = (0,)

    def params(self, rng):
        return _pose_params(rng)

    def prompt(self, p):
        return (
            _given(p) + " As one screw motion it turns by $\\theta \\in (0, \\pi]$ about an axis along $\\hat\\omega$ "
            "(the direction that makes $\\theta$ positive) and slides $d$ along $\\hat\\omega$. Find $(\\theta, d)$."
        )

    def answer(self, p):
        S_theta = sc.log_se3(_pose(p))
        theta = np.linalg.norm(S_theta[:3])
        return np.array([theta, S_theta[:3] @ S_theta[3:] / theta])

    def hint(self, p):
        return (
            r"$\operatorname{tr} R = 1 + 2\cos\theta$ gives $\theta$; the skew part "
            r"$(R - R^{\mathsf T})/(2\sin\theta)$ is $[\hat\omega]$; "
            r"the slide is the part of the translation along the axis, $d = \hat\omega\cdot p$."
        )

    def solution(self, p):
        theta, d = self.answer(p)
        t = _pose(p)[:3, 3]
        return (
            _angle_axis_working(p) + f"; $d = \\hat\\omega\\cdot p = {vec(p['s'])}\\cdot{vec(t)} = {num(d)}$. "
            f"So $(\\theta, d) = ({num(theta)}, {num(d)})$."
        )


class ChaslesAxisPoint(Exercise):
    key = "axis-point"
    title = "The axis of a displacement"
    labels = XYZ

    def params(self, rng):
        return _pose_params(rng)

    def prompt(self, p):
        return _given(p) + " Find the point of its screw axis nearest the origin."

    def answer(self, p):
        return sc.screw_axis(sc.log_se3(_pose(p))).point

    def hint(self, p):
        return (
            r"Points $q$ of the axis only slide: $Rq + p = q + d\hat\omega$. With $p_\perp = p - d\hat\omega$, the "
            r"part of $p$ across the axis, solve $(I - R)\,q = p_\perp$ with $q \perp \hat\omega$; its solution is "
            r"$q = \tfrac12\big(p_\perp + \cot\tfrac\theta2\,\hat\omega\times p_\perp\big)$."
        )

    def solution(self, p):
        T = _pose(p)
        w, t = p["s"], T[:3, 3]
        theta = p["angle"]
        perp = t - (w @ t) * w
        cot = 1 / math.tan(theta / 2)
        return (
            _angle_axis_working(p) + f". Then $d = \\hat\\omega\\cdot p = {num(w @ t)}$, "
            f"$p_\\perp = {vec(perp)}$, $\\hat\\omega\\times p_\\perp = {vec(np.cross(w, perp))}$ and "
            f"$\\cot\\tfrac\\theta2 = {num(cot)}$, so $q = \\tfrac12(p_\\perp + \\cot\\tfrac\\theta2\\,"
            f"\\hat\\omega\\times p_\\perp) = {vec(self.answer(p))}$."
        )


class ExponentialCoordinates(Exercise):
    key = "log"
    title = "Exponential coordinates: the logarithm"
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
        return sc.log_se3(_pose(p))

    def hint(self, p):
        return (
            r"Find $\theta$, $\hat\omega$, the slide $d$ and the axis point $q$ first (the exercises before); "
            r"then $S = (\hat\omega, v)$ with $v = -\hat\omega\times q + h\hat\omega$ and $h = d/\theta$."
        )

    def solution(self, p):
        w, q, theta, d = p["s"], sc.screw_axis(self.answer(p)).point, p["angle"], p["slide"]
        h = d / theta
        v = -np.cross(w, q) + h * w
        return (
            _angle_axis_working(p) + f". The slide is $d = \\hat\\omega\\cdot p = {num(d)}$, so "
            f"$h = d/\\theta = {num(h)}$, and the axis passes through $q = {vec(q)}$ (previous exercise). Then "
            f"$v = -\\hat\\omega\\times q + h\\hat\\omega = {vec(-np.cross(w, q))} + {vec(h * w)} = {vec(v)}$ and "
            f"$S\\theta = (\\hat\\omega\\theta, v\\theta) = {vec(self.answer(p))}$."
        )


class Exponential(Lesson):
    id = "exponential"
    number = 5
    title = "The exponential map"
    summary = "exp([S]θ) turns a screw and an angle into a pose, and the logarithm finds the screw of a pose."
    needs = ("chasles", "twists", "velocity-field")
    exercises = (
        RodriguesRotation(),
        ScrewDisplacement(),
        FirstOrder(),
        AngleAndSlide(),
        ChaslesAxisPoint(),
        ExponentialCoordinates(),
    )
    camera = ((4.0, -5.0, 3.5), (0.5, 0.0, 0.5))
    text = r"""
A twist is a velocity; a screw followed for a while is a displacement. The exponential map turns the
one into the other, and its inverse, the logarithm, finds the screw of any displacement: the axis, angle
and slide of {lesson:chasles}, now computed.

### The exponential of a screw

A unit screw $S = (\omega, v)$ ($\omega$ of length 1, or $\omega = 0$ and $v$ of length 1) followed for an
angle $\theta$ moves a body from the space frame to the pose given by the matrix exponential

$$T = e^{[S]\theta} = I + [S]\theta + \frac{([S]\theta)^2}{2!} + \cdots, \qquad
[S] = \begin{bmatrix} \lbrack\omega\rbrack & v \\ 0 & 0 \end{bmatrix},$$

where $[\omega]$ is the skew matrix with $[\omega]x = \omega\times x$. Moving along the screw from a pose
$T_0$ instead gives $e^{[S]\theta}\,T_0$ (the screw written in space coordinates) or $T_0\,e^{[S]\theta}$
(written in body coordinates).

### Rodrigues' formula

For a unit $\omega$, $[\omega]^3 = -[\omega]$: the powers repeat, and the series folds into sines and
cosines,

$$e^{[\omega]\theta} = I + \sin\theta\,[\omega] + (1 - \cos\theta)\,[\omega]^2, \qquad
e^{[S]\theta} = \begin{bmatrix} e^{[\omega]\theta} & G(\theta)\,v \\ 0 & 1 \end{bmatrix},$$

with $G(\theta) = I\theta + (1 - \cos\theta)[\omega] + (\theta - \sin\theta)[\omega]^2$. For a translation
($\omega = 0$) the series stops after two terms: $R = I$ and $p = v\theta$.

### A finite screw displacement

For the screw through $q$ along $\hat\omega$ with pitch $h$, so that $v = -\hat\omega\times q + h\hat\omega$
({lesson:twists}), the translation simplifies:

$$p = G(\theta)\,v = (I - R)\,q + h\theta\,\hat\omega .$$

The origin swings about the axis and slides $h\theta$ along it. Example: the hinge along $z$ through
$q = (1, 0, 0)$, $S = (0, 0, 1, 0, -1, 0)$, turned by $\theta = \pi/2$: $R$ takes $x$ to $y$,
$Rq = (0, 1, 0)$, and the origin goes to $p = q - Rq = (1, -1, 0)$. With pitch $h = 0.5$ m/rad it also
rises $h\theta = 0.785$ m.

### The logarithm: from a pose back to its screw

Given $T = (R, p)$ with $\theta \in (0, \pi)$, read the screw off in three steps:

$$\cos\theta = \frac{\operatorname{tr}R - 1}{2}, \qquad [\hat\omega] = \frac{R - R^{\mathsf T}}{2\sin\theta},
\qquad v = G(\theta)^{-1}p,$$

with $G(\theta)^{-1} = \tfrac1\theta I - \tfrac12[\hat\omega] + \big(\tfrac1\theta - \tfrac12\cot\tfrac\theta2\big)
[\hat\omega]^2$. Then $S\theta = (\hat\omega\theta, v\theta) = \log T$. The slide is $d = \hat\omega\cdot p$, the
pitch $h = d/\theta$, and the axis point nearest the origin solves $(I - R)\,q = p - d\hat\omega$. For a move
from $T_0$ to $T_1$ take the logarithm of $T_0^{-1}T_1$: this is the screw of {lesson:chasles}. Two
cases need care: $R = I$ (a translation, $S\theta = (0, p)$) and $\theta = \pi$, where $R - R^{\mathsf T} = 0$ and
$\hat\omega$ comes from $R + I = 2\hat\omega\hat\omega^{\mathsf T}$ instead.

### Small angles

To first order

$$e^{[S]\theta} \approx I + [S]\theta :$$

a point $p$ moves to $p + \theta\,(v + \omega\times p)$, $\theta$ times its velocity for the twist $S$
({lesson:velocity-field}). A twist is an infinitesimal screw displacement. The error is of order $\theta^2$,
and $I + [\omega]\theta$ is not even a rotation: it stretches vectors across $\omega$ by $\sqrt{1 + \theta^2}$.

### In the scene

The orange box and its frame sit at $e^{[S]\theta}$; at $\theta = 0$ they are the space frame. The line is
the screw axis, coloured by its pitch as everywhere (orange for the positive pitch it starts with), and the
grey curve is the helix of the box's origin. The purple outline is the box moved by a partial sum of the
series instead (choose how many terms): with one term it drifts off and swells as $\theta$ grows, with
more terms it closes in on the exact box. Try a small $\theta$ with one term, then a half turn; set the
pitch to 0 for a pure rotation.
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
