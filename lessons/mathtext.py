"""Markdown with LaTeX math → markdown with MathML, for viser's GUI markdown (which shows raw `$`).

`$…$` becomes inline MathML, `$$…$$` display MathML (latex2mathml, converted on the server).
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


def _render_prose(text: str) -> str:
    def sub(m: re.Match) -> str:
        if m.group(1) is not None:
            return latex(m.group(1), display=True)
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
