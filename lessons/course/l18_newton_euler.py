"""Lesson 18: Newton–Euler, step by step — the forward pass carries twists and accelerations out link by link,
the backward pass carries wrenches back; τ equals inverse_dynamics and the reciprocity sum of lesson 17."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import QUARTERS, UR5_SCALE, angles_tex
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, WRENCH, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ChainView, ScrewAxisView

G = 9.81
STEP_TIME = 0.9  # s per step while playing
PLANAR_GRAVITY = (0.0, -G, 0.0)  # the planar arm moves in the x–y plane with y up (as in lesson 17)
HAND_G = 10.0  # m/s², rounded for hand work in the exercises
MOTIONS = {  # name -> (θ, θ̇, θ̈) for the planar 3R and for the UR5 (degrees, rad/s, rad/s²)
    "held still against gravity": (
        ((30, 40, -60), (0, 0, 0), (0, 0, 0)),
        ((0, -60, 90, -30, 60, 0), (0,) * 6, (0,) * 6),
    ),
    "swinging (θ̇ ≠ 0)": (
        ((30, 40, -60), (1.0, -0.5, 0.8), (0, 0, 0)),
        ((0, -60, 90, -30, 60, 0), (0.5, -0.4, 0.6, 0.3, -0.5, 0.8), (0,) * 6),
    ),
    "speeding up (θ̈ ≠ 0)": (
        ((30, 40, -60), (1.0, -0.5, 0.8), (2.0, 1.0, -1.5)),
        ((0, -60, 90, -30, 60, 0), (0.5, -0.4, 0.6, 0.3, -0.5, 0.8), (1.0, 0.5, -0.8, 0.6, 0.4, -0.5)),
    ),
}


class Passes(NamedTuple):
    """The two passes at one state, in the fixed frame; row i for link/joint i + 1."""

    screws: np.ndarray  # S_i(θ), the joint screws now
    twists: np.ndarray  # s_i = s_{i-1} + S_i θ̇_i
    brackets: np.ndarray  # [s_{i-1}, S_i] θ̇_i: the part of ṡ_i that the moving joint screw makes
    accelerations: np.ndarray  # ṡ_i = ṡ_{i-1} + S_i θ̈_i + [s_{i-1}, S_i] θ̇_i (ṡ_0 = (0, -g))
    link_wrenches: np.ndarray  # N_i ṡ_i + {s_i, N_i s_i}
    transmitted: np.ndarray  # F_i = F_{i+1} + N_i ṡ_i + {s_i, N_i s_i} (F_{n+1} = 0)
    torques: np.ndarray  # τ_i = S_i ∘ F_i


def passes(chain, theta, dtheta, ddtheta, gravity) -> Passes:
    """Newton–Euler in the fixed frame (Selig), one link at a time: the forward pass out to the tip, then the
    backward pass in to the base. Computed with screwcore's Jacobian, bracket and co-adjoint bracket; the
    inertias N_i at this pose are link_wrenches'."""
    n = chain.dof
    theta, dtheta, ddtheta = (np.asarray(x, dtype=float) for x in (theta, dtheta, ddtheta))
    S = sc.jacobian_space(chain.screws, theta).T
    N = sc.link_wrenches(chain, theta, dtheta, ddtheta, gravity).inertias
    s, ds = np.zeros(6), np.concatenate([np.zeros(3), -np.asarray(gravity, dtype=float)])
    twists, brackets, accels = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
    for i in range(n):  # forward: twists and accelerations go out
        brackets[i] = (sc.ad(s) @ S[i]) * dtheta[i]
        ds = ds + S[i] * ddtheta[i] + brackets[i]
        s = s + S[i] * dtheta[i]
        twists[i], accels[i] = s, ds
    W = np.einsum("nij,nj->ni", N, accels) + sc.coadjoint_bracket(twists, np.einsum("nij,nj->ni", N, twists))
    F, torques, carried = np.zeros((n, 6)), np.zeros(n), np.zeros(6)
    for i in reversed(range(n)):  # backward: wrenches come back
        carried = carried + W[i]
        F[i] = carried
        torques[i] = sc.reciprocal_product(S[i], F[i])
    return Passes(S, twists, brackets, accels, W, F, torques)


def _planar_params(rng, moving: bool) -> dict:
    while True:
        p = {
            "m": rp.choice(rng, (1.0, 2.0)),
            "theta": np.array([rp.choice(rng, QUARTERS) for _ in range(3)]),
            "dtheta": rp.integers(rng, -2, 2, nonzero=True) if moving else np.zeros(3),
            "ddtheta": rp.integers(rng, -1, 1) if moving else np.zeros(3),
        }
        if not moving or abs(p["dtheta"][0] * p["dtheta"][1]) > 0:
            return p


def _arm_text(p, gravity: bool) -> str:
    g = "Gravity is $10$ m/s² along $-y$." if gravity else "There is no gravity."
    return (
        f"A planar 3R arm of three uniform rods, each 1 m long with mass ${num(p['m'])}$ kg (joints about $z$ at "
        f"home along $x$: $S_i = (0, 0, 1, 0, -(i - 1), 0)$), stands at $\\theta = {angles_tex(p['theta'])}$ with "
        f"$\\dot\\theta = {vec(p['dtheta'])}$ rad/s and $\\ddot\\theta = {vec(p['ddtheta'])}$ rad/s². {g}"
    )


class ForwardTerm(Exercise):
    key = "forward-term"
    title = "A forward-pass term: the acceleration of link 2"
    labels = TWIST

    def params(self, rng):
        return _planar_params(rng, moving=True)

    def answer(self, p):
        chain = sc.planar_3r_chain(1.0, p["m"])
        return passes(chain, p["theta"], p["dtheta"], p["ddtheta"], (0.0, 0.0, 0.0)).accelerations[1]

    def prompt(self, p):
        return _arm_text(p, gravity=False) + (
            r" The forward pass has reached link 2. Find its acceleration "
            r"$\dot s_2 = \dot s_1 + S_2\ddot\theta_2 + [s_1, S_2]\,\dot\theta_2$ in the fixed frame."
        )

    def hint(self, p):
        return (
            r"$s_1 = S_1\dot\theta_1$ and $\dot s_1 = S_1\ddot\theta_1$. $S_2(\theta) = (0, 0, 1, q_y, -q_x, 0)$ with "
            r"$q$ "
            r"joint 2's position now. For two screws along $z$, $[s_1, S_2] = (0,\ \omega_1\times v_2)$, "
            r"$\omega_1 = \dot\theta_1\hat z$."
        )

    def solution(self, p):
        chain = sc.planar_3r_chain(1.0, p["m"])
        P = passes(chain, p["theta"], p["dtheta"], p["ddtheta"], (0.0, 0.0, 0.0))
        return (
            f"$S_1 = {vec(P.screws[0])}$, $S_2(\\theta) = {vec(P.screws[1])}$, $s_1 = {vec(P.twists[0])}$, "
            f"$\\dot s_1 = {vec(P.accelerations[0])}$; $[s_1, S_2]\\,\\dot\\theta_2 = {vec(P.brackets[1])}$ and "
            f"$S_2\\ddot\\theta_2 = {vec(P.screws[1] * p['ddtheta'][1])}$, so $\\dot s_2 = {vec(self.answer(p))}$."
        )


class BackwardTerm(Exercise):
    key = "backward-term"
    title = "A backward-pass term: the wrench through joint 2"
    labels = WRENCH

    def params(self, rng):
        while True:
            p = _planar_params(rng, moving=False)
            if abs(self.answer(p)[2]) > 1e-9:  # links 2 and 3 not both straight above joint 2's vertical
                return p

    def answer(self, p):
        chain = sc.planar_3r_chain(1.0, p["m"])
        return passes(chain, p["theta"], p["dtheta"], p["ddtheta"], (0.0, -HAND_G, 0.0)).transmitted[1]

    def prompt(self, p):
        return _arm_text(p, gravity=True) + (
            " The arm is at rest: the forward pass gives every link $s_i = 0$ and $\\dot s_i = (0, -g) = "
            "(0, 0, 0, 0, 10, 0)$. Find the wrench $F_2 = F_3 + N_2\\dot s_2 + \\{s_2, N_2 s_2\\}$ that joint 2 passes "
            "on (moments about the origin)."
        )

    def hint(self, p):
        return (
            r"At rest the brackets vanish and $N_i\dot s_i = N_i(0, a) = (m\,r_{c,i}\times a,\ m\,a)$ with $a = (0, "
            r"10, 0)$ "
            r"and $r_{c,i}$ the centre of rod $i$: the force that holds the rod up, through its centre. "
            r"Add those of rods 2 and 3."
        )

    def solution(self, p):
        chain = sc.planar_3r_chain(1.0, p["m"])
        P = passes(chain, p["theta"], p["dtheta"], p["ddtheta"], (0.0, -HAND_G, 0.0))
        centres = chain.com_frames_at(p["theta"])[:3, :3, 3]
        return (
            f"The rods' centres are at $r_{{c,2}} = {vec(centres[1])}$ and $r_{{c,3}} = {vec(centres[2])}$, so "
            f"$F_3 = N_3\\dot s_3 = {vec(P.link_wrenches[2])}$ and $N_2\\dot s_2 = {vec(P.link_wrenches[1])}$: "
            f"$F_2 = {vec(self.answer(p))}$. (Then $\\tau_2 = S_2\\circ F_2 = {num(P.torques[1])}$ N·m.)"
        )


def _robot(key: str):
    """(chain for the numbers, the same chain as drawn, drawing scale, gravity) of a choice."""
    if key == "planar 3R":
        chain = sc.planar_3r_chain()
        return chain, chain, 1.0, PLANAR_GRAVITY
    chain = sc.ur5_chain()
    return chain, chain.scaled(UR5_SCALE), UR5_SCALE, (0.0, 0.0, -G)


def _drawn(axis: sc.ScrewAxis, scale: float) -> sc.ScrewAxis:
    """A screw axis in the enlarged picture (points and pitch scale with the lengths)."""
    return sc.ScrewAxis(axis.point * scale, axis.direction, axis.pitch * scale, axis.magnitude)


class NewtonEuler(Lesson):
    id = "newton-euler"
    number = 18
    title = "Newton–Euler, step by step"
    summary = "The forward pass carries twists and accelerations out, the backward pass carries wrenches back: τ."
    needs = ("lines-brackets", "rigid-body-dynamics", "chain-dynamics")
    exercises = (ForwardTerm(), BackwardTerm())
    play_once = True
    duration = 13 * STEP_TIME  # the UR5's 2·6 + 1 steps; the planar arm's 7 take the same time
    camera = ((2.5, -6.5, 4.0), (0.8, 0.0, 1.6))
    text = r"""
{Lesson:chain-dynamics} wrote each joint torque as a sum over the links beyond it. Computed as written, that sum
costs a lot; computed link by link, it becomes two short passes along the chain, the recursive Newton–Euler
algorithm. Here both passes run in the fixed frame, as Selig writes them.

### The forward pass: twists and accelerations go out

Start at the base, at rest but accelerating upwards at $g$ (so that gravity acts on every link), and walk out
to the tip, adding one joint at a time:

$$s_i = s_{i-1} + S_i\,\dot\theta_i, \qquad
\dot s_i = \dot s_{i-1} + S_i\,\ddot\theta_i + [s_{i-1}, S_i]\,\dot\theta_i, \qquad s_0 = 0,\ \dot s_0 = (0, -g).$$

Link $i$ moves as link $i - 1$ does, plus joint $i$'s own turn about its current screw $S_i(\theta)$. The
bracket is the rate at which the motion of link $i - 1$ carries joint $i$'s screw along ({lesson:lines-brackets}).

### Each link's own wrench

With every link's twist and acceleration known, the wrench that moves link $i$ follows from
{lesson:rigid-body-dynamics}, with its fixed-frame inertia $N_i$ at this pose:

$$N_i\dot s_i + \{s_i, N_i s_i\} .$$

### The backward pass: wrenches come back

Now walk in from the tip. Joint $n$ must supply link $n$'s wrench (plus whatever the tool pushes on); joint
$i$ must supply link $i$'s and pass on what joint $i + 1$ needs:

$$F_i = F_{i+1} + N_i\dot s_i + \{s_i, N_i s_i\}, \qquad F_{n+1} = F_{\text{tip}} .$$

### Torques by reciprocity

The reactions in joint $i$ are reciprocal to its screw, so only the motor's part of $F_i$ does work on the
joint's motion ({lesson:power-reciprocity}):

$$\tau_i = S_i(\theta)\circ F_i .$$

Unrolled, $F_i$ is the sum $\sum_{k\ge i}\big(N_k\dot s_k + \{s_k, N_k s_k\}\big)$ of {lesson:chain-dynamics}: the
passes only compute it in $O(n)$ steps instead of $O(n^2)$. Modern Robotics (§8.3) runs the same two passes in
each link's own frame, where the inertia is constant, with $V_i = \mathrm{Ad}_{T_i^{-1}}s_i$ and each wrench carried
from link to link by an adjoint transpose; screwcore's `inverse_dynamics` does that. Both give one $\tau$.

### In the scene

Pick the arm and a motion, then press *step* (or tick *play*): the forward pass lights up each link's twist $s_i$
as a screw at its joint, out to the tip; then the backward pass draws each wrench $F_i$ as a screw, back to the
base. The readout gives the step's numbers and, at the end, $\tau$ from the passes beside `inverse_dynamics`
and the sum of {lesson:chain-dynamics}, computed by `link_wrenches`. At rest the twists vanish and the wrenches are
the weights
that the joints hold; make the arm swing and the brackets appear. The UR5 is drawn {scale}× enlarged.
""".replace("{scale}", f"{UR5_SCALE:g}")

    def build(self):
        self.robot_choice = self.dropdown("robot", ("planar 3R", "UR5"))
        self.motion = self.dropdown("motion", tuple(MOTIONS), "swinging (θ̇ ≠ 0)")
        self.gravity_on = self.checkbox("gravity", True)
        self.step_button = self.button("step", self.step, hint="the next step of the passes")
        self.values = self.readout()
        self.models = {}
        for key in ("planar 3R", "UR5"):
            chain, drawn, scale, gravity = _robot(key)
            slug = key.replace(" ", "_")
            s = math.sqrt(0.5)
            wxyz = (s, s, 0.0, 0.0) if key == "planar 3R" else (1.0, 0.0, 0.0, 0.0)  # the planar arm: y up
            root = self.scene.add_frame(self.name(slug), show_axes=False, position=(0.0, 0.0, 1.6), wxyz=wxyz)
            view = ChainView(self.scene, self.name(slug, "chain"), drawn)
            view.ellipsoid_visible = False
            view.screws_visible = False
            n = chain.dof
            length = 1.2 if key == "planar 3R" else 0.9
            self.models[key] = {
                "root": root,
                "chain": chain,
                "view": view,
                "scale": scale,
                "gravity": np.array(gravity),
                "twists": [
                    ScrewAxisView(
                        self.scene, self.name(slug, f"s{i + 1}"), length=length, arrow_length=0.3, labels=False
                    )
                    for i in range(n)
                ],
                "wrenches": [
                    ScrewAxisView(
                        self.scene,
                        self.name(slug, f"F{i + 1}"),
                        length=length * 1.5,
                        arrow_length=0.35,
                        thickness=0.025,
                        units=("N", "N·m", "m"),
                        magnitude_names=("|f|", "|m|"),
                        labels=False,
                    )
                    for i in range(n)
                ],
            }

    def state(self):
        key = self.robot_choice.value
        th, dth, ddth = MOTIONS[self.motion.value][0 if key == "planar 3R" else 1]
        return np.radians(th), np.array(dth, dtype=float), np.array(ddth, dtype=float)

    def steps(self) -> int:
        return 2 * self.models[self.robot_choice.value]["chain"].dof

    def current_step(self) -> int:
        return min(int(self.t * (self.steps() + 1)), self.steps())

    def step(self) -> None:
        k = self.current_step() + 1
        self.time_slider.value = min(1.0, (k + 0.5) / (self.steps() + 1)) if k <= self.steps() else 0.0

    def update(self):
        key = self.robot_choice.value
        for k, m in self.models.items():
            m["root"].visible = k == key
        m = self.models[key]
        chain, n, scale = m["chain"], m["chain"].dof, m["scale"]
        theta, dtheta, ddtheta = self.state()
        gravity = m["gravity"] if self.gravity_on.value else np.zeros(3)
        P = passes(chain, theta, dtheta, ddtheta, gravity)
        state = m["view"].update(theta)
        k = self.current_step()
        joints = state.frames[:n, :3, 3]
        for i in range(n):
            shown = k >= i + 1
            moving = bool(np.linalg.norm(P.twists[i]) > 1e-9)
            m["twists"][i].visible = shown and moving
            if shown and moving:
                m["twists"][i].update(_drawn(sc.screw_axis(P.twists[i]), scale), anchor=joints[i])
            back = k >= 2 * n - i
            F = P.transmitted[i]
            m["wrenches"][i].visible = back and bool(np.linalg.norm(F) > 1e-9)
            if back and np.linalg.norm(F) > 1e-9:
                m["wrenches"][i].update(_drawn(sc.screw_axis(sc.wrench_to_twist(F)), scale), anchor=joints[i])
        given = f"$\\dot\\theta = {vec(dtheta, 2)}$ rad/s, $\\ddot\\theta = {vec(ddtheta, 2)}$ rad/s²  \n"
        self.show(self.values, given + self.describe(P, k, theta, dtheta, ddtheta, gravity))

    def describe(self, P: Passes, k: int, theta, dtheta, ddtheta, gravity) -> str:
        chain, n = self.models[self.robot_choice.value]["chain"], P.screws.shape[0]
        if k == 0:
            return (
                f"step 0 of {2 * n}: the base, $s_0 = 0$, $\\dot s_0 = (0, -g) = "
                f"{vec(np.concatenate([np.zeros(3), -gravity]), 3)}$  \npress *step* to start the forward pass"
            )
        if k <= n:
            i = k - 1
            return (
                f"step {k} of {2 * n}, forward pass, link {k}: $S_{k}(\\theta) = {vec(P.screws[i], 3)}$  \n"
                f"$s_{k} = s_{k - 1} + S_{k}\\dot\\theta_{k} = {vec(P.twists[i], 3)}$  \n"
                f"$[s_{k - 1}, S_{k}]\\,\\dot\\theta_{k} = {vec(P.brackets[i], 3)}$, "
                f"$\\dot s_{k} = {vec(P.accelerations[i], 3)}$"
            )
        j = 2 * n - k  # 0-based joint of this backward step
        text = (
            f"step {k} of {2 * n}, backward pass, joint {j + 1}: "
            f"$N_{j + 1}\\dot s_{j + 1} + \\{{s_{j + 1}, N_{j + 1}s_{j + 1}\\}} = {vec(P.link_wrenches[j], 3)}$  \n"
            f"$F_{j + 1} = {vec(P.transmitted[j], 3)}$, $\\tau_{j + 1} = S_{j + 1}\\circ F_{j + 1} = "
            f"{num(P.torques[j], 4)}$ N·m"
        )
        if j == 0:
            id_tau = sc.inverse_dynamics(chain, theta, dtheta, ddtheta, gravity)
            sum_tau = sc.link_wrenches(chain, theta, dtheta, ddtheta, gravity).torques
            text += (
                f"  \n$\\tau$ from the passes: ${vec(P.torques, 4)}$  \n"
                f"`inverse_dynamics`: ${vec(id_tau, 4)}$  \n"
                f"the reciprocity sum (`link_wrenches`): ${vec(sum_tau, 4)}$; largest difference "
                f"${num(max(np.abs(P.torques - id_tau).max(), np.abs(P.torques - sum_tau).max()), 12)}$"
            )
        return text
