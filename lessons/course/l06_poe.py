"""Lesson 6: the product of exponentials T(θ) = e^[S₁]θ₁ ⋯ e^[Sₙ]θₙ M — a planar 3R, the UR5, and DH beside it."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore.robots.dh import DHTable, dh_fk, dh_frames, dh_to_poe
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import (
    QUARTERS,
    UR5_SCALE,
    angle_tex,
    angles_tex,
    planar_3r,
    planar_3r_dh,
    sci_tex,
    ur5_dh,
)
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, XYZ, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ChainView, FrameView, ScrewAxesView

SCREWS = ("at home: S_i", "now: S_i(θ), carried by the joints before", "hidden")


class PlanarTool(Exercise):
    key = "planar-tool"
    title = "Forward kinematics of a planar 3R"
    labels = XYZ

    def params(self, rng):
        while True:
            p = {"L": rp.integers(rng, 1, 2), "theta": np.array([rp.choice(rng, QUARTERS) for _ in range(3)])}
            if np.any(np.round(self.answer(p), 9)):  # folded back onto the base: no question
                return p

    def prompt(self, p):
        S, M = planar_3r(p["L"])
        return (
            f"A planar 3R arm has links of lengths $\\ell = {vec(p['L'])}$ m, stretched along $x$ at home, so "
            f"$S_1 = {vec(S[0])}$, $S_2 = {vec(S[1])}$, $S_3 = {vec(S[2])}$ and $M$ is the translation by "
            f"${vec(M[:3, 3])}$. Find the tool position at $\\theta = {angles_tex(p['theta'])}$."
        )

    def answer(self, p):
        S, M = planar_3r(p["L"])
        return sc.fk_space(M, S, p["theta"])[:3, 3]

    def hint(self, p):
        return (
            r"$T = e^{[S_1]\theta_1}e^{[S_2]\theta_2}e^{[S_3]\theta_3}M$. In the plane this is "
            r"$x = \ell_1\cos\theta_1 + \ell_2\cos(\theta_1 + \theta_2) + \ell_3\cos(\theta_1 + \theta_2 + \theta_3)$ "
            r"and the same with $\sin$ for $y$."
        )

    def solution(self, p):
        c = np.cumsum(p["theta"])
        links = [p["L"][i] * np.array([np.cos(c[i]), np.sin(c[i]), 0.0]) for i in range(3)]
        return (
            f"The links point at the angles $\\theta_1, \\theta_1 + \\theta_2, \\theta_1 + \\theta_2 + \\theta_3 = "
            f"{angles_tex(c)}$, so they are the vectors $\\ell_i(\\cos, \\sin, 0) = {vec(links[0])}, {vec(links[1])}, "
            f"{vec(links[2])}$; their sum puts the tool at ${vec(self.answer(p))}$."
        )


class ScrewFromDH(Exercise):
    key = "dh-screw"
    title = "From a DH table to a POE screw"
    labels = TWIST
    unit = True

    def params(self, rng):
        return {
            "L": rp.integers(rng, 1, 2),
            "offset": np.array([rp.choice(rng, QUARTERS[1:]), rp.choice(rng, QUARTERS[:3]), 0.0]),
            "joint": int(rng.integers(2, 4)),
        }

    def table(self, p) -> DHTable:
        t = planar_3r_dh(p["L"])
        t.theta_offset = p["offset"]
        return t

    def prompt(self, p):
        rows = ", ".join(
            f"$(a_{i + 1}, \\alpha_{i + 1}, d_{i + 1}, \\theta^0_{i + 1}) = "
            f"({num(p['L'][i])}, 0, 0, {angle_tex(p['offset'][i])})$"
            for i in range(3)
        )
        return (
            f"A planar arm is given by the standard DH table {rows}, with $\\theta_i = q_i + \\theta^0_i$ and "
            r"$A_i = \mathrm{Rot}_z(\theta_i)\,\mathrm{Trans}_z(d_i)\,\mathrm{Trans}_x(a_i)\,"
            r"\mathrm{Rot}_x(\alpha_i)$. "
            f"Its home pose is $q = 0$. Find the POE screw $S_{p['joint']}$ (in the base frame)."
        )

    def answer(self, p):
        return dh_to_poe(self.table(p))[0][p["joint"] - 1]

    def hint(self, p):
        j = p["joint"]
        return (
            f"Joint {j} turns about the $z$ axis of DH frame {j - 1}, whose origin is at "
            f"$A_1(0)\\cdots A_{{{j - 1}}}(0)$: the sum of the first {j - 1} link vectors "
            r"$a_i(\cos\phi_i, \sin\phi_i, 0)$ with $\phi_i = \theta^0_1 + \cdots + \theta^0_i$. "
            r"Then $S = (\hat z, -\hat z \times o)$."
        )

    def solution(self, p):
        j = p["joint"]
        o = dh_frames(self.table(p), np.zeros(3))[j - 1, :3, 3]
        return (
            f"DH frame {j - 1} at $q = 0$ has its origin at $o = {vec(o)}$ and $z$ along $(0, 0, 1)$, so "
            f"$S_{j} = (\\hat z, -\\hat z\\times o) = {vec(self.answer(p))}$."
        )


class UR5OneJoint(Exercise):
    key = "ur5-joint"
    title = "The UR5 with one joint turned"
    labels = XYZ

    def params(self, rng):
        # not joint 6: its axis passes through the tool origin, which would not move
        return {"joint": int(rng.integers(1, 6)), "angle": rp.choice(rng, (math.pi / 2, -math.pi / 2, math.pi))}

    def trivial(self, p):
        if np.allclose(self.answer(p), sc.load_robot("ur5").home[:3, 3]):
            return "the tool origin does not move"
        return super().trivial(p)

    def prompt(self, p):
        r = sc.load_robot("ur5")
        j = p["joint"]
        return (
            f"The UR5 of the scene (Modern Robotics, Example 4.5) has home tool position ${vec(r.home[:3, 3])}$ "
            f"and joint {j} ({r.joint_names[j - 1]}) screw $S_{j} = {vec(r.screws[j - 1])}$. Only joint {j} "
            f"moves, by $\\theta_{j} = {angle_tex(p['angle'])}$. Where is the tool origin now?"
        )

    def answer(self, p):
        r = sc.load_robot("ur5")
        theta = np.zeros(6)
        theta[p["joint"] - 1] = p["angle"]
        return r.fk(theta)[:3, 3]

    def hint(self, p):
        return (
            r"With the other joints at 0, $T = e^{[S_j]\theta_j}M$: the tool origin turns about joint $j$'s axis "
            r"(direction $\omega$, through $q = \omega\times v$ for a unit $\omega$ and $v$ the last three "
            r"components), $p' = q + R\,(p - q)$."
        )

    def solution(self, p):
        r = sc.load_robot("ur5")
        S = r.screws[p["joint"] - 1]
        ax = sc.screw_axis(S)
        R = sc.exp_so3(S[:3] * p["angle"])
        return (
            f"The axis passes through $q = {vec(ax.point)}$ along ${vec(ax.direction)}$; "
            f"$R = {mat(R)}$ and $p' = q + R(p - q) = {vec(self.answer(p))}$."
        )


class ProductOfExponentials(Lesson):
    id = "poe"
    number = 6
    title = "Product of exponentials"
    summary = "T(θ) = e^[S₁]θ₁ ⋯ e^[Sₙ]θₙ M: a home pose and one screw per joint; a planar 3R, the UR5, and DH."
    needs = ("twists", "exponential")
    exercises = (PlanarTool(), ScrewFromDH(), UR5OneJoint())
    camera = ((2.5, -4.0, 3.2), (1.3, 0.4, 0.3))
    text = r"""
A serial arm is a chain of joints. Its forward kinematics, the tool's pose for given joint angles, needs no
frame on every link: a home pose and one screw per joint are enough.

### Two things measured at home

With every joint at zero (the **home** configuration) measure the tool's pose $M$, and for each joint $i$
its screw in the space frame:

$$S_i = (\hat\omega_i,\ -\hat\omega_i\times q_i) \ \text{(revolute)}, \qquad
S_i = (0,\ \hat v_i) \ \text{(prismatic)},$$

for a joint turning about the axis through $q_i$ along $\hat\omega_i$, or sliding along $\hat v_i$.

### The product of exponentials

For the joint angles $\theta = (\theta_1, \dots, \theta_n)$ of the $n$ joints,

$$T(\theta) = e^{[S_1]\theta_1}\, e^{[S_2]\theta_2} \cdots e^{[S_n]\theta_n}\, M .$$

Read it from the right, moving the joints one at a time, the **last first**. Turning joint $n$ moves the
tool to $e^{[S_n]\theta_n}M$, about the axis where $S_n$ says, since nothing else has moved. Turning joint
$n - 1$ then carries joint $n$ and the tool rigidly about its own axis, which is still where it was at home:
multiply by $e^{[S_{n-1}]\theta_{n-1}}$ on the left. And so on down to joint 1.

### A planar 3R

With links of length $\ell_i = 1$ m along $x$: $S_1 = (0, 0, 1, 0, 0, 0)$, $S_2 = (0, 0, 1, 0, -1, 0)$,
$S_3 = (0, 0, 1, 0, -2, 0)$, and $M$ is the translation by $(3, 0, 0)$. At $\theta = (\pi/2, -\pi/2, 0)$ link 1
points along $y$ and the others along $x$ again:

$$T(\pi/2, -\pi/2, 0) = \begin{bmatrix} I & (2, 1, 0)^{\mathsf T} \\ 0 & 1 \end{bmatrix}.$$

### The UR5

Modern Robotics' Example 4.5: six revolute joints with $\hat\omega$ along $z, y, y, y, -z, y$. At home the
arm is stretched out along $x$, with the tool at

$$p_M = (0.817,\ 0.191,\ -0.006) \text{ m}.$$

The shoulder lift, elbow and first wrist joints are parallel, 0.425 m and 0.392 m apart.

### Beside Denavit–Hartenberg

DH puts a frame on every link by fixed rules ($z_{i-1}$ along joint $i$, $x_i$ along the common normal of two
neighbouring axes) and describes each link by four numbers; in the standard convention

$$T(\theta) = A_1(\theta_1)\cdots A_n(\theta_n), \qquad
A_i = \mathrm{Rot}_z(\theta_i)\,\mathrm{Trans}_z(d_i)\,\mathrm{Trans}_x(a_i)\,\mathrm{Rot}_x(\alpha_i).$$

For the planar 3R, $a_i = \ell_i$ and $\alpha_i = d_i = 0$, and $A_1A_2A_3$ is the matrix of the POE above.
For the UR5, Universal Robots' table rounded to the millimetre as in Modern Robotics ($d_1 = 0.089$,
$a_2 = -0.425$, $a_3 = -0.392$, $d_4 = 0.109$, $d_5 = 0.095$, $d_6 = 0.082$,
$\alpha = (\pi/2, 0, 0, \pi/2, -\pi/2, 0)$) gives the POE model when its base frame is turned by $\pi$ about
$z$. From DH to POE is direct: $M$ is the DH product at zero, and $S_i$ is the $z$ axis of DH frame $i - 1$
there. DH uses 4 numbers per joint but needs the link frames and their rules; POE uses 6 per joint but only
the space and tool frames, any home you like, and treats prismatic joints the same way. For nearly
parallel axes the DH common normal can lie far away, so that a tiny tilt changes the table a lot, while
the screws change only a little.

### In the scene

Pick the robot and turn its joints. The tool frame is the POE product (the readout shows it beside the DH
product, equal to rounding). *Joint screws at home* shows the fixed $S_i$, the data of the formula, which
stay put as the arm moves; *now* shows where each axis has been carried by the joints before it. *DH
frames* draws $A_1\cdots A_i$; the frame $M$ marks the home tool pose. The UR5 is drawn {scale}× enlarged.
""".replace("{scale}", f"{UR5_SCALE:g}")

    def build(self):
        self.robot_choice = self.dropdown("robot", ("planar 3R", "UR5"))
        defaults = (30.0, 45.0, -60.0, 0.0, 0.0, 0.0)
        self.joints = [self.slider(f"θ{i + 1} (°)", -180.0, 180.0, 1.0, defaults[i]) for i in range(6)]
        self.screw_mode = self.dropdown("joint screws", SCREWS)
        self.dh_shown = self.checkbox("DH frames", True)
        self.home_shown = self.checkbox("home pose M", True)
        self.values = self.readout()
        self.models = {}
        for key, robot, table, scale in (
            ("planar 3R", sc.load_robot("planar_3r"), planar_3r_dh(np.ones(3)), 1.0),
            ("UR5", sc.load_robot("ur5"), ur5_dh(), UR5_SCALE),
        ):
            slug = key.replace(" ", "_")
            drawn = robot.scaled(scale)  # the readouts use `robot`; only the picture is enlarged
            n = robot.dof
            extent = float(np.abs(drawn.home[:3, 3]).max())
            self.models[key] = {
                "root": self.scene.add_frame(self.name(slug), show_axes=False),
                "robot": robot,
                "drawn": drawn,
                "scale": scale,
                "table": table,
                "chain": ChainView(self.scene, self.name(slug, "chain"), drawn),
                "home_screws": ScrewAxesView(
                    self.scene,
                    self.name(slug, "home_screws"),
                    n,
                    names=[f"S{i + 1}" for i in range(n)],
                    length=0.6 * extent,
                    arrow_length=0.2 * extent,
                    thickness=0.008 * extent,
                ),
                "home": FrameView(self.scene, self.name(slug, "home"), "M (home)", axes_length=0.2 * extent),
                "dh": [
                    FrameView(self.scene, self.name(slug, f"dh{i}"), f"DH {i}", axes_length=0.12 * extent)
                    for i in range(n + 1)
                ],
            }
        for m in self.models.values():
            d = m["drawn"]
            m["home"].update(d.home)
            m["chain"].ellipsoid_visible = False  # manipulability belongs to the singularities lesson
            m["home_screws"].update(sc.screw_axis(d.screws), anchors=d.joint_frames[: d.dof, :3, 3])

    def update(self):
        """Both arms are kept up to date (the hidden one too), so switching robots shows the current θ."""
        key = self.robot_choice.value
        mode = self.screw_mode.value
        for i, s in enumerate(self.joints):
            s.visible = i < self.models[key]["robot"].dof
        for k, m in self.models.items():
            m["root"].visible = k == key
            n = m["robot"].dof
            theta = np.radians([s.value for s in self.joints[:n]])
            m["chain"].update(theta)
            m["chain"].screws_visible = mode.startswith("now")
            m["home_screws"].visible = mode.startswith("at home")
            m["home"].visible = bool(self.home_shown.value)
            frames = dh_frames(m["table"], theta)
            frames[..., :3, 3] *= m["scale"]  # placed in the enlarged picture
            for view, F in zip(m["dh"], frames):
                view.update(F)
                view.visible = bool(self.dh_shown.value)
            if k == key:
                T = m["robot"].fk(theta)
                T_dh = dh_fk(m["table"], theta)
                self.show(
                    self.values,
                    f"POE: $T(\\theta) = {mat(T, 2)}$  \n"
                    f"DH: $\\max|A_1\\cdots A_{n} - T| = {sci_tex(np.abs(T_dh - T).max())}$",
                )
