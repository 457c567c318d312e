"""The UR5 of Modern Robotics, from its Slist and M, with a slider per joint.

Slist holds the joint screws as columns (as in the book, Example 4.5, and in the modern_robotics
package), so it is passed with layout="mr". Moving a slider redraws the joint screws S_i(θ) (the columns
of the space Jacobian), the tool frame and the tool's velocity ellipsoid; the panel reads out σ_min and the
condition number of J_s.
"""

import numpy as np

import screwlab

W1, W2, L1, L2, H1, H2 = 0.109, 0.082, 0.425, 0.392, 0.089, 0.095
M = np.array(
    [
        [-1, 0, 0, L1 + L2],
        [0, 0, 1, W1 + W2],
        [0, 1, 0, H1 - H2],
        [0, 0, 0, 1],
    ]
)
Slist = np.array(
    [
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, -H1, 0, 0],
        [0, 1, 0, -H1, 0, L1],
        [0, 1, 0, -H1, 0, L1 + L2],
        [0, 0, -1, -W1, L1 + L2, 0],
        [0, 1, 0, H2 - H1, 0, L1 + L2],
    ]
).T

v = screwlab.Viewer()
ur5 = v.robot((Slist, M), layout="mr", name="ur5")

sliders = [v.slider(f"θ{i + 1} (rad)", -np.pi, np.pi, 0.0, step=0.01) for i in range(6)]


def move(_) -> None:
    ur5.theta = [s.value for s in sliders]


for s in sliders:
    s.on_change(move)

v.wait()
