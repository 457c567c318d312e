"""Dynamics speed on the UR5 with Modern Robotics' inertial parameters: µs per configuration.

For each N, the batched call gets all N configurations at once; the loop calls the function once per
configuration (timed over the first min(N, 200) of them, since its cost per configuration does not
depend on N). Times are CPU time of this process (time.process_time: the code is single-threaded, so
on an idle machine this equals wall time, and on a shared one it leaves out the neighbours' time
slices), the best of several repeats. Run: python3 -m benchmarks dynamics (or
python3 benchmarks/bench_dynamics.py).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

if __name__ == "__main__":  # run as a script: make the repository root importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import screwcore as sc  # noqa: E402

SIZES = (1, 100, 10_000)
LOOP_MAX = 200
TARGETS = {("inverse_dynamics", 10_000): 1.5}  # (operation, N) -> target in µs per configuration (batched)


def best_seconds(fn, budget: float = 0.3, repeats: int = 5) -> float:
    """Best CPU time of one call of fn, over `repeats` rounds of about `budget` seconds in all."""
    fn()
    start = time.process_time()
    fn()
    once = max(time.process_time() - start, 1e-6)
    calls = max(1, int(budget / repeats / once))
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - start) / calls)
    return best


def _cases(chain, rng, N):
    theta = rng.uniform(-np.pi, np.pi, (N, 6))
    dtheta, ddtheta, tau = rng.normal(size=(3, N, 6))
    return [
        ("inverse_dynamics", lambda i: sc.inverse_dynamics(chain, theta[i], dtheta[i], ddtheta[i])),
        ("mass_matrix", lambda i: sc.mass_matrix(chain, theta[i])),
        ("forward_dynamics", lambda i: sc.forward_dynamics(chain, theta[i], dtheta[i], tau[i])),
    ]


def table():
    chain = sc.ur5_chain()
    rng = np.random.default_rng(0)
    by_op: dict[str, list] = {}
    for N in SIZES:
        for op, fn in _cases(chain, rng, N):
            batched = best_seconds(lambda fn=fn: fn(slice(None))) / N * 1e6
            few = range(min(N, LOOP_MAX))

            def loop(fn=fn, few=few):
                for i in few:
                    fn(i)

            looped = best_seconds(loop, repeats=3) / len(few) * 1e6
            target = TARGETS.get((op, N))
            verdict = "" if target is None else f"≤ {target:g}: {'met' if batched <= target else 'NOT met'}"
            by_op.setdefault(op, []).append([op, N, batched, looped, looped / batched, verdict])
    rows = [row for op_rows in by_op.values() for row in op_rows]
    title = "screwcore dynamics, UR5 (Modern Robotics' inertial parameters): CPU µs per configuration"
    header = ["operation", "N", "batched µs", "loop µs", "speed-up", "target (batched µs)"]
    return title, header, rows


PEER_N = 10_000
PEER_LOOP = {"pinocchio": 2000, "Modern Robotics": 50}
PEER_ROUNDS = 15
WHAT = "inverse dynamics, UR5 (Modern Robotics' inertias)"
PEER_TARGET = 2.0  # pinocchio's rnea loop / screwcore batched inverse_dynamics, medians, at N = 10,000


def peer_table():

    import modern_robotics as mr

    from benchmarks import peers

    robot = sc.ur5_chain()
    rng = np.random.default_rng(2)
    theta = rng.uniform(-np.pi, np.pi, (PEER_N, robot.dof))
    dtheta, ddtheta = rng.normal(size=(2, PEER_N, robot.dof))
    calls = {"screwcore inverse_dynamics": (lambda: sc.inverse_dynamics(robot, theta, dtheta, ddtheta), PEER_N)}
    pin = peers.pinocchio()
    if pin is not None:
        model, _ = peers.pinocchio_model(robot)
        peers.check_pinocchio_dynamics(robot, model, (theta[0], dtheta[0], ddtheta[0]))
        data = model.createData()
        k = PEER_LOOP["pinocchio"]
        few = list(zip(theta[:k], dtheta[:k], ddtheta[:k]))

        def rnea():
            for q, v, a in few:
                pin.rnea(model, data, q, v, a)

        calls["pinocchio rnea"] = (rnea, k)
    Slist, Mlist, Glist = robot.screws.T, list(robot.mlist), list(robot.link_inertias)
    k = PEER_LOOP["Modern Robotics"]
    g, f_tip = np.array([0.0, 0.0, -9.81]), np.zeros(6)

    def modern_robotics():
        for i in range(k):
            mr.InverseDynamics(theta[i], dtheta[i], ddtheta[i], g, f_tip, Mlist, Glist, Slist)

    calls["Modern Robotics InverseDynamics"] = (modern_robotics, k)
    t = peers.interleaved(calls, PEER_ROUNDS)
    rows = peers.ratio_rows(t, "screwcore inverse_dynamics", "pinocchio rnea" if pin else None, PEER_TARGET)
    return peers.title(WHAT, PEER_N, PEER_ROUNDS, "screwcore inverse_dynamics"), peers.HEADER, rows


def tables():
    return [table(), peer_table()]


if __name__ == "__main__":
    from benchmarks.__main__ import format_table

    for t in tables():
        print(format_table(*t), end="\n\n")
