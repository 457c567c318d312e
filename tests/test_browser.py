"""Real-browser tests: `screwlab` as a user starts it, in headless Chromium (Debian's, through Playwright).

One browser serves the whole module (a browser check costs about a minute on a loaded 2-core machine).
The robot test moves a joint slider with the keyboard; arrow keys on a slider are kept from viser's
keyboard camera controls (see browser_util), so the picture can only change because the slider moved
the robot. Screenshots go to docs/screenshots/, which the README shows.
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest
from browser_util import (
    ROOT,
    blank_reason,
    changed_fraction,
    new_page,
    run_app,
    wait_stable,
)

from screwlab.testing import serving

pytestmark = pytest.mark.browser

SHOTS = ROOT / "docs" / "screenshots"
MOVE = 0.06  # how far the key presses move the joint (rad or m)
MAX_PRESSES = 8
SAMPLE_W = 320  # the screenshot is read at about this width
LOCAL = ("http://127.0.0.1:", "ws://127.0.0.1:", "data:", "blob:")

SLIDERS_JS = """
() => [...document.querySelectorAll('label[for]')].flatMap((label) => {
  const root = document.getElementById(label.htmlFor);
  const thumb = root && root.querySelector('[role="slider"]');
  if (!thumb) return [];
  const box = root.parentElement.querySelector('input');
  return [{ uuid: label.htmlFor, label: label.textContent.trim(), now: Number(thumb.getAttribute('aria-valuenow')),
            min: Number(thumb.getAttribute('aria-valuemin')), max: Number(thumb.getAttribute('aria-valuemax')),
            shown: box ? box.value : null }];
})
"""


PANEL_MATH_JS = """
() => {
  // The control panel: the smallest ancestor of the Home button that holds a <math> and no <canvas>.
  const home = [...document.querySelectorAll('button')].find((b) => b.textContent.trim() === 'Home');
  let panel = home;
  while (panel && !panel.querySelector('math')) panel = panel.parentElement;
  if (!panel || panel.querySelector('canvas')) return [];
  return [...panel.querySelectorAll('math')].map((e) => {
    const r = e.getBoundingClientRect();
    return [r.width, r.height, getComputedStyle(e).display];
  });
}
"""


def sliders(page) -> dict[str, dict]:
    return {s["label"]: s for s in page.evaluate(SLIDERS_JS)}


def joint_slider(page) -> dict:
    """The first joint-angle slider of the robot view (not a joint-rate or display slider)."""
    found = list(sliders(page).values())
    joints = [s for s in found if not re.search(r"rate|θ̇|dot|speed|scale|density|extent|size", s["label"], re.I)]
    assert joints, f"no joint slider among {[s['label'] for s in found]}"
    return joints[0]


def wait_value(page, uuid: str, ok, timeout: float = 60) -> float:
    """Poll a slider's aria-valuenow until ok(value); return it."""
    deadline, value = time.monotonic() + timeout, None
    while time.monotonic() < deadline:
        value = page.evaluate(
            "uuid => Number(document.querySelector(`[id='${uuid}'] [role='slider']`).getAttribute('aria-valuenow'))",
            uuid,
        )
        if ok(value):
            return value
        time.sleep(0.2)
    raise AssertionError(f"slider {uuid}: value {value} after {timeout:.0f} s")


ERROR_TOAST = re.compile(r"error|could not|cannot|failed|went wrong", re.I)


def close_notifications(page) -> None:
    """Close toasts (e.g. "Software WebGL rendering detected") so the screenshots show the scene; a toast
    reporting an error (a failed callback shows one) fails the test."""
    titles = [t.strip() for t in page.locator(".mantine-Notification-title").all_inner_texts()]
    assert not [t for t in titles if ERROR_TOAST.search(t)], f"the page shows error notifications: {titles}"
    for button in page.locator(".mantine-Notification-closeButton").all():
        button.click()


def test_robot_view_renders_and_follows_a_joint_slider(browser):
    """The view settles on a non-blank picture; arrow keys on the first joint slider move its value by
    whole steps (thumb and number box); the settled picture then differs. Camera keys are shielded and
    the pointer rests on the panel, so with a slider whose callback does nothing the picture stays put
    and the test fails (checked against a stand-in app whose joint-1 slider had no callback)."""
    SHOTS.mkdir(parents=True, exist_ok=True)
    timings = {}
    t0 = time.monotonic()
    with serving("robot", "ur5") as (url, proc):
        page, watch = new_page(browser)
        page.goto(url)
        page.wait_for_selector('[role="slider"]', timeout=120_000)
        wait_stable(page)
        timings["first stable picture"] = round(time.monotonic() - t0, 1)
        joint = joint_slider(page)
        thumb = page.locator(f'[id="{joint["uuid"]}"] [role="slider"]')
        close_notifications(page)
        thumb.hover()  # the pointer rests on the panel, not on the 3-D view, from here on
        before = wait_stable(page, settle=2)
        page.screenshot(path=str(SHOTS / "robot_ur5.png"))
        timings["screenshot"] = round(time.monotonic() - t0, 1)

        key, sign = ("ArrowRight", 1) if joint["now"] < 0.5 * (joint["min"] + joint["max"]) else ("ArrowLeft", -1)
        thumb.focus()
        page.keyboard.press(key)
        wait_value(page, joint["uuid"], lambda v, v0=joint["now"]: v != v0)
        step = abs(sliders(page)[joint["label"]]["now"] - joint["now"])
        presses = int(np.clip(np.ceil(MOVE / step), 1, MAX_PRESSES))
        for _ in range(presses - 1):
            page.keyboard.press(key)
        target = joint["now"] + sign * presses * step
        wait_value(page, joint["uuid"], lambda v: abs(v - target) < 0.5 * step)
        timings["slider moved"] = round(time.monotonic() - t0, 1)
        moved = sliders(page)[joint["label"]]
        assert float(moved["shown"]) == pytest.approx(target, abs=0.5 * step), (joint, moved)

        after = wait_stable(page)
        timings["after the slider"] = round(time.monotonic() - t0, 1)
        close_notifications(page)
        page.screenshot(path=str(SHOTS / "robot_ur5_moved.png"))
        change = changed_fraction(before, after)
        assert change > 0.002, (
            f"moving {joint['label']!r} {joint['now']} -> {moved['now']} changed {change:.4%} of the view"
        )

        assert proc.poll() is None, "the app stopped"
        assert not watch.errors, watch.errors
        assert not watch.outside(LOCAL), f"requests outside 127.0.0.1: {watch.outside(LOCAL)}"
        assert any(u.startswith("ws://127.0.0.1:") for u in watch.requests), watch.requests
        page.context.close()
    print(f"robot view: {presses} key presses, {change:.2%} of the view changed; timings (s):", timings)


def lesson_ids() -> list[str]:
    """Lesson ids from `screwlab lessons`; skips while that subcommand does not exist yet."""
    try:
        from screwlab.cli import build_parser

        build_parser().parse_args(["lessons"])
    except (ImportError, SystemExit):
        pytest.skip("`screwlab lessons` does not exist yet (lessons not built)")
    out = run_app("lessons")
    assert out.returncode == 0, out.stderr
    rows = [line.split() for line in out.stdout.splitlines() if line.strip()]
    ids = [r[1] if r[0].isdigit() and len(r) > 1 else r[0] for r in rows]  # "  2  twists  Twists" -> twists
    if not ids:
        pytest.skip("`screwlab lessons` lists no lesson yet")
    return ids


def pick_lesson(ids: list[str]) -> str:
    return next((i for i in ids if "twist" in i), ids[0])


def test_lesson_page_shows_rendered_math(browser):
    lesson = pick_lesson(lesson_ids())
    with serving("lesson", lesson) as (url, proc):
        page, watch = new_page(browser)
        page.goto(url)
        page.wait_for_selector("math", state="attached", timeout=120_000)
        found = page.evaluate(PANEL_MATH_JS)
        # Chromium lays out MathML it renders as display "inline math" / "block math" (not as unknown inline text)
        rendered = [f for f in found if f[0] > 1 and f[1] > 1 and "math" in f[2]]
        assert rendered, f"lesson {lesson!r}: no rendered <math> in the panel among {found[:5]} ({len(found)})"
        close_notifications(page)
        page.screenshot(path=str(SHOTS / f"lesson_{lesson}.png"))
        assert not watch.errors, watch.errors
        assert not watch.outside(LOCAL), watch.outside(LOCAL)
        page.context.close()


def test_exported_lesson_renders_from_file(browser, tmp_path):
    lesson = pick_lesson(lesson_ids())
    try:
        from screwlab.cli import build_parser

        build_parser().parse_args(["export", lesson, "-o", "x.html"])
    except (ImportError, SystemExit):
        pytest.skip("`screwlab export` does not exist yet")
    target = tmp_path / f"{lesson}.html"
    out = run_app("export", lesson, "-o", str(target))
    assert out.returncode == 0, out.stderr
    assert target.stat().st_size > 10_000
    page, watch = new_page(browser)
    page.goto(target.as_uri())
    img = wait_stable(page)
    assert blank_reason(img) is None
    assert not watch.errors, watch.errors
    outside = watch.outside(("file://", "data:", "blob:"))
    assert not outside, f"the exported page requested {outside}"
    page.context.close()


def test_robot_view_screenshot_button_saves_the_3d_view_as_png(browser):
    """The Screenshot (PNG) button: the server asks this tab for a render of its 3-D view and sends it back
    as a download; the file is a PNG of the view's size that is not blank."""
    from test_app_robot_view import decode_png

    with serving("robot", "panda") as (url, proc):
        page, watch = new_page(browser)
        page.goto(url)
        page.wait_for_selector('[role="slider"]', timeout=120_000)
        wait_stable(page)
        close_notifications(page)
        size = page.evaluate(
            "() => { const c = window.__screwlabGL.filter((c) => c.isConnected)[0];"
            " return [c.clientWidth, c.clientHeight]; }"
        )
        with page.expect_download(timeout=120_000) as got:
            page.locator("button", has_text="Screenshot (PNG)").click()
        download = got.value
        assert download.suggested_filename.endswith(".png")
        image = decode_png(open(download.path(), "rb").read())
        assert abs(image.shape[1] - size[0]) <= 2 and abs(image.shape[0] - size[1]) <= 2, (image.shape, size)
        step = max(1, image.shape[1] // SAMPLE_W)
        assert blank_reason(image[::step, ::step, :3]) is None
        close_notifications(page)  # no error toast
        assert proc.poll() is None and not watch.errors, watch.errors
        page.context.close()
