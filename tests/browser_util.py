"""Helpers for the real-browser test: start the app as a user would, drive headless Chromium, read its WebGL canvas.

Chromium is Debian's /usr/bin/chromium driven by Playwright's Python package (no downloaded browsers).
The init script forces `preserveDrawingBuffer` on every WebGL context and remembers the canvases that hold
one, so the 3-D view can be read directly (the largest <canvas> on a viser page is an empty overlay).
It also keeps arrow keys pressed on a GUI slider from reaching the document, where viser's keyboard camera
controls listen: a picture change after the key presses then comes from the slider, not from the camera.
"""

from __future__ import annotations

import base64
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np

from screwlab.testing import app_command

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--no-first-run",
    "--disable-gpu",
    "--disable-quic",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]
VIEWPORT = {"width": 1280, "height": 800}

INIT_SCRIPT = """
(() => {
  window.__screwlabGL = [];
  const getContext = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, attrs) {
    if (type === "webgl" || type === "webgl2" || type === "experimental-webgl") {
      attrs = Object.assign({}, attrs || {}, { preserveDrawingBuffer: true });
      const ctx = getContext.call(this, type, attrs);
      if (ctx && !window.__screwlabGL.includes(this)) window.__screwlabGL.push(this);
      return ctx;
    }
    return getContext.call(this, type, attrs);
  };
  const arrows = new Set(["ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown"]);
  const shield = (e) => {
    const t = e.target;
    if (arrows.has(e.code) && t && t.closest && t.closest('[role="slider"]')) e.stopPropagation();
  };
  const attach = () => {
    document.body.addEventListener("keydown", shield);
    document.body.addEventListener("keyup", shield);
  };
  if (document.body) attach(); else document.addEventListener("DOMContentLoaded", attach);
})();
"""

READ_CANVAS = """
([w, h]) => {
  const gl = (window.__screwlabGL || []).filter((c) => c.isConnected && c.width > 0 && c.height > 0);
  if (gl.length === 0) return null;
  const src = gl.reduce((a, b) => (a.width * a.height >= b.width * b.height ? a : b));
  const c = document.createElement("canvas");
  c.width = w; c.height = h;
  const ctx = c.getContext("2d");
  ctx.drawImage(src, 0, 0, w, h);
  const data = ctx.getImageData(0, 0, w, h).data;
  let s = "";
  for (let i = 0; i < data.length; i += 8192) s += String.fromCharCode.apply(null, data.subarray(i, i + 8192));
  return { data: btoa(s), width: src.width, height: src.height };
}
"""

SAMPLE = (320, 200)


def run_app(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(app_command(*args), cwd=ROOT, capture_output=True, text=True, timeout=timeout)


class Watch:
    """Every request URL (http, websocket) and every console error or uncaught exception of one page."""

    def __init__(self, page):
        self.requests: list[str] = []
        self.errors: list[str] = []
        page.on("request", lambda r: self.requests.append(r.url))
        page.on("websocket", lambda ws: self.requests.append(ws.url))
        page.on("console", lambda m: m.type == "error" and self.errors.append(f"console: {m.text}"))
        page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))

    def outside(self, allowed: tuple[str, ...]) -> list[str]:
        return [u for u in self.requests if not u.startswith(allowed)]


def new_page(browser):
    context = browser.new_context(viewport=VIEWPORT, service_workers="block")
    context.add_init_script(INIT_SCRIPT)
    page = context.new_page()
    page.set_default_timeout(120_000)
    return page, Watch(page)


def read_canvas(page) -> np.ndarray | None:
    """The WebGL canvas, scaled to SAMPLE, as an (h, w, 3) uint8 array; None before a WebGL context exists."""
    got = page.evaluate(READ_CANVAS, list(SAMPLE))
    if got is None:
        return None
    rgba = np.frombuffer(base64.b64decode(got["data"]), dtype=np.uint8).reshape(SAMPLE[1], SAMPLE[0], 4)
    return rgba[..., :3].copy()


def blank_reason(img: np.ndarray | None) -> str | None:
    """Why a picture counts as blank (no canvas, one flat colour, almost nothing drawn), or None if it is not."""
    if img is None:
        return "no WebGL canvas"
    flat = img.reshape(-1, 3).astype(int)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    drawn = 1 - counts.max() / len(flat)
    if len(colours) < 16:
        return f"only {len(colours)} colours"
    if drawn < 0.01:
        return f"only {100 * drawn:.2f}% of the pixels differ from the background"
    return None


def changed_fraction(a: np.ndarray, b: np.ndarray, level: int = 12) -> float:
    """Fraction of pixels whose colour differs by more than `level` (of 255) in some channel."""
    return float(np.mean(np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > level))


def wait_stable(page, timeout: float = 180, period: float = 1.5, settle: int = 3, tol: float = 0.0005):
    """Poll the WebGL canvas until it is not blank and `settle` reads in a row agree; return the last read."""
    deadline, last, agree, reason = time.monotonic() + timeout, None, 0, "never read"
    while time.monotonic() < deadline:
        img = read_canvas(page)
        reason = blank_reason(img)
        if reason is None and last is not None and changed_fraction(img, last) <= tol:
            agree += 1
            if agree >= settle - 1:
                return img
        else:
            agree = 0
        last = img if reason is None else None
        time.sleep(period)
    raise AssertionError(f"the WebGL canvas did not settle on a non-blank picture within {timeout:.0f} s ({reason})")
