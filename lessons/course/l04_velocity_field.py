"""Lesson 4: the helicoidal velocity field v_p = v + ω × p and its symmetry about the screw axis."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwlab.lessons import params as rp
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import num, vec
from screwlab.lessons.lesson import Lesson
from screwlab.primitives import ArrowsView, PointsView, ScrewAxisView, VelocityFieldView, palette

V_LABELS = ("v_{p,x}", "v_{p,y}", "v_{p,z}")


class PointVelocity(Exercise):
    key = "point-velocity"
    title = "Velocity of a body point"
    labels = V_LABELS

    def params(self, rng):
        while True:
            V, p = rp.integers(rng, -3, 3, 6, nonzero=True), rp.integers(rng, -2, 2)
            if np.any(sc.point_velocity(V, p)):  # a point at rest would make the answer 0
                return {"V": V, "p": p}

    def prompt(self, p):
        return (
            f"A body moves with the twist $V = {vec(p['V'])}$. Find the velocity of its point at $p = {vec(p['p'])}$."
        )

    def answer(self, p):
        return sc.point_velocity(p["V"], p["p"])

    def hint(self, p):
        return r"$v_p = v + \omega \times p$ with $\omega$ the first three and $v$ the last three components of $V$."

    def solution(self, p):
        w, v = p["V"][:3], p["V"][3:]
        wxp = vec(np.cross(w, p["p"]))
        return f"$\\omega\\times p = {wxp}$, so $v_p = {vec(v)} + {wxp} = {vec(self.answer(p))}$."


class SpeedAtDistance(Exercise):
    key = "speed"
    title = "Speed at a distance from the axis"

    def params(self, rng):
        s = rp.axis(rng)
        n = rp.axis(rng)
        while abs(n @ s) > 0.5:
            n = rp.axis(rng)
        return {
            "s": s,
            "q": rp.perpendicular_point(rng, s, -2, 2),
            "h": rp.choice(rng, [0.0, 0.5, 1.0, -1.0, 2.0]),
            "rate": rp.nonzero_int(rng, -3, 3),
            "r": float(rng.integers(1, 4)),
            "n": n,
            "c": float(rng.integers(-2, 3)),
        }

    def point(self, p) -> np.ndarray:
        return p["q"] + p["r"] * p["n"] + p["c"] * p["s"]

    def prompt(self, p):
        return (
            f"A body turns at {num(p['rate'])} rad/s about the axis through $q = {vec(p['q'])}$ along "
            f"$\\hat s = {vec(p['s'])}$ with pitch $h = {num(p['h'])}$ m/rad. What is the speed (m/s) of its "
            f"point at ${vec(self.point(p))}$?"
        )

    def answer(self, p):
        V = sc.twist_from_screw(p["q"], p["s"], p["h"], p["rate"])
        return np.float64(np.linalg.norm(sc.point_velocity(V, self.point(p))))

    def hint(self, p):
        return (
            r"Only the distance $r$ from the axis matters: the velocity has $h|\omega|$ along the axis and "
            r"$r|\omega|$ around it, at right angles."
        )

    def solution(self, p):
        return (
            f"The point is $r = {num(p['r'])}$ m from the axis, so the speed is "
            f"$|\\omega|\\sqrt{{h^2 + r^2}} = {num(abs(p['rate']))}\\sqrt{{{num(p['h'] ** 2)} + {num(p['r'] ** 2)}}} "
            f"= {num(self.answer(p))}$ m/s."
        )


class OriginFromPoint(Exercise):
    key = "origin"
    title = "From one point to the origin"
    labels = ("v_x", "v_y", "v_z")

    def params(self, rng):
        while True:
            w, p, vp = (
                rp.integers(rng, -2, 2, nonzero=True),
                rp.integers(rng, -2, 2, nonzero=True),
                rp.integers(rng, -3, 3),
            )
            v = vp - np.cross(w, p)
            if np.any(v) and not any(np.allclose(v, x) for x in (w, p, vp)):  # 0 or a given vector: no question
                return {"w": w, "p": p, "vP": vp}

    def prompt(self, p):
        return (
            f"A body has angular velocity $\\omega = {vec(p['w'])}$ and its point at $p = {vec(p['p'])}$ moves at "
            f"$v_p = {vec(p['vP'])}$. Find $v$, the velocity of the body point at the origin (the last three "
            "components of the twist)."
        )

    def answer(self, p):
        # The same field, based at P: the origin is at 0 - p relative to P.
        return sc.point_velocity(np.concatenate([p["w"], p["vP"]]), -p["p"])

    def hint(self, p):
        return r"From $v_p = v + \omega\times p$: $v = v_p - \omega\times p$."

    def solution(self, p):
        return (
            f"$\\omega\\times p = {vec(np.cross(p['w'], p['p']))}$, so $v = v_p - \\omega\\times p = "
            f"{vec(self.answer(p))}$."
        )


class VelocityField(Lesson):
    id = "velocity-field"
    number = 4
    title = "The helicoidal velocity field"
    summary = "v_p = v + ω × p: the same picture on every cylinder around the screw axis."
    needs = ("twists", "pitch")
    exercises = (PointVelocity(), SpeedAtDistance(), OriginFromPoint())
    text = r"""
A twist $V = (\omega, v)$ gives the velocity of every point of the body. Drawn at many points, these
velocities make a picture with the symmetry of a screw: a helicoidal field.

### The field

The body point passing through $p$ moves at

$$v_p = v + \omega \times p ,$$

because $v$ is the velocity of the body point at the origin and $p$ sits at $p - 0$ from it.

### Slide plus swirl

Write $v = -\omega\times q + h\omega$ ({lesson:twists}) and the field becomes

$$v_p = h\,\omega + \omega \times (p - q).$$

Every point has the same slide $h\omega$ along the axis, plus a swirl $\omega\times(p - q)$ about it, across
both the axis and the line to it. At distance $r$ from the axis the two are at right angles, so the speed
is $|\omega|\sqrt{h^2 + r^2}$.

### A helicoidal field

The field looks the same after turning about the screw axis or sliding along it. Points on a line parallel
to the axis share one velocity; all points of a cylinder about the axis have one speed; each velocity is
tangent to a helix of pitch $h$ about the axis; the slowest points are those of the axis itself, moving at
$|h\omega|$ (still, for a hinge). One more property holds for any rigid motion: two points $a$, $b$ have the
same velocity component along the line joining them, so their distance does not change,

$$(v_a - v_b)\cdot(a - b) = 0 .$$

### In the scene

The blue arrows are $v_p$ at sample points: rings on a cylinder about the axis (equal lengths, turning
with the ring), or a line across the axis (lengths growing with the distance). The grid choice draws the
app's field view instead, its arrows coloured by speed. Change the pitch to tilt every arrow into a helix.
"""

    def build(self):
        self.az = self.slider("axis azimuth (°)", -180.0, 180.0, 5.0, 0.0)
        self.el = self.slider("axis elevation (°)", -90.0, 90.0, 5.0, 90.0)
        self.qx = self.slider("axis point x (m)", -2.0, 2.0, 0.1, 0.0)
        self.qy = self.slider("axis point y (m)", -2.0, 2.0, 0.1, 0.0)
        self.rate = self.slider("rate θ̇ (rad/s)", -3.0, 3.0, 0.1, 1.0)
        self.h = self.slider("pitch h (m/rad)", -1.0, 1.0, 0.05, 0.2)
        self.samples = self.dropdown("sample points", ("cylinder", "grid", "line across the axis"))
        self.radius = self.slider("cylinder radius (m)", 0.2, 2.5, 0.1, 1.0)
        self.scale = self.slider("arrow scale", 0.05, 1.0, 0.05, 0.3)
        self.values = self.readout()
        self.axis = ScrewAxisView(self.scene, self.name("axis"), length=6.0)
        self.grid_field = VelocityFieldView(self.scene, self.name("grid"), extent=2.0, density=5)
        self.arrows = ArrowsView(self.scene, self.name("field"), palette.BLUE, 0.012, 0.035, 0.07)
        self.points = PointsView(self.scene, self.name("points"), size=0.04)

    def sample_points(self, q: np.ndarray, s: np.ndarray) -> np.ndarray:
        kind = self.samples.value
        T = geometry.axis_frame(q, s)  # columns x, y, z = s: (y, −x) completes s to a right-handed frame
        e1, e2 = T[:3, 1], -T[:3, 0]
        if kind == "cylinder":
            phi = np.linspace(0.0, 2 * math.pi, 12, endpoint=False)
            heights = np.linspace(-1.5, 1.5, 4)
            ring = self.radius.value * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)
            return (q + ring[None] + heights[:, None, None] * s).reshape(-1, 3)
        return q + np.linspace(-2.5, 2.5, 11)[:, None] * e1

    def update(self):
        az, el = math.radians(self.az.value), math.radians(self.el.value)
        s = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        q = np.array([self.qx.value, self.qy.value, 0.0])
        V = sc.twist_from_screw(q, s, self.h.value, self.rate.value)
        grid = self.samples.value == "grid"
        self.radius.visible = self.samples.value == "cylinder"
        self.scale.visible = not grid
        self.axis.visible = self.grid_field.visible = bool(np.any(V))
        if not np.any(V):
            self.show(self.values, "$V = 0$: every point is at rest.")
            return
        ax = sc.screw_axis(V)
        self.axis.update(ax, anchor=q)
        self.grid_field.visible = grid
        if grid:  # the app's field view: an axis-aligned grid, arrows scaled to the fastest
            self.grid_field.update(V, near=q)
            vP = self.grid_field.velocities
        else:
            P = self.sample_points(q, s)
            vP = sc.point_velocity(V, P)
            self.points.update(P)
            self.arrows.update(P, self.scale.value * vP)
        self.points.handle.visible = self.arrows.handle.visible = not grid
        speeds = np.linalg.norm(vP, axis=-1)
        self.show(
            self.values,
            f"$V = {vec(V, 3)}$  \nspeed on the axis $|h\\omega| = {num(abs(ax.pitch * ax.magnitude), 3)}$ m/s; "
            f"at the samples from ${num(speeds.min(), 3)}$ to ${num(speeds.max(), 3)}$ m/s",
        )
