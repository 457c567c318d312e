"""A wrench and a twist it does no work on.

F is a 10 N force along z through (0.5, 0, 0) with a 2 N·m couple about z: a wrench of pitch 0.2 m. A
twist V does no work against F when their reciprocal product, the power V∘F = ω·m + v·f, is zero. V's
axis passes through (0.5, 0.3, 0), 0.3 m from F's axis, turned by the slider's angle α about the y axis;
for each axis there is one pitch that makes V reciprocal to F, h_V = −(V₀∘F)/(ŝ·f), V₀ the rotation about
that axis. At α = 0 the axes are parallel and h_V = −0.2 m/rad: coaxial-like screws are reciprocal when
their pitches add to zero.
"""

import numpy as np

import screwcore as sc
import screwlab

F = sc.wrench_from_force(force=(0.0, 0.0, 10.0), point=(0.5, 0.0, 0.0), couple=(0.0, 0.0, 2.0))
through = np.array([0.5, 0.3, 0.0])


def reciprocal_twist(alpha: float) -> np.ndarray:
    s = np.array([np.sin(alpha), 0.0, np.cos(alpha)])
    rotation = sc.twist_from_screw(through, s, 0.0)
    pitch = -sc.reciprocal_product(rotation, F) / np.dot(s, F[3:])
    return sc.twist_from_screw(through, s, pitch)


v = screwlab.Viewer()
v.wrench(F, scale=0.05)
V = reciprocal_twist(0.0)
axis = v.screw(V, label="V", at=through)
field = v.field(V, extent=0.5, density=5, near=through)
print(f"α = 0°: h_V = {sc.pitch(V):.3f} m/rad, V∘F = {sc.reciprocal_product(V, F):.2e} W")


def turn(degrees: float) -> None:
    V = reciprocal_twist(np.radians(degrees))
    axis.S = V
    field.V = V
    print(f"α = {degrees:.0f}°: h_V = {sc.pitch(V):.3f} m/rad, V∘F = {sc.reciprocal_product(V, F):.2e} W")


v.slider("α (degrees)", -75.0, 75.0, 0.0, step=1.0, on_change=turn)
v.wait()
