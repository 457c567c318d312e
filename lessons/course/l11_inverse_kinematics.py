"""Lesson 11: inverse kinematics — Newton–Raphson on the error twist log(T⁻¹T_d), damped least squares near
singularities, redundancy; the arm follows a dragged target iteration by iteration (ik_body / ik_space)."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import QUARTERS, UR5_SCALE, planar_3r, planar_3r_text, translation
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, mat, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ChainView, FrameView, PolylineView, palette, quaternions

ITERATIONS = 24  # iterations computed (and animated) per target
SOLVERS = ("body: ik_body, J_b", "space: ik_space, J_s", "position only: J_v⁺ (redundant)")
ROBOTS = {  # name, drawing scale, start θ, targets (name -> (θ* or None, extra translation))
    "planar 3R": (
        "planar_3r",
        1.0,
        (0.3, 0.3, 0.3),
        {
            "reachable": ((1.2, -0.6, 1.0), (0.0, 0.0, 0.0)),
            "near the stretched arm": ((0.2, 0.06, 0.0), (0.0, 0.0, 0.0)),
            "out of reach": ((0.6, 0.0, 0.0), (0.6, 0.3, 0.0)),
        },
    ),
    "UR5": (
        "ur5",
        UR5_SCALE,
        (0.0, -0.6, 0.8, -0.4, 0.6, 0.0),
        {
            "reachable": ((0.8, -1.0, 1.4, -0.8, 1.0, 0.5), (0.0, 0.0, 0.0)),
            "near the wrist singularity": ((0.3, -0.9, 1.2, -0.6, 0.02, 0.3), (0.0, 0.0, 0.0)),
            "out of reach": ((0.0, -0.3, 0.3, 0.0, 0.5, 0.0), (0.4, 0.0, 0.3)),
        },
    ),
}
TARGETS = tuple(dict.fromkeys(k for r in ROBOTS.values() for k in r[3]))


def position_step(robot: sc.Robot, theta, T_d, damping: float) -> np.ndarray:
    """One damped least-squares step for the tool origin only: Δθ = J_vᵀ(J_v J_vᵀ + λ²I)⁻¹(p_d − p), J_v the
    rows of jacobian_tool that give ṗ. With more joints than the 3 (or 2) coordinates asked for, this is the
    smallest step that does the job: redundancy."""
    T = robot.fk(theta)
    Jv = sc.jacobian_tool(robot.home, robot.screws, theta)[3:]
    e = T_d[:3, 3] - T[:3, 3]
    return Jv.T @ np.linalg.solve(Jv @ Jv.T + (damping**2 + 1e-12) * np.eye(3), e)


def iterates(robot: sc.Robot, solver: str, T_d, theta0, damping: float, count: int = ITERATIONS):
    """θ_0 … θ_count, one solver iteration each (ik_body / ik_space with max_iterations = 1), and the error
    |V_b| of each, V_b = log(T(θ_k)⁻¹ T_d) (the tool position's error for the position-only solver)."""
    thetas = [np.asarray(theta0, dtype=float)]
    for _ in range(count):
        th = thetas[-1]
        if solver.startswith("body"):
            th = sc.ik_body(robot.body_screws, robot.home, T_d, th, max_iterations=1, damping=damping).theta
        elif solver.startswith("space"):
            th = sc.ik_space(robot.screws, robot.home, T_d, th, max_iterations=1, damping=damping).theta
        else:
            th = th + position_step(robot, th, T_d, damping)
        thetas.append(th)
    thetas = np.array(thetas)
    T = robot.fk(thetas)
    if solver.startswith("position"):
        errors = np.linalg.norm(T_d[:3, 3] - T[:, :3, 3], axis=-1)
    else:
        errors = np.linalg.norm(sc.log_se3(sc.inv_se3(T) @ T_d), axis=-1)
    return thetas, errors


def _planar_params(rng, singular_ok: bool = False) -> dict:
    while True:
        p = {"L": rp.integers(rng, 1, 2), "theta": np.array([rp.choice(rng, QUARTERS) for _ in range(3)])}
        if singular_ok or abs(math.sin(p["theta"][1])) > 0.5:  # θ₂ = 0 or π: the joints on one line
            return p


def _arm_text(p) -> str:
    return planar_3r_text(p["L"], p["theta"], screws=True)


class ErrorTwist(Exercise):
    key = "error-twist"
    title = "The error twist"
    labels = TWIST

    def params(self, rng):
        p = _planar_params(rng, singular_ok=True)
        p["d"] = np.append(rp.integers(rng, -1, 1, 2, nonzero=True), 0.0)
        return p

    def poses(self, p):
        S, M = planar_3r(p["L"])
        T = sc.fk_space(M, S, p["theta"])
        return T, translation(p["d"]) @ T  # the target: the tool's pose moved by d, not turned

    def prompt(self, p):
        T, T_d = self.poses(p)
        return (
            _arm_text(p) + f" Its tool is at $$T = {mat(T)}.$$ The target $T_d$ has the same orientation, with its "
            f"origin at ${vec(T_d[:3, 3])}$. Find the error twist $V_b = \\log(T^{{-1}}T_d)$, in tool coordinates."
        )

    def answer(self, p):
        T, T_d = self.poses(p)
        return sc.log_se3(sc.inv_se3(T) @ T_d)

    def hint(self, p):
        return (
            r"With no turn, $T^{-1}T_d = (I,\ R^{\mathsf T}(p_d - p))$, a pure translation: its logarithm is "
            r"$(0,\ R^{\mathsf T}(p_d - p))$, the displacement written in the tool's axes."
        )

    def solution(self, p):
        T, T_d = self.poses(p)
        R, d = T[:3, :3], T_d[:3, 3] - T[:3, 3]
        return (
            f"$p_d - p = {vec(d)}$ in space axes; the tool's axes are the columns of $R = {mat(R)}$, so "
            f"$R^{{\\mathsf T}}(p_d - p) = {vec(R.T @ d)}$ and $V_b = {vec(self.answer(p))}$."
        )


class NewtonStep(Exercise):
    key = "newton-step"
    title = "One Newton–Raphson step"
    labels = (r"\Delta\theta_1", r"\Delta\theta_2", r"\Delta\theta_3")
    angles = (0, 1, 2)

    def params(self, rng):
        while True:
            p = _planar_params(rng)
            p["V"] = np.array([0.0, 0.0, rp.nonzero_int(rng, -1, 1), *rp.integers(rng, -2, 2, 2), 0.0])
            if np.all(np.abs(self.answer(p)) > 1e-9) or np.count_nonzero(np.round(self.answer(p), 9)) >= 2:
                return p

    def prompt(self, p):
        return (
            _arm_text(p) + f" The error twist, written in the space frame, is $V_s = {vec(p['V'])}$. Newton–Raphson "
            r"takes the step $\Delta\theta$ with $J_s(\theta)\,\Delta\theta = V_s$. Find it (rad; fractions such as "
            "`1/3` are accepted)."
        )

    def answer(self, p):
        S, _ = planar_3r(p["L"])
        J = sc.jacobian_space(S, p["theta"])
        return np.linalg.solve(J[[2, 3, 4]], p["V"][[2, 3, 4]])  # the planar rows (ω_z, v_x, v_y)

    def hint(self, p):
        return (
            r"Column $i$ of $J_s$ is $(0, 0, 1, q_{i,y}, -q_{i,x}, 0)$ with $q_i$ joint $i$'s current position. Three "
            r"rows are not zero: $\sum\Delta\theta_i = \omega_z$, $\sum q_{i,y}\Delta\theta_i = v_x$ and "
            r"$-\sum q_{i,x}\Delta\theta_i = v_y$. Solve them."
        )

    def solution(self, p):
        S, _ = planar_3r(p["L"])
        J = sc.jacobian_space(S, p["theta"])
        q = sc.screw_axis(J.T).point
        return (
            f"The joints are at ${vec(q[0][:2])}$, ${vec(q[1][:2])}$, ${vec(q[2][:2])}$, so the three rows are "
            f"$$\\begin{{bmatrix}} 1 & 1 & 1 \\\\ {num(q[0][1])} & {num(q[1][1])} & {num(q[2][1])} \\\\ "
            f"{num(-q[0][0])} & {num(-q[1][0])} & {num(-q[2][0])} \\end{{bmatrix}}\\Delta\\theta = "
            f"{vec(p['V'][[2, 3, 4]])}^{{\\mathsf T}},$$ and $\\Delta\\theta = {vec(self.answer(p))}$."
        )


class NullSpaceRates(Exercise):
    key = "redundancy"
    title = "Redundancy: turning the tool about its own origin"

    def params(self, rng):
        while True:
            p = _planar_params(rng)
            if abs(math.sin(p["theta"][2])) < 0.5:  # θ₃ = 0 or π: the last two joints cannot turn the tool alone
                continue
            a = self.answer(p)
            if abs(a[1]) > 1e-9 or abs(a[2]) > 1e-9:
                return p

    def prompt(self, p):
        return (
            _arm_text(p) + " Only the tool's position is asked for, so three joints serve two coordinates: one "
            "direction of joint rates moves nothing but the tool's orientation. Find the rates "
            r"$\dot\theta = (1, \dot\theta_2, \dot\theta_3)$ (rad/s) that keep the tool origin still."
        )

    def answer(self, p):
        S, M = planar_3r(p["L"])
        Jv = sc.jacobian_tool(M, S, p["theta"])[[3, 4]]  # (ṗ_x, ṗ_y)
        rest = np.linalg.solve(Jv[:, 1:], -Jv[:, 0])
        return np.concatenate([[1.0], rest])

    def hint(self, p):
        return (
            r"The tool origin moves at $\dot p = \sum_i \dot\theta_i\,\hat z\times(p - q_i)$. Set both components to "
            r"zero with $\dot\theta_1 = 1$: two equations for $\dot\theta_2$ and $\dot\theta_3$."
        )

    def solution(self, p):
        S, M = planar_3r(p["L"])
        T, J = sc.fk_jacobian_space(M, S, p["theta"])
        r = T[:3, 3] - sc.screw_axis(J.T).point
        cols = [np.cross([0.0, 0.0, 1.0], ri)[:2] for ri in r]
        return (
            f"With $p - q_i = {vec(r[0][:2])}, {vec(r[1][:2])}, {vec(r[2][:2])}$ the columns "
            f"$\\hat z\\times(p - q_i)$ are ${vec(cols[0])}, {vec(cols[1])}, {vec(cols[2])}$. Solving "
            f"${vec(cols[0])} + \\dot\\theta_2{vec(cols[1])} + \\dot\\theta_3{vec(cols[2])} = 0$ gives "
            f"$\\dot\\theta = {vec(self.answer(p))}$ rad/s: the tool turns at "
            f"${num(self.answer(p).sum())}$ rad/s about its own origin."
        )


class InverseKinematics(Lesson):
    id = "inverse-kinematics"
    number = 11
    title = "Inverse kinematics: Newton on the error twist"
    summary = (
        "Joint angles for a given tool pose: Newton–Raphson on log(T⁻¹T_d), damping near singularities, redundancy."
    )
    needs = ("exponential", "jacobian", "singularities")
    exercises = (ErrorTwist(), NewtonStep(), NullSpaceRates())
    play_once = True
    duration = ITERATIONS * 0.3
    camera = ((2.5, -4.5, 3.5), (1.0, 0.5, 0.5))
    text = r"""
Forward kinematics gives the tool's pose for given joint angles ({lesson:poe}). Inverse kinematics asks the
opposite: which angles put the tool at a desired pose $T_d$? There may be several answers, one, or none, and
in general no formula: we iterate.

### The error twist

At the current guess $\theta$ the tool is at $T(\theta)$. The displacement still to go, written in the tool
frame, is $T^{-1}T_d$, and its logarithm ({lesson:exponential}) is the **error twist**

$$V_b = \log\big(T(\theta)^{-1}\,T_d\big).$$

It is the body twist that would carry the tool onto the target in one second, and it is zero exactly when
the target is reached.

### Newton–Raphson

For a small change $\Delta\theta$ the tool moves by the body twist $J_b(\theta)\,\Delta\theta$
({lesson:jacobian}). Ask it to be the error twist, and repeat:

$$J_b(\theta)\,\Delta\theta = V_b, \qquad \theta \leftarrow \theta + \Delta\theta .$$

Near a solution each step roughly squares the error (it converges quadratically); far from one it may
wander or jump to another solution. In the space frame the same step is $J_s\,\Delta\theta = V_s$ with
$V_s = \mathrm{Ad}_T V_b$: `ik_body` and `ik_space` do one or the other.

### Damped least squares near singularities

At a singular pose ({lesson:singularities}) $J_b$ cannot be inverted, and near one the step
$J_b^{-1}V_b$ becomes huge. The damped step

$$\Delta\theta = \big(J_b^{\mathsf T}J_b + \lambda^2 I\big)^{-1}J_b^{\mathsf T}\,V_b$$

trades a little accuracy for safety: directions the arm can barely move in are taken slowly. screwcore's
solvers use $\lambda^2 = \delta^2\min(1, |V_b|) + 0.1\,|V_b|^2$, so the damping fades as the error does and the
last steps are plain Gauss–Newton, and they cap each step at 1 rad. An unreachable target is then approached
as closely as the arm can, instead of sending the joints spinning.

### Redundancy

When there are more joints than coordinates to reach, say the planar 3R asked only for a position, the
equations have a whole family of solutions. The least-squares step $\Delta\theta = J^{+}e$ is the smallest one,
and any rates in the null space of $J$ can be added without moving the tool:

$$\Delta\theta = J^{+}e + (I - J^{+}J)\,z \quad \text{for any } z .$$

### In the scene

Drag the target frame (the handle) or pick a target. The arm starts from where it stands and follows one
iteration at a time: tick *play*, or press *step*; *time* scrubs through the iterations. The grey curve is the
tool's path over the iterations, and the plot shows $\log_{10}$ of the error per iteration: watch it
plunge near the end (quadratic convergence). Near the singular pose raise the damping $\delta$ and compare;
try the target out of reach; switch to *position only* on the planar arm and the orientation is left free.
The UR5 is drawn {scale}× enlarged.
""".replace("{scale}", f"{UR5_SCALE:g}")

    def build(self):
        self.robot_choice = self.dropdown("robot", tuple(ROBOTS))
        self.target_choice = self.dropdown("target", TARGETS)
        self.solver = self.dropdown("solver", SOLVERS)
        self.damping = self.slider("damping δ", 0.0, 0.5, 0.01, 0.01, hint="λ² = δ² min(1, |V|) + 0.1 |V|²")
        self.step_button = self.button("step", self.step, hint="one more iteration")
        self.reset_button = self.button("start from home", self.reset, hint="start again from θ = 0")
        self.values = self.readout()
        self.plot = self.gui.add_uplot(
            (np.arange(ITERATIONS + 1, dtype=float), np.zeros(ITERATIONS + 1)),
            ({"label": "iteration"}, {"label": "log10 |error|", "stroke": "#d62728", "width": 2}),
            title="error per iteration (log10)",
            scales={"x": {"time": False, "range": (0.0, float(ITERATIONS))}, "y": {"range": (-16.0, 1.0)}},
            aspect=1.8,
        )
        self._gui_handles.append(self.plot)
        self.models = {}
        for key, (name, scale, start, _) in ROBOTS.items():
            slug = key.replace(" ", "_")
            robot = sc.load_robot(name)
            drawn = robot.scaled(scale)
            self.models[key] = {
                "root": self.scene.add_frame(self.name(slug), show_axes=False),
                "robot": robot,
                "scale": scale,
                "start": np.array(start),
                "chain": ChainView(self.scene, self.name(slug, "chain"), drawn),
                "target": FrameView(self.scene, self.name(slug, "target"), "T_d", axes_length=0.3 * scale),
                "path": PolylineView(self.scene, self.name(slug, "path"), palette.GREY, thickness=3.0),
            }
            self.models[key]["chain"].ellipsoid_visible = False
            handle = self.scene.add_transform_controls(
                self.name(slug, "drag"), scale=0.4 * scale, depth_test=False, disable_rotations=key == "planar 3R"
            )
            handle.on_update(self._guard(lambda event, key=key: self.dragged(key, event.target)))
            self.models[key]["drag"] = handle
        self._key = self._target_name = None
        self._cache_key = None

    # -- the target and the iterations --------------------------------------------------------------------------
    def preset(self, key: str) -> np.ndarray:
        robot = self.models[key]["robot"]
        targets = ROBOTS[key][3]
        theta, shift = targets.get(self.target_choice.value, next(iter(targets.values())))
        return translation(shift) @ robot.fk(np.array(theta, dtype=float))

    def set_target(self, key: str, T_d: np.ndarray, start, move_handle: bool = True) -> None:
        """Aim at T_d, starting the iterations from `start`; draw the target (in the enlarged picture)."""
        m = self.models[key]
        m["target_T"], m["start"] = T_d, np.asarray(start, dtype=float)
        drawn = T_d.copy()
        drawn[:3, 3] *= m["scale"]
        m["target"].update(drawn)
        if move_handle:
            m["drag"].position = tuple(drawn[:3, 3])
            m["drag"].wxyz = tuple(quaternions.wxyz(drawn[:3, :3]))

    def dragged(self, key: str, handle) -> None:
        """The target was dragged: the arm goes on from where it stands now."""
        with self.lock:
            if self.closed or key != self.robot_choice.value:
                return
            m = self.models[key]
            q = np.concatenate([np.asarray(handle.wxyz, dtype=float), np.zeros(4)])  # a dual quaternion, no shift
            T_d = sc.dualquat_to_se3(q / np.linalg.norm(q))
            T_d[:3, 3] = np.asarray(handle.position, dtype=float) / m["scale"]
            self.set_target(key, T_d, self.current(), move_handle=False)
        self.time_slider.value = 0.0
        self.refresh()

    def solve(self):
        """The iterates for the current robot, target, solver and damping (recomputed when one changes)."""
        key = self.robot_choice.value
        m = self.models[key]
        cache = (key, self.solver.value, float(self.damping.value), m["target_T"].tobytes(), m["start"].tobytes())
        if cache != self._cache_key:
            m["thetas"], m["errors"] = iterates(
                m["robot"], self.solver.value, m["target_T"], m["start"], self.damping.value
            )
            self._cache_key = cache
        return m["thetas"], m["errors"]

    def iteration(self) -> int:
        return int(round(self.t * ITERATIONS))

    def current(self) -> np.ndarray:
        thetas, _ = self.solve()
        return thetas[min(self.iteration(), ITERATIONS)]

    def step(self) -> None:
        self.time_slider.value = min(1.0, (self.iteration() + 1) / ITERATIONS)

    def reset(self) -> None:
        m = self.models[self.robot_choice.value]
        m["start"] = np.zeros(m["robot"].dof)
        self.time_slider.value = 0.0

    def update(self):
        key = self.robot_choice.value
        if key != self._key:  # a new robot starts from its own start pose
            self._key, self._target_name = key, self.target_choice.value
            self.set_target(key, self.preset(key), ROBOTS[key][2])
        elif self.target_choice.value != self._target_name:  # a new target: on from where the arm stands
            now = self.current()
            self._target_name = self.target_choice.value
            self.set_target(key, self.preset(key), now)
            if self.t > 0:
                self.time_slider.value = 0.0  # its callback redraws
                return
        for k, m in self.models.items():
            m["root"].visible = k == key
            m["drag"].visible = k == key
        m = self.models[key]
        thetas, errors = self.solve()
        k = min(self.iteration(), ITERATIONS)
        state = m["chain"].update(thetas[k])
        m["path"].update(
            m["robot"].fk(thetas[: k + 1])[:, :3, 3] * m["scale"] if k else np.zeros((2, 3)), visible=k > 0
        )
        self.plot.data = (np.arange(k + 1, dtype=float), np.log10(np.maximum(errors[: k + 1], 1e-16)))
        done = np.flatnonzero(errors < 1e-9)
        verdict = (
            f"reached ($|e| < 10^{{-9}}$) after {int(done[0])} iterations"
            if len(done)
            else f"not reached in {ITERATIONS} iterations: the closest is $|e| = {num(errors.min(), 4)}$"
        )
        kind = "position error $|p_d - p|$" if self.solver.value.startswith("position") else "$|V_b|$"
        T = m["robot"].fk(thetas[k])
        self.show(
            self.values,
            f"iteration ${k}$ of ${ITERATIONS}$: {kind} $= {num(errors[k], 6)}$  \n"
            f"$\\theta = {vec(thetas[k], 3)}$ rad  \n"
            f"$V_b = \\log(T^{{-1}}T_d) = {vec(sc.log_se3(sc.inv_se3(T) @ m['target_T']), 3)}$  \n"
            f"{verdict}; $\\sigma_{{\\min}}(J_s) = {num(state.sigma_min, 4)}$",
        )
