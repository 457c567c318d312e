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


def _arm(p) -> sc.Robot:
    return sc.planar_3r_chain(p["L"], p["m"])


def _arm_params(rng) -> dict:
    L, m = SIZES[rng.integers(len(SIZES))]
    return {"L": L, "m": m, "theta": np.array([rp.choice(rng, ANGLES) for _ in range(3)])}


def _given(p) -> str:
    return (
        f"A planar 3R arm of three uniform rods, each of length $\\ell = {num(p['L'])}$ m and mass "
        f"$m = {num(p['m'])}$ kg, joints about $z$, stands at $\\theta = ({', '.join(num(a) for a in p['theta'])})°$ "
        f"(all three zero: stretched along $+x$). Gravity is $9.81$ m/s² along $-y$."
    )


def _rad(p) -> np.ndarray:
    return np.radians(p["theta"])


def _points(p) -> tuple[np.ndarray, np.ndarray]:
    """(joints (3, 2), rod centres (3, 2)) in the plane, from screwcore's frames."""
    joints = ROBOT.joint_frames_at(_rad(p))[:3, :2, 3] * p["L"]  # ROBOT has ℓ = 1; the arm scales with ℓ
    centres = _arm(p).com_frames_at(_rad(p))[:3, :2, 3]
    return joints, centres


def _signed(x: float) -> str:
    """A number for a product: (-0.25) in brackets when negative."""
    return f"({num(x)})" if x < 0 else num(x)


def _mass_terms(p, i: int, j: int) -> list[tuple[int, np.ndarray, np.ndarray, float]]:
    """(k, r_ik, r_jk, m r_ik·r_jk + mℓ²/12) for the rods k ≥ max(i, j) (0-based)."""
    joints, centres = _points(p)
    m, L = p["m"], p["L"]
    out = []
    for k in range(max(i, j), 3):
        r_ik, r_jk = centres[k] - joints[i], centres[k] - joints[j]
        out.append((k, r_ik, r_jk, m * float(r_ik @ r_jk) + m * L * L / 12))
    return out


class GravityTorque(Exercise):
    key = "gravity-torque"
    title = "Holding the arm still"
    labels = (r"\tau_1", r"\tau_2", r"\tau_3")

    def params(self, rng):
        while True:
            p = _arm_params(rng)
            if np.any(np.round(self.answer(p), 9)):  # an arm standing straight up needs no torque
                return p

    def prompt(self, p):
        return _given(p) + r" Which joint torques $\tau_g(\theta)$ hold it at rest?"

    def answer(self, p):
        return sc.gravity_forces(_arm(p), _rad(p), GRAVITY)

    def hint(self, p):
        return (
            r"Joint $j$ carries the weight of every rod beyond it: $\tau_j = \sum_{k\ge j} m g\,(x_{c_k} - x_j)$, "
            r"with $x_j$ the joint's and $x_{c_k}$ rod $k$'s centre's horizontal position (the rod's middle). "
            r"In screw form: $\tau_j = -S_j^{\mathsf T}$ times the sum of the weights' wrenches beyond joint $j$."
        )

    def solution(self, p):
        joints, centres = _points(p)
        xj, xc = joints[:, 0], centres[:, 0]
        w = p["m"] * G
        rows = "; ".join(
            f"$\\tau_{j + 1} = {num(w, 4)}\\,({' + '.join(num(xc[k] - xj[j]) for k in range(j, 3))})$" for j in range(3)
        )
        return (
            f"Rod centres at $x = {vec(xc)}$ m, joints at $x = {vec(xj)}$ m, weight $mg = {num(w, 4)}$ N: {rows}. "
            f"So $\\tau_g(\\theta) = {vec(self.answer(p))}$ N·m."
        )


class MassMatrixEntry(Exercise):
    key = "mass-matrix-entry"
    title = "One entry of the mass matrix"

    def params(self, rng):
        p = _arm_params(rng)
        p["i"], p["j"] = int(rng.integers(3)), int(rng.integers(3))
        return p

    def prompt(self, p):
        return _given(p) + f" Find the entry $D_{{{p['i'] + 1}{p['j'] + 1}}}(\\theta)$ of its mass matrix (kg·m²)."

    def answer(self, p):
        return sc.mass_matrix(_arm(p), _rad(p))[p["i"], p["j"]]

    def hint(self, p):
        return (
            r"The kinetic energy of rod $k$ is $\tfrac12 m |v_{c_k}|^2 + \tfrac12 \tfrac{m\ell^2}{12}\dot\phi_k^2$ "
            r"with $v_{c_k} = \sum_{i\le k} \dot\theta_i\, \hat z\times r_{ik}$, $r_{ik}$ the vector from joint $i$ "
            r"to the centre of rod $k$, and $\dot\phi_k = \sum_{i\le k}\dot\theta_i$. So "
            r"$D_{ij} = \sum_{k\ge\max(i,j)} \big(m\, r_{ik}\cdot r_{jk} + \tfrac{m\ell^2}{12}\big)$."
        )

    def solution(self, p):
        i, j = p["i"], p["j"]
        terms = _mass_terms(p, i, j)
        parts = "; ".join(
            f"rod {k + 1}: $r_{{{i + 1}{k + 1}}} = {vec(a)}$"
            + ("" if i == j else f", $r_{{{j + 1}{k + 1}}} = {vec(b)}$")
            + f", $m\\,r\\cdot r + m\\ell^2/12 = {num(p['m'])}\\cdot{_signed(a @ b)} + "
            f"{num(p['m'] * p['L'] ** 2 / 12)} = {num(t)}$"
            for k, a, b, t in terms
        )
        return (
            f"Rods $k \\ge {max(i, j) + 1}$ count. {parts}. Adding them: "
            f"$D_{{{i + 1}{j + 1}}} = {num(self.answer(p))}$ kg·m²."
        )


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
            r"$K = \tfrac12\dot\theta^{\mathsf T} D(\theta)\,\dot\theta$ (J)?"
        )

    def answer(self, p):
        return sc.kinetic_energy(_arm(p), _rad(p), p["dtheta"])

    def hint(self, p):
        return (
            r"Build $D(\theta)$ from $D_{ij} = \sum_{k\ge\max(i,j)} (m\,r_{ik}\cdot r_{jk} + m\ell^2/12)$, or add up "
            r"the rods' energies $\tfrac12 m|v_{c_k}|^2 + \tfrac12\tfrac{m\ell^2}{12}\dot\phi_k^2$ directly."
        )

    def solution(self, p):
        D = sc.mass_matrix(_arm(p), _rad(p))
        Dq = D @ p["dtheta"]
        return (
            f"$D(\\theta) = {mat(D)}$ (each entry as in the previous exercise), $D\\dot\\theta = {vec(Dq)}$, and "
            f"$K = \\tfrac12\\dot\\theta\\cdot D\\dot\\theta = \\tfrac12\\cdot{num(p['dtheta'] @ Dq)} = "
            f"{num(self.answer(p))}$ J."
        )


class ChainDynamics(Lesson):
    id = "chain-dynamics"
    number = 17
    title = "Serial-chain dynamics: reactions drop out"
    summary = "τ_j = S_jᵀ Σ_{i≥j} (N_i ṡ_i + {s_i, N_i s_i}): a 3R arm falling under gravity, with its energy."
    needs = ("jacobian", "lines-brackets", "power-reciprocity", "rigid-body-dynamics")
    exercises = (GravityTorque(), MassMatrixEntry(), KineticEnergy())
    duration = T_END
    camera = ((0.8, -6.5, 2.6), (0.0, 0.0, PIVOT - 1.0))
    text = r"""
Each link of a serial chain is a rigid body, so {lesson:rigid-body-dynamics} applies to every one of them. The
joints push the links about with unknown reactions; reciprocity removes them all at once and leaves one
equation per joint.

### Each link is a rigid body

Link $i$ moves with the fixed-frame twist

$$s_i = \sum_{k\le i} S_k(\theta)\,\dot\theta_k ,$$

where $S_k(\theta)$ is joint $k$'s screw at the current pose (column $k$ of the space Jacobian, {lesson:jacobian}),
and has the fixed-frame inertia $N_i$ at that pose. The net wrench on it is $N_i\dot s_i + \{s_i, N_i s_i\}$. The
rate $\dot s_i$ has a part from the joints' accelerations and a part from the motion of the joint screws
themselves, each carried along by the links before it ({lesson:lines-brackets}):
$\dot s_i = \sum_{k\le i}\big(S_k\ddot\theta_k + [s_{k-1}, S_k]\,\dot\theta_k\big)$.

### The reactions drop out

The net wrench on link $i$ comes from joint $i$ (pushing from link $i - 1$), joint $i + 1$ (pushing back from
link $i + 1$) and gravity. Add up the equations of links $j, j + 1, \dots, n$: the wrenches between those links
cancel in pairs, and what is left is the wrench joint $j$ passes outwards,
$F_j = \sum_{i\ge j}\big(N_i\dot s_i + \{s_i, N_i s_i\}\big)$. Gravity is folded in by letting the base accelerate
upwards, that is by adding $(0, -g)$ to every $\dot s_i$. $F_j$ holds the motor's torque and the bearing's
**reaction**, which pushes and twists in every direction the joint does not move. A frictionless joint's
reaction does no work on the one motion the joint allows: it is reciprocal to the joint screw
({lesson:power-reciprocity}), and the reciprocal product with $S_j$ removes every reaction at once:

$$\tau_j = S_j(\theta)^{\mathsf T} \sum_{i\ge j} \big(N_i\dot s_i + \{s_i, N_i s_i\}\big), \qquad j = 1, \dots, n .$$

### The equation of motion

This is linear in $\ddot\theta$:

$$\tau = D(\theta)\,\ddot\theta + \tau_c(\theta, \dot\theta) + \tau_g(\theta).$$

$D(\theta)$ is the **mass matrix**: its column $j$ is $\tau$ for $\ddot\theta = e_j$ with no velocity and no
gravity. It is symmetric and positive definite, and the kinetic energy is $K = \tfrac12\dot\theta^{\mathsf
T}D\dot\theta$.
$\tau_c$ collects the velocity products (the brackets), and $\tau_g(\theta) = \partial U/\partial\theta$ is the
torque that holds the chain still against gravity. Forward dynamics solves $D\ddot\theta = \tau - \tau_c - \tau_g$,
and a simulation integrates it. screwcore's `link_wrenches` gives the terms above link by link, and
`inverse_dynamics` computes $\tau$ recursively.

### Example

The arm of the scene has three uniform rods ($\ell = 1$ m, $m = 1$ kg, $I_c = m\ell^2/12$ about the middle).
Stretched horizontally ($\theta = 0$), joint 3 holds one rod by its end, joint 2 two rods whose centres are 0.5
and 1.5 m out, joint 1 all three:

$$\tau_g = mg\,(0.5 + 1.5 + 2.5,\ 0.5 + 1.5,\ 0.5) = (44.145,\ 19.62,\ 4.905) \text{ N·m}.$$

The mass matrix follows from $D_{ij} = \sum_{k\ge\max(i,j)} (m\,r_{ik}\cdot r_{jk} + m\ell^2/12)$, with $r_{ik}$ the
vector from joint $i$ to the centre of rod $k$: for example $D_{33} = m\ell^2/4 + m\ell^2/12 = 1/3$ and
$D_{11} = 0.25 + 2.25 + 6.25 + 3/12 = 9$ kg·m².

### In the scene

The arm is let go at rest with no motor torque ($\tau = -\beta\dot\theta$, a damper only) and falls. Tick *play*:
each step integrates $D\ddot\theta = \tau - \tau_c - \tau_g$ (Runge–Kutta) as the motion plays, and the plot adds
kinetic, potential and total energy. Without damping the total stays constant up to the integration error:
pick a coarser time step and watch it drift. Raise the damping and the total falls. Changing the start pose, the
damping or the step restarts the fall. The red force and purple couple are the wrench $F_j$ that the chosen joint
passes outwards. In free fall its couple about the joint is $\tau_j = 0$, so the force's line passes through the
joint: what is left is a pure reaction, reciprocal to $S_j$. With damping a couple $\tau_j = -\beta\dot\theta_j$
appears.
"""

    def build(self):
        self.th = [
            self.slider(f"start θ{i + 1} (°)", -180.0, 180.0, 5.0, v, hint="the pose the arm is let go from")
            for i, v in enumerate((10.0, 40.0, -30.0))
        ]
        self.damping = self.slider("joint damping β (N·m·s/rad)", 0.0, 2.0, 0.1, 0.0, hint="τ = -β θ̇ at each joint")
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
        com_frames = CHAIN.com_frames_at(q)[:3]
        self.coms.update(com_frames[:, :3, 3])
        tips = ROBOT.joint_frames_at(self.q[max(0, k - TRAIL + 1) : k + 1])[:, -1, :3, 3]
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
            f"$t = {num(k * self.dt, 2)}$ s (step {num(self.dt, 2)} s, damping $\\beta = "
            f"{num(self.damping.value, 1)}$)  \n"
            f"$\\theta = {vec(np.degrees(q), 1)}$°, $\\dot\\theta = {vec(dq, 2)}$ rad/s, "
            f"$\\ddot\\theta = {vec(ddq, 2)}$ rad/s²  \n"
            f"$D(\\theta) = {mat(sc.mass_matrix(CHAIN, q), 3)}$, "
            f"$\\tau_g(\\theta) = {vec(sc.gravity_forces(CHAIN, q, GRAVITY), 2)}$ N·m  \n"
            f"kinetic ${num(K, 3)}$ J, potential ${num(U, 3)}$ J, total ${num(K + U, 3)}$ J "
            f"(change since release ${num(K + U - E0, 4)}$ J)  \n" + line,
        )
