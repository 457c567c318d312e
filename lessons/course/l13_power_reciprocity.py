"""Lesson 13: power and reciprocity — P = ω·m + v·f, reciprocal screws, joint constraints as reciprocal wrenches."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ScrewAxesView, ScrewAxisView, TwistView, WrenchView

FORCE_SCALE = 0.5  # m of arrow per N
Z = np.array([0.0, 0.0, 1.0])
JOINT_POINT = np.array([1.0, 0.0, 0.0])
JOINTS = {
    "revolute (pitch 0)": (0.0,),
    "helical (pitch 0.2 m/rad)": (0.2,),
    "prismatic (pitch ∞)": (np.inf,),
    "cylindrical (two freedoms)": (0.0, np.inf),
}
POWER_TOL = 1e-9


def _sum(a: float, b: float) -> str:
    """'a + b' or 'a - |b|' (LaTeX)."""
    return f"{num(a, 3)} {'-' if b < 0 else '+'} {num(abs(b), 3)}"


def _joint_twists(kind: str) -> np.ndarray:
    """The unit twists (k, 6) a joint of this kind about the vertical axis through JOINT_POINT allows."""
    return np.stack([sc.twist_from_screw(JOINT_POINT, Z, h) for h in JOINTS[kind]])


class PowerOfAForce(Exercise):
    key = "power"
    title = "The power of a force on a moving body"

    def params(self, rng):
        while True:
            d = rp.axis(rng)
            p = {
                "d": d,
                "q": rp.perpendicular_point(rng, d, -2, 2),
                "rate": rp.nonzero_int(rng, -3, 3),
                "f": rp.integers(rng, -3, 3, nonzero=True),
                "p": rp.integers(rng, -2, 2),
            }
            if abs(self.answer(p)) > 1e-9:  # no power at all would be a guess away
                return p

    def prompt(self, p):
        return (
            f"A body turns at ${num(p['rate'])}$ rad/s about the axis through $q = {vec(p['q'])}$ along "
            f"${vec(p['d'])}$ (pitch 0). A force $f = {vec(p['f'])}$ N acts on it at the point ${vec(p['p'])}$. "
            "Find the power $P$ (W) the force delivers."
        )

    def _V(self, p):
        return sc.twist_from_screw(p["q"], p["d"], 0.0, p["rate"])

    def answer(self, p):
        return sc.reciprocal_product(self._V(p), sc.wrench_from_force(p["f"], p["p"]))

    def hint(self, p):
        return (
            r"Write $V = \dot\theta\,(\hat s, -\hat s\times q)$ and $F = (p\times f, f)$, then $P = \omega\cdot m + "
            r"v\cdot f$. Or: $P = f\cdot v_p$ with $v_p = v + \omega\times p$ the velocity of the point the force "
            r"acts on."
        )

    def solution(self, p):
        V, F = self._V(p), sc.wrench_from_force(p["f"], p["p"])
        return (
            f"$V = {vec(V)}$, $F = {vec(F)}$: $\\omega\\cdot m = {num(V[:3] @ F[:3])}$, "
            f"$v\\cdot f = {num(V[3:] @ F[3:])}$, so $P = {num(self.answer(p))}$ W. (The point moves at "
            f"$v_p = {vec(sc.point_velocity(V, p['p']))}$ m/s, and $f\\cdot v_p$ is the same number.)"
        )


class ReciprocalPitch(Exercise):
    key = "reciprocal-pitch"
    title = "The pitch that makes a screw reciprocal"

    def params(self, rng):
        while True:
            d = rp.axis(rng)
            f = rp.integers(rng, -3, 3)
            f[np.abs(d) > 0.5] = rp.nonzero_int(rng, -3, 3)  # a force component along the axis
            m = rp.integers(rng, -4, 4, nonzero=True)
            if d @ m != 0:  # else the answer is pitch 0
                return {"d": d, "m": m, "f": f}

    def prompt(self, p):
        return (
            f"A screw axis passes through the origin along ${vec(p['d'])}$. For which pitch $h$ (m/rad) is the "
            f"twist on it reciprocal to the wrench $F = (m, f)$, $m = {vec(p['m'])}$ N·m, $f = {vec(p['f'])}$ N?"
        )

    def answer(self, p):
        F = np.concatenate([p["m"], p["f"]])
        turning = sc.reciprocal_product(np.concatenate([p["d"], np.zeros(3)]), F)  # the pitch-0 part
        sliding = sc.reciprocal_product(np.concatenate([np.zeros(3), p["d"]]), F)  # per unit of pitch
        return -turning / sliding

    def hint(self, p):
        return (
            r"Through the origin the twist is $V = (\hat s, h\hat s)$, so "
            r"$V\circ F = \hat s\cdot m + h\,\hat s\cdot f$. Set it to zero."
        )

    def solution(self, p):
        d = p["d"]
        return (
            f"$\\hat s\\cdot m = {num(d @ p['m'])}$ and $\\hat s\\cdot f = {num(d @ p['f'])}$, so "
            f"$h = -\\hat s\\cdot m/\\hat s\\cdot f = {num(self.answer(p))}$ m/rad."
        )


class ConstraintWrench(Exercise):
    key = "constraint-wrench"
    title = "A wrench the hinge carries"

    def params(self, rng):
        while True:
            p = {
                "q": np.append(rp.integers(rng, -2, 2, 2, nonzero=True), 0.0),
                "mxy": rp.integers(rng, -3, 3, 2),
                "f": rp.integers(rng, -3, 3, nonzero=True),
            }
            if abs(self.answer(p)) > 1e-9:
                return p

    def prompt(self, p):
        return (
            f"A hinge turns about the vertical line through $q = {vec(p['q'])}$ m (along $z$). A wrench "
            f"$F = (m, f)$ has $f = {vec(p['f'])}$ N and $m = ({num(p['mxy'][0])}, {num(p['mxy'][1])}, m_z)$ N·m. "
            "Find $m_z$ (N·m) so that the hinge carries $F$ as a constraint wrench (it does no work on the hinge's "
            "motion)."
        )

    def _S(self, p):
        return sc.twist_from_screw(p["q"], Z, 0.0)

    def answer(self, p):
        F0 = np.concatenate([p["mxy"], [0.0], p["f"]])
        return -sc.reciprocal_product(self._S(p), F0)  # S has ω = ẑ: the power is linear in m_z with slope 1

    def hint(self, p):
        return (
            r"The hinge's screw is $S = (\hat z, -\hat z\times q) = (0, 0, 1, q_y, -q_x, 0)$. A constraint "
            r"wrench is reciprocal: $S\circ F = m_z + q_y f_x - q_x f_y = 0$."
        )

    def solution(self, p):
        S = self._S(p)
        return (
            f"$S = {vec(S)}$, so $S\\circ F = m_z + ({num(S[3:] @ p['f'])}) = 0$ and $m_z = {num(self.answer(p))}$ "
            "N·m. (This $F$ is a force whose line meets the hinge axis, plus a couple perpendicular to it.)"
        )


class PowerReciprocity(Lesson):
    id = "power-reciprocity"
    number = 13
    title = "Power and reciprocity"
    summary = "A wrench does work ω·m + v·f on a twist; when that is zero the screws are reciprocal: joint constraints."
    needs = ("adjoint", "lines-brackets", "wrenches")
    exercises = (PowerOfAForce(), ReciprocalPitch(), ConstraintWrench())
    camera = ((4.5, -5.0, 3.5), (0.6, 0.3, 0.3))
    text = r"""
A wrench acting on a moving body does work. The rate of that work pairs a twist with a wrench, and when it
is zero the two screws are called reciprocal: that is how joints hold loads without moving.

### Power

A wrench $F = (m, f)$ acting on a body that moves with the twist $V = (\omega, v)$, both in one frame,
delivers the **power**

$$P = V\circ F = \omega\cdot m + v\cdot f \quad \text{(watts)}.$$

A force $f$ at the point $q$ delivers $f\cdot v_q$ with $v_q = v + \omega\times q$, and
$f\cdot(\omega\times q) = \omega\cdot(q\times f)$; a couple $c$ delivers $\omega\cdot c$. Add them and
$m = q\times f + c$ appears.

### Power does not depend on the frame

The power is a physical number, so $V_a\circ F_a = V_b\circ F_b$. Twists change frame by the adjoint
({lesson:adjoint}); for the power to stay the same, wrenches must change by its transpose:

$$V_a = \mathrm{Ad}_{T_{ab}}V_b, \qquad F_b = \mathrm{Ad}_{T_{ab}}^{\mathsf T}F_a, \qquad
F_a = \mathrm{Ad}_{T_{ba}}^{\mathsf T}F_b .$$

### Reciprocal screws

$V$ and $F$ are *reciprocal* when $V\circ F = 0$: the wrench does no work on that motion. In terms of the two
screw axes (pitches $h_1$, $h_2$, distance $d$ and angle $\alpha$ measured along their common normal, as for
the mutual moment of {lesson:lines-brackets}),

$$V\circ F = |\omega|\,|f|\,\big((h_1 + h_2)\cos\alpha - d\sin\alpha\big).$$

Two lines ($h_1 = h_2 = 0$) are reciprocal exactly when they meet or are parallel. A pure couple is
reciprocal to every pure translation, and a couple is reciprocal to a turn when it is across the axis.

### Example

The hinge about the vertical line through $(1, 0, 0)$ has $S = (0, 0, 1, 0, -1, 0)$. The force $(0, 2, 0)$ N
through $(1, 0, 0)$ has $F = (0, 0, 2, 0, 2, 0)$, and

$$S\circ F = 1\cdot 2 + (-1)\cdot 2 = 0 :$$

its line meets the axis, so it cannot turn the hinge. Moved to $(2, 0, 0)$ it has $m = (0, 0, 4)$ and
$S\circ F = 2$ W per rad/s: a torque of 2 N·m about the axis.

### Joint constraints

A joint lets a body move along some twists; the wrenches it carries without moving (the reactions of its
bearings) are those reciprocal to all of them. For $k$ independent freedoms they form a system of dimension

$$6 - k ,$$

`reciprocal_wrenches(twists)`: a hinge carries 5 (every force whose line meets or is parallel to the axis, and
every couple across it), a slider 5 (forces across the slide, every couple), a cylindrical joint 4. What is
left, the part of a wrench that *does* work on the freedom, is what the joint's motor must supply.

### In the scene

The blue line is the joint's screw (its twist at rate $\dot\theta$; the arrows show $\omega$ and the velocity $v_q$
of the point where the force acts), the red arrow the force at $q$ with the couple $c$, and the other line the
wrench's axis. The readout gives the power both ways. Start at the example ($P = 0$), then move $q_x$; try a
couple about $z$, then about $x$; change the joint to helical and find where the force must act for $P = 0$
again. *Constraint wrenches* draws a basis of the wrenches the joint carries (their pitches vary: all are
reciprocal to the joint).
"""

    def build(self):
        self.joint = self.dropdown("joint", tuple(JOINTS))
        self.rate = self.slider("joint rate θ̇ (rad/s or m/s)", -2.0, 2.0, 0.1, 1.0)
        self.f = [self.slider(f"force f{a} (N)", -3.0, 3.0, 0.5, v) for a, v in zip("xyz", (0.0, 2.0, 0.0))]
        self.q = [self.slider(f"point q{a} (m)", -2.0, 2.0, 0.1, v) for a, v in zip("xyz", (1.0, 0.0, 0.0))]
        self.c = [self.slider(f"couple c{a} (N·m)", -3.0, 3.0, 0.5, 0.0) for a in "xyz"]
        self.basis_on = self.checkbox("constraint wrenches", False, hint="a basis of the wrenches the joint carries")
        self.values = self.readout()
        self.joint_axis = ScrewAxisView(self.scene, self.name("joint"), name="joint", length=5.0)
        self.twist = TwistView(self.scene, self.name("twist"), scale=0.5)
        self.wrench = WrenchView(self.scene, self.name("wrench"), scale=FORCE_SCALE)
        self.constraints = {
            kind: ScrewAxesView(
                self.scene,
                self.name("constraints", str(i)),
                6 - len(h),
                length=4.0,
                arrow_length=0.4,
                units=("N", "N·m", "m"),
                magnitude_names=("|f|", "|m|"),
                show_magnitude=False,
            )
            for i, (kind, h) in enumerate(JOINTS.items())
        }

    def update(self):
        kind = self.joint.value
        twists = _joint_twists(kind)
        V = self.rate.value * twists[0]
        f = np.array([s.value for s in self.f])
        q = np.array([s.value for s in self.q])
        c = np.array([s.value for s in self.c])
        F = sc.wrench_from_force(f, q, c)
        self.joint_axis.update(sc.screw_axis(twists[0]), anchor=JOINT_POINT + Z)
        self.twist.update(V, reference=JOINT_POINT, body_point=q)
        self.wrench.visible = bool(np.any(F))
        if np.any(F):
            self.wrench.update(F, q, f, c)
        W = sc.reciprocal_wrenches(twists)
        for k, view in self.constraints.items():
            view.visible = self.basis_on.value and k == kind
        if self.basis_on.value:
            anchors = np.tile(JOINT_POINT, (len(W), 1))
            self.constraints[kind].update(sc.screw_axis(sc.wrench_to_twist(W)), anchors=anchors)
        P = sc.reciprocal_product(V, F)
        powers = sc.reciprocal_product(twists, F)
        v_q = sc.point_velocity(V, q)
        verdict = (
            "**reciprocal**: the joint carries $F$ without moving — a constraint wrench"
            if np.all(np.abs(powers) < POWER_TOL)
            else "not reciprocal: $F$ works on the joint's motion"
        )
        self.show(
            self.values,
            f"$V = {vec(V, 3)}$, $F = {vec(F, 3)}$  \n"
            f"$P = \\omega\\cdot m + v\\cdot f = {_sum(V[:3] @ F[:3], V[3:] @ F[3:])} = {num(P, 3)}$ W  \n"
            f"$P = f\\cdot v_q + c\\cdot\\omega = {_sum(f @ v_q, c @ V[:3])} = {num(P, 3)}$ W  \n"
            f"{verdict}  \n"
            f"constraint wrenches (rows, reciprocal to the joint): ${mat(W, 2)}$",
        )
