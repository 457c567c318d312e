"""A worker's part in a class: the join page, the class panel on every page of a joined tab, following the
teacher, and answering the question put to the class.

A tab opens on the join page (a name and the join code shown on the projector). A joined tab follows: it
shows the teacher's page with the teacher's values, its controls disabled; "Explore on my own" frees it
(unless the teacher locked following), "Follow the teacher" brings it back in one click. A question put to
the class shows in a folder of its own above the page, checked here; the answer goes to the teacher's
console through the hub (a worker sends the hub only its roster and its students' answers).
"""

from __future__ import annotations

import html
import json
import logging
import os
import secrets
import threading
from dataclasses import dataclass, field

import viser

from .. import viser_adapter
from ..extensions import Question, questions_for
from ..markup import plain
from ..page import PAGES, Page, guarded, notify_error, register_page
from . import follow
from .hub import HubLink

log = logging.getLogger("screwlab")

MAX_NAME = 40
MAX_ANSWER = 400
CLASS_KEY = "screwlab-class"  # the browser remembers the session it joined (its id and the name), not records
TIMEOUT_S = 3.0


def clean_name(text: str) -> str:
    """A display name: printable characters only, spaces collapsed, at most MAX_NAME characters."""
    kept = "".join(ch for ch in str(text) if ch.isprintable())
    return " ".join(kept.split())[:MAX_NAME]


@dataclass
class Tab:
    client: viser.ClientHandle
    name: str = ""
    learner: str = ""
    joined: bool = False
    following: bool = True
    seed: int = field(default_factory=lambda: secrets.randbelow(2**31))  # "fresh numbers each"
    panel: object = None
    shown: tuple = ()  # (following, locked) as the class panel shows them
    question: object = None  # the QuestionView shown in this tab


class StudentRole:
    """Attached to a worker's App: students join, follow and answer. `link` reaches the hub (None in tests
    that drive `on_message` directly; then `sent` collects what would have gone to the hub)."""

    def __init__(self, app, link_env=None):
        self.app = app
        self.worker = f"{os.environ.get('SCREWLAB_WORKER_INDEX', '0')}.{os.getpid()}"
        self.session: dict = {}
        self.state: dict | None = None
        self.question: dict | None = None
        self.tabs: dict[int, Tab] = {}
        self.sent: list[dict] = []
        self._lock = threading.RLock()
        self._roster_lock = threading.Lock()  # a roster is counted and sent in one step, so the last sent is the latest
        self._leaving: set[int] = set()  # tabs sent to reconnect whose connection has not closed yet
        self._wake = threading.Condition()
        self._seq = 0
        self._closed = False
        app.start, app.start_params = "join", {}
        app.classroom = self
        app.gate = lambda client, key: key == "join" or self.is_joined(client)
        app.decorators.append(self._decorate)
        app.server.on_client_disconnect(self._gone)
        app.server.on_client_connect(self._arrived)
        self.load: dict[str, int] = {}  # worker -> its connected tabs, as the teacher's process last heard
        self.link = None
        self.link = HubLink.from_env(link_env if link_env is not None else os.environ, self.on_message, self._hello)
        self._applier = threading.Thread(target=self._apply_loop, daemon=True, name="classroom-follow")
        self._applier.start()

    # -- the hub -------------------------------------------------------------------------------------------
    def send(self, message: dict) -> None:
        if self.link is not None:
            self.link.send(message)
        else:
            self.sent.append(message)

    def _hello(self, link) -> None:
        self.link = link  # (the link may connect before its constructor has returned)
        self.send_roster()

    def send_roster(self) -> None:
        with self._roster_lock:
            with self._lock:
                students = [
                    {"tab": cid, "name": t.name, "learner": t.learner, "following": t.following}
                    for cid, t in self.tabs.items()
                    if t.joined
                ]
            self.send({"t": "roster", "worker": self.worker, "students": students, "tabs": self.tab_count()})

    def tab_count(self) -> int:
        """The tabs this worker serves: its connections but those already sent to reconnect."""
        with self._lock:
            return len(self.app.server.get_clients().keys() - self._leaving)

    def _arrived(self, client) -> None:
        """A new tab: keep the workers even. The kernel spreads connections over the workers at random (25
        and 15 of 40 were seen), and the teacher's every move is redrawn in every follower's worker, so the
        busiest worker sets how long the last student waits. A tab arriving at a worker with at least two
        more tabs than another is sent back before it joins: its browser reconnects by itself (viser's client
        does) and lands on a worker again."""
        tabs = self.tab_count()
        others = [n for w, n in self.load.items() if w != self.worker]
        if others and tabs >= min(others) + 2 and not self.is_joined(client):
            with self._lock:
                self._leaving.add(client.client_id)
            log.info(
                "worker %s has %d tabs, another %d: tab %s is sent to reconnect",
                self.worker,
                tabs,
                min(others),
                client.client_id,
            )
            viser_adapter.reconnect(self.app.server, client)
            return
        self.send_roster()

    def on_message(self, message: dict) -> None:
        kind = message["t"]
        if kind == "session":
            self.session = message
        elif kind == "load":
            self.load = {str(w): int(n) for w, n in message.get("workers", {}).items()}
        elif kind == "state":
            with self._wake:
                self.state = message
                self._seq += 1
                self._wake.notify_all()
        elif kind == "question":
            self.question = message if message.get("key") else None
            for tab in self.joined_tabs():
                if self.question is None:
                    if tab.question is not None:
                        guarded(tab.client, tab.question.remove)()
                        tab.question = None
                else:
                    self._show_question(tab)

    # -- tabs ----------------------------------------------------------------------------------------------
    def tab(self, client) -> Tab:
        with self._lock:
            return self.tabs.setdefault(client.client_id, Tab(client))

    def is_joined(self, client) -> bool:
        with self._lock:
            tab = self.tabs.get(client.client_id)
        return tab is not None and tab.joined

    def joined_tabs(self) -> list[Tab]:
        with self._lock:
            return [t for t in self.tabs.values() if t.joined]

    def _gone(self, client) -> None:
        with self._lock:
            self.tabs.pop(client.client_id, None)
            self._leaving.discard(client.client_id)
        self.send_roster()  # (the other workers' balance counts this worker's tabs)

    def join(self, client, name: str, code: str, pin: str = "", remembered: bool = False) -> None:
        """Join the class as `name` with the session's code (ValueError, shown to that tab, otherwise). The
        name is a learner's of the records (a PIN if that learner has one); `remembered`: this browser joined
        this session before (a reload, or its worker restarted) as the learner it still has."""
        expected = str(self.session.get("code", ""))
        if expected and code.strip().upper() != expected:
            raise ValueError("that is not this class's join code (it is on the projector)")
        learner = self.app.learner(client)
        if not (remembered and learner.name):
            name = clean_name(name)
            if not name:
                raise ValueError("type your name to join")
            learner, _ = self.app.learners.sign_in(client, name, pin)
        tab = self.tab(client)
        with self._lock:
            tab.name, tab.learner, tab.joined, tab.following = learner.name or name, learner.id, True, True
        remember = json.dumps({"session": self.session.get("id"), "name": tab.name})
        storage = getattr(client, "local_storage", None)
        if storage is not None:
            try:
                storage.set_item(CLASS_KEY, remember)
            except Exception:  # a browser that keeps nothing joins again by hand after a reload
                log.debug("could not remember the class in tab %s", client.client_id, exc_info=True)
        self.send_roster()
        if self.question is not None:
            self._show_question(tab)
        self.catch_up(tab)

    def set_following(self, client, following: bool) -> None:
        tab = self.tab(client)
        if not following and self.locked:
            raise ValueError("the teacher is leading: following is locked for now")
        tab.following = bool(following)
        self.send_roster()
        if tab.following:
            self.catch_up(tab)
        else:
            page = self.app.page(client)
            if page is not None:
                self._decorate(client, page)

    @property
    def locked(self) -> bool:
        return bool(self.state and self.state.get("locked"))

    def catch_up(self, tab: Tab) -> None:
        """Show the teacher's current page and values in this tab now."""
        state = self.state
        if state is None:
            page = self.app.page(tab.client)
            if page is None or page.key == "join":
                self.app.open(tab.client, "home")
            return
        self._apply(tab, state)

    # -- following -----------------------------------------------------------------------------------------
    def _apply_loop(self) -> None:
        seen = 0
        while not self._closed:
            with self._wake:
                while self._seq == seen and not self._closed:
                    self._wake.wait(1.0)
                seen, state = self._seq, self.state  # only the latest state is applied
            if state is None:
                continue
            for tab in self.joined_tabs():
                if tab.following or state.get("locked"):
                    tab.following = True
                    self._apply(tab, state)

    def _apply(self, tab: Tab, state: dict) -> None:
        key = state.get("page")
        if key not in PAGES or not PAGES[key].shared or not self.is_joined(tab.client):
            return  # (a tab that went away meanwhile is not followed)
        try:  # (the control's own callback sends what it drew; no second flush here)
            self._apply_now(tab, state)
        except Exception as exc:
            log.exception("following the teacher failed in tab %s", tab.client.client_id)
            notify_error(tab.client, "Could not follow the teacher", exc)

    def _apply_now(self, tab: Tab, state: dict) -> None:
        before = self.app.page(tab.client)
        page = follow.apply_state(self.app, tab.client, state)
        if page is before and page is not None and tab.shown != (tab.following, self.locked):
            self._show_status(tab)  # (a new page was decorated when it opened)
        camera = state.get("camera")
        if camera:
            try:
                tab.client.camera.position = tuple(camera["position"])
                tab.client.camera.look_at = tuple(camera["look_at"])
            except Exception:  # a tab that has not reported its camera yet
                log.debug("could not move a follower's camera", exc_info=True)

    # -- the class panel on every page ---------------------------------------------------------------------
    def _decorate(self, client, page) -> None:
        tab = self.tab(client)
        if not tab.joined or page.key == "join":
            return
        gui = client.gui
        folder = page.own(gui.add_folder("Class", order=-1000.0))
        with folder:
            status = gui.add_markdown("")
            explore = gui.add_button("Explore on my own", icon=viser.Icon.WALK)
            rejoin = gui.add_button("Follow the teacher", icon=viser.Icon.USERS)
        explore.on_click(guarded(client, lambda _: self.set_following(client, False), title="Could not explore"))
        rejoin.on_click(guarded(client, lambda _: self.set_following(client, True), title="Could not follow"))
        tab.panel = (status, explore, rejoin, page)
        self._show_status(tab)

    def _show_status(self, tab: Tab) -> None:
        if tab.panel is None:
            return
        status, explore, rejoin, page = tab.panel
        if viser_adapter.is_removed(status):
            return
        following = tab.following or self.locked
        tab.shown = (tab.following, self.locked)
        who = plain(tab.name)
        if following:
            text = f"**{who}**, you are following the teacher" + (" (the teacher is leading)" if self.locked else "")
        else:
            text = f"**{who}**, you are exploring on your own"
        status.content = text
        explore.visible = following
        explore.disabled = self.locked
        rejoin.visible = not following
        for handle in follow.controls(page).values():
            handle.disabled = following
        nav = self.app.nav_button(tab.client)
        if nav is not None:
            nav.disabled = following  # a follower goes where the teacher goes

    # -- the question put to the class ---------------------------------------------------------------------
    def _question(self) -> tuple[Question, int] | None:
        q = self.question
        if q is None:
            return None
        found = [x for x in questions_for(q["page"], q["params"]) if x.key == q["key"]]
        return (found[0], q["seed"]) if found else None

    def _show_question(self, tab: Tab) -> None:
        found = self._question()
        if found is None:
            return
        question, seed = found
        guarded(tab.client, lambda: QuestionView.show(self, tab, question, seed), title="Could not show the question")()

    def remembered(self, client) -> bool:
        """Whether this browser joined this session before (read from its storage; waits for the browser)."""
        storage = getattr(client, "local_storage", None)
        if storage is None or not self.session.get("id"):
            return False
        try:
            data = json.loads(storage.get_item(CLASS_KEY, timeout=TIMEOUT_S) or "{}")
        except (RuntimeError, TimeoutError, ValueError, TypeError):
            return False
        return isinstance(data, dict) and data.get("session") == self.session.get("id")

    def submit(self, tab: Tab, question: Question, seed: int, text: str):
        text = str(text)[:MAX_ANSWER]
        verdict = question.check(text, seed)
        q = self.question or {}
        lesson, _, exercise = question.key.partition("/")
        try:
            self.app.records.record_answer(
                self.app.learner(tab.client),
                lesson,
                exercise or question.key,
                text,
                {"seed": seed, "class": self.session.get("id")},
                verdict.correct,
            )
        except Exception:  # the records say their own faults; the class goes on
            log.exception("could not record a class answer")
        self.send(
            {
                "t": "answer",
                "qid": q.get("qid"),
                "worker": self.worker,
                "tab": tab.client.client_id,
                "learner": tab.learner,
                "name": tab.name,
                "text": text,
                "correct": bool(verdict.correct),
                "kind": verdict.kind,
            }
        )
        return verdict

    def close(self) -> None:
        self._closed = True
        with self._wake:
            self._wake.notify_all()
        if self.link is not None:
            self.link.close()


class QuestionView:
    """The "Question from the teacher" folder of one tab (above the page, its own; it stays when the page
    changes, until the teacher closes the question)."""

    def __init__(self, role: StudentRole, tab: Tab, question: Question, seed: int):
        self.role, self.tab, self.question, self.seed = role, tab, question, seed
        gui = tab.client.gui
        prompt, expected = question.pose(seed)
        self.qid = (role.question or {}).get("qid")
        self.folder = gui.add_folder("Question from the teacher", order=-999.0)
        with self.folder:
            gui.add_markdown(f"**{html.escape(question.title)}**\n\n{prompt}\n\n{expected}")
            self.answer = gui.add_text("answer", "")
            self.submit = gui.add_button("Submit")
            self.feedback = gui.add_markdown("")
            self.solution = gui.add_markdown(question.solution(seed), visible=False)
        self.submit.on_click(guarded(tab.client, lambda _: self.check(), title="Could not check the answer"))
        self.reveal((role.question or {}).get("revealed", False))

    @classmethod
    def show(cls, role: StudentRole, tab: Tab, question: Question, seed: int | None) -> QuestionView:
        seed = tab.seed if seed is None else int(seed)
        old = tab.question
        qid = (role.question or {}).get("qid")
        if old is not None and old.qid == qid and not viser_adapter.is_removed(old.folder):
            old.reveal((role.question or {}).get("revealed", False))
            return old
        if old is not None:
            old.remove()
        tab.question = cls(role, tab, question, seed)
        return tab.question

    def check(self):
        verdict = self.role.submit(self.tab, self.question, self.seed, self.answer.value)
        self.feedback.content = ("**✓** " if verdict.correct else "✗ ") + verdict.message
        return verdict

    def reveal(self, shown: bool) -> None:
        self.solution.visible = bool(shown)

    def remove(self) -> None:
        if not viser_adapter.is_removed(self.folder):
            self.folder.remove()


@register_page
class JoinPage(Page):
    """A student's first page in a class: a name and the join code."""

    key = "join"
    title = "Join the class"

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        learner = app.learner(client) if app is not None else None
        with self.panel:
            self.gui.add_markdown(
                "**Join the class.** Type your name (classmates and the teacher see it) and the join code "
                "shown on the projector. A PIN only if you gave your name one."
            )
            self.name_field = self.gui.add_text("your name", (learner.name or "") if learner else "")
            self.pin_field = self.gui.add_text("PIN (if you have one)", "")
            self.code_field = self.gui.add_text("join code", "")
            self.join_button = self.on(self.gui.add_button("Join", icon=viser.Icon.LOGIN), lambda _: self.join())
        role = getattr(app, "classroom", None)
        if role is not None and learner is not None and learner.name:
            threading.Thread(target=self._rejoin, args=(role,), daemon=True, name="class-rejoin").start()

    def _rejoin(self, role) -> None:
        """A browser that joined this session before (a reload, a restarted worker) joins again by itself."""
        if role.remembered(self.client) and not self.closed:
            with self.lock:
                if not self.closed:
                    guarded(
                        self.client, lambda: role.join(self.client, "", role.session.get("code", ""), remembered=True)
                    )()

    def join(self) -> None:
        role = getattr(self.app, "classroom", None)
        if role is None:
            raise RuntimeError("this server is not serving a class")
        pin, self.pin_field.value = self.pin_field.value, ""
        role.join(self.client, self.name_field.value, self.code_field.value, pin=pin)
