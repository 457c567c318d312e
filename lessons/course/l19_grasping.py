"""Lesson 19: grasping — contact wrenches, friction cones, form and force closure."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import WRENCH, num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, PointsView, PolylineView, palette

HALF = 0.5  # the scene's object: a cube of side 1 m centred on the origin
LENGTH = 0.5  # characteristic length for the closure margin (moments / L)

# Contact points on the cube and inward normals (into the object).
GRASPS = {
    "two fingers, opposite": ([[HALF, 0, 0], [-HALF, 0, 0]], [[-1, 0, 0], [1, 0, 0]]),
    "three fingers": ([[HALF, 0, 0], [-HALF, 0.25, 0], [-HALF, -0.25, 0]], [[-1, 0, 0], [1, 0, 0], [1, 0, 0]]),
    "four fingers": (
        [[HALF, 0, 0], [-HALF, 0.25, 0.2], [-HALF, -0.25, 0.2], [0, 0, -HALF]],
        [[-1, 0, 0], [1, 0, 0], [1, 0, 0], [0, 0, 1]],
    ),
    "seven fingers (form closure)": (
        [
            [HALF, 0.25, -0.25],
            [-HALF, 0, 0],
            [-0.25, HALF, 0],
            [-0.25, -HALF, -0.25],
            [-0.25, 0.25, HALF],
            [0.25, -0.25, -HALF],
            [0.25, HALF, -0.25],
        ],
        [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1], [0, -1, 0]],
    ),
}


def _face_contact(rng, side: float = 1.0):
    """A point on a face of the cube [-side, side]³ with in-face coordinates in {-side, 0, side}, and the
    inward normal of that face."""
    n = rp.axis(rng)
    c = rng.integers(-1, 2, 3).astype(float) * side
    c[np.abs(n) > 0.5] = -side * n[np.abs(n) > 0.5]  # on the face the inward normal n points away from
    return c, n


class FingerWrenches(Exercise):
    key = "net-wrench"
    title = "The wrench of frictionless fingers"
    labels = WRENCH

    def params(self, rng):
        while True:
            k = int(rng.integers(2, 4))
            contacts = [_face_contact(rng) for _ in range(k)]
            p = {
                "c": np.array([c for c, _ in contacts]),
                "n": np.array([n for _, n in contacts]),
                "alpha": rng.integers(1, 6, k).astype(float),
            }
            if np.any(np.round(self.answer(p), 9)):  # fingers that balance exactly: the answer would be 0
                return p

    def prompt(self, p):
        fingers = "; ".join(
            f"at $p_{i + 1} = {vec(c)}$ with inward normal $n_{i + 1} = {vec(n)}$ pushing with "
            f"$\\alpha_{i + 1} = {num(a)}$ N"
            for i, (c, n, a) in enumerate(zip(p["c"], p["n"], p["alpha"], strict=True))
        )
        return (
            f"Frictionless fingers touch a cube of side 2 m centred on the origin: {fingers}. "
            "Find the total wrench $F = (m, f)$ they apply to the cube (moments about the origin)."
        )

    def answer(self, p):
        return sc.grasp_map(p["c"], p["n"], "frictionless") @ p["alpha"]

    def hint(self, p):
        return (
            r"A frictionless finger can only push along the normal: its wrench is $\alpha_i(p_i\times n_i,\ n_i)$. "
            r"Add them: $F = G\alpha$, the grasp map $G$ having the fingers' unit wrenches $(p_i\times n_i, n_i)$ as "
            r"columns."
        )

    def solution(self, p):
        parts = ", ".join(
            f"$\\alpha_{i + 1}(p_{i + 1}\\times n_{i + 1}, n_{i + 1}) = {vec(sc.wrench_from_force(a * n, c))}$"
            for i, (c, n, a) in enumerate(zip(p["c"], p["n"], p["alpha"], strict=True))
        )
        return f"{parts}; the sum is $F = {vec(self.answer(p))}$."


class ConeEdge(Exercise):
    key = "cone-edge"
    title = "A force on the edge of the friction cone"
    labels = WRENCH

    def params(self, rng):
        c, n = _face_contact(rng)
        t = rp.axis(rng)
        while abs(t @ n) > 0.5:
            t = rp.axis(rng)
        return {"c": c, "n": n, "t": t, "fn": float(rng.integers(1, 6)), "mu": rp.choice(rng, [0.2, 0.4, 0.5, 0.8])}

    def force(self, p) -> np.ndarray:
        return p["fn"] * (p["n"] + p["mu"] * p["t"])

    def prompt(self, p):
        return (
            f"A finger with friction coefficient $\\mu = {num(p['mu'])}$ touches an object at $p = {vec(p['c'])}$, "
            f"where the inward normal is $n = {vec(p['n'])}$. It presses with normal force {num(p['fn'])} N and "
            f"drags sideways along $t = {vec(p['t'])}$ as hard as friction allows without slipping. "
            "Find the wrench it applies (moments about the origin)."
        )

    def answer(self, p):
        return sc.wrench_from_force(self.force(p), p["c"])

    def hint(self, p):
        return (
            r"On the edge of the cone the tangential part is $\mu$ times the normal part: "
            r"$f = f_n(n + \mu t)$. The wrench is $(p\times f,\ f)$."
        )

    def solution(self, p):
        f = self.force(p)
        return f"$f = {vec(f)}$ N and $p\\times f = {vec(np.cross(p['c'], f))}$, so $F = {vec(self.answer(p))}$."


class BalanceLoad(Exercise):
    key = "balance"
    title = "What the grasp must supply"
    labels = WRENCH

    def params(self, rng):
        return {
            "W": float(rng.integers(1, 11)),
            "pg": rp.integers(rng, -1, 1),
            "fe": rp.integers(rng, -3, 3, nonzero=True),
            "pe": rp.integers(rng, -2, 2, nonzero=True),
        }

    def prompt(self, p):
        return (
            f"A held object weighs {num(p['W'])} N (gravity along $-z$) with its centre of mass at "
            f"$p_g = {vec(p['pg'])}$, and a tool pushes on it with the force $f_e = {vec(p['fe'])}$ N at "
            f"$p_e = {vec(p['pe'])}$. Which wrench $F = G\\alpha$ must the fingers apply to keep it still?"
        )

    def answer(self, p):
        load = sc.wrench_from_force([0.0, 0.0, -p["W"]], p["pg"]) + sc.wrench_from_force(p["fe"], p["pe"])
        return -load

    def hint(self, p):
        return (
            r"Equilibrium: $G\alpha + F_{\text{ext}} = 0$. Write each load as a wrench $(q\times f,\ f)$, add "
            r"them, and change the sign."
        )

    def solution(self, p):
        wg = sc.wrench_from_force([0.0, 0.0, -p["W"]], p["pg"])
        we = sc.wrench_from_force(p["fe"], p["pe"])
        return (
            f"The weight gives ${vec(wg)}$, the tool ${vec(we)}$; the fingers must supply minus their sum, "
            f"$F = {vec(self.answer(p))}$."
        )


class Grasping(Lesson):
    id = "grasping"
    number = 19
    title = "Grasping: contact wrenches and closure"
    summary = "Each finger applies wrenches from a cone; a grasp holds against everything when they span all wrenches."
    needs = ("wrenches", "power-reciprocity", "screw-systems")
    exercises = (FingerWrenches(), ConeEdge(), BalanceLoad())
    camera = ((2.6, -3.2, 2.0), (0.0, 0.0, 0.0))
    grid = False  # the world grid would cut through the object
    text = r"""
A hand holds an object by pushing on it. Each finger can give only some wrenches, those of a cone; a grasp
holds against every load when the fingers' wrenches together reach every direction of wrench space.

### A finger's wrench

A finger touching the object at the point $p$ can only push, never pull. Let $n$ be the unit normal of the
surface at $p$, pointing **into** the object. A force $f$ there gives the object the wrench

$$F = (p\times f,\ f)$$

({lesson:wrenches}; moments about the object's origin).

### Contact models

Which forces are possible depends on the contact:

- **frictionless:** $f = \alpha\,n$ with $\alpha \ge 0$, one primitive wrench $(p\times n, n)$;
- **point contact with friction** (Coulomb, coefficient $\mu$): any $f$ in the friction cone, where $f_n = f\cdot n$
  is the normal part and $f_t$ the tangential rest, replaced here by a pyramid of $k$ edges
  $f_j = n + \mu(\cos\theta_j\,t_1 + \sin\theta_j\,t_2)$, $\theta_j = 2\pi j/k$, and their non-negative combinations;
- **soft finger:** friction plus a twisting moment about the normal, $|\tau| \le \gamma f_n$.

$$|f_t| \le \mu\,f_n .$$

### The grasp map

Put the primitive wrenches of all contacts side by side as the columns of the **grasp map** $G$. The fingers apply

$$F = G\alpha, \qquad \alpha_j \ge 0 .$$

Example: a finger at $p = (0.5, 0, 0)$ pressing along $n = (-1, 0, 0)$ with $\mu = 0.5$. The normal push gives
$(0, 0, 0,\ -1, 0, 0)$ per newton; the pyramid edge that also pulls along $+y$ is $f = (-1, 0.5, 0)$, whose moment
is $p\times f = (0, 0, 0.25)$, so its wrench is $(0, 0, 0.25,\ -1, 0.5, 0)$.

### Force closure and form closure

A grasp is in **force closure** when it can balance *every* external wrench:

$$\text{for every } F_{\text{ext}}: \quad G\alpha = -F_{\text{ext}} \ \text{ for some } \alpha \ge 0 .$$

That holds exactly when the columns of $G$ have rank 6 and some strictly positive $\alpha$ gives $G\alpha = 0$: the
fingers can squeeze the object with no net effect, then add whatever is needed. **Form closure** is the same test
with frictionless contacts: the object is locked by geometry alone. Positively spanning $\mathbb{R}^6$ takes at
least 7 vectors, so form closure needs at least 7 contacts in space (4 in the plane). Two point contacts with
friction are never enough in space: every force they apply passes through $p_1$ or $p_2$, so none has a moment
about the line $p_1p_2$, and a torque about that line cannot be resisted. For opposite fingers, whose normals lie
along that line, soft fingers supply exactly that moment.

### How well: the Ferrari–Canny margin

The margin $\varepsilon$ is the radius of the largest ball about $0$ inside the convex hull of the primitive
wrenches (moments divided by a length, here $L_\varepsilon = 0.5$ m):

$$\varepsilon = \max\{r : |F| \le r \Rightarrow F \in \operatorname{conv}(G)\} .$$

With a total normal force of 1 N the grasp resists every wrench of norm up to $\varepsilon$.

### In the scene

The cube is green in force closure and grey otherwise. Grey arrows are the fingers' normal pushes, orange lines
the friction pyramids (opening outwards from the contacts). Start with two opposite fingers with friction (not
closed: the cube can spin about the line between them), then switch to soft fingers, or add a third finger. Set
$\mu = 0$ to see friction grasps fall apart; slide finger 1 along its face to change the geometry.
"""

    def build(self):
        self.grasp = self.dropdown("grasp", tuple(GRASPS), "two fingers, opposite")
        self.model = self.dropdown("contact model", sc.CONTACT_MODELS, "friction")
        self.mu = self.slider("friction μ", 0.0, 1.0, 0.05, 0.5)
        self.edges = self.slider("pyramid edges k", 3, 8, 1, 4)
        self.torsion = self.slider("soft-finger torsion γ (m)", 0.0, 0.1, 0.005, 0.03)
        self.offset = self.slider("slide finger 1 along its face (m)", -0.4, 0.4, 0.05, 0.0)
        self.values = self.readout()
        self.box = self.scene.add_box(self.name("object"), (150, 150, 150), dimensions=(2 * HALF,) * 3, opacity=0.45)
        self.points = PointsView(self.scene, self.name("contacts"), size=0.05)
        self.pushes = ArrowsView(self.scene, self.name("normals"), palette.GREY, 0.012, 0.035, 0.07)
        self.cone_edges = PolylineView(self.scene, self.name("cone-edges"), palette.ORANGE, thickness=2.5)
        self.cone_rims = PolylineView(self.scene, self.name("cone-rims"), palette.ORANGE, thickness=2.0)

    def contacts(self) -> tuple[np.ndarray, np.ndarray]:
        points, normals = (np.array(x, dtype=float) for x in GRASPS[self.grasp.value])
        slide = np.roll(np.abs(normals[0]), 1)  # an in-face direction of finger 1's face
        points[0] = points[0] + self.offset.value * slide
        return points, normals

    def update(self):
        points, normals = self.contacts()
        model, k = self.model.value, int(self.edges.value)
        mu, gamma = float(self.mu.value), float(self.torsion.value)
        G = sc.grasp_map(points, normals, model, mu=mu, edges=k, torsion=gamma)
        closure = sc.force_closure(G, length=LENGTH)
        self.box.color = (60, 180, 90) if closure.closed else (150, 150, 150)
        self.points.update(points)
        self.pushes.update(points - 0.4 * normals, 0.4 * normals)
        forces = np.swapaxes(sc.contact_wrenches(points, normals, model, mu, k, gamma)[..., 3:, :], -1, -2)
        forces = forces[:, : 1 if model == "frictionless" else k]  # soft fingers repeat each edge force
        unit = forces / np.linalg.norm(forces, axis=-1, keepdims=True)
        tips = points[:, None, :] - 0.35 * unit  # the cone opens outward from the contact
        edges = np.stack([np.broadcast_to(points[:, None, :], tips.shape), tips], axis=2).reshape(-1, 2, 3)
        self.cone_edges.update(edges, visible=model != "frictionless")
        self.cone_rims.update(np.concatenate([tips, tips[:, :1]], axis=1), visible=model != "frictionless")
        rank = sc.screw_span(G.T).dimension
        verdict = "**force closure**" if closure.closed else "not in force closure"
        if closure.closed and model == "frictionless":
            verdict = "**form closure** (frictionless force closure)"
        self.show(
            self.values,
            f"{len(points)} contacts, {G.shape[1]} primitive wrenches, rank $G = {rank}$: {verdict}  \n"
            f"Ferrari–Canny margin $\\varepsilon = {num(closure.margin, 3)}$ (moments / {LENGTH} m)  \n"
            f"model: {model}; $\\mu = {num(mu, 2)}$, $k = {k}$, soft-finger $\\gamma = {num(gamma, 3)}$ m",
        )
