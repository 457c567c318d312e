"""Markdown with LaTeX math → markdown with MathML, for viser's GUI markdown (which shows raw `$`).

`$…$` becomes inline MathML, `$$…$$` display MathML (latex2mathml, converted on the server), one line per part
of a display split at its top-level `\\qquad`s.
Code spans and fenced code blocks are left alone; `\\$` is a literal dollar sign.
The MathML is raw HTML and viser does not sanitize it: only trusted lesson text goes through
`render`, never student input.
"""

from __future__ import annotations

import re
from functools import lru_cache

from latex2mathml.converter import convert

_CODE = re.compile(r"(```.*?```|`[^`\n]*`)", re.DOTALL)
_MATH = re.compile(r"\$\$(.+?)\$\$|(?<![\\$])\$(?!\$)(.+?)(?<![\\$])\$", re.DOTALL)


class MathError(ValueError):
    """A LaTeX fragment that latex2mathml cannot convert (or converts with unknown commands)."""


@lru_cache(maxsize=4096)
def latex(tex: str, display: bool = False) -> str:
    """MathML for one LaTeX fragment (no dollar signs). Raises MathError naming the fragment."""
    try:
        mathml = convert(tex.strip(), display="block" if display else "inline")
    except Exception as exc:  # latex2mathml raises a zoo of exception types
        raise MathError(f"cannot convert LaTeX {tex!r}: {type(exc).__name__} {exc}") from None
    unknown = re.findall(r">([^<]*\\[^<]*)<", mathml)
    if unknown:
        raise MathError(f"unknown LaTeX command {unknown[0]!r} in {tex!r}")
    # Markdown would read * and _ between tags as emphasis: make them entities.
    return mathml.replace("*", "&#42;").replace("_", "&#95;").replace("\n", " ")


def display_parts(tex: str) -> list[str]:
    """A display equation split at its top-level `\\qquad`s (outside braces and environments): each part is
    set on a line of its own, so that a row of equations fits a narrow reading panel."""
    parts, depth, env, start, i = [], 0, 0, 0, 0
    while i < len(tex):
        if tex.startswith("\\begin{", i):
            env += 1
        elif tex.startswith("\\end{", i):
            env -= 1
        elif tex[i] == "{":
            depth += 1
        elif tex[i] == "}":
            depth -= 1
        elif tex.startswith("\\qquad", i) and depth == 0 and env == 0 and not tex[i + 6 : i + 7].isalpha():
            parts.append(tex[start:i])
            start = i = i + 6
            continue
        i += 1
    parts.append(tex[start:])
    return [p.strip() for p in parts if p.strip()]


def _display(tex: str) -> str:
    """Display math, one block per part, each in a box that scrolls sideways rather than being cut off."""
    return "".join(
        f'<div style="overflow-x:auto;overflow-y:hidden">{latex(part, display=True)}</div>'
        for part in display_parts(tex)
    )


def _render_prose(text: str) -> str:
    def sub(m: re.Match) -> str:
        if m.group(1) is not None:
            return _display(m.group(1))
        return latex(m.group(2))

    return _MATH.sub(sub, text).replace("\\$", "$")


def render(markdown: str) -> str:
    """Markdown with `$…$` / `$$…$$` LaTeX → the same markdown with MathML in place of the math."""
    parts = _CODE.split(markdown)
    return "".join(part if i % 2 else _render_prose(part) for i, part in enumerate(parts))


def fragments(markdown: str) -> list[tuple[str, bool]]:
    """Every LaTeX fragment in the markdown as (tex, display): what `render` would convert."""
    out = []
    for i, part in enumerate(_CODE.split(markdown)):
        if i % 2 == 0:
            out += [(m.group(1), True) if m.group(1) is not None else (m.group(2), False) for m in _MATH.finditer(part)]
    return out
