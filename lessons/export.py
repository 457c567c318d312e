"""Export one lesson's scene as a single self-contained HTML file that plays offline (view only).

The scene is built on a private ViserServer and recorded with viser's scene serializer (animated
lessons are recorded over their whole motion); viser's standalone client renders the recording
from file://. A banner and a label in the scene say that controls and exercises need the live app.
"""

from __future__ import annotations

import contextlib
import html
import io
from pathlib import Path

import viser

from . import catalog

NOTE = "View-only export: the controls and exercises need the live app"


def _banner(cls) -> str:
    text = catalog.render(catalog.needs_line(cls) + "\n\n" + cls.text)  # trusted lesson text
    return (
        '<div id="screwlab-export-banner" style="position:fixed;top:0;left:0;right:0;z-index:10000;'
        "background:#fff8e1;border-bottom:1px solid #e0c060;padding:6px 12px;font:14px sans-serif;"
        'max-height:45vh;overflow:auto">'
        f"<b>screwlab · Lesson {cls.number}: {html.escape(cls.title)}</b> — {NOTE}: run "
        f"<code>screwlab lesson {html.escape(cls.id)}</code>."
        f"<details><summary>Lesson text</summary><div>{text}</div></details></div>"
    )


def export_html(lesson_id: str, fps: float = 20.0, dark_mode: bool = False) -> str:
    """The exported page as one HTML string (about 1 MB: it embeds viser's client)."""
    cls = catalog.get(lesson_id)
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    lesson = None
    try:
        server.scene.configure_environment_map(None)
        server.initial_camera.position, server.initial_camera.look_at = cls.camera
        lesson = cls(server.scene, server.gui, root="/lesson")
        server.scene.add_label(
            "/export-note", f"{NOTE} (screwlab lesson {cls.id})", position=(0.0, 0.0, -1.5), font_screen_scale=0.8
        )
        serializer = server.get_scene_serializer()
        if cls.duration > 0:
            n = max(2, round(cls.duration * fps))
            for k in range(n + 1):
                lesson.set_time(k / n)
                serializer.insert_sleep(cls.duration / n)
        page = serializer.as_html(dark_mode=dark_mode)
    finally:
        if lesson is not None:
            lesson.close()
        server.stop()
    start = page.index("<body")
    start = page.index(">", start) + 1
    return page[:start] + _banner(cls) + page[start:]


def export_lesson(lesson_id: str, path: str | Path, fps: float = 20.0) -> Path:
    """Write the lesson's view-only scene to `path` (one HTML file) and return the path."""
    path = Path(path)
    path.write_text(export_html(lesson_id, fps=fps), encoding="utf-8")
    return path
