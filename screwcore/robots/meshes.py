"""Link geometry of a URDF as trimesh meshes placed on the Robot's joint frames.

Each link hangs from the deepest chain joint above it (links off the chain are frozen at their home
pose; links with no chain joint above them go on the base, key -1). A visual mesh's pose in its frame
is T_frame_mesh = joint_frames[i]⁻¹ · P_link · origin_visual, with P_link the link's home pose.
`package://NAME/rest` is found by searching upward from the URDF for a directory NAME (or one whose
package.xml names NAME); a mesh that cannot be found or read is drawn as the link's collision shape,
or else a 5 cm box, with a warning. With files=False no mesh file is opened at all (an uploaded URDF comes
without its meshes, and its mesh paths point wherever its author chose): every mesh geometry, visual or
collision, is drawn that way, from the parsed tree alone.
"""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

import numpy as np

FALLBACK_BOX = 0.05


def package_dir(name: str, start: Path) -> Path | None:
    """The directory of ROS package `name`, searching start and its ancestors."""
    for d in [start, *start.parents]:
        if d.name == name:
            return d
        if (d / name).is_dir():
            return d / name
        xml = d / "package.xml"
        if xml.is_file():
            m = re.search(r"<name>\s*([^<\s]+)\s*</name>", xml.read_text(errors="replace"))
            if m and m.group(1) == name:
                return d
    return None


def resolve_mesh(filename: str, urdf: Path) -> Path:
    """The file a URDF mesh filename refers to (it may not exist)."""
    here = urdf.resolve().parent
    if filename.startswith("package://"):
        rest = filename[len("package://") :].lstrip("/")
        pkg, _, sub = rest.partition("/")
        d = package_dir(pkg, here)
        if d is not None:
            return d / sub
        return here / sub
    if filename.startswith("file://"):
        return Path(unquote(filename[len("file://") :]))
    p = Path(filename)
    return p if p.is_absolute() else here / p


def primitive(geom):
    import trimesh

    if geom.kind == "box":
        return trimesh.creation.box(extents=geom.size)
    if geom.kind == "cylinder":
        return trimesh.creation.cylinder(radius=geom.size[0], height=geom.size[1], sections=24)
    if geom.kind == "sphere":
        return trimesh.creation.icosphere(subdivisions=2, radius=geom.size[0])
    return None


def load_mesh(file: Path, cache: dict):
    """A trimesh.Trimesh from a file (cached, and so is a failure); raises on a missing or unreadable file."""
    import trimesh

    key = str(file)
    if key not in cache:
        try:
            if not file.is_file():
                raise FileNotFoundError(f"no such file {file}")
            mesh = trimesh.load(key, force="mesh")
            if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
                raise ValueError(f"{file.name} holds no triangles")
            cache[key] = mesh
        except Exception as exc:
            cache[key] = exc
    if isinstance(cache[key], Exception):
        raise cache[key]
    return cache[key].copy()


class MeshFilesNotRead(Exception):
    """A mesh geometry of a URDF read with files=False."""


def geometry_mesh(geom, urdf: Path, cache: dict, files: bool = True):
    if geom.kind != "mesh":
        return primitive(geom)
    if not files:
        raise MeshFilesNotRead(geom.filename)
    mesh = load_mesh(resolve_mesh(geom.filename, urdf), cache)
    s = geom.scale
    if not np.allclose(s, 1):
        mesh.apply_transform(np.diag([*s, 1.0]))
    return mesh


def colored(mesh, rgba):
    import trimesh

    if rgba is not None:
        c = np.clip(np.asarray(rgba) * 255, 0, 255).astype(np.uint8)
        mesh.visual = trimesh.visual.ColorVisuals(mesh, face_colors=np.tile(c, (len(mesh.faces), 1)))
    return mesh


def fallback(link, urdf: Path, cache: dict, files: bool = True):
    """(mesh, origin): the link's first usable collision geometry, else a small box."""
    import trimesh

    for g in sorted(link.collisions, key=lambda g: g.kind == "mesh"):
        try:
            return geometry_mesh(g, urdf, cache, files), g.origin, f"its collision {g.kind}"
        except Exception:
            continue
    return trimesh.creation.box(extents=[FALLBACK_BOX] * 3), None, f"a {FALLBACK_BOX * 100:g} cm box"


def attach_meshes(
    robot, urdf: Path, links: dict, parent_joint: dict, poses: dict, to_base, chain_children, cache=None, files=True
):
    """Fill robot.meshes {frame index: [(Trimesh, T_frame_mesh)]} and add a warning per mesh not found (with
    files=False, one warning for all: none is read). cache: the meshes already read from this file (kept by
    the caller, so another chain of it reads no file again)."""
    index = {c: i for i, c in enumerate(chain_children)}
    cache = {} if cache is None else cache
    skipped = 0
    inv_frames = np.linalg.inv(robot.joint_frames)
    for name, link in links.items():
        n, key = name, -1
        while True:
            if n in index:
                key = index[n]
                break
            j = parent_joint.get(n)
            if j is None:
                break
            n = j.parent
        P = to_base @ poses[name]
        F_inv = np.eye(4) if key < 0 else inv_frames[key]
        for geom in link.visuals:
            try:
                mesh, origin = geometry_mesh(geom, urdf, cache, files), geom.origin
            except Exception as exc:
                mesh, origin, what = fallback(link, urdf, cache, files)
                origin = geom.origin if origin is None else origin
                if isinstance(exc, MeshFilesNotRead):
                    skipped += 1
                else:
                    reason = " ".join(str(exc).split()) or type(exc).__name__
                    msg = f"link {name!r}: mesh {geom.filename!r} not loaded ({reason}); drawn as {what}"
                    robot.warnings.append(f"{urdf}: {msg}")
            if mesh is None:
                continue
            mesh = colored(mesh, geom.rgba)
            mesh.metadata["link"] = name
            robot.meshes.setdefault(key, []).append((mesh, F_inv @ P @ origin))
    if skipped:
        robot.warnings.append(
            f"{urdf}: read without its {skipped} mesh file{'s' * (skipped != 1)}: each mesh is drawn as its "
            "link's collision shape or a small box"
        )
