"""MuJoCo MJCF files (`.xml` with a `<mujoco>` root), compiled by the optional `mujoco` package.

MuJoCo compiles the file (includes, defaults, degrees → radians); its bodies are the links, and the edge into a
body holds that body's joints in order. Along a chain base → tip, with every joint of the chain at qpos = 0
and the others at qpos0, MuJoCo's own kinematics gives each joint's anchor p and axis a (world), expressed in
the base body's frame: a hinge is S = (a, −a × p), a slide S = (0, a); link frame i is joint i's body frame
moved to its anchor; M is the tip body's pose. So θ is MuJoCo's qpos of the chain's joints. Joint ranges of
limited joints are the limits (an unlimited hinge is continuous); a keyframe named "home" is home_theta.
reference_fk sets qpos and runs mj_kinematics: MuJoCo's forward kinematics, which the POE fk is checked
against. Ball and free joints cannot be a POE joint: a chain through one is refused, naming a sub-chain.
Geoms of the visual groups 0–2 (planes and height fields excepted) become the link meshes.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import chains
from .model import Robot, RobotFileError, joint_screw

MAX_BYTES = 10_000_000
MAX_BODIES = 2000
MAX_CHAIN_JOINTS = 64
INSTALL = "pip install mujoco  (or pip install 'screwlab[robots]')"
VISUAL_GROUPS = 3  # geoms of groups 0, 1, 2 are drawn (MuJoCo's default visible groups)


def is_mjcf(path: Path) -> bool:
    """A `.xml` file whose root element is <mujoco> (read from its first 4 KB)."""
    if path.suffix.lower() != ".xml":
        return False
    try:
        with open(path, "rb") as f:
            head = f.read(4096).decode("utf-8", errors="replace")
    except OSError:
        return False
    import re

    head = re.sub(r"<\?.*?\?>|<!--.*?-->|<!DOCTYPE[^>]*>", "", head, flags=re.DOTALL)
    return re.match(r"\s*<mujoco[\s>/]", head) is not None


def _mujoco():
    try:
        import mujoco
    except ImportError:
        return None
    return mujoco


def _one_line(text) -> str:
    return " ".join(str(text).split())


def _compile_error(path: Path, message: str) -> str:
    """`path: line N: MuJoCo cannot compile it: …`, with the line MuJoCo's message gives (in either of its
    forms, "Element 'body', line 3" or "Line number=3"). MuJoCo gives line 0 for an error in an included
    file: then the files the model includes are named instead."""
    import re

    m = re.search(r"(?:, line |Line number=)(\d+)", message)
    if m and m.group(1) != "0":
        return f"{path}: line {m.group(1)}: MuJoCo cannot compile it: {message}"
    if m:
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            text = ""
        included = re.findall(r"<include\s+file\s*=\s*[\"']([^\"']+)", text)[:5]
        if included:
            message += f" (in a file it includes: {', '.join(included)}; MuJoCo gives no line there)"
    return f"{path}: MuJoCo cannot compile it: {message}"


@dataclass
class Edge:
    """The edge from a body's parent into it: the body's joints (ids, in file order)."""

    name: str
    parent: str
    child: str
    joints: list = field(default_factory=list)
    kinds: list = field(default_factory=list)  # "hinge", "slide", "ball", "free"
    mimic: None = None


class MjcfFile:
    """An MJCF file compiled once; robot(base, tip) takes any chain of its body tree, with the geoms read once."""

    def __init__(self, path: Path):
        mujoco = _mujoco()
        self.path = Path(path)
        if mujoco is None:
            raise RobotFileError(f"{path}: reading MJCF needs the optional package mujoco; {INSTALL}")
        try:
            size = self.path.stat().st_size
        except OSError as exc:
            raise RobotFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
        if size > MAX_BYTES:
            raise RobotFileError(f"{path}: {size} bytes is more than the {MAX_BYTES} a robot file may have")
        try:
            self.model = mujoco.MjModel.from_xml_path(str(self.path))
        except Exception as exc:  # MuJoCo's message names the element and its line
            raise RobotFileError(_compile_error(self.path, _one_line(exc))) from None
        m = self.model
        if m.nbody > MAX_BODIES:
            raise RobotFileError(f"{path}: {m.nbody} bodies is more than the {MAX_BODIES} allowed")
        J = mujoco.mjtJoint
        kinds = {
            int(J.mjJNT_HINGE): "hinge",
            int(J.mjJNT_SLIDE): "slide",
            int(J.mjJNT_BALL): "ball",
            int(J.mjJNT_FREE): "free",
        }
        self.name = m.names[: m.names.index(b"\0")].decode() if m.names else self.path.stem
        self.name = self.name or self.path.stem
        self.body_names = [m.body(i).name or f"body{i}" for i in range(m.nbody)]
        self.joint_names = [m.joint(j).name or f"joint{j}" for j in range(m.njnt)]
        self.links = {n: i for i, n in enumerate(self.body_names)}
        if len(self.links) != m.nbody:
            raise RobotFileError(f"{path}: two bodies share a name")
        self.children = {n: [] for n in self.body_names}
        self.edge_into = {}
        for b in range(1, m.nbody):
            joints = [j for j in range(m.njnt) if m.jnt_bodyid[j] == b]
            name = self.joint_names[joints[0]] if joints else f"{self.body_names[b]} (welded)"
            e = Edge(
                name,
                self.body_names[m.body_parentid[b]],
                self.body_names[b],
                joints,
                [kinds[int(m.jnt_type[j])] for j in joints],
            )
            self.children[e.parent].append(e)
            self.edge_into[e.child] = e
        self.lock = threading.Lock()
        self.data = mujoco.MjData(m)
        self.mesh_cache: dict = {}

    # -- the tree -------------------------------------------------------------------------------------------
    @property
    def link_names(self) -> list[str]:
        return list(self.body_names)

    @property
    def default_base(self) -> str:
        """The world, or the body a free joint carries when the world holds exactly one body (a floating base)."""
        top = self.children["world"] if "world" in self.children else self.children[self.body_names[0]]
        if len(top) == 1 and top[0].kinds == ["free"]:
            return top[0].child
        return self.body_names[0]

    @staticmethod
    def moving(e: Edge) -> int:
        return sum(k in ("hinge", "slide") for k in e.kinds)

    @staticmethod
    def refused(e: Edge) -> str | None:
        bad = [k for k in e.kinds if k in ("ball", "free")]
        return f"a {bad[0]} joint" if bad else None

    def default_tip(self, base: str | None = None) -> str:
        base = self.default_base if base is None else base
        return chains.default_tip(base, self.body_names, self.children, moving=self.moving, refused=self.refused)

    def path_edges(self, base: str, tip: str) -> list | None:
        out, n = [], tip
        while n != base:
            e = self.edge_into.get(n)
            if e is None:
                return None
            out.append(e)
            n = e.parent
        return out[::-1]

    # -- a chain --------------------------------------------------------------------------------------------
    def robot(self, base_link=None, tip_link=None, meshes=True) -> Robot:
        mujoco = _mujoco()
        m, path = self.model, self.path
        base = self.default_base if base_link is None else str(base_link)
        for which, link in (("base", base), ("tip", tip_link)):
            if link is not None and link not in self.links:
                some = ", ".join(self.body_names[:8]) + (", ..." if len(self.body_names) > 8 else "")
                raise RobotFileError(f"{path}: {which} body {link!r}: no such body (bodies: {some})")
        tip = self.default_tip(base) if tip_link is None else str(tip_link)
        edges = self.path_edges(base, tip)
        if edges is None:
            raise RobotFileError(f"{path}: tip body {tip!r} is not below base body {base!r}")
        for e in edges:
            why = self.refused(e)
            if why:
                j = e.joints[e.kinds.index(why.split()[1])]
                raise RobotFileError(
                    f"{path}: body {e.child!r}: joint {self.joint_names[j]!r} on the chain {base} → {tip} is {why}, "
                    f"which a chain of screws cannot hold; choose a sub-chain: --tip above it (e.g. {e.parent!r}) "
                    f"or --base at or below it (e.g. {e.child!r})"
                )
        joints = [j for e in edges for j in e.joints]
        if not joints:
            raise RobotFileError(f"{path}: the chain {base} → {tip} has no hinge or slide joint; choose another tip")
        if len(joints) > MAX_CHAIN_JOINTS:
            raise RobotFileError(
                f"{path}: {len(joints)} joints on the chain is more than the {MAX_CHAIN_JOINTS} allowed"
            )
        adr = [int(m.jnt_qposadr[j]) for j in joints]
        with self.lock:
            d = self.data
            d.qpos[:] = m.qpos0
            d.qpos[adr] = 0.0
            mujoco.mj_kinematics(m, d)
            to_base = np.linalg.inv(_pose(d.xpos[self.links[base]], d.xmat[self.links[base]]))
            anchors, axes = d.xanchor[joints].copy(), d.xaxis[joints].copy()
            bodies = [_pose(d.xpos[b], d.xmat[b]) for b in range(m.nbody)]
            geoms = (d.geom_xpos.copy(), d.geom_xmat.copy())
        R, o = to_base[:3, :3], to_base[:3, 3]
        screws, frames, types, continuous, limits, link_names = [], [], [], [], [], []
        for k, j in enumerate(joints):
            w, p = R @ axes[k], R @ anchors[k] + o
            w = w / np.linalg.norm(w)
            slide = int(m.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE)
            screws.append(joint_screw(w, p, slide))
            F = to_base @ bodies[m.jnt_bodyid[j]]
            F[:3, 3] = p
            frames.append(F)
            types.append("prismatic" if slide else "revolute")
            limited = bool(m.jnt_limited[j])
            limits.append(m.jnt_range[j].copy() if limited else (-np.inf, np.inf))
            continuous.append(not limited and not slide)
            link_names.append(self.body_names[m.jnt_bodyid[j]])
        M = to_base @ bodies[self.links[tip]]
        frames.append(M)
        link_names.append(tip)
        home = [k for k in range(m.nkey) if m.key(k).name == "home"]
        robot = Robot(
            name=f"{self.name} ({base} → {tip})",
            screws=np.array(screws).reshape(-1, 6),
            home=M,
            joint_names=[self.joint_names[j] for j in joints],
            joint_types=types,
            limits=np.array(limits, dtype=np.float64).reshape(-1, 2),
            joint_frames=np.array(frames),
            source=f"MJCF {path.name}",
            path=str(path),
            continuous=continuous,
            link_names=link_names,
            tree=self,
            base_link=base,
            home_theta=m.key_qpos[home[0]][adr].copy() if home else None,
        )
        robot.reference_fk, robot.reference = MujocoReference(self, base, tip, adr), "MuJoCo"
        if meshes:
            self.attach_geoms(robot, base, edges, to_base, bodies, geoms)
        return robot

    def attach_geoms(self, robot: Robot, base: str, edges: list, to_base, bodies, geoms) -> None:
        """robot.meshes from the visual geoms: each on the deepest chain joint's frame above its body."""
        from .meshes import colored

        m = self.model
        body_joint_index = {}  # body -> index of the last chain joint on it
        k = -1
        for e in edges:
            k += len(e.joints)
            body_joint_index[self.links[e.child]] = k
        inv_frames = np.linalg.inv(robot.joint_frames)
        xpos, xmat = geoms
        for g in range(m.ngeom):
            if m.geom_group[g] >= VISUAL_GROUPS:
                continue
            mesh = self.geom_mesh(g)
            if mesh is None:
                continue
            b, key = int(m.geom_bodyid[g]), -1
            while True:  # the deepest chain body at or above the geom's body
                if b in body_joint_index:
                    key = body_joint_index[b]
                    break
                if b == 0 or self.body_names[b] == base:
                    break
                b = int(m.body_parentid[b])
            rgba = m.mat_rgba[m.geom_matid[g]] if m.geom_matid[g] >= 0 else m.geom_rgba[g]
            if rgba[3] <= 0:
                continue
            mesh = colored(mesh, rgba)
            mesh.metadata["link"] = self.body_names[int(m.geom_bodyid[g])]
            F_inv = np.eye(4) if key < 0 else inv_frames[key]
            robot.meshes.setdefault(key, []).append((mesh, F_inv @ to_base @ _pose(xpos[g], xmat[g])))

    def geom_mesh(self, g: int):
        """A trimesh of geom g in its own frame (cached), or None for a plane or a height field."""
        if g in self.mesh_cache:
            return None if self.mesh_cache[g] is None else self.mesh_cache[g].copy()
        import trimesh

        mujoco = _mujoco()
        m, t, size = self.model, self.model.geom_type[g], self.model.geom_size[g]
        G = mujoco.mjtGeom
        mesh = None
        if t == G.mjGEOM_BOX:
            mesh = trimesh.creation.box(extents=2 * size)
        elif t == G.mjGEOM_SPHERE:
            mesh = trimesh.creation.icosphere(subdivisions=2, radius=size[0])
        elif t == G.mjGEOM_ELLIPSOID:
            mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
            mesh.apply_scale(size)
        elif t == G.mjGEOM_CAPSULE:
            mesh = trimesh.creation.capsule(height=2 * size[1], radius=size[0], count=[16, 8])
        elif t == G.mjGEOM_CYLINDER:
            mesh = trimesh.creation.cylinder(radius=size[0], height=2 * size[1], sections=24)
        elif t == G.mjGEOM_MESH and m.geom_dataid[g] >= 0:
            i = int(m.geom_dataid[g])
            v0, nv, f0, nf = m.mesh_vertadr[i], m.mesh_vertnum[i], m.mesh_faceadr[i], m.mesh_facenum[i]
            mesh = trimesh.Trimesh(m.mesh_vert[v0 : v0 + nv].astype(float), m.mesh_face[f0 : f0 + nf], process=False)
        self.mesh_cache[g] = mesh
        return None if mesh is None else mesh.copy()


def _pose(x, xmat) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.asarray(xmat, dtype=float).reshape(3, 3)
    T[:3, 3] = x
    return T


class MujocoReference:
    """θ ↦ T_base_tip(θ) by MuJoCo's mj_kinematics: the chain's qpos set to θ, every other joint at qpos0."""

    def __init__(self, file: MjcfFile, base: str, tip: str, qpos_adr: list):
        self.file, self.base, self.tip, self.adr = file, base, tip, list(qpos_adr)
        self.data = None

    def __call__(self, theta) -> np.ndarray:
        mujoco = _mujoco()
        theta = np.asarray(theta, dtype=np.float64)
        n = len(self.adr)
        if theta.shape[-1:] != (n,):
            raise ValueError(f"theta must have shape (..., {n}), got {theta.shape}")
        m = self.file.model
        flat = theta.reshape(-1, n)
        out = np.empty((flat.shape[0], 4, 4))
        b, t = self.file.links[self.base], self.file.links[self.tip]
        with self.file.lock:
            if self.data is None:
                self.data = mujoco.MjData(m)
            d = self.data
            for k, row in enumerate(flat):
                d.qpos[:] = m.qpos0
                d.qpos[self.adr] = row
                mujoco.mj_kinematics(m, d)
                out[k] = np.linalg.solve(_pose(d.xpos[b], d.xmat[b]), _pose(d.xpos[t], d.xmat[t]))
        return out.reshape(theta.shape[:-1] + (4, 4))


def robot_from_mjcf(path: Path, base_link=None, tip_link=None, meshes=True) -> Robot:
    return MjcfFile(path).robot(base_link, tip_link, meshes=meshes)
