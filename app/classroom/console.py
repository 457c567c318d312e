"""The teacher's console: the teacher's own screwlab (on 127.0.0.1 unless asked otherwise) that leads a class.

Every page the teacher opens carries a "Class" folder: how many joined and follow, pacing (lock following),
sharing the camera, the projector style, and putting the page's exercise to the class. The console page
("class") shows the students' URL, its QR code and the join code large for the projector, who is there, and
the answers to the question live: how many answered and answered right, the wrong answers grouped as bars,
who has not answered (names hidden on request), and a button that reveals the solution to every student.

What reaches the students is the state of the teacher's leading tab (page, parameters, control values and,
if shared, the camera), sent through the hub when it changes; each student's scene is built in the worker
that serves that student. No student message reaches this process's GUI: the students' browsers speak to
the workers only.
"""

from __future__ import annotations

import hmac
import html
import logging
import threading
import time

import numpy as np
import viser

from .. import viser_adapter
from ..extensions import questions_for
from ..markup import plain
from ..page import Page, guarded, register_page
from ..primitives import emphasis
from . import follow
from .session import Answer, Session

log = logging.getLogger("screwlab")

POLL_S = 0.005  # the teacher's tab is read 200 times a second (≈ 50 µs each); a change goes out at once
RESULTS_S = 0.2  # the console's results are redrawn at most 5 times a second
BAR = 24  # characters of the longest bar


def qr_image(text: str, scale: int = 8) -> np.ndarray:
    """The QR code of `text` as an RGB image (black on white, a 4-module quiet zone)."""
    import segno

    m = np.array(segno.make(text, error="m").matrix, dtype=bool)
    m = np.pad(m, 4)
    img = np.where(m, 0, 255).astype(np.uint8)
    img = np.kron(img, np.ones((scale, scale), dtype=np.uint8))
    return np.repeat(img[:, :, None], 3, axis=2)


def bars(rows: list[tuple[str, int]], total: int) -> str:
    """Markdown lines "████ 5 · label" for the wrong answers, longest first."""
    if not rows:
        return "_no wrong answers_"
    top = max(c for _, c in rows)
    lines = []
    for label, count in rows:
        width = max(1, round(BAR * count / top))
        lines.append(f"`{'█' * width}` **{count}** · {plain(label)}")
    return "  \n".join(lines)


class TeacherRole:
    """Attached to the teacher's App: reads its leading tab, keeps the Session, talks to the hub."""

    def __init__(self, app, hub, session: Session, student_urls: list[str], pin: str | None = None, records=None):
        self.app, self.hub, self.session = app, hub, session
        self.records = records if records is not None else app.records  # where the class's answers are kept
        self.student_urls = list(student_urls)
        self.pin = pin
        self.unlocked: set[int] = set()
        self.leader: viser.ClientHandle | None = None
        self.followed: dict | None = None  # the state of the last page of the teacher's the class can follow
        self.results_views: list[ConsolePage] = []
        self._dirty = threading.Event()
        self._closed = threading.Event()
        self._last_sent: dict | None = None
        app.classroom = self
        app.start, app.start_params = ("teacher-pin" if pin else "class"), {}
        app.decorators.append(self._decorate)
        app.server.on_client_connect(self._connected)
        app.server.on_client_disconnect(self._disconnected)
        self._worker_of: dict[int, str] = {}  # hub connection -> the worker name its roster gave
        self._tabs: dict[str, int] = {}  # worker -> its connected tabs (for the workers' balance)
        self._load_lock = threading.Lock()  # one update of `_tabs` and its broadcast at a time, in order
        hub.on_message(self._from_worker)
        hub.on_disconnect(self._worker_gone)
        hub.broadcast({"t": "session", "id": session.id, "code": session.code})
        hub.broadcast({"t": "question", "key": None})
        for target, name in ((self._poll, "classroom-lead"), (self._results_loop, "classroom-results")):
            threading.Thread(target=target, daemon=True, name=name).start()

    # -- tabs of the teacher -------------------------------------------------------------------------------
    def _connected(self, client) -> None:
        if self.pin is None:
            self.unlocked.add(client.client_id)
            self.leader = client

    def _disconnected(self, client) -> None:
        self.unlocked.discard(client.client_id)
        if self.leader is not None and self.leader.client_id == client.client_id:
            others = [c for cid, c in self.app.server.get_clients().items() if cid in self.unlocked]
            self.leader = others[-1] if others else None

    def check_pin(self, client, pin: str) -> None:
        if self.pin is None or hmac.compare_digest(str(pin).strip(), self.pin):
            self.unlocked.add(client.client_id)
            self.leader = client
            self.app.open(client, "class")
        else:
            time.sleep(1.0)  # a guess costs a second
            raise ValueError("wrong PIN (it is printed in the terminal that started the class)")

    def allowed(self, client) -> bool:
        return self.pin is None or client.client_id in self.unlocked

    # -- leading -------------------------------------------------------------------------------------------
    def state(self) -> dict | None:
        """The leading tab's state as students get it; while the teacher is on a console page, the last page
        the class could follow. None before there is any."""
        client = self.leader
        page = self.app.page(client) if client is not None else None
        if page is not None and page.shared and not page.closed:
            self.followed = follow.page_state(page)
        if self.followed is None:
            return None
        state = {"t": "state", **self.followed, "locked": self.session.locked, "projector": self.session.projector}
        if self.session.share_camera and client is not None:
            try:
                cam = client.camera
                state["camera"] = {
                    "position": [float(x) for x in cam.position],
                    "look_at": [float(x) for x in cam.look_at],
                }
            except Exception:  # no camera reported yet
                pass
        return state

    def _poll(self) -> None:
        while not self._closed.wait(POLL_S):
            try:
                state = self.state()
            except Exception:  # a page closing under us: read it again next time
                log.debug("reading the teacher's tab failed", exc_info=True)
                continue
            if state is not None and state != self._last_sent:
                self._last_sent = state
                self.hub.broadcast(state)

    def broadcast_now(self) -> None:
        state = self.state()
        if state is not None:
            self._last_sent = state
            self.hub.broadcast(state)

    # -- the workers ---------------------------------------------------------------------------------------
    def _from_worker(self, wid: int, message: dict) -> None:
        kind = message.get("t")
        if kind == "roster":
            worker = str(message.get("worker", wid))
            self._worker_of[wid] = worker
            self.session.set_roster(worker, list(message.get("students", [])))
            self._set_load(worker, int(message.get("tabs", 0)))
        elif kind == "answer":
            qid = message.get("qid")
            learner = str(message.get("learner") or f"{message.get('worker')}:{message.get('tab')}")
            answer = Answer(
                learner,
                str(message.get("name", ""))[:40],
                str(message.get("text", ""))[:400],
                bool(message.get("correct")),
                str(message.get("kind", ""))[:80],
            )
            q = self.session.question
            if isinstance(qid, int) and self.session.record(qid, answer) and q is not None and q.qid == qid:
                try:
                    self.records.record_class_answer(
                        self.session.id,
                        answer.sid,
                        answer.name,
                        q.key,
                        q.title,
                        q.seed,
                        answer.text,
                        answer.correct,
                        answer.kind,
                    )
                except Exception:  # the records say their own faults; the class goes on
                    log.exception("could not keep a class answer")
        self._refresh()

    def _worker_gone(self, wid: int) -> None:
        """A worker's connection closed (it died, or is restarting): its students are not here until its
        successor (or another worker) says so."""
        worker = self._worker_of.pop(wid, None)
        if worker is not None:
            self.session.drop_worker(worker)
            self._set_load(worker, None)
        self._refresh()

    def _set_load(self, worker: str, tabs: int | None) -> None:
        with self._load_lock:
            if tabs is None:
                self._tabs.pop(worker, None)
            else:
                self._tabs[worker] = tabs
            self.hub.broadcast({"t": "load", "workers": dict(self._tabs)})

    def _refresh(self) -> None:
        self._dirty.set()

    def _results_loop(self) -> None:
        while not self._closed.is_set():
            if not self._dirty.wait(1.0):
                continue
            self._dirty.clear()
            for view in list(self.results_views):
                if view.closed:
                    self.results_views.remove(view)
                    continue
                guarded(view.client, view.show_results, title="Could not show the results")()
            for client in list(self.app.server.get_clients().values()):
                page = self.app.page(client)
                panel = getattr(page, "_class_status", None)
                if panel is not None and not viser_adapter.is_removed(panel):
                    guarded(client, lambda p=page: self._show_counts(p), title="Class panel")()
            self._closed.wait(RESULTS_S)

    # -- asking --------------------------------------------------------------------------------------------
    def ask(self, page, index: int, same_numbers: bool) -> None:
        qs = questions_for(page.key, page.follow_params())
        if not 0 <= index < len(qs):
            raise ValueError("this page has no such exercise to put to the class")
        q = qs[index]
        posed = self.session.pose(page.key, page.follow_params(), q.key, q.title, same_numbers)
        self.broadcast_now()
        self.hub.broadcast(posed.message())
        self._refresh()

    def reveal(self) -> None:
        q = self.session.question
        if q is None:
            raise ValueError("no question is open")
        q.revealed = True
        self.hub.broadcast(q.message())
        self._refresh()

    def close_question(self) -> None:
        self.session.question = None
        self.hub.broadcast({"t": "question", "key": None})
        self._refresh()

    # -- the class panel on the teacher's pages ------------------------------------------------------------
    def _decorate(self, client, page) -> None:
        if not self.allowed(client) or page.key in ("teacher-pin",):
            return
        gui = client.gui
        folder = page.own(gui.add_folder("Class", order=-1000.0))
        with folder:
            page._class_status = gui.add_markdown("")
            lock = gui.add_checkbox("lock following (pace the class)", self.session.locked)
            camera = gui.add_checkbox("share my camera", self.session.share_camera)
            projector = gui.add_checkbox("projector style", self.session.projector)
            qs = questions_for(page.key, page.follow_params()) if page.shared else []
            if qs:
                titles = [f"{i + 1}. {q.title}" for i, q in enumerate(qs)]
                which = gui.add_dropdown("exercise", titles, initial_value=titles[0])
                same = gui.add_checkbox("same numbers for all", True)
                ask = gui.add_button("Ask the class", icon=viser.Icon.QUESTION_MARK)
                ask.on_click(
                    guarded(client, lambda _: self.ask(page, titles.index(which.value), same.value), title="Ask")
                )
            if page.key != "class":
                console = gui.add_button("Class console", icon=viser.Icon.PRESENTATION)
                console.on_click(guarded(client, lambda _: self.app.open(client, "class"), title="Console"))
        lock.on_update(guarded(client, lambda _: self._set("locked", lock.value), title="Lock"))
        camera.on_update(guarded(client, lambda _: self._set("share_camera", camera.value), title="Camera"))
        projector.on_update(guarded(client, lambda _: self._set_projector(client, projector.value), title="Style"))
        if self.session.projector:
            emphasis.emphasize(client.scene, emphasis.PROJECTOR)
        self._show_counts(page)

    def _set(self, name: str, value: bool) -> None:
        setattr(self.session, name, bool(value))
        self.broadcast_now()

    def _set_projector(self, client, on: bool) -> None:
        if bool(on) == self.session.projector:
            return
        self.session.projector = bool(on)
        emphasis.emphasize(client.scene, emphasis.PROJECTOR if on else 1 / emphasis.PROJECTOR)
        self.broadcast_now()

    def _show_counts(self, page) -> None:
        joined, following = self.session.counts()
        url = self.student_urls[0] if self.student_urls else ""
        text = (
            f"**{joined}** joined · **{following}** following · join code **{self.session.code}**  \n"
            f"students open {html.escape(url)}"
        )
        q = self.session.question
        if q is not None:
            r = self.session.results(q.qid)
            text += (
                f"  \nquestion: **{r.answered}** of {r.joined} answered · **{r.right}** right (the console has more)"
            )
        page._class_status.content = text

    def close(self) -> None:
        self._closed.set()


@register_page
class ConsolePage(Page):
    """The console: join information large, who is there, and the question's results."""

    key = "class"
    title = "Class console"
    shared = False

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        role: TeacherRole = getattr(app, "classroom", None)
        if role is None or not role.allowed(client):
            raise PermissionError("the class console is the teacher's")
        self.role = role
        urls = role.student_urls or ["(no address)"]
        with self.panel:
            self.gui.add_markdown(
                f"## Join the class\n\nOpen **{html.escape(urls[0])}** and type the code\n\n"
                f"# {role.session.code}\n\n" + "".join(f"or {html.escape(u)}  \n" for u in urls[1:])
            )
            self.gui.add_image(qr_image(urls[0]), label="students' URL", format="png")
            self.back = self.on(
                self.gui.add_button("Back to the class's page", icon=viser.Icon.ARROW_BACK), self.go_back
            )
            with self.gui.add_folder("Who is here"):
                self.roster = self.gui.add_markdown("")
            with self.gui.add_folder("The question"):
                self.hide_names = self.gui.add_checkbox("hide names (for the projector)", False)
                self.results = self.gui.add_markdown("")
                self.reveal_button = self.on(self.gui.add_button("Reveal the solution to all"), lambda _: role.reveal())
                self.close_button = self.on(self.gui.add_button("Close the question"), lambda _: role.close_question())
            self.on(self.hide_names, lambda _: self.show_results())
        role.results_views.append(self)
        self.show_results()

    def go_back(self, _=None) -> None:
        last = self.role.followed or {"page": "home", "params": {}}
        self.app.open(self.client, last["page"], **last.get("params", {}))

    def show_results(self) -> None:
        s = self.role.session
        hide = bool(self.hide_names.value)
        students = s.students()
        if hide:
            self.roster.content = f"{len(students)} students joined (names hidden)"
        else:
            rows = [f"{plain(st.name)}{'' if st.following else ' (exploring)'}" for st in students]
            self.roster.content = "  \n".join(rows) or "_nobody yet_"
        q = s.question
        if q is None:
            self.results.content = "_No question is open. Open a lesson and use “Ask the class” in its Class folder._"
            return
        r = s.results(q.qid)
        head = (
            f"**{html.escape(q.title)}** ({'the same numbers for all' if q.seed is not None else 'fresh numbers each'})"
            f"  \n**{r.answered}** of {r.joined} answered · **{r.right}** right · {r.answered - r.right} wrong"
        )
        missing = (
            f"{len(r.missing)} have not answered"
            if hide
            else ("not answered yet: " + ", ".join(plain(n) for n in r.missing) if r.missing else "everyone answered")
        )
        self.results.content = f"{head}\n\n**wrong answers**  \n{bars(r.wrong, r.answered)}\n\n{missing}"


@register_page
class TeacherPinPage(Page):
    """The PIN the console asks for when it is served beyond this machine (--teacher-host)."""

    key = "teacher-pin"
    title = "Teacher's console"
    shared = False

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        with self.panel:
            self.gui.add_markdown(
                "This is the teacher's console. Type the PIN printed in the terminal that started the class."
            )
            self.pin = self.gui.add_text("PIN", "")
            self.on(self.gui.add_button("Open the console", icon=viser.Icon.LOCK), self.unlock)

    def unlock(self, _=None) -> None:
        role = getattr(self.app, "classroom", None)
        if role is None:
            raise RuntimeError("this server is not a teacher's console")
        role.check_pin(self.client, self.pin.value)
