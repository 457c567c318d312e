"""A URDF's joint screws checked against your own DH table.

The UR5 URDF of example-robot-data (pip install example-robot-data) against the UR5's standard DH
parameters as Universal Robots publish them. screwcore turns both into space-frame joint screws S_i at
home (θ = 0); equal screws mean the same axis, direction and pitch. The script prints the difference joint
by joint, once for the DH table as published and once with its base frame turned by π about z, and draws
the URDF robot with the published table's screws (labelled DH) over its own.
"""

import numpy as np

import screwcore as sc
import screwlab
from screwcore.robots.dh import DHTable, dh_to_poe

try:
    urdf = sc.load_robot("example:ur5", meshes=False)
except sc.RobotFileError as exc:
    raise SystemExit(str(exc)) from None


def dh_screws(base: np.ndarray) -> np.ndarray:
    table = DHTable(
        convention="standard",
        a=np.array([0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]),
        alpha=np.array([np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0]),
        d=np.array([0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]),
        theta_offset=np.zeros(6),
        types=["revolute"] * 6,
        base=base,
        tool=np.eye(4),
    )
    S, M, frames = dh_to_poe(table)  # screws, home pose, link frames
    return S


published = dh_screws(np.eye(4))
turned = dh_screws(np.diag([-1.0, -1.0, 1.0, 1.0]))  # Rot_z(π)
print(f"{'joint':<22} {'|ΔS| published':>15} {'|ΔS| base turned':>17}")
for name, a, b, c in zip(urdf.joint_names, urdf.screws, published, turned):
    print(f"{name:<22} {np.abs(a - b).max():>15.2e} {np.abs(a - c).max():>17.2e}")
if np.allclose(urdf.screws, turned, atol=1e-6):
    print("every joint screw agrees once the DH base is turned by π about z")

v = screwlab.Viewer()
v.robot(urdf, name="urdf")
v.screw(published, label=[f"DH {i + 1}" for i in range(6)], layout="rows", length=1.2, name="dh")
v.wait()
