"""Kinematics speed on the UR5 of Modern Robotics Example 4.5: µs per configuration, batched vs a loop.

For each N, the batched call gets all N configurations at once; the loop calls the function once per
configuration (timed over the first min(N, 1000) of them, since its cost per configuration does not
depend on N). Each figure is the CPU time of this process (time.process_time, which counts every
thread) of the best of many calls, so that other jobs on the machine inflate it as little as possible;
"fk_space + jacobian_space" is the sum of the two calls' figures.
"""

from __future__ import annotations

import os
import time
from functools import partial

import numpy as np

import screwcore as sc

SIZES = (1, 100, 10_000)
LOOP_MAX = 1000
# (operation, N) -> target in µs per configuration (batched)
TARGETS = {
    ("fk_space + jacobian_space", 10_000): 1.5,
    ("fk_space + jacobian_space", 1): 60.0,
    ("exp_se3", 10_000): 0.3,
    ("log_se3", 10_000): 0.3,
}


def best_seconds(fn, budget: float = 0.6, round_time: float = 0.0) -> float:
    """Best CPU time of one call of fn over many short rounds (about `round_time` each, `budget` in all):
    short rounds are often not interrupted, and the best one is the cost of the code itself."""
    clock = time.process_time
    fn()
    start = clock()
    fn()
    once = max(clock() - start, 1e-6)
    calls = max(1, int(round_time / once))
    rounds = max(5, int(budget / (calls * once)))
    best = float("inf")
    for _ in range(rounds):
        start = clock()
        for _ in range(calls):
            fn()
        best = min(best, (clock() - start) / calls)
    return best


def _cases(robot, rng, N):
    """(operation, the calls it sums, their input) for N configurations."""
    M, S = robot.home, robot.screws
    theta = rng.uniform(-np.pi, np.pi, (N, S.shape[0]))
    V = rng.normal(size=(N, 6))
    V[:, :3] *= rng.uniform(0, np.pi, (N, 1)) / np.linalg.norm(V[:, :3], axis=1, keepdims=True)
    T = sc.exp_se3(V)
    return [
        ("fk_space + jacobian_space", [lambda th: sc.fk_space(M, S, th), lambda th: sc.jacobian_space(S, th)], theta),
        ("fk_jacobian_space", [lambda th: sc.fk_jacobian_space(M, S, th)], theta),
        ("exp_se3", [sc.exp_se3], V),
        ("log_se3", [sc.log_se3], T),
    ]


def _loop(fn, few):
    def run():
        for x in few:
            fn(x)

    return run


def table():
    robot = sc.load_robot("ur5")
    rng = np.random.default_rng(0)
    by_op: dict[str, list] = {}
    for N in SIZES:
        for op, fns, data in _cases(robot, rng, N):
            few = data[: min(N, LOOP_MAX)]
            batched = sum(best_seconds(partial(fn, data)) for fn in fns) / N * 1e6
            looped = sum(best_seconds(_loop(fn, few), budget=0.5) for fn in fns) / len(few) * 1e6
            target = TARGETS.get((op, N))
            verdict = "" if target is None else f"≤ {target:g}: {'met' if batched <= target else 'NOT met'}"
            by_op.setdefault(op, []).append([op, N, batched, looped, looped / batched, verdict])
    title = (
        "screwcore kinematics, UR5 (Modern Robotics Example 4.5): µs per configuration "
        f"(CPU time; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the end)"
    )
    header = ["operation", "N", "batched µs", "loop µs", "speed-up", "target (batched µs)"]
    return title, header, [row for rows in by_op.values() for row in rows]


PEER_N = 10_000  # screwcore's batch; the loops of the peers run over the first PEER_LOOP of its configurations
PEER_LOOP = {"pinocchio": 2000, "Modern Robotics": 100}
PEER_ROUNDS = 15
WHAT = "fk + space Jacobian, UR5"
PEER_TARGET = 2.0  # pinocchio's loop / screwcore batched, medians, for fk + J at N = 10,000


def _peer_calls(robot, theta):
    """{name: (call, configurations per call)}: screwcore batched, pinocchio and MR looped, on the same UR5."""
    import modern_robotics as mr

    from benchmarks import peers

    M, S = robot.home, robot.screws
    calls = {
        "screwcore fk_jacobian_space": (lambda: sc.fk_jacobian_space(M, S, theta), len(theta)),
        "screwcore fk_space + jacobian_space": (
            lambda: (sc.fk_space(M, S, theta), sc.jacobian_space(S, theta)),
            len(theta),
        ),
    }
    pin = peers.pinocchio()
    if pin is not None:
        model, tool = peers.pinocchio_model(robot)
        peers.check_pinocchio_kinematics(robot, model, tool, theta[0])
        data, WORLD = model.createData(), pin.ReferenceFrame.WORLD
        few = list(theta[: PEER_LOOP["pinocchio"]])

        def frame_jacobian():
            for q in few:
                pin.computeFrameJacobian(model, data, q, tool, WORLD)
                pin.updateFramePlacement(model, data, tool)  # the tool pose T (computeFrameJacobian leaves it)

        def joint_jacobians():
            for q in few:
                pin.computeJointJacobians(model, data, q)
                pin.updateFramePlacement(model, data, tool)
                pin.getFrameJacobian(model, data, tool, WORLD)

        calls["pinocchio computeFrameJacobian"] = (frame_jacobian, len(few))
        calls["pinocchio computeJointJacobians + getFrameJacobian"] = (joint_jacobians, len(few))
    few_mr, Slist = theta[: PEER_LOOP["Modern Robotics"]], S.T

    def modern_robotics():
        for q in few_mr:
            mr.FKinSpace(M, Slist, q), mr.JacobianSpace(Slist, q)

    calls["Modern Robotics FKinSpace + JacobianSpace"] = (modern_robotics, len(few_mr))
    return calls


def peer_table():
    from benchmarks import peers

    robot = sc.load_robot("ur5")
    theta = np.random.default_rng(1).uniform(-np.pi, np.pi, (PEER_N, robot.dof))
    calls = _peer_calls(robot, theta)
    t = peers.interleaved(calls, PEER_ROUNDS)
    pins = [k for k in t if k.startswith("pinocchio")]
    faster = min(pins, key=lambda k: t[k][0]) if pins else None  # the faster of the two pinocchio loops
    rows = peers.ratio_rows(t, "screwcore fk_jacobian_space", faster, PEER_TARGET)
    return peers.title(WHAT, PEER_N, PEER_ROUNDS, "screwcore fk_jacobian_space"), peers.HEADER, rows


def tables():
    return [table(), peer_table()]
