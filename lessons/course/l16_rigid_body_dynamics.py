"""Lesson 16: rigid-body dynamics in screw form — spatial inertia, momentum and the Newton–Euler equation."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import translation
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import WRENCH, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, FrameView, ScrewAxisView, WrenchView, palette

MOMENTUM = (r"H_{\omega,x}", r"H_{\omega,y}", r"H_{\omega,z}", "H_{v,x}", "H_{v,y}", "H_{v,z}")
HEIGHT = 1.3  # m: the fixed frame of the scene sits this high above the floor grid
L_SCALE, H_SCALE, F_SCALE = 0.15, 0.6, 0.04  # arrow lengths per kg·m/s, per kg·m²/s, per N


def box_inertia(mass, dims) -> np.ndarray:
    """I_c of a solid box with sides (a, b, h) along its own x, y, z: m/12 diag(b² + h², a² + h², a² + b²)."""
    a, b, h = dims
    return mass / 12.0 * np.diag([b * b + h * h, a * a + h * h, a * a + b * b])


def _inertia_params(rng) -> dict:
    return {
        "m": rp.choice(rng, (1.0, 2.0, 3.0, 4.0)),
        "I": rp.integers(rng, 1, 3),  # the diagonal of I_c
        "c": rp.integers(rng, -2, 2, nonzero=True),
    }


def _given(p) -> str:
    return (
        f"A body of mass $m = {num(p['m'])}$ kg has its centre of mass at $r_c = {vec(p['c'])}$ m and, about the "
        f"centre of mass, the inertia $I_c = {mat(np.diag(p['I']))}$ kg·m² (axes of the frame)."
    )


class InertiaAboutOrigin(Exercise):
    key = "inertia-about-origin"
    title = "The rotational block of N"

    def params(self, rng):
        return _inertia_params(rng)

    def prompt(self, p):
        return (
            _given(p)
            + " Write the upper-left $3\\times3$ block of its spatial inertia $N$ (the inertia about the origin)."
        )

    def answer(self, p):
        return sc.spatial_inertia(p["m"], np.diag(p["I"]), p["c"])[:3, :3]

    def hint(self, p):
        return (
            r"The parallel-axis theorem in matrix form: $I_c + m[r_c]^{\mathsf T}[r_c]$, and "
            r"$[r_c]^{\mathsf T}[r_c] = |r_c|^2 I - r_c\,r_c^{\mathsf T}$."
        )

    def solution(self, p):
        c = p["c"]
        shift = float(c @ c) * np.eye(3) - np.outer(c, c)
        return (
            f"$|r_c|^2 = {num(c @ c)}$, so $[r_c]^{{\\mathsf T}}[r_c] = {mat(shift)}$ and "
            f"$I_c + m[r_c]^{{\\mathsf T}}[r_c] = {mat(self.answer(p))}$."
        )


class Momentum(Exercise):
    key = "momentum"
    title = "Momentum H = N V"
    labels = MOMENTUM

    def params(self, rng):
        while True:
            p = _inertia_params(rng)
            p["c"] = rp.integers(rng, -1, 1, nonzero=True)
            p["V"] = rp.integers(rng, -2, 2, 6, nonzero=True)
            if not np.allclose(self.answer(p), p["V"]):
                return p

    def prompt(self, p):
        return _given(p) + (
            f" It moves with the twist $V = (\\omega, v) = {vec(p['V'])}$ (frame coordinates). Find its momentum "
            r"$H = N V = (H_\omega, H_v)$: the angular momentum about the origin and the linear momentum."
        )

    def answer(self, p):
        return sc.momentum(sc.spatial_inertia(p["m"], np.diag(p["I"]), p["c"]), p["V"])

    def hint(self, p):
        return (
            r"The centre of mass moves with $v_c = v + \omega\times c$, so $l = m\,v_c$; then "
            r"$H_\omega = I_c\,\omega + r_c \times H_v$ (spin about the centre of mass plus the moment of $H_v$)."
        )

    def solution(self, p):
        w, v, c = p["V"][:3], p["V"][3:], p["c"]
        vc = sc.point_velocity(p["V"], c)
        P = self.answer(p)
        return (
            f"$v_c = {vec(v)} + {vec(w)}\\times{vec(c)} = {vec(vc)}$, $H_v = m v_c = {vec(P[3:])}$; "
            f"$I_c\\omega = {vec(np.diag(p['I']) @ w)}$, $r_c\\times H_v = {vec(np.cross(c, P[3:]))}$, "
            f"so $H = {vec(P)}$."
        )


class GyroscopicWrench(Exercise):
    key = "gyroscopic-wrench"
    title = "The wrench on a spinning body"
    labels = WRENCH

    def params(self, rng):
        return {
            "m": rp.choice(rng, (1.0, 2.0, 3.0)),
            "I": rp.integers(rng, 1, 4),
            "w": rp.integers(rng, -2, 2, nonzero=True),
            "v": rp.integers(rng, -1, 1),
            "dV": rp.integers(rng, -1, 1, 6),
        }

    def prompt(self, p):
        return (
            f"In a frame at its centre of mass, a body has $m = {num(p['m'])}$ kg and principal inertia "
            f"$I_c = {mat(np.diag(p['I']))}$ kg·m². Its twist is $V = ({vec(p['w'])[1:-1]}, {vec(p['v'])[1:-1]})$ "
            f"and its twist acceleration $\\dot V = {vec(p['dV'])}$ (body frame). Which total wrench "
            r"$F = N\dot V + \{V, NV\}$ acts on it?"
        )

    def answer(self, p):
        N = sc.spatial_inertia(p["m"], np.diag(p["I"]))
        return sc.body_wrench(N, np.concatenate([p["w"], p["v"]]), p["dV"])

    def hint(self, p):
        return (
            r"With the origin at the centre of mass $N = \mathrm{diag}(I_c, m\,I)$, and "
            r"$\{V, NV\} = (\omega\times I_c\omega + v\times m v,\ \omega\times m v)$; the term "
            r"$v \times m v$ is zero."
        )

    def solution(self, p):
        I = np.diag(p["I"])
        w, v, m = p["w"], p["v"], p["m"]
        return (
            f"$N\\dot V = {vec(sc.momentum(sc.spatial_inertia(m, I), p['dV']))}$; "
            f"$\\omega\\times I_c\\omega = {vec(w)}\\times{vec(I @ w)} = {vec(np.cross(w, I @ w))}$ (gyroscopic), "
            f"$\\omega\\times m v = {vec(np.cross(w, m * v))}$; so $F = {vec(self.answer(p))}$."
        )


class RigidBodyDynamics(Lesson):
    id = "rigid-body-dynamics"
    number = 16
    title = "Rigid-body dynamics in screw form"
    summary = "Spatial inertia N, momentum H = N V, and the wrench N V̇ + {V, N V} that moves a rigid body."
    needs = ("lines-brackets", "power-reciprocity", "wrenches")
    exercises = (InertiaAboutOrigin(), Momentum(), GyroscopicWrench())
    duration = 6.0
    camera = ((1.7, -2.3, 2.1), (0.0, 0.0, HEIGHT - 0.1))
    text = r"""
A twist says how a rigid body moves; its momentum says how much motion it carries. In screw form Newton's and
Euler's laws become one equation between a wrench and the rate of change of a momentum.

### Momentum and spatial inertia

The linear momentum $m\,v_c$ (with $v_c = v + \omega\times r_c$ the velocity of the centre of mass $r_c$) and the
angular momentum about the origin are both linear in $V$, so one $6\times6$ matrix, the **spatial inertia**
$N$, gives both:

$$H = \begin{bmatrix} H_\omega \\ H_v \end{bmatrix} = N V, \qquad
N = \begin{bmatrix} I_c + m[r_c]^{\mathsf T}[r_c] & m[r_c] \\ m[r_c]^{\mathsf T} & m\,I \end{bmatrix}.$$

Here $m$ is the mass, $I_c$ the rotational inertia about the centre of mass (in the frame's axes) and $[r_c]$ the
skew matrix of the centre of mass. The upper-left block is the parallel-axis theorem: the inertia about the
origin. In a frame at the centre of mass ($r_c = 0$), $N = \mathrm{diag}(I_c, mI)$. $N$ is symmetric and
positive definite, the kinetic energy is $\tfrac12 V^{\mathsf T}NV = \tfrac12 V\circ H$
({lesson:power-reciprocity}), and the momentum $H$ changes frame the way a wrench does.

### The co-adjoint bracket

A twist carried along by the motion $V$ changes at the rate $[V, X] = \mathrm{ad}_V X$
({lesson:lines-brackets}). A momentum (or a wrench) carried along changes at the rate given by the transpose:

$$\{V, H\} = -\mathrm{ad}_V^{\mathsf T}\,H = (\omega\times H_\omega + v\times H_v,\ \omega\times H_v).$$

It is zero for a translating body ($\omega = 0$, $v\times H_v = v\times mv = 0$): only turning moves a momentum.

### The equation of motion

The total wrench on the body is the rate of change of its momentum:

$$F = N\dot V + \{V, NV\} .$$

It holds in the body frame, where $N$ is constant, and just as well in the fixed frame at any instant: there
$N$ changes as the body turns, and its rate of change times $V$ is exactly $\{V, NV\}$. The bracket is the part
of the change of momentum that the motion itself causes, and it is why a spinning body needs a wrench even
when its speed is constant.

### At the centre of mass

With $V = (\omega, v_c)$ and $N = \mathrm{diag}(I_c, mI)$ the bracket splits into two familiar terms,

$$\{V, NV\} = (\omega\times I_c\,\omega,\ m\,\omega\times v_c):$$

the **gyroscopic couple** $\omega\times I_c\omega$, zero only when $\omega$ lies along a principal axis of $I_c$,
and the **centripetal force** $m\,\omega\times v_c$.

### Example

A box of $0.4\times0.2\times0.2$ m and $m = 3$ kg has $I_c = \mathrm{diag}(0.02, 0.05, 0.05)$ kg·m². With its
centre at $r_c = (0, 0.5, 0)$, spinning at $\omega = (0, 0, 2)$ rad/s about the $z$ axis, $V = (0, 0, 2, 0, 0, 0)$:
$H_v = m\,\omega\times r_c = (-3, 0, 0)$ and $H_\omega = I_c\omega + r_c\times H_v = (0, 0, 1.6)$. The spin is steady
($\dot V = 0$), so

$$F = \{V, H\} = (\omega\times H_\omega,\ \omega\times H_v) = (0, 0, 0,\ 0, -6, 0),$$

a 6 N force through the origin towards the axis: $m\omega^2 r$ with $r = 0.5$ m. Put the centre back on the
axis and tilt the spin to $\omega = (2, 0, 2)$ instead: now $I_c\omega = (0.04, 0, 0.1)$ is no longer parallel to
$\omega$, and the bearings must supply the gyroscopic couple $\omega\times I_c\omega = (0, -0.12, 0)$ N·m, which
turns with the box.

### In the scene

A grey box turns steadily about a fixed axis (the blue line, $\dot V = 0$ in the fixed frame), so the wrench
drawn is exactly what the bearings must supply, $F = \{V, NV\}$: a force (red) through the centre of mass and
a couple (purple). The arrows at the centre of mass are $\omega$ (thin red), the angular momentum $I_c\omega$
about the centre of mass (orange) and $H_v$ (green). Tick *play*: with a tilted axis $I_c\omega$ leans away from
$\omega$ and swings round with the box, and so does the couple. Set the tilt to 0° or 90° (a principal axis of
the box) and the couple disappears; move the axis off the centre and the centripetal force appears. The
readout also computes the wrench in the body frame and carries it back, as a check.
"""

    def build(self):
        self.a = self.slider("box side a along x (m)", 0.1, 1.0, 0.05, 0.8)
        self.b = self.slider("box side b along y (m)", 0.1, 1.0, 0.05, 0.4)
        self.h = self.slider("box side h along z (m)", 0.1, 1.0, 0.05, 0.2)
        self.mass = self.slider("mass (kg)", 0.5, 3.0, 0.1, 2.0)
        self.spin = self.slider("spin rate ω (rad/s)", 0.0, 6.0, 0.1, 4.0)
        self.tilt = self.slider("axis tilt from the box's z (°)", 0.0, 90.0, 5.0, 30.0)
        self.offset = self.slider("axis offset from the centre (m)", 0.0, 0.6, 0.05, 0.3)
        self.show_momentum = self.checkbox("show momentum", True)
        self.show_wrench = self.checkbox("show wrench", True)
        self.values = self.readout()
        rig = self.name("rig")
        self.scene.add_frame(rig, show_axes=False, position=(0.0, 0.0, HEIGHT))
        self.fixed = self.scene.add_frame(self.name("rig", "fixed"), axes_length=0.3, axes_radius=0.01)
        self.body = FrameView(
            self.scene,
            self.name("rig", "body"),
            axes_length=0.3,
            box=(0.8, 0.4, 0.2),
            box_color=palette.GREY,
            opacity=0.55,
        )
        self.axis = ScrewAxisView(self.scene, self.name("rig", "axis"), name="spin axis", length=3.0)
        self.omega = ArrowsView(self.scene, self.name("rig", "omega"), palette.RED, 0.01, 0.03, 0.07)
        self.ang = ArrowsView(self.scene, self.name("rig", "angular"), palette.ORANGE, 0.02, 0.05, 0.1)
        self.lin = ArrowsView(self.scene, self.name("rig", "linear"), palette.GREEN, 0.02, 0.05, 0.1)
        self.wrench = WrenchView(self.scene, self.name("rig", "wrench"), scale=F_SCALE, line_length=3.0)

    def state(self) -> dict:
        """The box's pose at the animation angle φ = 2π t and everything screwcore says about it."""
        dims = (self.a.value, self.b.value, self.h.value)
        m, w = float(self.mass.value), float(self.spin.value)
        tilt = math.radians(self.tilt.value)
        u = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
        S = sc.twist_from_screw([0.0, self.offset.value, 0.0], u, 0.0)  # unit screw of the fixed spin axis
        V = w * S
        T = sc.exp_se3(S * 2.0 * math.pi * self.t)  # the box's pose (it starts centred on the origin)
        R, c = T[:3, :3], T[:3, 3]
        Ic = box_inertia(m, dims)
        N = sc.spatial_inertia(m, R @ Ic @ R.T, c)  # fixed-frame inertia at this instant
        P = sc.momentum(N, V)
        W = sc.body_wrench(N, V, np.zeros(6))  # steady spin: V̇ = 0, W = {V, NV}
        T_cs = translation(-c)  # a frame at the centre of mass, axes parallel to the fixed ones
        P_c, W_c = sc.transform_wrench(T_cs, P), sc.transform_wrench(T_cs, W)  # about the centre of mass
        N_b = sc.spatial_inertia(m, Ic)  # body frame: at the centre, box axes
        V_b = sc.transform_twist(sc.inv_se3(T), V)
        W_b = sc.body_wrench(N_b, V_b, np.zeros(6))
        return dict(T=T, c=c, S=S, V=V, N=N, P=P, W=W, P_c=P_c, W_c=W_c, W_b=W_b, W_from_b=sc.transform_wrench(T, W_b))

    def update(self):
        self.body.box.dimensions = (self.a.value, self.b.value, self.h.value)
        s = self.state()
        c = s["c"]
        self.body.update(s["T"])
        w, P_c, W_c = s["V"][:3], s["P_c"], s["W_c"]
        moving = float(self.spin.value) > 0
        self.axis.update(sc.screw_axis(s["V"] if moving else s["S"]), anchor=c)  # at rest: the unit screw
        show_p = bool(self.show_momentum.value) and moving
        self.omega.update(c, w * 0.15, visible=show_p)
        self.ang.update(c, P_c[:3] * H_SCALE, visible=show_p and float(np.linalg.norm(P_c[:3])) > 1e-9)
        self.lin.update(c, P_c[3:] * L_SCALE, visible=show_p and float(np.linalg.norm(P_c[3:])) > 1e-9)
        W, W_c = (np.where(np.abs(x) > 1e-10, x, 0.0) for x in (s["W"], W_c))  # rounding residue is no wrench
        has_wrench = bool(np.any(W))
        self.wrench.visible = bool(self.show_wrench.value) and has_wrench
        if has_wrench:
            self.wrench.update(W, c, W_c[3:], W_c[:3])
        N = s["N"]
        gap = float(np.abs(s["W_from_b"] - s["W"]).max())
        self.show(
            self.values,
            f"turned $\\varphi = {num(360 * self.t, 1)}°$ about the axis, $V = {vec(s['V'], 3)}$, $\\dot V = 0$  \n"
            f"$N = {mat(N, 3)}$  \n"
            f"$H = NV = {vec(s['P'], 3)}$, kinetic energy $\\tfrac12 V\\circ H = {num(0.5 * s['V'] @ s['P'], 3)}$ J  \n"
            f"$F = \\{{V, NV\\}} = {vec(s['W'], 3)}$  \n"
            f"at the centre of mass: gyroscopic couple $\\omega\\times I_c\\omega = {vec(W_c[:3], 3)}$ N·m, "
            f"centripetal force $m\\,\\omega\\times v_c = {vec(W_c[3:], 3)}$ N  \n"
            f"from the body frame: $F_b = {vec(s['W_b'], 3)}$, carried to the fixed frame it differs by "
            f"${num(gap, 6)}$",
        )
