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
