"""Lesson 20: parallel mechanisms — the Stewart platform's legs as zero-pitch wrenches, and its singularities."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.course._kinematics import yaw_pose
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import WRENCH, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, FrameView, PolylineView, ScrewAxesView, ScrewAxisView, WrenchView, palette

DESIGN = sc.stewart_platform()
NEAR_SINGULAR = 0.02  # a platform twist counts as "nearly free" when σ_min < 2 % of σ_max
SINGULAR_CONDITION = 1e9
FORCE_SCALE = 0.004  # m per N for the leg-force arrows
MAX_ARROW = 1.5  # m: longer force arrows are clipped (the forces themselves are shown in the readout)

# Integer directions with integer lengths: leg vectors students can normalise by hand.
PYTHAGOREAN = ((0, 0, 2), (1, 2, 2), (2, 1, 2), (2, 2, 1), (0, 3, 4), (3, 0, 4), (2, 3, 6), (3, 2, 6), (2, 6, 3))


def _leg_vector(rng) -> np.ndarray:
    d = np.array(PYTHAGOREAN[rng.integers(len(PYTHAGOREAN))], dtype=float)
    d[:2] *= rng.choice([-1.0, 1.0], 2)
    return d


def _one_leg(b, p):
    """Six copies of one leg (base point b, platform point p): screwcore's Stewart functions take six legs."""
    return np.tile(b, (6, 1)), np.tile(p, (6, 1))


class LegLength(Exercise):
    key = "leg-length"
    title = "Inverse kinematics of one leg"

    def params(self, rng):
        p = rp.integers(rng, -1, 1)
        p[2] = 0.0
        d = _leg_vector(rng)  # the leg vector P - b, of integer length
        t = np.array([*rp.integers(rng, -1, 1, 2), d[2]])  # so that b lies on the base plane z = 0
        yaw = rp.choice(rng, [0.0, 90.0, 180.0, -90.0])
        P = yaw_pose(yaw, t)[:3, :3] @ p + t
        return {"p": p, "t": t, "yaw": yaw, "b": np.round(P - d, 12) + 0.0}

    def prompt(self, p):
        return (
            f"A leg joins the base point $b = {vec(p['b'])}$ to the platform point $a = {vec(p['p'])}$ (platform "
            f"frame). The platform is turned by {num(p['yaw'])}° about the vertical $z$ axis and its origin is at "
            f"$p = {vec(p['t'])}$. How long (m) is the leg?"
        )

    def answer(self, p):
        return np.float64(sc.leg_lengths(*_one_leg(p["b"], p["p"]), yaw_pose(p["yaw"], p["t"]))[0])

    def hint(self, p):
        return r"The platform point sits at $\bar a = Ra + p$ in the base frame; the leg length is $l = |\bar a - b|$."

    def solution(self, p):
        P = yaw_pose(p["yaw"], p["t"])[:3, :3] @ p["p"] + p["t"]
        return (
            f"$\\bar a = Ra + p = {vec(P)}$, $\\bar a - b = {vec(P - p['b'])}$, so $l = |\\bar a - b| = "
            f"{num(self.answer(p))}$ m."
        )


class LegWrench(Exercise):
    key = "leg-wrench"
    title = "A leg as a zero-pitch wrench"
    labels = WRENCH
    unit = True

    def params(self, rng):
        b = rp.integers(rng, -2, 2)
        b[2] = 0.0
        return {"b": b, "P": b + np.abs(_leg_vector(rng)) * [rng.choice([-1, 1]), rng.choice([-1, 1]), 1]}

    def prompt(self, p):
        return (
            f"A Stewart-platform leg runs from $b = {vec(p['b'])}$ on the base to $\\bar a = {vec(p['P'])}$ on the "
            "platform (both in the base frame). Find the unit wrench $\\$ = (m, f)$ it applies to the platform when "
            "it pushes with 1 N (moments about the base origin)."
        )

    def answer(self, p):
        return sc.stewart_legs(*_one_leg(p["b"], p["P"]), np.eye(4)).wrenches[0]

    def hint(self, p):
        return (
            r"The leg can only push along its own line, with unit direction $u = (\bar a - b)/|\bar a - b|$; a force "
            r"along "
            r"a line through $b$ has moment $b\times u$ about the origin: $\$ = (b\times u,\ u)$."
        )

    def solution(self, p):
        d = p["P"] - p["b"]
        u = d / np.linalg.norm(d)
        return (
            f"$u = {vec(d)}/{num(np.linalg.norm(d))} = {vec(u)}$ and $b\\times u = {vec(np.cross(p['b'], u))}$, "
            f"so $\\$ = {vec(self.answer(p))}$ (pitch $0$: $m\\cdot f = 0$)."
        )


class LegRate(Exercise):
    key = "leg-rate"
    title = "How fast a leg extends"

    def params(self, rng):
        b = rp.integers(rng, -2, 2)
        b[2] = 0.0
        while True:
            P = b + np.abs(_leg_vector(rng)) * [rng.choice([-1, 1]), rng.choice([-1, 1]), 1]
            p = {"b": b, "P": P, "V": rp.integers(rng, -2, 2, 6, nonzero=True)}
            if abs(self.answer(p)) > 1e-9:  # a twist reciprocal to the leg leaves it as long as it was
                return p

    def prompt(self, p):
        return (
            f"A leg runs from $b = {vec(p['b'])}$ to the platform point now at $\\bar a = {vec(p['P'])}$. The platform "
            f"moves with the spatial twist $V = {vec(p['V'])}$. At what rate $\\dot l$ (m/s) does the leg extend?"
        )

    def answer(self, p):
        L = sc.line_matrix(*_one_leg(p["b"], p["P"]), np.eye(4))
        return np.float64((L.T @ p["V"])[0])

    def hint(self, p):
        return (
            r"$\dot l = u\cdot v_{\bar a}$ with $v_{\bar a} = v + \omega\times\bar a$; equivalently $\dot l = \$\circ "
            r"V = "
            r"(b\times u)\cdot\omega + u\cdot v$, the reciprocal product of the leg's unit wrench with the twist."
        )

    def solution(self, p):
        d = p["P"] - p["b"]
        u = d / np.linalg.norm(d)
        vP = sc.point_velocity(p["V"], p["P"])
        return (
            f"$u = {vec(u)}$, $v_{{\\bar a}} = {vec(vP)}$, so $\\dot l = u\\cdot v_{{\\bar a}} = "
            f"{num(self.answer(p))}$ m/s."
        )


LEG_TYPES = {"UPS": (2, 1, 3), "SPS": (3, 1, 3), "RPS": (1, 1, 3), "PUS": (1, 2, 3), "RRS": (1, 1, 3)}
PLANAR_LEGS = {"RRR": (1, 1, 1), "RPR": (1, 1, 1), "PRR": (1, 1, 1)}


class Mobility(Exercise):
    key = "mobility"
    title = "Counting freedoms"

    def params(self, rng):
        while True:
            spatial = bool(rng.random() < 0.7)
            types = LEG_TYPES if spatial else PLANAR_LEGS
            name = list(types)[rng.integers(len(types))]
            p = {"spatial": spatial, "leg": name, "k": int(rng.choice([2, 3, 4, 6] if spatial else [2, 3]))}
            if self.answer(p) != 0:  # a count of 0 is a guess away
                return p

    def count(self, p):
        freedoms = (LEG_TYPES if p["spatial"] else PLANAR_LEGS)[p["leg"]]
        return 2 + 2 * p["k"], 3 * p["k"], list(freedoms) * p["k"]

    def prompt(self, p):
        where = "in space" if p["spatial"] else "in the plane"
        return (
            f"A platform is carried above the ground {where} by {p['k']} identical {p['leg']} legs (each leg: "
            "three joints in that order from the ground, two moving links between them). How many degrees of "
            "freedom (dof) does the Grübler–Kutzbach count give?"
        )

    def answer(self, p):
        n, _, freedoms = self.count(p)
        return np.float64(sc.mobility(n, freedoms, spatial=p["spatial"]))

    def hint(self, p):
        lam = 6 if p["spatial"] else 3
        return (
            f"$\\mathrm{{dof}} = \\lambda(\\text{{links}} - 1 - \\text{{joints}}) + \\sum f_i$ with $\\lambda = "
            f"{lam}$; "
            "the links include the ground and the platform. R and P have 1 freedom, U 2, S 3."
        )

    def solution(self, p):
        n, j, freedoms = self.count(p)
        lam = 6 if p["spatial"] else 3
        return (
            f"links $= 2 + 2\\cdot{p['k']} = {n}$, joints $= 3\\cdot{p['k']} = {j}$, $\\sum f_i = {sum(freedoms)}$: "
            f"$\\mathrm{{dof}} = {lam}({n} - 1 - {j}) + {sum(freedoms)} = {num(self.answer(p))}$."
        )


class StewartPlatform(Lesson):
    id = "stewart-platform"
    number = 20
    title = "Parallel mechanisms: the Stewart platform"
    summary = "Six legs, six zero-pitch wrenches: statics by one 6×6 matrix, and what happens when it turns singular."
    needs = ("lines-brackets", "power-reciprocity", "statics")
    exercises = (LegLength(), LegWrench(), LegRate(), Mobility())
    camera = ((2.8, -3.4, 2.4), (0.0, 0.0, 0.6))
    text = r"""
A **Stewart–Gough platform** carries a moving platform on six legs. Where a serial arm's joints give twists, a
parallel platform's legs give wrenches: its statics and its velocities both come from one $6\times6$ matrix of
lines.

### Each leg is a line

Each leg has a universal joint at the base, a prismatic actuator and a spherical joint at the platform (U-P-S).
The spherical joint passes only a force through its centre, and the universal joint lets the leg swing freely
across its line, so that force must lie along the leg: with the actuator force $f_i$, leg $i$ applies the
**zero-pitch wrench** $f_i\,\$_i$, where

$$\$_i = (b_i\times u_i,\ u_i), \qquad u_i = \frac{\bar a_i - b_i}{l_i}, \qquad \bar a_i = R a_i + p .$$

$b_i$ is the base point, $a_i$ the platform point in the platform frame, $\bar a_i$ the same point in the base frame
for the platform pose $T = (R, p)$, and $l_i = |\bar a_i - b_i|$ the leg length: inverse kinematics is just this
distance.

### The line matrix

The six unit wrenches are the columns of the **line matrix** $L = [\,\$_1 \cdots \$_6\,]$:

$$F = L f \quad\text{(statics)}, \qquad \dot l = L^{\mathsf T} V \quad\text{(kinematics)}.$$

The second line is reciprocity ({lesson:power-reciprocity}): a leg extends at
$\dot l_i = \$_i\circ V = (b_i\times u_i)\cdot\omega + u_i\cdot v$, the power its unit force would deliver on the
platform twist $V$. A serial arm has twists as the columns of its Jacobian; a parallel platform has wrenches as
the columns of its line matrix. Example: at the demo design's home pose (base radius $r_b = 1$ m, platform radius
$r_p = 0.6$ m, height 1 m) every leg is 1.2003 m long with $u_z = 1/1.2003$; holding 100 N at the platform centre,
the six legs share the load equally, $6fu_z = 100$, so $f = 20.005$ N each.

### Singularities

When the six leg lines become dependent, $\det L = 0$:

$$L^{\mathsf T}V = 0 \quad \text{for some twist } V \ne 0 .$$

The platform can then move (to first order) with all legs locked, and some wrenches can no longer be balanced by
any leg forces; near there the forces needed grow like $1/\sigma_{\min}(L)$. For the demo design this happens
whenever the platform is **level** (no roll, no pitch) and turned by $\pm90°$ about the vertical, at every height
and every sideways offset. If it is also **centred** ($x = y = 0$), the free twist is a screw about the vertical
axis through the centre, of pitch $\mp r_b r_p\cos\beta/z$ ($\beta = 40°$ here, $z$ the height); shifted sideways,
the free screw tilts (at $x = 0.2$ m it leans by 11° and its pitch is $-0.442$ m/rad at $z = 1$). Roll or pitch
the platform and the singularity at $\pm90°$ goes away: at yaw $90°$ with a roll of $10°$, $\det L \approx
-2.3\times10^{-3}$.

### Counting freedoms

The Grübler–Kutzbach count, with $\lambda = 6$ in space, gives for 14 links (ground, platform, two per leg), 18
joints and $\sum f_i = 6(2 + 1 + 3) = 36$:

$$\mathrm{dof} = \lambda(\text{links} - 1 - \text{joints}) + \sum_i f_i = 6(14 - 1 - 18) + 36 = 6 .$$

With S-P-S legs it gives 12, six of them idle spins of the legs about their own lines.

### In the scene

The legs are coloured by their force (blue pushes, red pulls), with arrows at the platform; the load (weight and
side force at the platform centre) is drawn in red. Turn the *yaw* towards $90°$ with the platform level: the
determinant falls, the condition number and the leg forces explode, and within 2 % of singular the nearly free
twist appears as a screw axis. Add a little roll and the singularity is gone; shift the platform and watch the
free screw tilt. Tick *leg lines* to see the six wrench axes extended through space.
"""

    def build(self):
        self.x = self.slider("platform x (m)", -0.4, 0.4, 0.02, 0.0)
        self.y = self.slider("platform y (m)", -0.4, 0.4, 0.02, 0.0)
        self.z = self.slider("platform height z (m)", 0.6, 1.6, 0.02, 1.0)
        self.roll = self.slider("roll about x (°)", -30.0, 30.0, 1.0, 0.0)
        self.pitch = self.slider("pitch about y (°)", -30.0, 30.0, 1.0, 0.0)
        self.yaw = self.slider("yaw about z (°)", -120.0, 120.0, 1.0, 0.0)
        self.weight = self.slider("load: weight (N)", 0.0, 200.0, 5.0, 100.0)
        self.side = self.slider("load: side force along x (N)", -100.0, 100.0, 5.0, 0.0)
        self.lines = self.checkbox("leg lines", False, hint="the six zero-pitch wrench axes, extended")
        self.values = self.readout()
        self.base = PolylineView(self.scene, self.name("base"), palette.GREY, thickness=4.0)
        self.base.update(np.concatenate([DESIGN.base_points, DESIGN.base_points[:1]]))
        self.platform = PolylineView(self.scene, self.name("platform"), palette.BLACK, thickness=4.0)
        self.frame = FrameView(self.scene, self.name("platform-frame"), "platform", axes_length=0.3)
        self.legs = self.scene.add_line_segments(
            self.name("legs"), np.zeros((6, 2, 3)), np.zeros((6, 2, 3), np.uint8), thickness=0.03
        )
        self.forces = ArrowsView(self.scene, self.name("leg-forces"), palette.PURPLE, 0.012, 0.035, 0.07)
        self.load = WrenchView(self.scene, self.name("load"), scale=0.005, line_length=1.5)
        self.leg_axes = ScrewAxesView(
            self.scene,
            self.name("leg-lines"),
            6,
            length=5.0,
            arrow_length=0.3,
            units=("N", "N·m", "m"),
            magnitude_names=("|f|", "|m|"),
            labels=False,
        )
        self.free = ScrewAxisView(self.scene, self.name("free-twist"), name="nearly free twist", length=3.0)

    def pose(self) -> np.ndarray:
        w = np.radians([self.roll.value, self.pitch.value, self.yaw.value])
        T = np.eye(4)
        T[:3, :3] = (
            sc.exp_so3(np.array([0.0, 0.0, w[2]]))
            @ sc.exp_so3(np.array([0.0, w[1], 0.0]))
            @ sc.exp_so3(np.array([w[0], 0.0, 0.0]))
        )
        T[:3, 3] = (self.x.value, self.y.value, self.z.value)
        return T

    def update(self):
        T = self.pose()
        b, p = DESIGN.base_points, DESIGN.platform_points
        legs = sc.stewart_legs(b, p, T)
        measure = sc.singularity_measure(b, p, T)
        centre = T[:3, 3]
        load_force = np.array([self.side.value, 0.0, -self.weight.value])
        load = sc.wrench_from_force(load_force, centre)
        self.load.visible = bool(np.any(load_force))
        if np.any(load_force):
            self.load.update(load, centre, load_force)
        singular = measure.condition > SINGULAR_CONDITION
        f = np.zeros(6) if singular else sc.actuator_forces(b, p, T, -load)
        self.frame.update(T)
        self.platform.update(np.concatenate([legs.end, legs.end[:1]]))
        self.legs.points = np.stack([legs.start, legs.end], axis=1)
        push, pull = np.array(palette.BLUE), np.array(palette.RED)
        colors = np.where((f >= 0)[:, None], push, pull) if not singular else np.tile(palette.BLACK, (6, 1))
        self.legs.colors = np.repeat(colors[:, None, :], 2, axis=1).astype(np.uint8)
        arrows = FORCE_SCALE * f[:, None] * legs.directions
        long = np.linalg.norm(arrows, axis=-1, keepdims=True)
        arrows = np.where(long > MAX_ARROW, arrows * MAX_ARROW / np.maximum(long, 1e-12), arrows)
        self.forces.update(legs.end, arrows, visible=not singular)
        self.leg_axes.visible = self.lines.value
        self.leg_axes.update(sc.screw_axis(sc.wrench_to_twist(legs.wrenches)), anchors=legs.start)
        free = sc.reciprocal_twists(legs.wrenches, tol=NEAR_SINGULAR)
        self.free.visible = len(free) > 0
        if len(free):
            self.free.update(sc.screw_axis(free[0]), anchor=centre)
        m = sc.mobility(14, [2, 1, 3] * 6)
        forces = (
            "the pose is singular: no leg forces balance the load" if singular else f"leg forces $f = {vec(f, 1)}$ N"
        )
        self.show(
            self.values,
            f"leg lengths $l = {vec(legs.lengths, 3)}$ m  \n{forces}  \n"
            f"$\\det L = {num(measure.determinant, 4)}$, condition number ${num(measure.condition, 1)}$  \n"
            + (
                f"nearly free twist: pitch ${num(sc.pitch(free[0]), 3)}$ m/rad  \n"
                if len(free)
                else "no twist is nearly reciprocal to all six legs  \n"
            )
            + f"Grübler–Kutzbach mobility (U-P-S legs): $M = {m}$",
        )
