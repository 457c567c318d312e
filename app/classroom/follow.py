"""Following: what a tab shows, as plain data read from the teacher's tab and applied to a student's.

A tab's state is {"page": key, "params": {...}, "values": {path: value}}: its page's key, the parameters that
build it again (Page.follow_params()), and the values of the page's controls (viser_adapter.gui_inputs of its
panel, by the path of labels). Applying a state to another tab opens the same page there if another one is
open, then assigns each value that differs: an assignment on the server runs the control's callbacks, as a
move in that tab's browser would, so each student's scene is built where that student is served.
"""

from __future__ import annotations

import math

from .. import viser_adapter


def _plain(value):
    """A control's value as JSON data (tuples as lists), or None when it is not one."""
    if isinstance(value, bool | str | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, tuple | list) and all(isinstance(x, int | float) and math.isfinite(x) for x in value):
        return list(value)
    return None


def controls(page) -> dict[str, object]:
    """path -> handle of the page's followed controls (found once per page: a page builds its panel once)."""
    found = getattr(page, "_followed_controls", None)
    if found is None:
        found = page._followed_controls = dict(viser_adapter.gui_inputs(page.panel))
    return found


def page_state(page) -> dict:
    """The state of the page open in a tab."""
    values = {}
    for path, handle in controls(page).items():
        v = _plain(handle.value)
        if v is not None:
            values[path] = v
    return {"page": page.key, "params": page.follow_params(), "values": values}


def _same(a, b) -> bool:
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        try:
            return abs(float(a) - float(b)) <= 1e-12 * max(1.0, abs(float(b)))
        except (TypeError, ValueError):
            return False
    return a == b


def apply_state(app, client, state: dict):
    """Bring the tab of `client` to `state`: the page (opened when its key or parameters differ), then each
    control's value. Returns the page open afterwards."""
    page = app.page(client)
    params = state.get("params", {})
    if page is None or page.key != state["page"] or page.follow_params() != params:
        page = app.open(client, state["page"], **params)
    handles = controls(page)
    for path, value in state.get("values", {}).items():
        if app.page(client) is not page or page.closed:
            break  # a control opened another page (e.g. the robot menu): the next state goes on from there
        handle = handles.get(path)
        if handle is None or _same(handle.value, value):
            continue
        with page.lock:
            handle.value = tuple(value) if isinstance(value, list) else value
    return app.page(client)
