"""Lesson 15: screw systems — the span of a set of screws, its reciprocal system, and the cylindroid."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import PolylineView, ScrewAxesView, ScrewAxisView, palette

SURFACE_LINES = 48
PHIS = (30.0, 45.0, 60.0, 120.0, 135.0, 150.0)


def _joint(rng, point=None, hinge: bool | None = None) -> np.ndarray:
    """A unit hinge (pitch 0) along ±x/y/z through an integer point, or a unit slider (pitch ∞)."""
    s = rp.axis(rng)
    hinge = rng.random() < 0.7 if hinge is None else hinge
    if not hinge:
        return np.concatenate([np.zeros(3), s])
    q = rp.perpendicular_point(rng, s, -2, 2) if point is None else point
    return sc.twist_from_screw(q, s, 0.0, 1.0)


def _perpendicular_pair(d, h1, h2) -> np.ndarray:
    """Screw A along x through the origin (pitch h1) and screw B along y through (0, 0, d) (pitch h2)."""
    A = sc.twist_from_screw([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], h1, 1.0)
    B = sc.twist_from_screw([0.0, 0.0, d], [0.0, 1.0, 0.0], h2, 1.0)
    return np.stack([A, B])


class SpanDimension(Exercise):
    key = "span"
    title = "Dimension of a span and of its reciprocal"
    labels = ("r", "6 - r")

    def params(self, rng):
        family = int(rng.integers(3))
        k = int(rng.integers(3, 5))
        if family == 0:  # parallel hinges and sliders across them: a planar set
            z = np.array([0.0, 0.0, 1.0])
            twists = [sc.twist_from_screw(rp.perpendicular_point(rng, z, -2, 2), z, 0.0, 1.0) for _ in range(k - 1)]
            twists.append(np.array([0.0, 0.0, 0.0, *rp.AXES[rng.integers(4)]]))
        elif family == 1:  # hinges through one point
            q = rp.integers(rng, -2, 2)
            twists = [_joint(rng, point=q, hinge=True) for _ in range(k)]
        else:
            twists = [_joint(rng) for _ in range(k)]
        return {"S": np.stack(twists)}

    def prompt(self, p):
        lines = ", ".join(f"$V_{i + 1} = {vec(V)}$" for i, V in enumerate(p["S"]))
        return (
            f"The joints of a mechanism have the unit twists {lines}. Find the dimension $r$ of the screw system "
            "they span and the dimension of the system of wrenches reciprocal to all of them."
        )

    def answer(self, p):
        n = sc.screw_span(p["S"]).dimension
        return np.array([n, sc.reciprocal_wrenches(p["S"]).shape[0]], dtype=float)

    def hint(self, p):
        return (
            r"$r$ is the rank of the matrix whose rows are the twists: find which twists are combinations of the "
            r"others. The reciprocal wrenches $F$ solve $V_i^{\mathsf T}F = 0$ for every $i$ (the reciprocal product "
            r"$\omega\cdot m + v\cdot f$ is a plain dot product), so they form the null space: $6 - r$ dimensions."
        )

    def solution(self, p):
        n, r = self.answer(p)
        basis, notes = [], []
        for i, V in enumerate(p["S"]):
            if basis:
                B = np.array([p["S"][j] for j in basis])
                c = np.linalg.lstsq(B.T, V, rcond=None)[0]
                if np.allclose(B.T @ c, V, atol=1e-9):
                    combo = " ".join(
                        f"{'-' if x < 0 else '+'} {'' if abs(abs(x) - 1) < 1e-9 else num(abs(x))}V_{j + 1}"
                        for x, j in zip(c, basis)
                        if abs(x) > 1e-9
                    )
                    combo = combo[2:] if combo.startswith("+ ") else "-" + combo[2:]
                    notes.append(f"$V_{i + 1} = {combo or '0'}$")
                    continue
            basis.append(i)
        kept = ", ".join(f"V_{j + 1}" for j in basis)
        dependent = (" and " + ", ".join(notes)) if notes else " (no twist is a combination of the others)"
        return (
            f"${kept}$ are independent{dependent}, so $r = {num(n)}$ and the reciprocal wrenches form a "
            f"${num(r)}$-system: $(r, 6 - r) = ({num(n)}, {num(r)})$."
        )


class PrincipalPitches(Exercise):
    key = "principal-pitches"
    title = "Principal pitches of two skew screws"
    labels = ("h_a", "h_b")

    def params(self, rng):
        return {
            "d": rp.choice(rng, [0.5, 1.0, 2.0, 3.0]),
            "h1": rp.choice(rng, [0.0, 0.0, 0.5, -0.5, 1.0]),
            "h2": rp.choice(rng, [0.0, 0.5, 1.0, -1.0, 2.0]),
        }

    def prompt(self, p):
        return (
            f"Screw $A$ lies on the $x$ axis with pitch $h_1 = {num(p['h1'])}$; screw $B$ runs along $y$ through "
            f"$(0, 0, {num(p['d'])})$ with pitch $h_2 = {num(p['h2'])}$. Together they span a cylindroid. "
            "Find its two principal pitches $(h_a, h_b)$ with $h_a < h_b$."
        )

    def answer(self, p):
        return sc.cylindroid(_perpendicular_pair(p["d"], p["h1"], p["h2"])).pitches

    def hint(self, p):
        return (
            r"Take $V(\varphi) = \cos\varphi\,A + \sin\varphi\,B$: $\omega = (\cos\varphi, \sin\varphi, 0)$ and "
            r"$v = (h_1\cos\varphi - d\sin\varphi,\ h_2\sin\varphi,\ 0)$, so "
            r"$h(\varphi) = \omega\cdot v = h_1\cos^2\varphi + h_2\sin^2\varphi - d\sin\varphi\cos\varphi$. "
            r"Its smallest and largest values over $\varphi$ are the principal pitches."
        )

    def solution(self, p):
        h1, h2, d = p["h1"], p["h2"], p["d"]
        mid, amp = (h1 + h2) / 2, math.hypot((h1 - h2) / 2, d / 2)
        ha, hb = self.answer(p)
        return (
            r"$h(\varphi) = \tfrac{h_1 + h_2}{2} + \tfrac{h_1 - h_2}{2}\cos 2\varphi - \tfrac{d}{2}\sin 2\varphi$ "
            f"swings by $\\sqrt{{((h_1 - h_2)/2)^2 + (d/2)^2}} = {num(amp)}$ about ${num(mid)}$: "
            f"$(h_a, h_b) = ({num(ha)}, {num(hb)})$."
        )


class CylindroidMember(Exercise):
    key = "member"
    title = "A screw on the cylindroid"
    labels = ("h", "z")

    def params(self, rng):
        ha = rp.choice(rng, [-1.0, -0.5, 0.0, 0.5])
        return {"ha": ha, "hb": ha + rp.choice(rng, [0.5, 1.0, 2.0]), "phi": rp.choice(rng, PHIS)}

    def twist(self, p) -> np.ndarray:
        Va, Vb = _perpendicular_pair(0.0, p["ha"], p["hb"])
        phi = math.radians(p["phi"])
        return math.cos(phi) * Va + math.sin(phi) * Vb

    def prompt(self, p):
        return (
            f"A cylindroid has its principal screws on the $x$ axis (pitch $h_a = {num(p['ha'])}$) and on the "
            f"$y$ axis (pitch $h_b = {num(p['hb'])}$), crossing at the origin. The screw "
            f"$V = \\cos\\varphi\\, V_a + \\sin\\varphi\\, V_b$ with $\\varphi = {num(p['phi'])}°$ has pitch $h$ and "
            "meets the $z$ axis at height $z$. Find $(h, z)$."
        )

    def answer(self, p):
        ax = sc.screw_axis(self.twist(p))
        return np.array([ax.pitch, ax.point[2]])

    def hint(self, p):
        return (
            r"$\omega = (\cos\varphi, \sin\varphi, 0)$, $v = (h_a\cos\varphi, h_b\sin\varphi, 0)$; the pitch is "
            r"$\omega\cdot v/|\omega|^2$ and the axis point nearest the origin is $\omega\times v/|\omega|^2$."
        )

    def solution(self, p):
        h, z = self.answer(p)
        return (
            r"$h = h_a\cos^2\varphi + h_b\sin^2\varphi = "
            f"{num(h)}$ and $z = (h_b - h_a)\\sin\\varphi\\cos\\varphi = {num(z)}$: $(h, z) = ({num(h)}, {num(z)})$."
        )


class ScrewSystems(Lesson):
    id = "screw-systems"
    number = 15
    title = "Screw systems and the cylindroid"
    summary = "All combinations of a few screws, the wrenches reciprocal to them, and the surface two screws span."
    needs = ("lines-brackets", "power-reciprocity")
    exercises = (SpanDimension(), PrincipalPitches(), CylindroidMember())
    camera = ((4.0, -5.0, 3.0), (0.0, 0.0, 0.5))
    text = r"""
Twists add, so a few screws span a whole family of motions, a screw system; the wrenches that do no work on
any of them form another. Two screws span the most famous of these families, the cylindroid.

### The span of a set of screws

If a body can move with the twists $V_1, \dots, V_k$ (say, the joints of a chain at one instant), it can move with
every combination of them. These combinations form a linear subspace of $\mathbb{R}^6$, the **screw system**
spanned by the set, of dimension

$$r = \operatorname{rank}\begin{bmatrix} V_1 & \cdots & V_k \end{bmatrix}, \qquad 1 \le r \le 6 .$$

A hinge alone spans a 1-system, a spherical joint (three hinges through one point) a 3-system, a free body the
whole 6-system.

### The reciprocal system

The **reciprocal system** is the set of wrenches $F = (m, f)$ that do no work on any twist of the span
({lesson:power-reciprocity}):

$$V_i\circ F = \omega_i\cdot m + v_i\cdot f = 0 \quad \text{for all } i, \qquad \dim = 6 - r .$$

These are the wrenches the mechanism holds without any joint effort, its constraint wrenches. For the
spherical joint they are all forces through its centre (pure forces $(0, f)$ when the centre is the origin).
Between a unit twist of pitch $h_1$ and a unit wrench of pitch $h_2$ the product is
$(h_1 + h_2)\cos\alpha - d\sin\alpha$, so a force is reciprocal to a hinge exactly when their lines meet or are
parallel.

### The cylindroid

Two screws $A$, $B$ with non-parallel axes span a 2-system. Among its members $\cos\varphi\,V_a + \sin\varphi\,V_b$
two **principal screws** $V_a$, $V_b$ cross at right angles at the centre; every other member meets their common
perpendicular, the **nodal axis** $\hat n = \hat\omega_a\times\hat\omega_b$, at right angles, at the height and
with the pitch

$$z(\varphi) = (h_b - h_a)\sin\varphi\cos\varphi, \qquad h(\varphi) = h_a\cos^2\varphi + h_b\sin^2\varphi .$$

The axes sweep a ruled surface, the cylindroid (Plücker's conoid), between $z = \pm(h_b - h_a)/2$.

### Example

$A$ is a hinge on the $x$ axis, $B$ a hinge along $y$ through $(0, 0, 1)$. Then

$$\cos\varphi\,A + \sin\varphi\,B = (\cos\varphi, \sin\varphi, 0,\ -\sin\varphi, 0, 0),$$

of pitch $-\sin\varphi\cos\varphi = -\tfrac12\sin 2\varphi$: the principal pitches are $\mp\tfrac12$, at
$\varphi = \pm 45°$, on the lines through the centre $(0, 0, \tfrac12)$ along $(1, \pm 1, 0)/\sqrt2$. The force along
the nodal axis (the $z$ axis) meets every screw of the surface at right angles, so it is reciprocal to all of
them.

### In the scene

The generators $A$ and $B$ (set their distance, angle and pitches), the cylindroid's axes coloured by pitch from
low (blue) to high (red), the nodal axis (black) and the member $\cos\varphi\,A + \sin\varphi\,B$ picked by the
slider $\varphi$, drawn with its pitch. Tick *reciprocal wrenches* to draw a basis of the $6 - r$ wrenches
reciprocal to the span. Make the axes parallel ($\alpha = 0$) and the cylindroid collapses into a plane of
parallel screws.
"""

    def build(self):
        self.d = self.slider("distance d (m)", 0.0, 2.0, 0.1, 1.0)
        self.alpha = self.slider("angle α from A to B (°)", 0.0, 180.0, 5.0, 90.0)
        self.h1 = self.slider("pitch of A (m/rad)", -1.0, 1.0, 0.05, 0.0)
        self.h2 = self.slider("pitch of B (m/rad)", -1.0, 1.0, 0.05, 0.0)
        self.phi = self.slider("φ: member cos φ A + sin φ B (°)", 0.0, 180.0, 1.0, 30.0)
        self.show_recip = self.checkbox("reciprocal wrenches", False, hint="a basis of the reciprocal system")
        self.values = self.readout()
        self.generators = ScrewAxesView(
            self.scene, self.name("generators"), 2, length=4.0, thickness=0.025, names=["A", "B"]
        )
        self.member = ScrewAxisView(self.scene, self.name("member"), name="V(φ)", length=3.0)
        self.surface = self.scene.add_line_segments(
            self.name("surface"),
            np.zeros((SURFACE_LINES, 2, 3)),
            np.zeros((SURFACE_LINES, 2, 3), np.uint8),
            thickness=2.5,
            thickness_units="screen",
        )
        self.nodal = PolylineView(self.scene, self.name("nodal"), palette.BLACK, thickness=3.0)
        self.recip = [
            ScrewAxisView(
                self.scene,
                self.name(f"reciprocal{i}"),
                length=3.0,
                arrow_length=0.4,
                thickness=0.02,
                units=("N", "N·m", "m"),
                magnitude_names=("|f|", "|m|"),
                labels=False,
            )
            for i in range(6)
        ]

    def generator_twists(self) -> np.ndarray:
        a = math.radians(self.alpha.value)
        A = sc.twist_from_screw([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], self.h1.value, 1.0)
        B = sc.twist_from_screw([0.0, 0.0, self.d.value], [math.cos(a), math.sin(a), 0.0], self.h2.value, 1.0)
        return np.stack([A, B])

    def draw_surface(self, cls) -> str:
        if cls.kind not in ("cylindroid", "planar pencil"):
            self.surface.visible = False
            self.nodal.update(np.zeros((2, 3)), visible=False)
            return ""
        cyl = sc.cylindroid(self.gens)
        gen = sc.cylindroid_screws(cyl, np.linspace(0.0, math.pi, SURFACE_LINES, endpoint=False))
        colors = palette.speed_colors(gen.pitch - gen.pitch.min())
        self.surface.points = np.stack([gen.point - 1.5 * gen.direction, gen.point + 1.5 * gen.direction], axis=1)
        self.surface.colors = np.repeat(colors[:, None, :], 2, axis=1)
        self.surface.visible = True
        half = 0.5 * abs(cyl.pitches[1] - cyl.pitches[0]) + 0.5
        self.nodal.update([cyl.center - half * cyl.nodal_axis, cyl.center + half * cyl.nodal_axis])
        return (
            f"principal pitches $h_a = {num(cyl.pitches[0], 3)}$, $h_b = {num(cyl.pitches[1], 3)}$ m/rad, "
            f"centre ${vec(cyl.center, 2)}$, nodal axis ${vec(cyl.nodal_axis, 2)}$  \n"
        )

    def update(self):
        self.gens = self.generator_twists()
        self.generators.update(sc.screw_axis(self.gens))
        cls = sc.classify_screws(self.gens)
        about = self.draw_surface(cls)
        phi = math.radians(self.phi.value)
        V = math.cos(phi) * self.gens[0] + math.sin(phi) * self.gens[1]
        moving = bool(np.linalg.norm(V) > 1e-9)
        self.member.visible = moving
        if moving:
            self.member.update(sc.screw_axis(V))
            member = f"$V(\\varphi) = {vec(V, 3)}$, pitch ${num(sc.pitch(V), 3)}$  \n"
        else:
            member = "$V(\\varphi) = 0$ (A and B cancel)  \n"
        wrenches = sc.reciprocal_wrenches(self.gens)
        for i, view in enumerate(self.recip):
            view.visible = self.show_recip.value and i < len(wrenches)
            if i < len(wrenches):
                view.update(sc.screw_axis(sc.wrench_to_twist(wrenches[i])))
        self.show(
            self.values,
            f"span: ${cls.dimension}$-system, {cls.kind}  \n{about}{member}"
            f"reciprocal wrenches: a ${len(wrenches)}$-system; "
            f"largest $|V(\\varphi)\\circ F_j| = {num(np.abs(sc.reciprocal_product(V, wrenches)).max(), 6)}$",
        )
