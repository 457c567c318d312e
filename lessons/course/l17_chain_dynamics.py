"""Lesson 17: serial-chain dynamics — reciprocity removes the joint reactions; a 3R arm falling under gravity."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import translation
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, ChainView, PointsView, PolylineView, WrenchView, palette

G = 9.81
GRAVITY = (0.0, -G, 0.0)  # the arm moves in the x–y plane with y up
CHAIN = sc.planar_3r_chain()  # L = 1 m, m = 1 kg per rod
ROBOT = sc.load_robot("planar_3r")  # the same kinematics, for drawing
T_END = 6.0  # s of simulated motion (played in real time)
PIVOT = 3.4  # m: height of joint 1 above the floor grid
STEPS = {"0.01 s": 0.01, "0.02 s": 0.02, "0.05 s": 0.05}
TRAIL = 80  # samples of the tip's recent path
ANGLES = (0.0, 90.0, -90.0, 180.0, 60.0, -60.0, 120.0)
SIZES = ((1.0, 1.0), (1.0, 2.0), (0.5, 2.0), (2.0, 1.0), (0.5, 4.0))  # (L, m) pairs with easy numbers


def _arm(p) -> sc.Chain:
    return sc.planar_3r_chain(p["L"], p["m"])


def _arm_params(rng) -> dict:
    L, m = SIZES[rng.integers(len(SIZES))]
    return {"L": L, "m": m, "theta": np.array([rp.choice(rng, ANGLES) for _ in range(3)])}


def _given(p) -> str:
    return (
        f"A planar 3R arm of three uniform rods, each of length $L = {num(p['L'])}$ m and mass "
        f"$m = {num(p['m'])}$ kg, joints about $z$, stands at $\\theta = ({', '.join(num(a) for a in p['theta'])})°$ "
        f"(all three zero: stretched along $+x$). Gravity is $9.81$ m/s² along $-y$."
    )


def _rad(p) -> np.ndarray:
    return np.radians(p["theta"])


class GravityTorque(Exercise):
    key = "gravity-torque"
    title = "Holding the arm still"
    labels = (r"\tau_1", r"\tau_2", r"\tau_3")

    def params(self, rng):
        return _arm_params(rng)

    def prompt(self, p):
        return _given(p) + r" Which joint torques $g(\theta)$ hold it at rest?"

    def answer(self, p):
        return sc.gravity_forces(_arm(p), _rad(p), GRAVITY)

    def hint(self, p):
        return (
            r"Joint $j$ carries the weight of every rod beyond it: $\tau_j = \sum_{k\ge j} m g\,(x_{c_k} - x_j)$, "
            r"with $x_j$ the joint's and $x_{c_k}$ rod $k$'s centre's horizontal position (the rod's middle). "
            r"In screw form: $\tau_j = -S_j^{\mathsf T}$ times the sum of the weights' wrenches beyond joint $j$."
        )

    def solution(self, p):
        xc = _arm(p).frames(_rad(p))[:3, 0, 3]  # the rods' centres
        xj = ROBOT.frames(_rad(p))[:3, 0, 3] * p["L"]  # the joints (ROBOT has L = 1; the arm scales with L)
        return (
            f"Rod centres at $x = {vec(xc)}$ m, joints at $x = {vec(xj)}$ m; "
            f"$\\tau_j = {num(p['m'] * G, 4)}\\sum_{{k\\ge j}} (x_{{c_k}} - x_j) = {vec(self.answer(p))}$ N·m."
        )


class MassMatrixEntry(Exercise):
    key = "mass-matrix-entry"
    title = "One entry of the mass matrix"

    def params(self, rng):
        p = _arm_params(rng)
        p["i"], p["j"] = int(rng.integers(3)), int(rng.integers(3))
        return p

    def prompt(self, p):
        return _given(p) + f" Find the entry $M_{{{p['i'] + 1}{p['j'] + 1}}}(\\theta)$ of its mass matrix (kg·m²)."

    def answer(self, p):
        return sc.mass_matrix(_arm(p), _rad(p))[p["i"], p["j"]]

    def hint(self, p):
        return (
            r"The kinetic energy of rod $k$ is $\tfrac12 m |v_{c_k}|^2 + \tfrac12 \tfrac{mL^2}{12}\dot\phi_k^2$ with "
            r"$v_{c_k} = \sum_{i\le k} \dot\theta_i\, \hat z\times r_{ik}$, $r_{ik}$ the vector from joint $i$ to "
            r"the centre of rod $k$, and $\dot\phi_k = \sum_{i\le k}\dot\theta_i$. So "
            r"$M_{ij} = \sum_{k\ge\max(i,j)} \big(m\, r_{ik}\cdot r_{jk} + \tfrac{mL^2}{12}\big)$."
        )

    def solution(self, p):
        M = sc.mass_matrix(_arm(p), _rad(p))
        return f"$M(\\theta) = {mat(M)}$, so $M_{{{p['i'] + 1}{p['j'] + 1}}} = {num(self.answer(p))}$ kg·m²."


class KineticEnergy(Exercise):
    key = "kinetic-energy"
    title = "Kinetic energy"

    def params(self, rng):
        p = _arm_params(rng)
        p["dtheta"] = rp.integers(rng, -2, 2, nonzero=True)
        return p

    def prompt(self, p):
        return _given(p) + (
            f" Its joints turn at $\\dot\\theta = {vec(p['dtheta'])}$ rad/s. What is its kinetic energy "
            r"$K = \tfrac12\dot\theta^{\mathsf T} M(\theta)\,\dot\theta$ (J)?"
        )

    def answer(self, p):
        return sc.kinetic_energy(_arm(p), _rad(p), p["dtheta"])

    def hint(self, p):
        return (
            r"Build $M(\theta)$ from $M_{ij} = \sum_{k\ge\max(i,j)} (m\,r_{ik}\cdot r_{jk} + mL^2/12)$, or add up "
            r"the rods' energies $\tfrac12 m|v_{c_k}|^2 + \tfrac12\tfrac{mL^2}{12}\dot\phi_k^2$ directly."
        )

    def solution(self, p):
        M = sc.mass_matrix(_arm(p), _rad(p))
        K = num(self.answer(p))
        return f"$M(\\theta) = {mat(M)}$ and $K = \\tfrac12\\dot\\theta^{{\\mathsf T}}M\\dot\\theta = {K}$ J."


class ChainDynamics(Lesson):
    id = "chain-dynamics"
    number = 17
    title = "Serial-chain dynamics: reactions drop out"
    summary = "τ_j = S_jᵀ Σ_{i≥j} (N_i ṡ_i + {s_i, N_i s_i}): a 3R arm falling under gravity, with its energy."
    exercises = (GravityTorque(), MassMatrixEntry(), KineticEnergy())
    duration = T_END
    camera = ((0.8, -6.5, 2.6), (0.0, 0.0, PIVOT - 1.0))
    text = r"""
Each link of a serial chain is a rigid body, so lesson 14 applies to it. Link $i$ moves with the
fixed-frame twist $s_i = \sum_{k\le i} S_k(\theta)\,\dot\theta_k$, where $S_k(\theta)$ is joint $k$'s screw at
the current pose (column $k$ of the space Jacobian), and has the fixed-frame inertia $N_i$ at that pose.
The net wrench on it is $N_i\dot s_i + \{s_i, N_i s_i\}$.

That net wrench comes from joint $i$ (pushing from link $i-1$), joint $i+1$ (pushing back from link
$i+1$) and gravity. Add up the equations of links $j, j+1, \dots, n$: the wrenches between
those links cancel in pairs, and what is left is the wrench that joint $j$ passes outwards,
$F_j = \sum_{i\ge j} \big(N_i\dot s_i + \{s_i, N_i s_i\}\big)$. Gravity is folded in by letting the base
accelerate upwards, i.e. adding $(0, -g)$ to every $\dot s_i$.

$F_j$ is unknown: besides the motor torque it contains the bearing's **reaction**, which can push and
twist in every direction the joint does not move. A frictionless joint's reaction does no work on the one
motion the joint allows, so it is reciprocal to the joint screw: $S_j^{\mathsf T} R_j = 0$. Taking the
reciprocal product with $S_j$ removes every reaction at once:

$$\tau_j = S_j(\theta)^{\mathsf T} \sum_{i\ge j} \big(N_i\dot s_i + \{s_i, N_i s_i\}\big), \qquad j = 1, \dots, n,$$

with $\dot s_i = \sum_{k\le i}\big(S_k\ddot\theta_k + [s_{k-1}, S_k]\,\dot\theta_k\big)$ (plus $(0, -g)$).
This is linear in $\ddot\theta$:

$$\tau = M(\theta)\,\ddot\theta + c(\theta, \dot\theta) + g(\theta).$$

$M(\theta)$ is the **mass matrix**: its column $j$ is $\tau$ for $\ddot\theta = e_j$ with no velocity and no gravity.
It is symmetric and positive definite, and the kinetic energy is $K = \tfrac12\dot\theta^{\mathsf T} M\dot\theta$.
$c$ collects the velocity products (the brackets and the $[s_{k-1}, S_k]$ terms), and
$g(\theta) = \partial U/\partial\theta$ is the torque that holds the chain still. Forward dynamics solves
$M\ddot\theta = \tau - c - g$, and a simulation integrates it. screwcore's `inverse_dynamics` runs
the same equations recursively in the link frames, and `link_wrenches` gives the terms above link by link.

**Example.** The arm in the scene has three uniform rods ($L = 1$ m, $m = 1$ kg, $I_c = mL^2/12$ about the middle).
Stretched horizontally ($\theta = 0$), joint 3 holds one rod by its end: $g_3 = mg\,L/2 = 4.905$ N·m.
Joint 2 holds rods 2 and 3, whose centres are $0.5$ and $1.5$ m out: $g_2 = mg(0.5 + 1.5) = 19.62$ N·m. Joint 1 has
$g_1 = mg(0.5 + 1.5 + 2.5) = 44.145$ N·m. The mass matrix follows from
$M_{ij} = \sum_{k\ge\max(i,j)} (m\,r_{ik}\cdot r_{jk} + mL^2/12)$, with $r_{ik}$ from joint $i$ to the centre of
rod $k$. For example $M_{33} = mL^2/4 + mL^2/12 = 1/3$ and $M_{11} = 0.25 + 2.25 + 6.25 + 3/12 = 9$ kg·m².

**In the scene** the arm is let go at rest, with no motor torque ($\tau = -b\dot\theta$, a damper only),
and falls. Press *play*: each step integrates $M\ddot\theta = \tau - c - g$ (Runge–Kutta) as the motion plays,
and the plot adds kinetic, potential and total energy. Without damping the total stays constant up to
the integration error: pick a coarser time step and watch it drift. Raise the damping and the total
falls. Changing the start pose, the damping or the step restarts the fall. The red force and purple
couple are the wrench $F_j$ that the chosen joint passes outwards.
In free fall its couple about the joint is $\tau_j = 0$, so the force's line passes through the joint:
what is left is a pure reaction, reciprocal to $S_j$. With damping a couple $\tau_j = -b\dot\theta_j$ appears.
"""

    def build(self):
        self.th = [
            self.slider(f"start θ{i + 1} (°)", -180.0, 180.0, 5.0, v, hint="the pose the arm is let go from")
            for i, v in enumerate((10.0, 40.0, -30.0))
        ]
        self.damping = self.slider("joint damping b (N·m·s/rad)", 0.0, 2.0, 0.1, 0.0, hint="τ = -b θ̇ at each joint")
        self.step = self.dropdown("time step", tuple(STEPS), "0.01 s", hint="Runge–Kutta step: coarser drifts more")
        self.joint = self.dropdown("wrench through joint", ("joint 1", "joint 2", "joint 3", "none"), "joint 2")
        self.plot = self.gui.add_uplot(
            (np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1)),
            (
                {"label": "t (s)"},
                {"label": "kinetic", "stroke": "#d62728", "width": 2},
                {"label": "potential", "stroke": "#1f77b4", "width": 2},
                {"label": "total", "stroke": "#2a2a2a", "width": 2},
            ),
            title="energy (J)",
            scales={"x": {"time": False, "range": (0.0, T_END)}},
            aspect=1.6,
        )
        self._gui_handles.append(self.plot)  # removed with the lesson's other controls
        self.values = self.readout()
        arm = self.name("arm")
        s = math.sqrt(0.5)
        self.scene.add_frame(arm, show_axes=False, position=(0.0, 0.0, PIVOT), wxyz=(s, s, 0.0, 0.0))  # y up
        self.view = ChainView(self.scene, self.name("arm", "chain"), ROBOT)
        self.view.ellipsoid_visible = False
        self.view.screws_visible = False
        self.coms = PointsView(self.scene, self.name("arm", "coms"), palette.BLACK, 0.08)
        self.trail = PolylineView(self.scene, self.name("arm", "trail"), palette.PURPLE, thickness=2.0)
        self.wrench = WrenchView(self.scene, self.name("arm", "wrench"), scale=0.02, line_length=4.0)
        self.gravity = ArrowsView(self.scene, self.name("arm", "gravity"), palette.GREY, 0.02, 0.06, 0.15)
        self.gravity.update((-1.6, -0.2, 0.0), (0.0, -0.6, 0.0))
        self.scene.add_label(self.name("arm", "gravity-label"), "g", position=(-1.6, -0.9, 0.0))
        self._settings = None

    def settings(self) -> tuple:
        return (tuple(float(h.value) for h in self.th), float(self.damping.value), STEPS[self.step.value])

    def torque(self, theta, dtheta) -> np.ndarray:
        return -float(self.damping.value) * np.asarray(dtheta)

    def advance(self, k: int) -> None:
        """Make sure the simulation has reached sample k (it is extended as the motion plays)."""
        key = self.settings()
        if key != self._settings:
            self._settings = key
            self.dt = key[2]
            th0 = np.radians(key[0])
            self.q, self.dq = th0[None], np.zeros((1, 3))
            self.energy = np.array([[0.0, float(sc.potential_energy(CHAIN, th0, GRAVITY))]])
        missing = k + 1 - len(self.q)
        if missing > 0:
            traj = sc.simulate(
                CHAIN, self.q[-1], self.dq[-1], lambda t, q, dq: self.torque(q, dq), self.dt, missing, GRAVITY
            )
            q, dq = traj.theta[1:], traj.dtheta[1:]
            e = np.stack([sc.kinetic_energy(CHAIN, q, dq), sc.potential_energy(CHAIN, q, GRAVITY)], axis=-1)
            self.q, self.dq = np.concatenate([self.q, q]), np.concatenate([self.dq, dq])
            self.energy = np.concatenate([self.energy, e])

    def update(self):
        if self.settings() != self._settings and self.t > 0:
            self._settings = None
            self.time_slider.value = 0.0  # a new start, damping or step restarts the fall (its callback redraws)
            return
        self.advance(0)
        k = round(self.t * T_END / self.dt)
        self.advance(k)
        q, dq = self.q[k], self.dq[k]
        tau = self.torque(q, dq)
        state = self.view.update(q)
        com_frames = CHAIN.frames(q)[:3]
        self.coms.update(com_frames[:, :3, 3])
        tips = ROBOT.frames(self.q[max(0, k - TRAIL + 1) : k + 1])[:, -1, :3, 3]
        self.trail.update(np.concatenate([np.repeat(tips[:1], TRAIL - len(tips), axis=0), tips]))

        ddq = sc.forward_dynamics(CHAIN, q, dq, tau, GRAVITY)
        terms = sc.link_wrenches(CHAIN, q, dq, ddq, GRAVITY)
        j = ("joint 1", "joint 2", "joint 3", "none").index(self.joint.value)
        self.wrench.visible = j < 3
        line = ""
        if j < 3:
            F = terms.transmitted[j]
            T_js = translation(-state.frames[j, :3, 3])  # a frame at joint j, fixed axes
            F_j = np.where(np.abs(x := sc.transform_wrench(T_js, F)) > 1e-9, x, 0.0)
            self.wrench.update(np.where(np.abs(F) > 1e-9, F, 0.0), state.frames[j, :3, 3], F_j[3:], F_j[:3])
            line = (
                f"joint {j + 1} passes on $F_{j + 1} = {vec(F, 2)}$: force ${vec(F_j[3:], 2)}$ N, couple about "
                f"the joint ${vec(F_j[:3], 3)}$ N·m; $S_{j + 1}^{{\\mathsf T}} F_{j + 1} = "
                f"{num(terms.torques[j], 4)} = \\tau_{j + 1}$  \n"
            )
        K, U = self.energy[k]
        E0 = self.energy[0].sum()
        n = k + 1
        every = max(1, n // 300)
        e = self.energy[:n:every]
        self.plot.data = (np.arange(0, n, every) * self.dt, e[:, 0].copy(), e[:, 1].copy(), e.sum(axis=1))
        self.show(
            self.values,
            f"$t = {num(k * self.dt, 2)}$ s (step {num(self.dt, 2)} s, damping $b = {num(self.damping.value, 1)}$)  \n"
            f"$\\theta = {vec(np.degrees(q), 1)}$°, $\\dot\\theta = {vec(dq, 2)}$ rad/s, "
            f"$\\ddot\\theta = {vec(ddq, 2)}$ rad/s²  \n"
            f"$M(\\theta) = {mat(sc.mass_matrix(CHAIN, q), 3)}$, "
            f"$g(\\theta) = {vec(sc.gravity_forces(CHAIN, q, GRAVITY), 2)}$ N·m  \n"
            f"kinetic ${num(K, 3)}$ J, potential ${num(U, 3)}$ J, total ${num(K + U, 3)}$ J "
            f"(change since release ${num(K + U - E0, 4)}$ J)  \n" + line,
        )
