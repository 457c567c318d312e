"""Lesson 10: singularities and manipulability — joint screws become dependent; velocity ellipsoids."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots import singularity_report
from screwcore.robots.configuration import configuration
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import QUARTERS, UR5_SCALE, angles_tex, planar_3r, planar_3r_text
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ChainView, PolylineView, palette, quaternions

# The UR5's shoulder singularity with θ3 = −90°, θ4 = 0: the wrist point (where the axes of joints 5 and 6
# meet) lies in the vertical plane through axis 1 parallel to axes 2–4, i.e. its x is 0 (θ1 = 0). With Modern
# Robotics' dimensions x = L1 cos θ2 + L2 cos(θ2 + θ3) − H2 sin(θ2 + θ3 + θ4) = (L1 + H2) cos θ2 + L2 sin θ2
# (θ3 = −90°, θ4 = 0), zero at θ2 = −atan((L1 + H2)/L2). tests/test_lessons_course_9_12.py checks it.
SHOULDER_THETA2 = -math.degrees(math.atan2(0.425 + 0.095, 0.392))

POSES = {
    "UR5: general": ("UR5", (0.0, -60.0, 90.0, -30.0, 60.0, 0.0)),
    "UR5: wrist singularity (θ5 = 0)": ("UR5", (0.0, -60.0, 90.0, -30.0, 0.0, 0.0)),
    "UR5: elbow singularity (θ3 = 0)": ("UR5", (0.0, -60.0, 0.0, -30.0, 60.0, 0.0)),
    "UR5: shoulder singularity": ("UR5", (0.0, SHOULDER_THETA2, -90.0, 0.0, 90.0, 0.0)),
    "planar 3R: general": ("planar 3R", (0.0, 60.0, -90.0)),
    "planar 3R: stretched (θ2 = 0)": ("planar 3R", (30.0, 0.0, 45.0)),
}
ELLIPSOIDS = ("linear velocity of the tool origin", "angular velocity", "none")
ANGULAR_SCALE = 0.4  # m of drawn ellipsoid per rad/s (the linear one: ChainView, 0.3 m per drawn m/s)
HIGHLIGHT = (230, 30, 30)


def _stretched(rng) -> dict:
    return {
        "L": rp.integers(rng, 1, 3),
        "theta": np.array([rp.choice(rng, QUARTERS), rp.choice(rng, (0.0, math.pi)), rp.choice(rng, QUARTERS)]),
    }


def _arm_text(p) -> str:
    return planar_3r_text(p["L"], p["theta"], screws=False)


class SelfMotion(Exercise):
    key = "self-motion"
    title = "Joint rates that move nothing"

    def params(self, rng):
        return _stretched(rng)

    def prompt(self, p):
        return (
            _arm_text(p) + " Its joint screws are dependent. Find the joint rates $\\dot\\theta = (1, \\dot\\theta_2, "
            "\\dot\\theta_3)$ (rad/s) for which the tool's twist $J_s(\\theta)\\,\\dot\\theta$ is zero."
        )

    def answer(self, p):
        S, _ = planar_3r(p["L"])
        J = sc.jacobian_space(S, p["theta"])
        rest = np.linalg.lstsq(J[:, 1:], -J[:, 0], rcond=None)[0]  # J (1, r2, r3) = 0; rank 2, so unique
        return np.concatenate([[1.0], rest])

    def hint(self, p):
        return (
            r"All three joints lie on one line. Each column is $(0, 0, 1, q_y, -q_x, 0)$ with $q$ the joint's "
            r"position, so a zero twist needs $\sum_i \dot\theta_i = 0$ and $\sum_i \dot\theta_i\, q_i = 0$: "
            r"with $s_i$ the position of joint $i$ along the line, $\sum_i \dot\theta_i s_i = 0$."
        )

    def solution(self, p):
        S, _ = planar_3r(p["L"])
        q = sc.screw_axis(sc.jacobian_space(S, p["theta"]).T).point
        far = q[int(np.argmax(np.linalg.norm(q - q[0], axis=1)))] - q[0]  # a joint off joint 1, on the line
        e = far / np.linalg.norm(far)
        s_pos = (q - q[0]) @ e  # the joints' positions along their common line, from joint 1
        r = self.answer(p)
        return (
            f"The joints are at ${vec(q[0][:2])}$, ${vec(q[1][:2])}$ and ${vec(q[2][:2])}$, at the positions "
            f"$s = {vec(s_pos)}$ along their common line. The two equations $1 + \\dot\\theta_2 + \\dot\\theta_3 = 0$ "
            f"and "
            f"${num(s_pos[1])}\\dot\\theta_2 + {num(s_pos[2])}\\dot\\theta_3 = 0$ give "
            f"$\\dot\\theta = {vec(r)}$ rad/s: joint 1's rotation is undone by the other two; the links move, but the "
            "tool stands still (to first order)."
        )


class EllipseArea(Exercise):
    key = "ellipse"
    title = "The manipulability of a planar arm"

    def params(self, rng):
        while True:
            p = {"L": rp.integers(rng, 1, 2), "theta": np.array([rp.choice(rng, QUARTERS) for _ in range(3)])}
            if self.answer(p) > 1e-9:  # a collapsed ellipse (a singular pose) would make the answer 0
                return p

    def prompt(self, p):
        return (
            _arm_text(p) + " For joint rates with $|\\dot\\theta| \\le 1$ the tool origin's velocity fills an "
            "ellipse in the plane. Find the product $\\sigma_1\\sigma_2$ of its two semi-axes (Yoshikawa's "
            "manipulability of the linear velocity, in (m/s)²)."
        )

    def answer(self, p):
        S, M = planar_3r(p["L"])
        m = sc.manipulability(sc.jacobian_tool(M, S, p["theta"]))
        radii = np.sort(geometry.ellipsoid_pose(m.linear_axes)[1])
        return radii[1] * radii[2]  # the third semi-axis (along z) is zero

    def hint(self, p):
        return (
            r"The tool velocity is $\dot p = J_v\dot\theta$ with columns $\hat z\times(p - q_i)$ ($q_i$ the joint "
            r"positions, $p$ the tool's). $\sigma_1\sigma_2 = \sqrt{\det(J_v J_v^{\mathsf T})}$ (in the plane), "
            r"and by Cauchy–Binet $\det(J_v J_v^{\mathsf T}) = \sum_{i<j} \big(r_i\times r_j\big)_z^2$ "
            r"with $r_i = p - q_i$."
        )

    def solution(self, p):
        S, M = planar_3r(p["L"])
        T, J = sc.fk_jacobian_space(M, S, p["theta"])
        r = T[:3, 3] - sc.screw_axis(J.T).point
        minors = [np.cross(r[i], r[j])[2] for i, j in ((0, 1), (0, 2), (1, 2))]
        return (
            f"The tool is at ${vec(T[:2, 3])}$; $r_1, r_2, r_3 = {vec(r[0][:2])}, {vec(r[1][:2])}, {vec(r[2][:2])}$; "
            f"the minors are ${', '.join(num(x) for x in minors)}$, so $\\sigma_1\\sigma_2 = "
            f"\\sqrt{{{num(sum(x * x for x in minors))}}} = {num(self.answer(p))}$."
        )


class WristTranslation(Exercise):
    key = "wrist-translation"
    title = "Two parallel joints at the wrist singularity"
    labels = TWIST

    def params(self, rng):
        theta = np.zeros(6)
        theta[1:4] = [rp.choice(rng, QUARTERS[:3]) for _ in range(3)]
        pair = ((1, 2), (1, 3), (1, 5), (2, 3), (2, 5), (3, 5))[rng.integers(6)]
        return {"theta": theta, "pair": np.array(pair), "rate": rp.choice(rng, (1, 2, -1, -2))}

    def _J(self, p):
        return sc.load_robot("ur5").jacobian(p["theta"])

    def _rates(self, p):
        rates = np.zeros(6)
        rates[p["pair"]] = (p["rate"], -p["rate"])
        return rates

    def prompt(self, p):
        i, j = (int(k) for k in p["pair"])
        q = sc.screw_axis(self._J(p).T).point
        return (
            f"The UR5 stands at $\\theta = {angles_tex(p['theta'])}$: $\\theta_5 = 0$, the wrist singularity. Joints "
            f"{i + 1} and {j + 1} then turn about parallel lines along $+y$, through $q_{{{i + 1}}} = {vec(q[i], 3)}$ "
            f"and $q_{{{j + 1}}} = {vec(q[j], 3)}$ m. They turn at $\\dot\\theta_{{{i + 1}}} = {num(p['rate'])}$ and "
            f"$\\dot\\theta_{{{j + 1}}} = {num(-p['rate'])}$ rad/s, the others stand still. "
            "Find the tool's twist $V_s$."
        )

    def answer(self, p):
        return geometry.twist_from_rates(self._J(p), self._rates(p))

    def hint(self, p):
        return (
            r"Add the two twists $\dot\theta_i(\hat y, -\hat y\times q_i)$: the $\omega$ parts cancel, and what is "
            r"left, $\dot\theta_i\,\hat y\times(q_j - q_i)$, is a translation perpendicular to both axes."
        )

    def solution(self, p):
        i, j = (int(k) for k in p["pair"])
        q = sc.screw_axis(self._J(p).T).point
        d = q[j] - q[i]
        return (
            f"$q_{{{j + 1}}} - q_{{{i + 1}}} = {vec(d, 3)}$, so $V_s = {num(p['rate'])}\\,(0,\\ \\hat y\\times"
            f"(q_{{{j + 1}}} - q_{{{i + 1}}})) = {vec(self.answer(p), 3)}$: a pure translation across the axes. "
            "Two parallel hinges turning at opposite rates make such a translation in every pose, so this is not "
            "what the singularity takes away. What $\\theta_5 = 0$ changes is that axis 6 becomes parallel to axes "
            "2, 3 and 4 as well: four parallel axes span only three independent twists (a turn about their "
            "direction and two translations across it), so the six joint screws span at most five dimensions "
            "and the arm has lost a direction of motion."
        )


class Singularities(Lesson):
    id = "singularities"
    number = 10
    title = "Singularities and manipulability"
    summary = "Where the joint screws become dependent the arm loses a direction of motion; ellipsoids show how near."
    needs = ("lines-brackets", "jacobian")
    exercises = (SelfMotion(), EllipseArea(), WristTranslation())
    camera = ((3.0, -4.5, 3.2), (1.2, 0.3, 0.6))
    text = r"""
The tool's twist is a combination of the current joint screws, $V = J(\theta)\dot\theta$ ({lesson:jacobian}).
Where those screws become dependent, the arm loses a direction of motion; near there, it can only just
move that way.

### When the joint screws become dependent

A six-joint arm can give its tool every twist as long as its six joint screws are independent. At a
**singular configuration** they are not:

$$\operatorname{rank} J(\theta) < 6 .$$

Then some twist cannot be made however fast the joints turn, and some combination of joint rates moves
nothing at all. `singularity_report(robot, theta)` finds the dependent joints and says why.

### Lines that depend on each other

For revolute joints the screws are lines ({lesson:lines-brackets}), and their dependence is geometry: two
axes on one line give one twist, not two; four parallel axes give only three independent twists (a turn
about their common direction and two translations across it), three parallel axes in one plane only two;
four axes through one point, or four in one plane, span only three; three through one point and in one
plane, two. And six lines that all meet (or are parallel to) one common line are dependent, because each
has zero mutual moment with it:

$$L_i\circ L = 0 \ \text{ for } i = 1, \dots, 6 \quad\Longrightarrow\quad \operatorname{rank}\,[L_1 \cdots L_6] \le 5
.$$

### The UR5's three singularities

In Modern Robotics' model with $\theta_1 = 0$, joints 2, 3 and 4 are always parallel (along $y$).

- *Wrist:* $\theta_5 = 0$ (or $\pi$) turns axis 6 parallel to them: four parallel axes, rank 5.
- *Elbow:* $\theta_3 = 0$ (or $\pi$) puts axes 2, 3 and 4 in one plane: the arm is stretched (or folded)
  and can hardly move the wrist along itself.
- *Shoulder:* the wrist point, where axes 5 and 6 meet, lies in the plane through axis 1 parallel to axes
  2–4. Then the line along $y$ through the wrist point meets or is parallel to all six axes. With
  $\theta_3 = -90°$ and $\theta_4 = 0$ this happens at

$$\theta_2 = -\arctan\frac{0.425 + 0.095}{0.392} = -53.0° .$$

### How near: manipulability

Near a singularity $J$ still has full rank, but barely. Its singular values $\sigma_1 \ge \dots \ge \sigma_6$
tell how near: $\sigma_6 \to 0$ at the singularity and the condition number $\sigma_1/\sigma_6$ grows without
bound. The joint rates with $|\dot\theta| \le 1$ move the tool origin with velocities that fill an
**ellipsoid**,

$$\dot p = J_v\,\dot\theta, \quad |\dot\theta| \le 1, \qquad w = \sigma_1\sigma_2\cdots ,$$

with semi-axes the singular values of $J_v$ along its left singular vectors; the angular velocities fill
another one (from $J_\omega$). Yoshikawa's measure $w$ is proportional to its volume, and a flat direction is
one the tool can hardly move in. ($J_s$ mixes rad/s and m/s, so its $\sigma$s depend on the unit of length;
their vanishing does not.) The two 3-D ellipsoids are only shadows of the 6-D picture: the lost direction
is a twist, which may mix rotation and translation, so at a singularity neither ellipsoid need be flat.
The rank of $J$ decides.

### Example: a planar arm

With 1 m links at $\theta = (0, \pi/2, 0)$: joints at $(0, 0)$, $(1, 0)$, $(1, 1)$, the tool at $(1, 2)$.
With $r_i = p - q_i = (1, 2), (0, 2), (0, 1)$ the tool velocity's ellipse has

$$\sigma_1\sigma_2 = \sqrt{2^2 + 1^2 + 0^2} = \sqrt 5 .$$

Stretched ($\theta_2 = \theta_3 = 0$), all $r_i$ are parallel and the ellipse collapses to a segment across
the arm.

### In the scene

Pick a pose, then nudge the joints with the $\Delta\theta$ sliders. The dependent joint screws light up in
red; the readout gives the report, the smallest singular value of $J_s$ and the ellipsoid's semi-axes. Start
from *UR5: wrist singularity* with the angular ellipsoid: in this pose axis 5 is vertical like axis 1, so the
angular velocities lose a direction too and the ellipsoid is flat. Move $\Delta\theta_4$: the ellipsoid opens,
yet the arm stays singular ($\theta_5$ is still 0). Move $\Delta\theta_5$ instead: the highlight goes out and
$\sigma_6$ grows. From the elbow pose, watch the linear ellipsoid thin as $\Delta\theta_3 \to 0$; at the
shoulder pose no ellipsoid is flat at all. The UR5 is drawn {scale}× enlarged.
""".replace("{scale}", f"{UR5_SCALE:g}")

    def build(self):
        self.pose = self.dropdown("pose", tuple(POSES))
        self.offsets = [self.slider(f"Δθ{i + 1} (°)", -90.0, 90.0, 1.0, 0.0) for i in range(6)]
        self.ellipsoid = self.dropdown("ellipsoid", ELLIPSOIDS)
        self.values = self.readout()
        self.models = {}
        for key, robot, scale in (
            ("UR5", sc.load_robot("ur5"), UR5_SCALE),
            ("planar 3R", sc.load_robot("planar_3r"), 1.0),
        ):
            slug = key.replace(" ", "_")
            drawn = robot.scaled(scale)  # the readouts use `robot`; only the picture is enlarged
            self.models[key] = {
                "root": self.scene.add_frame(self.name(slug), show_axes=False),
                "robot": robot,
                "drawn": drawn,
                "chain": ChainView(self.scene, self.name(slug, "chain"), drawn),
                "angular": self.scene.add_icosphere(
                    self.name(slug, "angular"), radius=1.0, color=palette.OMEGA, opacity=0.35, subdivisions=3
                ),
                "dependent": PolylineView(self.scene, self.name(slug, "dependent"), HIGHLIGHT, thickness=7.0),
            }

    def update(self):
        """Both arms are kept up to date (the hidden one too): every Δθ slider changes the scene."""
        key, base = POSES[self.pose.value]
        which = self.ellipsoid.value
        for i, s in enumerate(self.offsets):
            s.visible = i < self.models[key]["robot"].dof
        for k, m in self.models.items():
            robot = m["robot"]
            n = robot.dof
            m["root"].visible = k == key
            pose = np.asarray(base if k == key else POSES[f"{k}: general"][1], dtype=float)
            theta = np.radians(pose + [s.value for s in self.offsets[:n]])
            state = m["chain"].update(theta)  # the drawn arm: the picture
            report = singularity_report(robot, theta)
            m["chain"].ellipsoid_visible = which == ELLIPSOIDS[0]
            R, radii = geometry.ellipsoid_pose(state.tool.angular_axes)
            ang = m["angular"]
            ang.visible = which == ELLIPSOIDS[1]
            ang.position = tuple(state.T[:3, 3])
            ang.wxyz = tuple(quaternions.wxyz(R))
            ang.scale = tuple(float(x) for x in np.maximum(radii * ANGULAR_SCALE, 0.02))  # a flat one stays visible
            joints = state.frames[:-1, :3, 3]
            idx = report.dependent
            size = 0.6 * float(np.abs(m["drawn"].joint_frames[:, :3, 3]).max())
            if idx:
                centre = geometry.nearest_axis_point(state.axes.point[idx], state.axes.direction[idx], joints[idx])
                half = state.axes.direction[idx] * size
                m["dependent"].update(np.stack([centre - half, centre + half], axis=1))
            else:
                m["dependent"].update(np.zeros((1, 2, 3)), visible=False)
            if k != key:
                continue
            real = configuration(robot, theta)  # the numbers: the real arm
            lin = np.sort(np.linalg.norm(real.tool.linear_axes, axis=-2))[::-1]
            angular = np.sort(np.linalg.norm(real.tool.angular_axes, axis=-2))[::-1]
            sv = real.singular_values
            dims = 2 if k == "planar 3R" else 3  # the planar arm's tool moves in its plane only
            cond = "\\infty" if math.isinf(real.condition) else num(real.condition, 1)
            self.show(
                self.values,
                f"$\\theta = {vec(np.degrees(theta), 1)}$°  \n"
                f"**{report.message.replace('_', chr(92) + '_')}**  \n"
                f"rank $J_s = {report.rank}$ of {report.full_rank}; $\\sigma(J_s) = {vec(sv, 3)}$, "
                f"condition ${cond}$  \n"
                f"linear ellipsoid semi-axes ${vec(lin, 3)}$ m/s, angular ${vec(angular, 3)}$ rad/s  \n"
                f"Yoshikawa $w$ of $J_v$ ({dims} semi-axes): ${num(float(np.prod(lin[:dims])), 4)}$",
            )
