"""A trajectory from inverse kinematics, played back.

The UR5's tool is sent around a circle of radius 0.15 m, its orientation fixed. ik_space solves each of
the 60 poses, starting from the previous solution so that the joints move smoothly, and v.play shows the
configurations in a loop; the pink points are the targets, and the panel's "step" slider scrubs through them.
"""

import numpy as np

import screwcore as sc
import screwlab

robot = sc.load_robot("ur5")  # Modern Robotics Example 4.5, shipped with screwcore
theta = np.array([0.3, -0.8, 1.2, -0.4, 1.4, 0.0])
start = robot.fk(theta)

angle = np.linspace(0.0, 2 * np.pi, 60)
targets = np.tile(start, (len(angle), 1, 1))
targets[:, :3, 3] += 0.15 * np.stack([np.cos(angle) - 1, np.sin(angle), np.zeros_like(angle)], axis=-1)

thetas = []
for T in targets:
    result = sc.ik_space(robot.screws, robot.home, T, theta)
    if not result.converged:
        raise SystemExit(f"ik_space did not converge (|V_b| = {result.error:.2g})")
    theta = result.theta
    thetas.append(theta)
thetas = np.array(thetas)
error = np.abs(robot.fk(thetas)[:, :3, 3] - targets[:, :3, 3]).max()
print(f"{len(thetas)} configurations, largest tool position error {error:.1e} m")

v = screwlab.Viewer()
v.robot(robot, theta=thetas[0])
v.points(targets[:, :3, 3], color=(230, 60, 140), size=0.015)
v.play(thetas, dt=0.05)
v.wait()
