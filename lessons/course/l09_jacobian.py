"""Lesson 9: Jacobians — the columns are the current joint screws, and V = J(θ) θ̇."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import QUARTERS, UR5_SCALE, planar_3r, planar_3r_text
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, XYZ, mat, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ChainView, PolylineView, ScrewAxisView, TwistView, palette

MODES = ("space: columns of J_s", "body: columns of J_b (in the tool frame)")


def _arm_params(rng, rates: bool) -> dict:
    while True:
        p = {"L": rp.integers(rng, 1, 2), "theta": np.array([rp.choice(rng, QUARTERS) for _ in range(3)])}
        if not rates:
            return p
        p["rates"] = rp.integers(rng, -2, 2, nonzero=True)
        S, M = planar_3r(p["L"])
        V = geometry.twist_from_rates(sc.jacobian_space(S, p["theta"]), p["rates"])
        dp = sc.point_velocity(V, sc.fk_space(M, S, p["theta"])[:3, 3])
        if np.any(np.round(V, 9)) and np.any(np.round(dp, 9)) and not np.allclose(dp, p["rates"]):
            return p  # neither the twist nor the tool's velocity is zero (or the rates by chance)


def _arm_text(p) -> str:
    return planar_3r_text(p["L"], p["theta"], screws=True)


class JacobianColumn(Exercise):
    key = "column"
    title = "A column of the space Jacobian"
    labels = TWIST
    unit = True

    def params(self, rng):
        p = _arm_params(rng, rates=False)
        p["joint"] = int(rng.integers(2, 4))
        return p

    def prompt(self, p):
        return _arm_text(p) + f" Find column {p['joint']} of its space Jacobian $J_s(\\theta)$."

    def answer(self, p):
        S, _ = planar_3r(p["L"])
        return sc.jacobian_space(S, p["theta"])[:, p["joint"] - 1]

    def hint(self, p):
        return (
            r"Column $i$ is joint $i$'s screw where it is now: find the current position $q$ of the joint "
            r"(the earlier links have moved it), then $J_{s,i} = (\hat z, -\hat z\times q)$ "
            r"$= (0, 0, 1, q_y, -q_x, 0)$."
        )

    def solution(self, p):
        q = sc.screw_axis(self.answer(p)).point
        return f"Joint {p['joint']} is now at $q = {vec(q)}$, so the column is ${vec(self.answer(p))}$."


class TwistFromRates(Exercise):
    key = "twist"
    title = "The twist V = J θ̇"
    labels = TWIST

    def params(self, rng):
        return _arm_params(rng, rates=True)

    def prompt(self, p):
        return (
            _arm_text(p) + f" Its joints turn at $\\dot\\theta = {vec(p['rates'])}$ rad/s. Find the spatial twist "
            "$V_s = J_s(\\theta)\\,\\dot\\theta$ of the tool."
        )

    def answer(self, p):
        S, _ = planar_3r(p["L"])
        return geometry.twist_from_rates(sc.jacobian_space(S, p["theta"]), p["rates"])

    def hint(self, p):
        return (
            r"Write the three columns (each $(0, 0, 1, q_y, -q_x, 0)$ with $q$ the joint's current position) "
            r"and add them weighted by the rates."
        )

    def solution(self, p):
        S, _ = planar_3r(p["L"])
        J = sc.jacobian_space(S, p["theta"])
        return f"$$J_s = {mat(J)},$$ so $V_s = J_s\\dot\\theta = {vec(self.answer(p))}$."


class ToolVelocity(Exercise):
    key = "tool-velocity"
    title = "How fast the tool moves"
    labels = XYZ

    def params(self, rng):
        return _arm_params(rng, rates=True)

    def prompt(self, p):
        return (
            _arm_text(p) + f" Its joints turn at $\\dot\\theta = {vec(p['rates'])}$ rad/s. Find the velocity "
            "$\\dot p$ of the tool origin (m/s)."
        )

    def answer(self, p):
        S, M = planar_3r(p["L"])
        return geometry.twist_from_rates(sc.jacobian_tool(M, S, p["theta"]), p["rates"])[3:]

    def hint(self, p):
        return (
            r"Find $V_s = J_s\dot\theta$ (previous exercise) and the tool position $p$ ({lesson:poe}); the tool "
            r"origin is a body point, so $\dot p = v_s + \omega_s\times p$."
        )

    def solution(self, p):
        S, M = planar_3r(p["L"])
        T, J = sc.fk_jacobian_space(M, S, p["theta"])
        V = geometry.twist_from_rates(J, p["rates"])
        return (
            f"$V_s = {vec(V)}$ and the tool is at $p = {vec(T[:3, 3])}$, so $\\dot p = v_s + \\omega_s\\times p = "
            f"{vec(V[3:])} + {vec(np.cross(V[:3], T[:3, 3]))} = {vec(self.answer(p))}$."
        )


class Jacobian(Lesson):
    id = "jacobian"
    number = 9
    title = "Jacobians"
    summary = "The columns of J(θ) are the joint screws where they are now; the tool's twist is V = J(θ) θ̇."
    needs = ("poe", "adjoint", "velocity-field")
    exercises = (JacobianColumn(), TwistFromRates(), ToolVelocity())
    duration = 3.0
    camera = ((2.5, -4.0, 3.2), (1.3, 0.4, 0.3))
    text = r"""
When the joints of an arm turn at the rates $\dot\theta$, the tool moves with a twist. The Jacobian maps the
one to the other, and its columns are the joint screws themselves, wherever the joints before have carried
them.

### The twist of the tool

In the space frame ($[V_s] = \dot T T^{-1}$) the tool's twist is

$$V_s = J_s(\theta)\,\dot\theta = \sum_i J_{s,i}(\theta)\,\dot\theta_i .$$

The twists of the joints simply add: at one instant every joint contributes its unit screw times its rate.

### The columns are the current joint screws

$$J_{s,1} = S_1, \qquad J_{s,i} = \mathrm{Ad}_{e^{[S_1]\theta_1}\cdots e^{[S_{i-1}]\theta_{i-1}}}\,S_i .$$

Joint $i$ turns the rest of the arm about its own axis. That axis has been carried away from home by joints
$1, \dots, i-1$, that is by the displacement $e^{[S_1]\theta_1}\cdots e^{[S_{i-1}]\theta_{i-1}}$, and a screw
carried by a displacement $T$ becomes $\mathrm{Ad}_T S$ ({lesson:adjoint}). Joints after $i$ do not move it.

### In the tool frame

In the tool frame ($[V_b] = T^{-1}\dot T$) the same joint screws are written in tool coordinates:

$$V_b = J_b(\theta)\,\dot\theta, \qquad J_b = \mathrm{Ad}_{T^{-1}}J_s, \qquad
J_{b,i} = \mathrm{Ad}_{e^{-[B_n]\theta_n}\cdots e^{-[B_{i+1}]\theta_{i+1}}}\,B_i ,$$

so the last column is $B_n$.

### The tool's velocity

A twist is a velocity field ({lesson:velocity-field}): the tool origin $p$ moves at

$$\dot p = v_s + \omega_s\times p = R\,v_b .$$

### Example

The planar 3R with 1 m links at $\theta = (0, \pi/2, 0)$ has its joints at $(0, 0, 0)$, $(1, 0, 0)$,
$(1, 1, 0)$ and the tool at $(1, 2, 0)$. The columns are

$$J_s = \begin{bmatrix} 0 & 0 & 0 \\ 0 & 0 & 0 \\ 1 & 1 & 1 \\ 0 & 0 & 1 \\ 0 & -1 & -1 \\ 0 & 0 & 0 \end{bmatrix}.$$

With $\dot\theta = (0, 0, 1)$, $V_s = (0, 0, 1, 1, -1, 0)$ and
$\dot p = (1, -1, 0) + (0, 0, 1)\times(1, 2, 0) = (-1, 0, 0)$: the tool, 1 m above joint 3, swings
towards $-x$ at 1 m/s.

### In the scene

Set the joint angles and rates. The lines on the joints are the columns of the Jacobian (in body mode the
columns of $J_b$ drawn in the tool frame: the same lines). The thick line is the screw of the tool's twist
$V = J\dot\theta$, the arrows at the tool its $\omega$ and the velocity $\dot p$ of the tool origin. Tick
*play* to run the joints at these rates for {duration} s: the tool follows the grey curve, which starts
along $\dot p$. Try one rate at a time: the twist's screw is then that joint's column. The UR5 is drawn
{scale}× enlarged.
""".replace("{scale}", f"{UR5_SCALE:g}").replace("{duration}", "3")

    def build(self):
        self.robot_choice = self.dropdown("robot", ("planar 3R", "UR5"))
        angles = (0.0, 90.0, 0.0, 0.0, 0.0, 0.0)
        rates = (0.0, 0.0, 0.5, 0.0, 0.0, 0.0)
        self.joints = [self.slider(f"θ{i + 1} (°)", -180.0, 180.0, 1.0, angles[i]) for i in range(6)]
        self.rates = [self.slider(f"θ̇{i + 1} (rad/s)", -1.0, 1.0, 0.05, rates[i]) for i in range(6)]
        self.mode = self.dropdown("joint screws", MODES)
        self.values = self.readout()
        self.models = {}
        for key, robot, scale in (
            ("planar 3R", sc.load_robot("planar_3r"), 1.0),
            ("UR5", sc.load_robot("ur5"), UR5_SCALE),
        ):
            slug = key.replace(" ", "_")
            drawn = robot.scaled(scale)  # the readouts use `robot`; only the picture is enlarged
            extent = float(np.abs(drawn.home[:3, 3]).max())
            self.models[key] = {
                "root": self.scene.add_frame(self.name(slug), show_axes=False),
                "robot": robot,
                "drawn": drawn,
                "chain": ChainView(self.scene, self.name(slug, "chain"), drawn),
                "twist_axis": ScrewAxisView(
                    self.scene,
                    self.name(slug, "V"),
                    name="V = Jθ̇",
                    length=1.2 * extent,
                    arrow_length=0.25 * extent,
                    thickness=0.015 * extent,
                ),
                "twist": TwistView(self.scene, self.name(slug, "tool_twist"), scale=0.5, radius=0.006 * extent),
                "path": PolylineView(self.scene, self.name(slug, "path"), palette.GREY, thickness=3.0),
            }
            self.models[key]["chain"].ellipsoid_visible = False  # manipulability belongs to the singularities lesson

    def update(self):
        """Both arms are kept up to date (the hidden one too), so switching robots shows the current θ, θ̇.
        The picture uses the drawn (possibly enlarged) arm; the readout the real one."""
        key = self.robot_choice.value
        mode = "space" if self.mode.value.startswith("space") else "body"
        for i in range(6):
            self.joints[i].visible = self.rates[i].visible = i < self.models[key]["robot"].dof
        for k, m in self.models.items():
            m["root"].visible = k == key
            robot, drawn, n = m["robot"], m["drawn"], m["robot"].dof
            if m["chain"].mode != mode:
                m["chain"].set_mode(mode)
            theta0 = np.radians([s.value for s in self.joints[:n]])
            rates = np.array([s.value for s in self.rates[:n]])
            ts = np.linspace(0.0, self.duration, 61)
            m["path"].update(drawn.fk(theta0 + ts[:, None] * rates)[:, :3, 3])
            theta = theta0 + self.t * self.duration * rates
            state = m["chain"].update(theta)
            V_drawn = geometry.twist_from_rates(state.J_s, rates)
            p_drawn = state.T[:3, 3]
            moving = bool(np.any(V_drawn))
            m["twist_axis"].visible = moving
            if moving:
                m["twist_axis"].update(sc.screw_axis(V_drawn), anchor=p_drawn)
            m["twist"].update(V_drawn, reference=p_drawn)
            if k == key:
                T, J_s = robot.fk_jacobian(theta)
                J = J_s if mode == "space" else sc.jacobian_body(robot.body_screws, theta)
                V_s = geometry.twist_from_rates(J_s, rates)
                V = geometry.twist_from_rates(J, rates)
                name = "s" if mode == "space" else "b"
                p = T[:3, 3]
                self.show(
                    self.values,
                    f"$J_{name}(\\theta) = {mat(J, 2)}$  \n"
                    f"$V_{name} = J_{name}\\dot\\theta = {vec(V, 2)}$  \n"
                    f"tool at $p = {vec(p, 3)}$ m, moving at $\\dot p = {vec(sc.point_velocity(V_s, p), 3)}$ m/s",
                )
