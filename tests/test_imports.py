"""`import screwcore` loads numpy and nothing else outside the standard library (file formats, meshes and
scipy load only when a function needs them), and the robots package has no import circles."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import screwcore

BLOCKED = ("lxml", "yaml", "trimesh", "yourdfpy", "scipy")

PROBE = f"""
import sys

class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {BLOCKED!r}:
            raise ImportError(f"blocked for the test: {{name}}")
        return None

sys.meta_path.insert(0, Blocker())
before = set(sys.modules)
import screwcore as sc
import numpy as np

# the math runs with the blocked packages out of reach
robot = sc.ur5_chain()
T, J = sc.fk_jacobian_space(robot.home, robot.screws, np.zeros(6))
sc.inverse_dynamics(robot, np.zeros(6), np.zeros(6), np.zeros(6))
sc.ik_space(robot.screws, robot.home, T, np.full(6, 0.1))
third = sorted({{m.split(".")[0] for m in set(sys.modules) - before}} - set(sys.stdlib_module_names) - {{"screwcore"}})
print(" ".join(third))
"""


def test_import_screwcore_loads_numpy_only():
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["numpy"], out.stdout


def test_the_blocker_blocks():
    """The probe can fail: a blocked module imported on purpose is refused."""
    probe = PROBE.replace("import screwcore as sc\n", "import screwcore as sc\nimport yaml\n", 1)
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert out.returncode != 0 and "blocked for the test: yaml" in out.stderr


def _imports(path: Path, package: str) -> set[str]:
    """Modules of `package` that the module at `path` imports, at any depth of its code."""
    tree = ast.parse(path.read_text())
    here = package + "." + path.stem
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = here.rsplit(".", node.level)[0]
            target = f"{base}.{node.module}" if node.module else base
            out.add(target)
            if not node.module:
                out.update(f"{base}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_no_import_circles_between_screwcore_modules():
    root = Path(screwcore.__file__).parent
    graph = {}
    for path in root.rglob("*.py"):
        rel = path.relative_to(root.parent).with_suffix("")
        name = ".".join(rel.parts)
        if path.name == "__init__.py":
            continue
        graph[name] = {m for m in _imports(path, name.rsplit(".", 1)[0]) if m in _all_modules(root)}
    for a, deps in graph.items():
        for b in deps:
            assert a not in _reach(graph, b), f"import circle: {a} → {b} → … → {a}"


def _all_modules(root: Path) -> set[str]:
    return {".".join(p.relative_to(root.parent).with_suffix("").parts) for p in root.rglob("*.py")}


def _reach(graph: dict, start: str) -> set[str]:
    seen, stack = set(), [start]
    while stack:
        for m in graph.get(stack.pop(), ()):
            if m not in seen:
                seen.add(m)
                stack.append(m)
    return seen
