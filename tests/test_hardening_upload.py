"""Uploaded robot files: the size is checked while the file streams in (a declared size over the limit, or
parts beyond the declared size, end the transfer at once); the file is loaded in another process with a time
and memory limit, a few at a time, so a hostile upload cannot stall the server and a flood of uploads never
starves another tab's controls; a URDF's mesh paths are taken from the parsed tree and never read (entities,
character references, attributes holding `>` and DTD defaults cannot point elsewhere on the disk)."""

from __future__ import annotations

import os
import threading
import time

import pytest
import trimesh

from screwcore.robots import RobotFileError
from screwlab import viser_adapter
from screwlab.robot_upload import load_upload
from screwlab.server import App
from screwlab.testing import FakeBrowser, open_tab, serving, wait_for
from tests.test_hardening_bounded_input import chain_urdf, laughs

HOME = "home: [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
VALID = (HOME + "joints: [{name: j1, screw: [0,0,1,0,0,0]}]\n").encode()
BOMB = (laughs(leaf="0") + "home: *l8\njoints: [{name: j1, screw: [0,0,1,0,0,0]}]\n").encode()


@pytest.fixture
def planted(tmp_path):
    """A mesh somewhere on the disk that an uploaded URDF must not be able to read: 1280 triangles."""
    path = tmp_path / "private" / "secret.stl"
    path.parent.mkdir()
    trimesh.creation.icosphere(subdivisions=3).export(path)
    return path


def mesh_urdf(geometry: str, doctype: str = "") -> str:
    visual = f"<visual><geometry>{geometry}</geometry></visual>"
    return (
        chain_urdf(1)
        .replace('<link name="l1"/>', f'<link name="l1">{visual}</link>')
        .replace('<?xml version="1.0"?>', '<?xml version="1.0"?>' + doctype)
    )


def bypasses(secret: str) -> dict[str, str]:
    refs = secret.replace("/", "&#47;")
    return {
        "absolute path": mesh_urdf(f'<mesh filename="{secret}"/>'),
        "file url": mesh_urdf(f'<mesh filename="file://{secret}"/>'),
        "character references": mesh_urdf(f'<mesh filename="{refs}"/>'),
        "attribute holding >": mesh_urdf(f'<mesh scale="1 1 1" name="a>b" filename="{secret}"/>'),
        "internal entity": mesh_urdf('<mesh filename="&p;"/>', f'<!DOCTYPE robot [<!ENTITY p "{secret}">]>'),
        "DTD default": mesh_urdf("<mesh/>", f'<!DOCTYPE robot [<!ATTLIST mesh filename CDATA "{secret}">]>'),
    }


@pytest.mark.parametrize("case", list(bypasses("/x")))
def test_an_uploaded_urdf_never_reads_a_mesh_from_the_disk(planted, case):
    text = bypasses(str(planted))[case]
    try:
        robot = load_upload("arm.urdf", text.encode())
    except RobotFileError as exc:
        assert str(planted.parent) not in str(exc)
        return
    faces = [len(m.faces) for meshes in robot.meshes.values() for m, _ in meshes]
    assert 1280 not in faces, f"{case}: the planted mesh was read"
    assert not any(str(planted.parent) in w for w in robot.warnings)


def test_a_long_upload_name_loads_and_never_shows_the_temporary_path():
    robot = load_upload("x" * 300 + ".yaml", VALID)
    assert robot.dof == 1 and "screwlab-upload" not in robot.source
    with pytest.raises(RobotFileError) as e:
        load_upload("y" * 300 + ".yaml", b"home: 3\n")
    assert "screwlab-upload" not in str(e.value) and len(str(e.value)) < 400


def test_an_uploaded_bomb_is_refused_in_bounded_time():
    t0 = time.monotonic()
    with pytest.raises(RobotFileError, match="alias"):
        load_upload("bomb.yaml", BOMB)
    assert time.monotonic() - t0 < 30


@pytest.fixture
def robot_tab():
    app = App(port=0, start="robot", start_params={"robot": "ur5"})
    b, c = open_tab(app.server, record=True)
    page = wait_for(lambda: app.page(c))
    yield app, b, c, page
    b.close()
    app.stop()


def acks(browser, transfer: str) -> int:
    return sum(m.get("type") == "FileTransferPartAck" and m.get("transfer_uuid") == transfer for m in browser.messages)


def test_a_declared_size_over_the_limit_is_refused_before_any_part(robot_tab):
    app, b, c, page = robot_tab
    uuid = viser_adapter.gui_uuid(page.menu_part.upload)
    transfer = b.upload(uuid, "big.yaml", b"#" * (3 * 512 * 1024), size=200_000_000)
    note = wait_for(lambda: [n for n in b.notes() if "big.yaml" in n[0]], timeout=10)[0]
    assert "MB" in note[1] or "bytes" in note[1]
    time.sleep(0.5)
    assert acks(b, transfer) == 0, "parts of a refused upload were buffered"
    assert app.page(c) is page


def test_parts_beyond_the_declared_size_end_the_transfer(robot_tab):
    app, b, c, page = robot_tab
    uuid = viser_adapter.gui_uuid(page.menu_part.upload)
    part = 512 * 1024
    transfer = b.upload(uuid, "liar.yaml", b"#" * (40 * part), size=part)  # says 512 KB, sends 20 MB
    wait_for(lambda: [n for n in b.notes() if "liar.yaml" in n[0]], timeout=10)
    time.sleep(0.5)
    assert acks(b, transfer) <= 1


def probe_answers(url_port: int, stop: threading.Event, worst: list, errors: list) -> None:
    """A second tab moving a UR5 joint slider; each move must be redrawn (a new readout) within 1 s."""
    tab = FakeBrowser(url_port, record=True)
    try:
        slider = tab.control("shoulder_lift", timeout=60)["uuid"]
        value = 0.0
        while not stop.is_set():
            value = 0.3 if value != 0.3 else -0.3
            n = len(tab.messages)
            t0 = time.monotonic()
            tab.set_gui(slider, value)
            try:
                wait_for(
                    lambda n=n: any("tool position" in str(m.get("updates", "")) for m in tab.messages[n:]), timeout=30
                )
            except TimeoutError:
                errors.append("no answer within 30 s")
                return
            worst.append(time.monotonic() - t0)
            time.sleep(0.05)
    finally:
        tab.close()


def rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024


def test_a_flood_of_hostile_uploads_never_stalls_another_tab():
    """Four tabs upload 40 alias bombs as fast as they can while a fifth tab's slider must keep answering.
    Each tab's uploads are answered one at a time (a later one replaces or waits for an earlier one): each
    tab hears about its last file and about a bomb it loaded (refused, naming the alias limit), and the
    server's memory stays small."""
    with serving("robot", "ur5", "--workers", "1", memory=6 << 30) as (url, proc):
        port = int(url.rstrip("/").rsplit(":", 1)[1])
        stop, worst, errors = threading.Event(), [], []
        prober = threading.Thread(target=probe_answers, args=(port, stop, worst, errors), daemon=True)
        prober.start()
        wait_for(lambda: worst, timeout=120)
        attackers = [FakeBrowser(port, record=True) for _ in range(4)]
        peak = 0.0
        try:
            uploads = [a.control("Load a robot file…", timeout=60)["uuid"] for a in attackers]
            t0 = time.monotonic()
            for i in range(10):
                for a, uuid in zip(attackers, uploads):
                    a.upload(uuid, f"bomb{i}.yaml", BOMB)

            def answered(a) -> bool:  # its last file, and a bomb it loaded, refused for the alias limit
                notes = a.notes()
                return any(t == "Could not load bomb9.yaml" for t, _ in notes) and any("alias" in b for _, b in notes)

            while not all(answered(a) for a in attackers) and time.monotonic() - t0 < 120 and not errors:
                peak = max(peak, rss_mb(proc.pid))
                time.sleep(0.2)
            elapsed = time.monotonic() - t0
            slowest = max(worst)
            print(f"\n40 uploads answered in {elapsed:.1f} s; peak RSS {peak:.0f} MB; slowest answer {slowest:.3f} s")
            assert not errors, errors
            assert all(answered(a) for a in attackers), f"a tab never heard about its last upload ({elapsed:.0f} s)"
            notes = [body for a in attackers for _, body in a.notes()]
            assert not any("Traceback" in body or "screwlab-upload" in body for body in notes)
            assert slowest < 1.0, f"the other tab waited {slowest:.2f} s"
            assert peak < 1500
        finally:
            stop.set()
            prober.join(60)
            for a in attackers:
                a.close()
        assert proc.poll() is None, "the server died"


def test_the_child_process_limits_time_and_memory():
    from screwlab.robot_upload import UploadLimits, run_limited

    with pytest.raises(RobotFileError, match="longer than"):
        run_limited(time.sleep, (30,), "slow.yaml", UploadLimits(seconds=1.0))
    with pytest.raises(RobotFileError, match="memory"):
        run_limited(bytearray, (4 << 30,), "fat.yaml", UploadLimits(memory=256 << 20))
    assert run_limited(os.getpid, (), "pid.yaml", UploadLimits()) != os.getpid()
