"""A screw and its helicoidal field.

The twist of pitch 0.2 m/rad about the vertical line through (0.5, 0, 0): its screw axis, labelled with
the pitch, and the velocity v + ω × p of the points of a grid around it, coloured by speed. The slider
changes the pitch: at 0 the field turns about the axis, the larger |h| the more it slides along it.
"""

import screwcore as sc
import screwlab

v = screwlab.Viewer()

S = sc.twist_from_screw(point=(0.5, 0.0, 0.0), direction=(0.0, 0.0, 1.0), pitch=0.2)
axis = v.screw(S, label="S")
field = v.field(S, extent=0.8, density=7)


def set_pitch(h: float) -> None:
    S = sc.twist_from_screw((0.5, 0.0, 0.0), (0.0, 0.0, 1.0), h)
    axis.S = S  # assignment redraws the same scene nodes
    field.V = S


v.slider("pitch h (m/rad)", -0.5, 0.5, 0.2, step=0.01, on_change=set_pitch)
v.wait()  # serve until Ctrl-C
