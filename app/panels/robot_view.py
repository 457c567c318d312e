"""The robot page's parts for reading the view: the joint table with the label switch (names by default, the
selected joint in full; a joint is selected by clicking its axis in the scene or its row), and the view
itself (the camera framing the robot from a three-quarter view, a floor grid at the base, a "frame robot"
button, a screenshot of the 3-D view as PNG). See robot_debug.Part for the hooks."""

from __future__ import annotations

import logging
import math
import struct
import zlib
from dataclasses import dataclass

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots.extent import bounds

from ..page import notify_error
from ..primitives import palette
from ..primitives.chain import LABEL_MODES
from . import robot_readouts as text
from .robot_debug import Part

log = logging.getLogger("screwlab")

VIEW_DIRECTION = (1.0, -1.0, 0.75)  # the three-quarter view: from the front right, about 28° above the floor
DEFAULT_FOV = math.radians(50)
GLYPH_REACH = 0.3  # the joint axes and arrows stand out of the robot's box by up to this fraction of robot_size
RENDER_TIMEOUT = 30.0  # s to wait for the browser's picture


@dataclass
class JointScrews:
    S: np.ndarray  # (6, n) the drawn columns (J_s, or J_b in body mode)
    q: np.ndarray  # (n, 3) a point on each drawn axis
    pitch: np.ndarray  # (n,)


class JointTablePart(Part):
    """A row (a button) per joint, the label switch, and the selected joint's full screw."""

    def build_gui(self) -> None:
        gui = self.gui
        with gui.add_folder("Joint screws"):
            self.labels = gui.add_dropdown(
                "labels", LABEL_MODES, initial_value="names", hint="names: the selected joint in full"
            )
            gui.add_markdown("Click a joint's axis in the view, or its row, to see its screw in full.")
            self.rows = [gui.add_button(self.row_text(i)) for i in range(self.robot.dof)]
            self.detail = gui.add_markdown("")

    def row_text(self, i: int) -> str:
        kind = "P" if self.robot.joint_types[i] == "prismatic" else "R"
        return f"{i + 1}. {self.robot.joint_names[i]} ({kind})"

    def connect(self) -> None:
        page = self.page
        page.on(self.labels, lambda _: self.set_mode())
        for i, row in enumerate(self.rows):
            page.on(row, lambda _, i=i: self.toggle(i))
        page.chain.on_pick(page.guard(lambda k, _event: self.toggle(k), title="Could not select the joint"))

    @property
    def selected(self) -> int | None:
        return self.page.chain.selected

    def set_mode(self) -> None:
        self.page.chain.set_label_mode(self.labels.value)
        self.page.update()

    def toggle(self, i: int) -> None:
        """Select joint i (or clear the selection when it is selected already)."""
        self.select(None if self.selected == i else i)

    def select(self, i: int | None) -> None:
        self.page.chain.select(i)
        for k, row in enumerate(self.rows):
            self.page.put(row, "color", "blue" if k == i else None)
        self.page.update()

    def screws(self, state) -> JointScrews:
        """The drawn columns from the Jacobian part's share of this state (computed once per state)."""
        if self not in state.parts or state.parts[self] is None:
            d = state.parts[self.page.jacobian_part]
            pitch = np.asarray(sc.screw_axis(d.J.T).pitch, dtype=float).reshape(-1) if self.robot.dof else np.zeros(0)
            state.parts[self] = JointScrews(d.J, d.q, pitch)
        return state.parts[self]

    def draw(self, state) -> None:
        d = self.screws(state)
        marks = self.page.jacobian_part.marks(state)
        body = " (body)" if self.page.chain.mode == "body" else ""
        names = self.robot.joint_names  # scene labels are plain text, not Markdown
        short = [f"{n}{body}{m}" for n, m in zip(names, marks)]
        full = [text.screw_full_label(f"{n}{body}", d.S[:, i], d.q[i], marks[i]) for i, n in enumerate(names)]
        self.page.chain.set_label_texts(short, full)

    def readout(self, state) -> None:
        d = self.screws(state)
        i = self.selected
        if i is None:
            content = "No joint selected."
        else:
            body = self.page.chain.mode == "body"
            name = self.robot.joint_names[i]  # (joint_detail escapes it)
            theta = float(state.chain.theta[i])
            content = text.joint_detail(self.robot, i, name, theta, d.S[:, i], d.q[i], d.pitch[i], body)
        self.page.put(self.detail, "content", content)


def floor_cell(width: float) -> float:
    """A round cell size (1, 2 or 5 × 10^k m) giving 10 to 25 cells across `width`."""
    raw = max(width, 1e-3) / 20
    k = math.floor(math.log10(raw))
    return min((c * 10.0**k for c in (1, 2, 5, 10)), key=lambda c: abs(math.log(raw / c)))


def png_bytes(image: np.ndarray) -> bytes:
    """A PNG file of an (h, w, 3) or (h, w, 4) uint8 image (8-bit RGB or RGBA, no filtering)."""
    img = np.ascontiguousarray(np.asarray(image, dtype=np.uint8))
    if img.ndim != 3 or img.shape[2] not in (3, 4):
        raise ValueError(f"image must be (h, w, 3) or (h, w, 4), got {img.shape}")
    h, w, c = img.shape
    raw = np.concatenate([np.zeros((h, 1), dtype=np.uint8), img.reshape(h, w * c)], axis=1).tobytes()

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", w, h, 8, 6 if c == 4 else 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")


class ViewPart(Part):
    """The camera, the floor grid and the screenshot button."""

    def build_gui(self) -> None:
        gui = self.gui
        with gui.add_folder("View"):
            self.frame_button = gui.add_button("Frame robot", icon="focus-2", hint="look at the whole robot")
            self.screenshot = gui.add_button("Screenshot (PNG)", icon="camera", hint="save the 3-D view as a PNG")
            self.show_floor = gui.add_checkbox("floor grid", True)

    def build_scene(self) -> None:
        lo, hi = self.home_box = bounds(self.robot, self.page.theta)
        self.floor_z = min(0.0, float(lo[2]))
        reach = float(max(np.abs(lo[:2]).max(), np.abs(hi[:2]).max(), 0.1))
        cell = floor_cell(2.4 * reach)
        side = 2 * cell * math.ceil(1.2 * reach / cell)
        self.floor = self.page.scene.add_grid(
            self.page.name("floor"),
            width=side,
            height=side,
            plane="xy",
            cell_size=cell,
            section_size=5 * cell,
            cell_color=palette.FLOOR,
            section_color=palette.FLOOR_SECTION,
            position=(0.0, 0.0, self.floor_z),
            shadow_opacity=0.0,
        )

    def connect(self) -> None:
        page = self.page
        page.on(self.frame_button, lambda _: self.frame())
        page.on(self.show_floor, lambda _: setattr(self.floor, "visible", self.show_floor.value))
        self.screenshot.on_click(lambda _: self.save_screenshot())

    def camera(self, theta=None) -> tuple[tuple, tuple]:
        """(position, look_at) that frame the robot at θ (its link frames and meshes, grown by the reach of its
        glyphs) from VIEW_DIRECTION, for this tab's field of view and picture size."""
        lo, hi = bounds(self.robot, self.page.theta if theta is None else theta)
        grow = GLYPH_REACH * self.page.size
        lo, hi = lo - grow, hi + grow
        cam = self.page.client.camera
        try:
            fov, aspect = float(cam.fov), cam.image_width / cam.image_height
        except Exception:  # a tab that has not reported its camera yet
            fov, aspect = DEFAULT_FOV, 16 / 9
        if not (0.05 < fov < 3.0 and 0.1 < aspect < 10):
            fov, aspect = DEFAULT_FOV, 16 / 9
        position, look_at = geometry.frame_view(lo, hi, fov, aspect, VIEW_DIRECTION)
        return tuple(float(x) for x in position), tuple(float(x) for x in look_at)

    def frame(self) -> None:
        position, look_at = self.camera()
        cam = self.page.client.camera
        with self.page.client.atomic():
            cam.up_direction = (0.0, 0.0, 1.0)
            cam.position = position
            cam.look_at = look_at

    def file_name(self) -> str:
        stem = "".join(c if c.isalnum() or c in "-_" else "_" for c in self.robot.name).strip("_") or "robot"
        return f"{stem[:60]}.png"

    def save_screenshot(self) -> None:
        """Ask this tab for a picture of its 3-D view and send it back as a PNG download (not under the page
        lock: the browser takes up to a few seconds to answer, while the sliders keep working)."""
        client = self.page.client
        try:
            cam = client.camera
            w, h = int(cam.image_width), int(cam.image_height)
            if w < 16 or h < 16:
                raise RuntimeError("the tab has not reported the size of its view yet")
            image = client.get_render(h, w, transport_format="png", timeout=RENDER_TIMEOUT)
            client.send_file_download(self.file_name(), png_bytes(image), save_immediately=True)
        except Exception as exc:
            log.exception("screenshot failed for client %s", client.client_id)
            notify_error(client, "Could not save a screenshot", exc)
