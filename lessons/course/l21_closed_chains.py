"""Lesson 21: closed chains — the Stewart platform's forward kinematics by Newton on the leg lengths, and a
four-bar's loop closure and constraint Jacobian."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import Z, translation, yaw_pose
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import FrameView, PolylineView, ScrewAxesView, palette

DESIGN = sc.stewart_platform()
ITERATIONS = 10  # Newton iterations shown for the platform
MECHANISMS = ("Stewart platform: forward kinematics", "four-bar linkage: loop closure")
GUESSES = {"home (level, 1 m up)": (0.0, 0.0, 1.0, 0.0), "turned back by 60°": (0.0, 0.0, 1.0, -60.0)}

# The four-bar: ground A–D, crank A–B, coupler B–C, rocker C–D (a crank-rocker: 1 + 3 ≤ 2.5 + 2).
CRANK, COUPLER, ROCKER, GROUND = 1.0, 2.5, 2.0, 3.0
HOME_CRANK = math.radians(60.0)


def _home_four_bar() -> np.ndarray:
    """Joint points A, B, C, D (4, 3) with the crank at HOME_CRANK: C where the circles about B (coupler) and
    D (rocker) cross, on the upper side."""
    A, D = np.zeros(3), np.array([GROUND, 0.0, 0.0])
    B = CRANK * np.array([math.cos(HOME_CRANK), math.sin(HOME_CRANK), 0.0])
    d = float(np.linalg.norm(D - B))
    a = (COUPLER**2 - ROCKER**2 + d * d) / (2 * d)
    h = math.sqrt(COUPLER**2 - a * a)
    e = (D - B) / d
    C = B + a * e + h * np.array([-e[1], e[0], 0.0])
    return np.stack([A, B, C, D])


FOUR_BAR_HOME = _home_four_bar()
LOOP = sc.twist_from_screw(FOUR_BAR_HOME, Z, 0.0)  # (4, 6): the loop's joint screws at home, around A→B→C→D
PLANAR_ROWS = [2, 3, 4]  # (ω_z, v_x, v_y): the rows of a planar twist that are not zero


def stewart_newton(lengths, T, base=DESIGN.base_points, platform=DESIGN.platform_points) -> np.ndarray:
    """One Newton step on the leg lengths: Lᵀ(T) V = l* − l(T) (a leg extends at l̇ = Lᵀ V), T ← e^[V] T."""
    residual = np.asarray(lengths, dtype=float) - sc.leg_lengths(base, platform, T)
    V = np.linalg.solve(sc.line_matrix(base, platform, T).T, residual)
    return sc.exp_se3(V) @ T


def stewart_iterates(lengths, T0, count: int = ITERATIONS) -> list[np.ndarray]:
    out = [np.asarray(T0, dtype=float)]
    for _ in range(count):
        try:
            out.append(stewart_newton(lengths, out[-1]))
        except np.linalg.LinAlgError:  # a singular guess: Newton cannot go on
            out.append(out[-1])
    return out


def close_loop(theta1: float, start=None, step: float = math.radians(5.0)) -> np.ndarray:
    """The four-bar's joint angles θ (4,) for the crank turned by theta1 from home: Newton on the loop closure
    log(e^[S₁]θ₁ ⋯ e^[S₄]θ₄) = 0 for θ₂, θ₃, θ₄, marching in steps of at most 5° from `start` (a closed θ,
    default home) so that the linkage stays in one assembly."""
    theta = np.zeros(4) if start is None else np.array(start, dtype=float)
    n = max(1, math.ceil(abs(theta1 - theta[0]) / step))
    for target in np.linspace(theta[0], theta1, n + 1)[1:]:
        theta[0] = target
        for _ in range(20):
            V = sc.log_se3(sc.fk_space(np.eye(4), LOOP, theta))  # what is left of closing the loop
            if np.abs(V).max() < 1e-13:
                break
            J = sc.jacobian_space(LOOP, theta)
            theta[1:] -= np.linalg.solve(J[PLANAR_ROWS][:, 1:], V[PLANAR_ROWS])
    return theta


def loop_rates(theta) -> np.ndarray:
    """Joint rates (1, θ̇₂, θ̇₃, θ̇₄) with J_s(θ) θ̇ = 0: the loop's one freedom."""
    J = sc.jacobian_space(LOOP, theta)[PLANAR_ROWS]
    rest = np.linalg.solve(J[:, 1:], -J[:, 0])
    return np.concatenate([[1.0], rest])


class StewartHeightStep(Exercise):
    key = "stewart-newton"
    title = "One Newton step on the leg lengths"

    def params(self, rng):
        z0 = rp.choice(rng, (0.8, 1.0, 1.2))
        return {"z0": z0, "target": rp.choice(rng, (1.1, 1.3, 1.5, 1.0)) + 0.1 * rp.choice(rng, (0.0, 1.0))}

    def rho(self) -> float:
        """The horizontal offset of every leg of the demo design, level and unturned."""
        d = DESIGN.platform_points - DESIGN.base_points
        return float(np.linalg.norm(d[0, :2]))

    def prompt(self, p):
        l0 = math.hypot(self.rho(), p["z0"])
        return (
            f"The demo platform hangs level and unturned at the height $z_0 = {num(p['z0'])}$ m; every leg then runs "
            f"$\\rho = {num(self.rho())}$ m sideways, so all six are $l_0 = \\sqrt{{\\rho^2 + z_0^2}} = {num(l0)}$ m "
            f"long. "
            f"The actuators are set to $l^* = {num(p['target'])}$ m each. Newton's method on the leg lengths solves "
            "$L^{\\mathsf T}V = l^* - l$ and moves the platform by $e^{[V]}$. Where does the first step put it: the "
            "new height $z_1$ (m)?"
        )

    def answer(self, p):
        T1 = stewart_newton(np.full(6, p["target"]), translation([0.0, 0.0, p["z0"]]))
        return np.float64(T1[2, 3])

    def hint(self, p):
        return (
            r"By symmetry the step is a pure lift $V = (0, 0, 0, 0, 0, \Delta z)$, and each leg extends at "
            r"$\dot l = u\cdot v = (z_0/l_0)\,\Delta z$. So $\Delta z = (l^* - l_0)\,l_0/z_0$."
        )

    def solution(self, p):
        l0 = math.hypot(self.rho(), p["z0"])
        dz = (p["target"] - l0) * l0 / p["z0"]
        return (
            f"$l^* - l_0 = {num(p['target'] - l0)}$ and $u_z = z_0/l_0 = {num(p['z0'] / l0)}$, so "
            f"$\\Delta z = {num(dz)}$ and $z_1 = z_0 + \\Delta z = {num(self.answer(p))}$ m. (The true height is "
            f"$\\sqrt{{l^{{*2}} - \\rho^2}} = {num(math.sqrt(p['target'] ** 2 - self.rho() ** 2))}$ m: Newton gets "
            f"there "
            "in a few more steps.)"
        )


class FourBarRates(Exercise):
    key = "four-bar-rates"
    title = "The constraint Jacobian of a four-bar"
    labels = (r"\dot\theta_2", r"\dot\theta_3", r"\dot\theta_4")

    def params(self, rng):
        while True:
            pts = np.array([[0, 0], [0, 0], [0, 0], [0, 0]], dtype=float)
            pts[1] = rp.integers(rng, -1, 1, 2, nonzero=True)
            pts[2] = rp.integers(rng, 1, 3, 2)
            pts[3] = [float(rng.integers(2, 4)), 0.0]

            def area(i, j, k, pts=pts):  # twice the signed area of the triangle of three joints
                (a, b), (c, d) = pts[j] - pts[i], pts[k] - pts[i]
                return a * d - b * c

            three = [area(*ijk) for ijk in ((0, 1, 2), (1, 2, 3), (0, 2, 3), (0, 1, 3))]
            if min(abs(x) for x in three) > 0.5:  # no three joints on one line
                p = {"points": np.column_stack([pts, np.zeros(4)])}
                if np.all(np.abs(self.answer(p)) > 1e-9):
                    return p

    def screws(self, p) -> np.ndarray:
        return sc.twist_from_screw(p["points"], Z, 0.0)

    def prompt(self, p):
        A, B, C, D = (vec(x[:2]) for x in p["points"])
        return (
            f"A four-bar's hinges (all about $z$) are at $A = {A}$, $B = {B}$, $C = {C}$ and $D = {D}$; the link "
            "$DA$ is the ground. Going round the loop A→B→C→D, the joints' twists must add up to zero: "
            r"$\sum_i S_i\dot\theta_i = 0$. The crank turns at $\dot\theta_1 = 1$ rad/s: find "
            r"$(\dot\theta_2, \dot\theta_3, \dot\theta_4)$ (rad/s; fractions are accepted)."
        )

    def answer(self, p):
        J = self.screws(p).T[PLANAR_ROWS]
        return np.linalg.solve(J[:, 1:], -J[:, 0])

    def hint(self, p):
        return (
            r"Each hinge's screw is $S_i = (0, 0, 1, q_{i,y}, -q_{i,x}, 0)$. Three rows are not zero: "
            r"$\sum_i\dot\theta_i = 0$, $\sum_i q_{i,y}\dot\theta_i = 0$ and $\sum_i q_{i,x}\dot\theta_i = 0$. With "
            r"$\dot\theta_1 = 1$ they are three equations for the other three."
        )

    def solution(self, p):
        q = p["points"]
        rows = [_linear(coeffs) for coeffs in (np.ones(4), q[:, 1], q[:, 0])]
        a = self.answer(p)
        return (
            f"The three rows read ${rows[0]} = 0$, ${rows[1]} = 0$ and ${rows[2]} = 0$, so "
            f"$(\\dot\\theta_2, \\dot\\theta_3, \\dot\\theta_4) = {vec(a)}$. The coupler turns at "
            f"$\\dot\\theta_1 + \\dot\\theta_2 = {num(1 + a[0])}$ rad/s, the rocker at $-\\dot\\theta_4 = "
            f"{num(-a[2])}$ rad/s."
        )


class ClosedChains(Lesson):
    id = "closed-chains"
    number = 21
    title = "Closed chains: Newton on the loop"
    summary = "A platform's pose from its leg lengths by Newton, and a four-bar's loop closure and constraint Jacobian."
    needs = ("exponential", "jacobian", "inverse-kinematics", "stewart-platform")
    exercises = (StewartHeightStep(), FourBarRates())
    duration = 8.0
    camera = ((3.2, -4.2, 3.0), (0.8, 0.3, 0.6))
    text = r"""
A serial arm's forward kinematics is a product of exponentials; a closed chain's is a set of equations. Both
are solved the way inverse kinematics was ({lesson:inverse-kinematics}): by Newton's method on a twist.

### The Stewart platform's forward kinematics

For a parallel platform the easy direction is the inverse one: a pose gives the leg lengths directly
({lesson:stewart-platform}). The forward problem asks for the pose $T$ that makes the six legs as long as the
actuators say, $l(T) = l^*$: six equations for six unknowns, with no formula. A leg extends at $\dot l = L^{\mathsf T}V$
when the platform moves with the twist $V$, so one Newton step is

$$L^{\mathsf T}(T)\,V = l^* - l(T), \qquad T \leftarrow e^{[V]}\,T .$$

From a nearby guess it converges quadratically. A general Stewart platform has up to 40 poses with the same leg
lengths (assembly modes); which one Newton finds depends on where it starts. Where $L$ is singular the step
cannot be taken, as at the singularities of {lesson:stewart-platform}.

### A four-bar's loop

Walk round a closed loop of joints and you come back to where you started. For the four-bar, four hinges
$A\to B\to C\to D$ with the link $DA$ fixed to the ground, the product of exponentials around the loop is the
identity:

$$e^{[S_1]\theta_1}\,e^{[S_2]\theta_2}\,e^{[S_3]\theta_3}\,e^{[S_4]\theta_4} = I .$$

Given the crank angle $\theta_1$, Newton on the logarithm of the left side (the twist still missing to close the
loop) finds $\theta_2, \theta_3, \theta_4$, exactly like inverse kinematics with the identity as target.

### The constraint Jacobian

Differentiate the loop closure: the joints' twists around the loop add up to zero,

$$J_s(\theta)\,\dot\theta = \sum_i S_i(\theta)\,\dot\theta_i = 0 .$$

The $6\times4$ matrix $J_s$ of the loop is its **constraint Jacobian**. In the plane only three of its rows are not
zero and they have rank 3, so its null space is one-dimensional: the four-bar has one freedom, as the count
$\mathrm{dof} = 3(\text{links} - 1 - \text{joints}) + \sum_i f_i = 3(4 - 1 - 4) + 4 = 1$ says. Choose the crank rate
$\dot\theta_1$ and the null space gives the others. Where the rank drops (the linkage folded flat, three joints on
one line) the count lies: the loop can then move in two ways at once, or lock.

### In the scene

Pick the mechanism. For the platform, set the true pose with the sliders: that fixes the leg lengths $l^*$. The
black platform is Newton's guess, the grey one the true pose; press *step* or tick *play* to watch the guess
converge, iteration by iteration, and start from a guess turned back to see it find its way round. For the
four-bar, drag the crank angle (or tick *play* to turn it): the links follow by Newton on the loop, the lines
are the joint screws, and the readout gives the constraint Jacobian and the rates it allows.
"""

    def build(self):
        self.mechanism = self.dropdown("mechanism", MECHANISMS)
        self.x = self.slider("true pose: x (m)", -0.3, 0.3, 0.02, 0.1)
        self.z = self.slider("true pose: height z (m)", 0.7, 1.5, 0.02, 1.2)
        self.yaw = self.slider("true pose: yaw (°)", -60.0, 60.0, 1.0, 25.0)
        self.guess = self.dropdown("first guess", tuple(GUESSES))
        self.step_button = self.button("step", self.step, hint="one more Newton iteration")
        self.crank = self.slider("four-bar: crank angle θ₁ (°)", -180.0, 180.0, 1.0, 30.0)
        self.values = self.readout()
        self.stewart = self.scene.add_frame(self.name("stewart"), show_axes=False)
        base = PolylineView(self.scene, self.name("stewart", "base"), palette.GREY, thickness=4.0)
        base.update(np.concatenate([DESIGN.base_points, DESIGN.base_points[:1]]))
        self.true_platform = PolylineView(self.scene, self.name("stewart", "true"), palette.GREY, thickness=2.0)
        self.guess_platform = PolylineView(self.scene, self.name("stewart", "guess"), palette.BLACK, thickness=4.0)
        self.legs = PolylineView(self.scene, self.name("stewart", "legs"), palette.BLUE, thickness=3.0)
        self.guess_frame = FrameView(self.scene, self.name("stewart", "frame"), "guess", axes_length=0.25)
        self.four_bar = self.scene.add_frame(self.name("four-bar"), show_axes=False, position=(-1.0, 1.5, 0.0))
        self.links = PolylineView(self.scene, self.name("four-bar", "links"), palette.BLACK, thickness=5.0)
        self._loop = None
        self.hinges = ScrewAxesView(
            self.scene, self.name("four-bar", "hinges"), 4, length=0.8, arrow_length=0.25, names=["A", "B", "C", "D"]
        )

    def step(self) -> None:
        k = round(self.t * ITERATIONS) + 1
        self.time_slider.value = k / ITERATIONS if k <= ITERATIONS else 0.0

    def true_pose(self) -> np.ndarray:
        return yaw_pose(self.yaw.value, (self.x.value, 0.0, self.z.value))

    def update(self):
        stewart = self.mechanism.value == MECHANISMS[0]
        self.stewart.visible, self.four_bar.visible = stewart, not stewart
        # the platform: Newton from the first guess towards the leg lengths of the true pose
        T_true = self.true_pose()
        target = sc.leg_lengths(DESIGN.base_points, DESIGN.platform_points, T_true)
        key = (target.tobytes(), self.guess.value)
        if key != getattr(self, "_stewart_key", None):
            x, y, z, yaw = GUESSES[self.guess.value]
            self._stewart_key, self._stewart = key, stewart_iterates(target, yaw_pose(yaw, (x, y, z)))
        Ts = self._stewart
        k = min(round(self.t * ITERATIONS), ITERATIONS)
        T = Ts[k]
        legs = sc.stewart_legs(DESIGN.base_points, DESIGN.platform_points, T)
        self.true_platform.update(_ring(T_true))
        self.guess_platform.update(_ring(T))
        self.legs.update(np.stack([legs.start, legs.end], axis=1))
        self.guess_frame.update(T)
        residuals = [
            float(np.abs(sc.leg_lengths(DESIGN.base_points, DESIGN.platform_points, X) - target).max()) for X in Ts
        ]
        # the four-bar: Newton on the loop, the crank turned by the slider plus a full turn over the motion
        theta1 = math.remainder(math.radians(self.crank.value) + 2 * math.pi * self.t - HOME_CRANK, 2 * math.pi)
        last = self._loop if self._loop is not None and abs(self._loop[0] - theta1) < math.pi else None
        theta = close_loop(theta1, start=last)  # on from the last closed pose: cheap while playing
        self._loop = theta
        J = sc.jacobian_space(LOOP, theta)
        axes = sc.screw_axis(J.T)
        points = axes.point
        self.links.update(np.concatenate([points, points[:1]]))
        self.hinges.update(axes, anchors=points)
        rates = loop_rates(theta)
        closure = float(np.abs(sc.log_se3(sc.fk_space(np.eye(4), LOOP, theta))).max())
        rows = r" \\ ".join(" & ".join(num(v, 2) for v in J[r]) for r in PLANAR_ROWS)
        if stewart:
            text = (
                f"iteration ${k}$ of ${ITERATIONS}$: largest leg error $|l - l^*| = {num(residuals[k], 8)}$ m  \n"
                f"errors per iteration: ${', '.join(f'{e:.0e}' for e in residuals[: k + 1])}$  \n"
                f"guess at $p = {vec(T[:3, 3], 3)}$, true $p = {vec(T_true[:3, 3], 3)}$"
            )
        else:
            text = (
                f"joint points ${', '.join(vec(q[:2], 2) for q in points)}$; loop closure error ${num(closure, 12)}$  "
                f"\n"
                f"constraint Jacobian (rows $\\omega_z, v_x, v_y$): "
                f"$\\begin{{bmatrix}} {rows} \\end{{bmatrix}}$  \n"
                f"rates with $\\dot\\theta_1 = 1$: $\\dot\\theta = {vec(rates, 3)}$ (sum ${num(rates.sum(), 6)}$)"
            )
        self.show(self.values, text)


def _linear(coeffs) -> str:
    """c₁ + c₂θ̇₂ + c₃θ̇₃ + c₄θ̇₄ with θ̇₁ = 1, as LaTeX without zero terms or unit coefficients."""
    out = ""
    for i, c in enumerate(coeffs):
        if abs(c) < 1e-12:
            continue
        mag = num(abs(c)) if i == 0 or abs(abs(c) - 1) > 1e-12 else ""
        term = mag + (f"\\dot\\theta_{i + 1}" if i else "")
        out += (" - " if c < 0 else " + ") + term if out else ("-" if c < 0 else "") + term
    return out or "0"


def _ring(T) -> np.ndarray:
    """The platform's outline at pose T (drawing data)."""
    pts = DESIGN.platform_points @ T[:3, :3].T + T[:3, 3]
    return np.concatenate([pts, pts[:1]])
