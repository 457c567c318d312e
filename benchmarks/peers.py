"""The peers screwcore is timed against in the same run: Modern Robotics' code library (a loop over
configurations) and pinocchio (the `pin` package, benchmark extra: pip install 'screwlab[bench]').

Both get the same UR5 as screwcore: pinocchio's model is built here from the Robot's screws (a joint frame
on each axis with z along it, so every joint is pinocchio's RZ or PZ; the inertias moved into those
frames), and checked against screwcore before it is timed.

Timing: `interleaved` runs every contender once per round, round after round, so that the machine's load
falls on all of them alike; each figure is the median CPU time (time.process_time) over the rounds, with the
best beside it; a ratio is the peer's figure over screwcore's, median over median and best over best.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import screwcore as sc
from screwcore import geometry


def pinocchio():
    """The pinocchio module, or None when the benchmark extra is not installed."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    return pin


def interleaved(calls: dict, rounds: int) -> dict:
    """{name: (median s, best s)} per configuration for calls {name: (fn, configurations one fn() does)}."""
    clock = time.process_time
    for fn, _ in calls.values():
        fn()  # warm up (caches, first-call set-up)
    times = {k: [] for k in calls}
    for _ in range(rounds):
        for k, (fn, per) in calls.items():
            start = clock()
            fn()
            times[k].append((clock() - start) / per)
    return {k: (statistics.median(t), min(t)) for k, t in times.items()}


def title(what: str, n: int, rounds: int, ours: str) -> str:
    import os

    return (
        f"{what} against the peers, N = {n:,}: CPU µs per configuration, median of {rounds} interleaved rounds "
        f"(best beside it); ratio = that row / {ours} (load average {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} cores)"
    )


def _joint_frames(robot, near) -> list[np.ndarray]:
    """For each joint, a frame on its home axis with z along it (the point nearest `near[i]`)."""
    out = []
    for i, S in enumerate(robot.screws):
        w, v = S[:3], S[3:]
        if np.linalg.norm(w) < 1e-12:  # prismatic: z along v, through near[i]
            out.append(geometry.axis_frame(near[i], v))
        else:
            ax = sc.screw_axis(S)
            out.append(geometry.axis_frame(geometry.nearest_axis_point(ax.point, ax.direction, near[i]), w))
    return out


def pinocchio_model(robot):
    """(model, tool frame id) of `robot` (revolute and prismatic joints of unit screws) for pinocchio; with
    the robot's inertias when it has them."""
    pin = pinocchio()
    has_mass = robot.link_inertias is not None
    near = robot.com_frames[:-1, :3, 3] if has_mass else robot.joint_frames[:-1, :3, 3]
    frames = _joint_frames(robot, near)
    model = pin.Model()
    parent, prev = 0, np.eye(4)
    for i, (F, kind) in enumerate(zip(frames, robot.joint_types)):
        joint = pin.JointModelPZ() if kind == "prismatic" else pin.JointModelRZ()
        parent = model.addJoint(parent, joint, pin.SE3(np.linalg.inv(prev) @ F), f"j{i + 1}")
        if has_mass:
            X = np.linalg.inv(F) @ robot.com_frames[i]  # the centre-of-mass frame in the joint frame
            G = robot.link_inertias[i]
            m = G[3, 3]
            com = sc.unskew(G[:3, 3:] / m)
            body = pin.Inertia(m, com, G[:3, :3] - m * sc.skew(com).T @ sc.skew(com))
            model.appendBodyToJoint(parent, pin.SE3(X).act(body), pin.SE3.Identity())
        prev = F
    tool = model.addFrame(
        pin.Frame("tool", parent, 0, pin.SE3(np.linalg.inv(prev) @ robot.home), pin.FrameType.OP_FRAME)
    )
    return model, tool


def check_pinocchio_kinematics(robot, model, tool, theta) -> None:
    """pinocchio's tool pose and world Jacobian (v, ω) equal screwcore's T and J_s (ω, v) at theta."""
    pin = pinocchio()
    data = model.createData()
    J = pin.computeFrameJacobian(model, data, theta, tool, pin.ReferenceFrame.WORLD)
    pin.updateFramePlacement(model, data, tool)
    T, J_s = sc.fk_jacobian_space(robot.home, robot.screws, theta)
    assert np.allclose(data.oMf[tool].homogeneous, T, atol=1e-9), "pinocchio's model is not the robot"
    assert np.allclose(np.vstack([J[3:], J[:3]]), J_s, atol=1e-9), "pinocchio's Jacobian is not J_s"


def check_pinocchio_dynamics(robot, model, state) -> None:
    pin = pinocchio()
    theta, dtheta, ddtheta = state
    tau = pin.rnea(model, model.createData(), theta, dtheta, ddtheta)
    assert np.allclose(tau, sc.inverse_dynamics(robot, theta, dtheta, ddtheta), atol=1e-8), "pinocchio's rnea differs"


HEADER = ["call", "how", "median µs", "best µs", "ratio (median)", "ratio (best)", "target"]


def ratio_rows(times: dict, ours: str, judged: str | None, target: float) -> list[list]:
    """Table rows from interleaved() times: µs per configuration, each row's ratio to `ours` (median over
    median, best over best) and, on row `judged` (the faster pinocchio call), whether ratio ≥ target."""
    base = times[ours]
    rows = []
    for name, (med, best) in times.items():
        ratio = med / base[0]
        verdict = f"≥ {target:g}×: {'met' if ratio >= target else 'NOT met'}" if name == judged else ""
        how = "batched" if name.startswith("screwcore") else "loop"
        rows.append([name, how, med * 1e6, best * 1e6, ratio, best / base[1], verdict])
    if judged is None:
        rows.append(["pinocchio (not installed: pip install 'screwlab[bench]')", "", "", "", "", "", ""])
    return rows
