"""Run every ``benchmarks/bench_*.py`` module and print its table.

Each module exposes ``table() -> (title, header, rows)``, or ``tables()`` returning a list of them;
``python3 -m benchmarks [name ...]`` runs all of them (or only those whose name contains one of the given
words) from the repository root.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import time
from pathlib import Path


def _cell(x) -> str:
    if isinstance(x, float):
        return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"
    return str(x)


def format_table(title: str, header: list[str], rows: list[list]) -> str:
    """An aligned text table: text columns left-aligned, numeric columns right-aligned."""
    cells = [[_cell(x) for x in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(header)]
    numeric = [all(isinstance(row[i], int | float) for row in rows) and bool(rows) for i in range(len(header))]

    def line(values):
        return "  ".join(v.rjust(w) if num else v.ljust(w) for v, w, num in zip(values, widths, numeric)).rstrip()

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([title, "=" * len(title), line(header), rule, *(line(r) for r in cells)])


def modules(words: list[str]) -> list[str]:
    names = sorted(m.name for m in pkgutil.iter_modules([str(Path(__file__).parent)]) if m.name.startswith("bench_"))
    return [n for n in names if not words or any(w in n for w in words)]


def main(argv: list[str]) -> int:
    names = modules(argv)
    if not names:
        print(f"no benchmark module matches {argv}", file=sys.stderr)
        return 1
    for name in names:
        start = time.perf_counter()
        module = importlib.import_module(f"benchmarks.{name}")
        for title, header, rows in module.tables() if hasattr(module, "tables") else [module.table()]:
            print(format_table(title, header, rows), end="\n\n", flush=True)
        print(f"({name}: {time.perf_counter() - start:.1f} s)\n", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
