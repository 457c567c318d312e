"""Text from a file or a user (robot, joint and link names, a student's name or answer), made safe for the
panel's Markdown, which viser renders with raw HTML allowed.

`plain(text)` is Markdown that shows exactly the characters of `text` and creates no element: the characters
that can start markup become character references, which Markdown and HTML both show as the character itself
and never read as syntax: `& < >` (tags, entities), `[ ]` (links, images), `* _ ~` (emphasis), backquotes
(code), `|` (table cells), `#` (headings, colour chips), backslashes (escapes). GFM finds bare URLs and e-mail
addresses in the text *after* references are decoded, so the `:` of `scheme://`, the `.` of `www.` and every
`@` are put in an empty <span> instead, which splits the text where a link would be found. Line breaks and
other control or invisible characters become spaces, so nothing starts a new block. It is safe anywhere in a
line of Markdown except inside a code span (write `code(text)` instead).
"""

from __future__ import annotations

import re
import unicodedata

_REFERENCES = {"&": "&amp;", "<": "&lt;", ">": "&gt;"} | {c: f"&#{ord(c)};" for c in "[]*_~`|#\\"}
# the `:` of scheme://, the `.` of www., every `@`, each perhaps backslash-escaped already
_AUTOLINK = re.compile(r"(?<=[a-z0-9+.-])(\\?:)(?=//)|(?<=www)(\\?\.)|(@)", re.IGNORECASE)


def _break_autolinks(markdown: str) -> str:
    """Markdown in which GFM finds no bare URL or e-mail address: the character a link would hinge on is put
    in an empty <span>."""
    return _AUTOLINK.sub(lambda m: f"<span>{m.group()}</span>", markdown)


def plain(text) -> str:
    """`text` as Markdown that displays it literally (see the module docstring)."""
    out = []
    for c in str(text):
        if c in _REFERENCES:
            out.append(_REFERENCES[c])
        elif unicodedata.category(c).startswith(("C", "Z")) and c != " ":
            out.append(" ")  # line and paragraph breaks, tabs, zero-width and other invisible characters
        else:
            out.append(c)
    return _break_autolinks("".join(out))


def code(text) -> str:
    """`text` in a monospaced span, displayed literally."""
    return f"<code>{plain(text)}</code>"
