"""Lesson 12: wrenches — F = (m, f) with m = q × f, the wrench's pitch, and Poinsot's central axis."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import WRENCH, XYZ, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import VelocityFieldView, WrenchView

FORCE_SCALE = 0.1  # m of arrow per N
VIEWS = ("as applied: f at q, plus the couple c", "reduced: f on the central axis, plus the couple h f")


def _axis_wrench(rng) -> dict:
    """A wrench (m, f) with f along a coordinate axis (|f| ∈ 1…4) and integer m: hand-computable pitch and axis;
    m neither across f (pitch 0) nor along it (the axis through the origin)."""
    while True:
        f = rp.axis(rng) * rp.choice(rng, (1, 2, 3, 4))
        m = rp.integers(rng, -4, 4, nonzero=True)
        if m @ f != 0 and np.any(np.cross(f, m)):
            return {"F": np.concatenate([m, f])}


def _wrench_text(F) -> str:
    return f"the wrench $F = (m, f)$ with $m = {vec(F[:3])}$ N·m and $f = {vec(F[3:])}$ N"


class ForceWrench(Exercise):
    key = "force-wrench"
    title = "The wrench of a force"
    labels = WRENCH

    def params(self, rng):
        return {"f": rp.integers(rng, -3, 3, nonzero=True), "q": rp.integers(rng, -2, 2, nonzero=True)}

    def prompt(self, p):
        return (
            f"A force $f = {vec(p['f'])}$ N acts along a line through $q = {vec(p['q'])}$ m. "
            "Write its wrench $F = (m, f)$ in the space frame."
        )

    def answer(self, p):
        return sc.wrench_from_force(p["f"], p["q"])

    def hint(self, p):
        return (
            r"The moment about the origin is $m = q\times f = (q_y f_z - q_z f_y,\; q_z f_x - q_x f_z,\; "
            r"q_x f_y - q_y f_x)$; the force itself is the second half."
        )

    def solution(self, p):
        F = self.answer(p)
        return f"$m = {vec(p['q'])}\\times{vec(p['f'])} = {vec(F[:3])}$, so $F = {vec(F)}$."


class WrenchPitch(Exercise):
    key = "pitch"
    title = "The pitch of a wrench"

    def params(self, rng):
        return _axis_wrench(rng)

    def prompt(self, p):
        return f"Find the pitch $h$ (in m) of {_wrench_text(p['F'])}."

    def answer(self, p):
        return geometry.wrench_axis(p["F"]).pitch

    def hint(self, p):
        return r"$h = \dfrac{m\cdot f}{f\cdot f}$: the couple along the force, per newton of force squared."

    def solution(self, p):
        F = p["F"]
        return (
            f"$m\\cdot f = {num(F[:3] @ F[3:])}$ and $f\\cdot f = {num(F[3:] @ F[3:])}$, so "
            f"$h = {num(self.answer(p))}$ m."
        )


class CentralAxis(Exercise):
    key = "central-axis"
    title = "Poinsot's central axis"
    labels = XYZ

    def params(self, rng):
        return _axis_wrench(rng)

    def prompt(self, p):
        return (
            f"The loads on a body add up to {_wrench_text(p['F'])}. Find the point $r_0$ of its central axis "
            "nearest the origin (m)."
        )

    def answer(self, p):
        return geometry.wrench_axis(p["F"]).point

    def hint(self, p):
        return (
            r"$r_0 = \dfrac{f\times m}{f\cdot f}$. Check: the moment about $r_0$, $m - r_0\times f$, "
            r"must be parallel to $f$ (it is $h f$)."
        )

    def solution(self, p):
        F = p["F"]
        r0 = self.answer(p)
        h = geometry.wrench_axis(F).pitch
        return (
            f"$f\\times m = {vec(np.cross(F[3:], F[:3]))}$ and $f\\cdot f = {num(F[3:] @ F[3:])}$, so "
            f"$r_0 = {vec(r0)}$ m. The moment there is $m - r_0\\times f = {vec(F[:3] - np.cross(r0, F[3:]))}$ "
            f"$= h f$ with $h = {num(h)}$ m."
        )


class Wrenches(Lesson):
    id = "wrenches"
    number = 12
    title = "Wrenches"
    summary = "A force on its line plus a couple make a wrench F = (m, f): a screw with a central axis and a pitch."
    needs = ("velocity-field", "lines-brackets")
    exercises = (ForceWrench(), WrenchPitch(), CentralAxis())
    camera = ((4.0, -5.0, 3.5), (0.0, 0.5, 0.0))
    text = r"""
Forces and moments on a rigid body are gathered, like velocities ({lesson:twists}), into one six-vector: a
wrench. It is a screw too, with an axis and a pitch, and any load on a body reduces to one force on one line
plus a couple along it.

### A force on its line

A force $f$ whose line of action passes through the point $q$ is, in the frame $\{s\}$, the **wrench**

$$F = (m, f), \qquad m = q \times f,$$

where $m$, the moment of the force about the origin, comes first. Any point of the line gives the same $m$
(this is the moment of a line, {lesson:lines-brackets}, times $|f|$). A pure **couple** $c$, two equal and
opposite forces on parallel lines, has no net force: $F = (c, 0)$. A force plus a couple is
$F = (q\times f + c,\ f)$, and the loads on a body simply add, $F = \sum_i F_i$.

### Example

The force $f = (10, 0, 0)$ N through $q = (0, 1, 0)$ m has the moment
$m = q\times f = (1\cdot 0 - 0\cdot 0,\ 0\cdot 10 - 0\cdot 0,\ 0\cdot 0 - 1\cdot 10)$: pushing along $+x$ on a line
1 m to the $+y$ side of the origin turns the body clockwise seen from above, a negative moment about $z$:

$$F = (0, 0, -10,\ 10, 0, 0).$$

### The moment depends on the point

About a point $p$ the same loads have the moment

$$m_p = m - p\times f = m + f\times p .$$

This is the velocity field $v_p = v + \omega\times p$ of {lesson:velocity-field} with $(\omega, v)$ replaced by
$(f, m)$: a wrench is a screw written with its halves swapped.

### Pitch

$$h = \frac{m\cdot f}{f\cdot f} \quad \text{(metres)}$$

measures the couple along the force. It does not depend on the point, since $(p\times f)\cdot f = 0$. A pure
force on a line has $h = 0$; a pure couple has $h = \infty$.

### Poinsot's central axis

Any system of forces and couples on a rigid body is equivalent to one force $f$ on one line, the *central
axis*, plus a couple $hf$ along that same line. Its point nearest the origin is

$$r_0 = \frac{f\times m}{f\cdot f},$$

and indeed $m - r_0\times f = \frac{(m\cdot f)\,f}{f\cdot f} = hf$. On the central axis the moment is smallest and
parallel to $f$; at the distance $d$ from it, $|m_p|^2 = |f|^2(h^2 + d^2)$. Line, pitch and magnitude $|f|$:
the same three things as for a twist.

### In the scene

The red arrow is the force on its thin line of action, the purple arc the couple, and the line coloured by
pitch the central axis. Start with the example: add a couple along $x$ and the pitch appears; add a couple
along $y$ or $z$ and the central axis moves off the force's line, by $f\times c/|f|^2$. Switch the view to
*reduced* to see the same wrench as a force on the central axis plus a couple along it (Poinsot). The moment
field shows $m_p$ at points around the axis: it twists about the central axis exactly like a velocity field.
"""

    def build(self):
        self.f = [self.slider(f"force f{a} (N)", -10.0, 10.0, 1.0, v) for a, v in zip("xyz", (10.0, 0.0, 0.0))]
        self.q = [self.slider(f"point q{a} (m)", -2.0, 2.0, 0.1, v) for a, v in zip("xyz", (0.0, 1.0, 0.0))]
        self.c = [self.slider(f"couple c{a} (N·m)", -10.0, 10.0, 1.0, 0.0) for a in "xyz"]
        self.view = self.dropdown("show", VIEWS)
        self.field_on = self.checkbox("moment field m_P", False, hint="the moment of the loads about points around")
        self.values = self.readout()
        self.applied = WrenchView(self.scene, self.name("applied"), scale=FORCE_SCALE)
        self.reduced = WrenchView(self.scene, self.name("reduced"), scale=FORCE_SCALE)
        self.field = VelocityFieldView(self.scene, self.name("moments"), extent=1.5, density=6)

    def update(self):
        f = np.array([s.value for s in self.f])
        q = np.array([s.value for s in self.q])
        c = np.array([s.value for s in self.c])
        F = sc.wrench_from_force(f, q, c)
        reduced = self.view.value == VIEWS[1]
        if not np.any(F):
            self.applied.visible = self.reduced.visible = self.field.visible = False
            self.show(self.values, "$F = 0$: no load, no axis.")
            return
        axis = geometry.wrench_axis(F)
        self.applied.visible, self.reduced.visible = not reduced, reduced
        self.applied.update(F, q, f, c)
        self.field.visible = self.field_on.value
        if self.field_on.value:
            self.field.update(sc.wrench_to_twist(F), near=q)
        if math.isinf(axis.pitch):
            self.reduced.update(F, np.zeros(3), f, F[:3])
            self.show(
                self.values,
                f"$F = {vec(F, 3)}$  \n$f = 0$: a pure couple $m = {vec(F[:3], 3)}$ N·m, pitch $h = \\infty$; "
                "it has a direction but no line.",
            )
            return
        h = float(axis.pitch)
        self.reduced.update(F, axis.point, f, h * f)
        self.show(
            self.values,
            f"$F = (m, f) = {vec(F, 3)}$, $m = q\\times f + c$  \n"
            f"pitch $h = m\\cdot f/f\\cdot f = {num(h, 3)}$ m  \n"
            f"central axis through $r_0 = f\\times m/f\\cdot f = {vec(axis.point, 3)}$ m "
            f"along ${vec(axis.direction, 3)}$  \n"
            f"moment on the axis $h f = {vec(h * f, 3)}$ N·m",
        )
