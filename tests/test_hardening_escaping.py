"""Every string from a robot file (robot, joint and link names, and the warnings and lint findings that quote
them) is escaped before it reaches the panel's Markdown, which renders raw HTML: a hostile name shows as the
characters it is made of and creates no element. Headless: the Markdown the tab receives holds no live markup
from the names. In Chromium: the rendered page holds no element, link, image or frame the names asked for."""

from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest

import screwcore as sc
from screwlab.server import App
from screwlab.testing import open_tab, serving, wait_for

ROBOT_NAME = '<b id="pwn-b">bold</b><img id="pwn-img" src="x" onerror="document.title=\'pwned-img\'">'
JOINTS = [
    '<iframe id="pwn-iframe" srcdoc="<script>parent.document.title=\'pwned-iframe\'</script>"></iframe>',
    "[pwn-link](http://example.invalid/pwn-link)",
    "![pwn-image](http://127.0.0.1:9/pwn-image.png)",
    "**pwn-strong** _pwn-em_",
    "x` <img id=pwn-code src=x> `y",
    "a | b\n\n# pwn-heading",
    '<svg id="pwn-svg" onload="document.title=\'pwned-svg\'"></svg>',
    "&lt;i id=pwn-entity&gt;",
]
LIVE = ["<b id", "<img", "<iframe", "<svg", "](http", "**pwn-strong**", "_pwn-em_", "\n# pwn", "` <img", "<i id"]


def hostile_robot(path) -> None:
    screws = [[0, 0, 1, 0, -0.3 * i, 0] for i in range(len(JOINTS))]
    screws[0] = [0, 0, 2, 0, 0, 0]  # not unit: the lint quotes the joint's name
    data = {
        "name": ROBOT_NAME,
        "home": [[1, 0, 0, 2.4], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
        "joints": [{"name": n, "screw": s} for n, s in zip(JOINTS, screws)],
    }
    path.write_text(json.dumps(data))


def markdown_sent(browser) -> list[str]:
    out = []
    for m in list(browser.messages):
        if m.get("type") == "GuiMarkdownMessage":
            out.append(m["props"].get("_markdown", m["props"].get("markdown", "")))
        elif m.get("type") == "GuiUpdateMessage":
            for k in ("content", "_markdown", "markdown"):
                if k in m.get("updates", {}):
                    out.append(str(m["updates"][k]))
    return out


def test_hostile_names_reach_the_panel_only_as_text(tmp_path):
    path = tmp_path / "hostile.json"
    hostile_robot(path)
    robot = sc.load_robot(path)
    app = App(port=0, start="robot", start_params={"robot": robot})
    b, c = open_tab(app.server, record=True)
    try:
        page = wait_for(lambda: app.page(c))
        b.set_gui(page.joint_sliders[1], 0.4)  # the readouts are redrawn with the names in them
        time.sleep(1.0)
        sent = markdown_sent(b)
        assert any("pwn-link" in s for s in sent), "the names never reached the panel"
        for s in sent:
            for live in LIVE:
                assert live not in s, f"{live!r} reached the Markdown unescaped:\n{s[:400]}"
    finally:
        b.close()
        app.stop()


ELEMENTS_JS = """
() => {
  const own = (t) => [...document.querySelectorAll('*')]
    .filter((e) => e.children.length === 0 && e.textContent.trim() === t);
  return {
    ids: [...document.querySelectorAll('[id^="pwn"]')].map((e) => e.id),
    links: [...document.querySelectorAll('a[href*="pwn"], a[href*="example.invalid"]')].length,
    images: [...document.querySelectorAll('img')].filter((e) => /pwn|^x$/.test(e.getAttribute('src') || '')).length,
    frames: document.querySelectorAll('iframe').length,
    svgs: document.querySelectorAll('svg[onload]').length,
    marked: ['pwn-strong', 'pwn-em', 'pwn-heading'].flatMap(own).map((e) => e.tagName),
    title: document.title,
    text: document.body.innerText,
  };
}
"""


@pytest.mark.browser
def test_chromium_renders_hostile_names_without_creating_elements(tmp_path):
    from browser_util import CHROMIUM, CHROMIUM_ARGS, new_page

    if not os.path.exists(CHROMIUM):
        pytest.skip(f"no Chromium at {CHROMIUM}")
    sync_api = pytest.importorskip("playwright.sync_api")
    path = tmp_path / "hostile.json"
    hostile_robot(path)
    with serving("robot", str(path)) as (url, _), sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True, timeout=120_000)
        try:
            page, watch = new_page(browser)
            page.goto(url)
            page.wait_for_function("document.body.innerText.includes('pwn-link')", timeout=180_000)
            time.sleep(3.0)  # every panel drawn
            got = page.evaluate(ELEMENTS_JS)
            page.screenshot(path=str(tmp_path / "hostile.png"))
        finally:
            browser.close()
    assert got["ids"] == [] and got["links"] == 0 and got["images"] == 0, got
    assert got["frames"] == 0 and got["svgs"] == 0 and got["marked"] == [], got
    assert not got["title"].startswith("pwned"), got["title"]
    for name in ("[pwn-link](http://example.invalid/pwn-link)", "**pwn-strong** _pwn-em_", "&lt;i id=pwn-entity&gt;"):
        assert name in got["text"], f"{name!r} is not shown as written"
    assert not [u for u in watch.requests if "pwn" in u or "example.invalid" in u]
    assert np.isfinite(0)
