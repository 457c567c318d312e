"""Lesson 14: statics — the joint torques τ = Jᵀ F that hold a wrench at the tool."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import QUARTERS, UR5_SCALE, angles_tex, planar_3r, planar_3r_text, translation
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, ChainView, WrenchView

G = 10.0  # m/s², rounded for hand work in the exercises
ROBOTS = {  # key: (robot name, drawing scale, m of force arrow per N, m of torque arrow per N·m)
    "planar 3R": ("planar_3r", 1.0, 0.2, 0.08),
    "UR5": ("ur5", UR5_SCALE, 0.05, 0.06),
}
TORQUE_COLORS = ((38, 110, 210), (220, 50, 47))  # τ ≥ 0, τ < 0


def _arm(rng, turns=QUARTERS) -> dict:
    return {"L": rp.integers(rng, 1, 2), "theta": np.array([rp.choice(rng, turns) for _ in range(3)])}


def _arm_text(p) -> str:
    return planar_3r_text(p["L"], p["theta"], screws=False)


class TipForceTorques(Exercise):
    key = "tip-force"
    title = "Torques that hold a force at the tool"

    def params(self, rng):
        while True:
            p = _arm(rng)
            p["f"] = np.append(rp.integers(rng, -3, 3, 2, nonzero=True), 0.0)
            tau = np.round(self.answer(p), 9)
            if np.any(tau) and not np.allclose(tau, p["f"]):  # carried by the structure alone, or f by chance
                return p

    def prompt(self, p):
        return (
            _arm_text(p) + f" The tool pushes on a wall with the force $f = {vec(p['f'])}$ N (at the tool origin, no "
            "couple). Find the joint torques $\\tau$ (N·m)."
        )

    def answer(self, p):
        S, M = planar_3r(p["L"])
        T, J = sc.fk_jacobian_space(M, S, p["theta"])
        return sc.joint_torques(J, sc.wrench_from_force(p["f"], T[:3, 3]))

    def hint(self, p):
        return (
            r"$\tau = J_s^{\mathsf T} F_s$ with $F_s = (p\times f, f)$, $p$ the tool position. Row by row: "
            r"$\tau_i = S_i(\theta)\circ F_s$ is the moment of $f$ about joint $i$'s axis, "
            r"$\big((p - q_i)\times f\big)_z$ with $q_i$ the joint's current position."
        )

    def solution(self, p):
        S, M = planar_3r(p["L"])
        T = sc.fk_space(M, S, p["theta"])
        F = sc.wrench_from_force(p["f"], T[:3, 3])
        J = sc.jacobian_space(S, p["theta"])
        q = sc.screw_axis(J.T).point
        arms = "; ".join(
            f"joint {i + 1} at ${vec(q[i][:2])}$: $((p - q_{i + 1})\\times f)_z = "
            f"{num(np.cross(T[:3, 3] - q[i], p['f'])[2])}$"
            for i in range(3)
        )
        return (
            f"The tool is at $p = {vec(T[:3, 3])}$, so $F_s = (p\\times f, f) = {vec(F)}$. Joint by joint, {arms}: "
            f"$\\tau = J_s^{{\\mathsf T}}F_s = {vec(self.answer(p))}$ N·m."
        )


class PayloadTorques(Exercise):
    key = "payload"
    title = "The UR5 holding a payload"

    def params(self, rng):
        while True:
            theta = np.zeros(6)
            theta[1:5] = [rp.choice(rng, QUARTERS[:3]) for _ in range(4)]
            p = {"theta": theta, "mass": rp.choice(rng, (1, 2, 3, 4, 5))}
            if np.count_nonzero(np.round(self.answer(p), 9)) >= 2:  # not a payload straight above the joints
                return p

    def _state(self, p):
        robot = sc.load_robot("ur5")
        T, J = robot.fk_jacobian(p["theta"])
        return T[:3, 3], J, sc.screw_axis(J.T)

    def prompt(self, p):
        tool, _, axes = self._state(p)
        pts = ", ".join(f"$q_{i + 1} = {vec(axes.point[i], 3)}$" for i in (1, 2, 3))
        return (
            f"The UR5 stands at $\\theta = {angles_tex(p['theta'])}$ with its tool origin at $p = {vec(tool, 3)}$ m "
            f"and holds still a payload weighing ${num(p['mass'] * G)}$ N there (gravity along "
            f"$-z$). Joints 2, 3 and 4 turn about lines along $+y$ through {pts} m. "
            "Find their torques $(\\tau_2, \\tau_3, \\tau_4)$ (N·m)."
        )

    def answer(self, p):
        tool, J, _ = self._state(p)
        F = sc.wrench_from_force([0.0, 0.0, p["mass"] * G], tool)  # the tool pushes the payload up
        return sc.joint_torques(J, F)[1:4]

    def hint(self, p):
        return (
            r"The wrench the tool exerts holds the payload up: $f = (0, 0, w)$ at $p$, $w$ the weight. Joint $i$ "
            r"must supply "
            r"the moment of that force about its axis, $\tau_i = \hat y\cdot\big((p - q_i)\times f\big) = "
            r"-(p_x - q_{i,x})\,w$."
        )

    def solution(self, p):
        tool, _, axes = self._state(p)
        w = p["mass"] * G
        arms = ", ".join(num(tool[0] - axes.point[i][0], 3) for i in (1, 2, 3))
        return (
            f"$w = {num(w)}$ N; the lever arms $p_x - q_{{i,x}}$ are ${arms}$ m, so "
            f"$(\\tau_2, \\tau_3, \\tau_4) = {vec(self.answer(p), 3)}$ N·m."
        )


class WrenchFromTorques(Exercise):
    key = "wrench-from-torques"
    title = "What the motors push with"

    def params(self, rng):
        while True:
            p = _arm(rng)
            p["theta"][1] = rp.choice(rng, (math.pi / 2, -math.pi / 2))  # not stretched or folded: not singular
            p["tau"] = rp.integers(rng, -3, 3, nonzero=True)
            if not np.allclose(self.answer(p), p["tau"]):
                return p

    def prompt(self, p):
        return (
            _arm_text(p) + f" Its motors hold the torques $\\tau = {vec(p['tau'])}$ N·m while the tool presses on "
            "something that does not move. Find the couple $c_z$ (N·m) and the force $(f_x, f_y)$ (N) the tool "
            "exerts at its origin: answer $(c_z, f_x, f_y)$."
        )

    def answer(self, p):
        S, M = planar_3r(p["L"])
        T, J = sc.fk_jacobian_space(M, S, p["theta"])
        planar = J[[2, 3, 4], :]  # the rows of J_s that meet (m_z, f_x, f_y); the other three are zero
        m_z, f_x, f_y = np.linalg.solve(planar.T, p["tau"])  # τ = J_sᵀ F_s
        F_s = np.array([0.0, 0.0, m_z, f_x, f_y, 0.0])
        F_tool = sc.transform_wrench(translation(-T[:3, 3]), F_s)  # moments about the tool origin
        return np.array([F_tool[2], f_x, f_y])

    def hint(self, p):
        return (
            r"Each joint gives one equation $\tau_i = S_i(\theta)\circ F_s = m_z + q_{i,y} f_x - q_{i,x} f_y$, "
            r"with $q_i$ the joint's position and $m_z$ the moment about the origin: three equations, three "
            r"unknowns. Then move the moment to the tool origin: $c_z = m_z - (p\times f)_z$."
        )

    def solution(self, p):
        S, M = planar_3r(p["L"])
        T, J = sc.fk_jacobian_space(M, S, p["theta"])
        q = sc.screw_axis(J.T).point
        c_z, f_x, f_y = self.answer(p)
        m_z = c_z + T[0, 3] * f_y - T[1, 3] * f_x
        return (
            f"The joints are at ${vec(q[0][:2])}$, ${vec(q[1][:2])}$, ${vec(q[2][:2])}$ and the tool at "
            f"${vec(T[:2, 3])}$. Solving gives $m_z = {num(m_z)}$, $f = ({num(f_x)}, {num(f_y)})$; about the tool "
            f"origin $c_z = {num(c_z)}$ N·m. Answer $({num(c_z)}, {num(f_x)}, {num(f_y)})$."
        )


class Statics(Lesson):
    id = "statics"
    number = 14
    title = "Statics: τ = Jᵀ F"
    summary = "The joint torques that hold a wrench at the tool are τ = Jᵀ(θ) F: each is a joint screw ∘ the wrench."
    needs = ("jacobian", "singularities", "power-reciprocity")
    exercises = (TipForceTorques(), PayloadTorques(), WrenchFromTorques())
    camera = ((2.5, -4.5, 3.5), (1.2, 0.5, 0.5))
    text = r"""
An arm at rest at $\theta$ presses on its surroundings with the wrench $F$ at the tool. Which torques must its
motors supply? Power answers it in one line.

### Virtual power

For any small joint motion $\dot\theta$ the motors' power $\tau\cdot\dot\theta$ must equal the power the tool
delivers, $V\circ F$ with $V = J(\theta)\dot\theta$ ({lesson:power-reciprocity}). So
$\tau^{\mathsf T}\dot\theta = F^{\mathsf T}J\dot\theta$ for every $\dot\theta$, and

$$\tau = J^{\mathsf T}(\theta)\,F, \qquad \tau_i = J_i(\theta)\circ F .$$

Each torque is the power of the wrench on that joint's current screw: the moment of $F$ about the joint's
axis (for a prismatic joint, the force along its slide). Use the pair of one frame:
$\tau = J_s^{\mathsf T}F_s = J_b^{\mathsf T}F_b$ (`joint_torques(J, F)`). Here $F$ is the wrench the tool exerts
on its surroundings; they push back with $-F$.

### Example

The planar 3R with 1 m links at $\theta = (0, \pi/2, 0)$ has its joints at $(0, 0)$, $(1, 0)$, $(1, 1)$ and the
tool at $(1, 2)$. The tool pushes with $f = (1, 0, 0)$ N: about each joint the moment is
$\big((p - q_i)\times f\big)_z = -(p_y - q_{i,y})\,f_x$, so

$$\tau = (-2, -2, -1) \text{ N·m}.$$

A push along $y$, $f = (0, 1, 0)$, gives $\tau = (1, 0, 0)$: joints 2 and 3 lie on the force's line, which has
no lever arm about them.

### Singular poses carry some wrenches for free

The wrenches with

$$J^{\mathsf T}(\theta)\,F = 0$$

are those reciprocal to every joint screw: the structure holds them with no torque at all. Away from
singularities a 6-joint arm has none; at a singularity ({lesson:singularities}) there is at least one, and near
one the wrenches close to it need only small torques: the arm can push hard that way with weak motors (and,
the other side of the coin, it can hardly move that way). The planar arm always carries the out-of-plane
wrenches ($f_z$, $m_x$, $m_y$) in its bearings.

### In the scene

Set the joints and the tool's force $f$ and couple $c$ (in space axes, at the tool origin), or drag the small
handle at the tip of the force arrow. The arrows along the joint axes are the torques, blue for positive about
the joint's axis and red for negative; the chart below the readout shows them as bars. Try the example; stretch
the arm ($\theta_2 = 0$) and push along it; hang a weight ($f_z > 0$ on the UR5: the tool holds the load up)
and watch the shoulder work hardest. The UR5 is drawn {scale}× enlarged.
""".replace("{scale}", f"{UR5_SCALE:g}")

    def build(self):
        self.robot_choice = self.dropdown("robot", tuple(ROBOTS))
        angles = (0.0, 90.0, 0.0, 0.0, 90.0, 0.0)
        self.joints = [self.slider(f"θ{i + 1} (°)", -180.0, 180.0, 1.0, angles[i]) for i in range(6)]
        start = (4.0, 0.0, 0.0)
        self.f = [self.slider(f"tool force f{a} (N)", -10.0, 10.0, 0.5, v) for a, v in zip("xyz", start)]
        self.c = [self.slider(f"tool couple c{a} (N·m)", -5.0, 5.0, 0.5, 0.0) for a in "xyz"]
        self.values = self.readout()
        self.chart = self.gui.add_uplot(
            (np.zeros(2), np.zeros(2)),
            (
                {"label": "joint"},
                {
                    "label": "τ (N·m)",
                    "stroke": "rgb(38, 110, 210)",
                    "fill": "rgba(38, 110, 210, 0.5)",
                    "points": {"show": False},
                },
            ),
            axes=({"label": "joint", "incrs": (1.0,)}, {"label": "τ (N·m)", "space": 20.0}),
            title="joint torques τ = Jᵀ F",
            aspect=1.1,
            legend={"show": False},
        )
        self._gui_handles.append(self.chart)
        self.models = {}
        for key, (name, scale, force_scale, torque_scale) in ROBOTS.items():
            slug = key.replace(" ", "_")
            robot = sc.load_robot(name)
            drawn = robot.scaled(scale)  # the numbers use `robot`; only the picture is enlarged
            model = {
                "root": self.scene.add_frame(self.name(slug), show_axes=False),
                "robot": robot,
                "force_scale": force_scale,
                "torque_scale": torque_scale,
                "tool": None,  # the drawn tool position
                "chain": ChainView(self.scene, self.name(slug, "chain"), drawn),
                "wrench": WrenchView(self.scene, self.name(slug, "wrench"), scale=force_scale, line_length=2.0),
                "torques": [
                    ArrowsView(self.scene, self.name(slug, f"torques{k}"), color, 0.015, 0.045, 0.09)
                    for k, color in enumerate(TORQUE_COLORS)
                ],
            }
            model["chain"].ellipsoid_visible = False
            handle = self.scene.add_transform_controls(
                self.name(slug, "drag"), scale=0.35, disable_rotations=True, depth_test=False
            )
            handle.on_update(self._guard(lambda event, key=key: self._dragged(key, event.target.position)))
            model["drag"] = handle
            self.models[key] = model

    def _dragged(self, key: str, position) -> None:
        """The force arrow's tip was dragged to `position`: set the force sliders."""
        with self.lock:
            m = self.models[key]
            if self.closed or m["tool"] is None:
                return
            f = (np.asarray(position) - m["tool"]) / m["force_scale"]
        for slider, value in zip(self.f, f):
            slider.value = float(np.clip(np.round(value / slider.step) * slider.step, slider.min, slider.max))

    def update(self):
        """Both arms are kept up to date (the hidden one too), so switching robots shows the current values.
        The picture uses the drawn (possibly enlarged) arm, the torques and the readout the real one."""
        key = self.robot_choice.value
        f = np.array([s.value for s in self.f])
        c = np.array([s.value for s in self.c])
        for i, s in enumerate(self.joints):
            s.visible = i < self.models[key]["robot"].dof
        for k, m in self.models.items():
            m["root"].visible = k == key
            robot = m["robot"]
            theta = np.radians([s.value for s in self.joints[: robot.dof]])
            T, J_s = robot.fk_jacobian(theta)
            p = T[:3, 3]
            F = sc.wrench_from_force(f, p, c)
            tau = sc.joint_torques(J_s, F)
            drawn = m["chain"].update(theta)
            tool = drawn.T[:3, 3]
            m["tool"] = tool
            m["drag"].position = tuple(tool + f * m["force_scale"])
            m["wrench"].visible = bool(np.any(F))
            if np.any(F):
                m["wrench"].update(sc.wrench_from_force(f, tool, c), tool, f, c)  # the same load, drawn
            joints = drawn.frames[:-1, :3, 3]
            arrows = drawn.axes.direction * (tau * m["torque_scale"])[:, None]
            for sign, arrow in zip((tau >= 0, tau < 0), m["torques"]):
                arrow.update(joints[sign], arrows[sign], visible=bool(sign.any()))
            if k != key:
                continue
            F_b = sc.transform_wrench(sc.inv_se3(T), F)
            tau_b = sc.joint_torques(sc.jacobian_body(robot.body_screws, theta), F_b)
            carried = sc.reciprocal_wrenches(J_s.T, tol=1e-6)
            self._chart(tau)
            self.show(
                self.values,
                f"$F_s = (p\\times f + c, f) = {vec(F, 3)}$  \n"
                f"$\\tau = J_s^{{\\mathsf T}}F_s = {vec(tau, 3)}$ N·m  \n"
                f"$J_b^{{\\mathsf T}}F_b = {vec(tau_b, 3)}$ (the same)  \n"
                f"tool at $p = {vec(p, 3)}$ m; wrenches held with zero torque: "
                + (f"a {len(carried)}-dimensional system" if len(carried) else "none (not singular)"),
            )

    def _chart(self, tau) -> None:
        """Bars as a filled outline: each joint i a rectangle from i − 0.3 to i + 0.3, height τ_i."""
        n = len(tau)
        x = np.repeat(np.arange(1, n + 1), 4) + np.tile([-0.3, -0.3, 0.3, 0.3], n)
        y = np.stack([np.zeros(n), tau, tau, np.zeros(n)], axis=1).ravel()
        top = max(float(np.abs(tau).max()), 1.0) * 1.1
        self.chart.data = (x, y)
        self.chart.scales = {"x": {"time": False, "range": [0.5, n + 0.5]}, "y": {"range": [-top, top]}}
