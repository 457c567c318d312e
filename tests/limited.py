"""Run a piece of work in a child Python process with a wall-clock and memory limit, so a test of hostile
input can fail (rather than hang the suite or fill the machine's memory) on code that does not bound it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
from dataclasses import dataclass

CHILD = """
import json, resource, sys
limit = {memory}
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
try:
    import screwcore as sc
    robot = sc.load_robot(sys.argv[1])
    print(json.dumps({{"ok": True, "dof": robot.dof, "name": robot.name[:200]}}))
except BaseException as exc:
    print(json.dumps({{"ok": False, "type": type(exc).__name__, "message": str(exc)[:2000]}}))
"""


@dataclass
class Outcome:
    ok: bool  # the file loaded
    type: str = ""  # the exception's class name when it did not
    message: str = ""
    dof: int = 0
    seconds: float = 0.0
    timed_out: bool = False


def load_in_child(path, timeout: float = 30.0, memory: int = 2 << 30) -> Outcome:
    """sc.load_robot(path) in a child process limited to `memory` bytes of address space and `timeout` s."""
    code = textwrap.dedent(CHILD.format(memory=int(memory)))
    t0 = time.monotonic()
    try:
        out = subprocess.run(
            [sys.executable, "-c", code, str(path)],
            capture_output=True,
            text=True,
            timeout=timeout,
            env={**os.environ, "OPENBLAS_NUM_THREADS": "1"},
        )
    except subprocess.TimeoutExpired:
        return Outcome(False, "Timeout", f"no answer within {timeout:.0f} s", seconds=timeout, timed_out=True)
    seconds = time.monotonic() - t0
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
    if not lines:
        return Outcome(False, "Crash", (out.stderr or out.stdout)[-2000:], seconds=seconds)
    got = json.loads(lines[-1])
    return Outcome(got["ok"], got.get("type", ""), got.get("message", ""), got.get("dof", 0), seconds)
