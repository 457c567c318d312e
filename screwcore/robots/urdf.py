"""URDF → POE: a serial chain of a URDF tree as space-frame screws.

The file is parsed here (lxml, so errors name the line); yourdfpy parses it again independently to
give reference_fk. Along the chain base → tip, with P_j the home pose (base frame) of joint j's child
link, P_j = P_parent · origin_j (origin = Trans(xyz) Rot_z(yaw) Rot_y(pitch) Rot_x(roll)), and the joint
axis a_j (unit, in the child frame): ω = R_j a_j, S = (ω, -ω × p_j) for revolute/continuous joints,
S = (0, R_j a_j) for prismatic ones; fixed joints only carry P along. M = P_tip.
"""

from __future__ import annotations

import io
import logging
import threading
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import tolerances
from . import chains
from .model import Robot, RobotFileError, joint_screw

MOVABLE = ("revolute", "continuous", "prismatic")
KNOWN = MOVABLE + ("fixed", "floating", "planar")


@dataclass
class Geometry:
    kind: str  # mesh, box, cylinder, sphere
    origin: np.ndarray
    filename: str = ""
    scale: np.ndarray = field(default_factory=lambda: np.ones(3))
    size: np.ndarray = field(default_factory=lambda: np.zeros(3))  # box extents / (radius, length, 0) / (r, 0, 0)
    rgba: np.ndarray | None = None


@dataclass
class Link:
    name: str
    line: int
    visuals: list
    collisions: list


@dataclass
class Joint:
    name: str
    type: str
    line: int
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    limits: tuple
    mimic: str | None


def rpy_matrix(rpy) -> np.ndarray:
    """R = Rot_z(yaw) Rot_y(pitch) Rot_x(roll) for rpy = (roll, pitch, yaw), as URDF defines it."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


class Parser:
    """Reads the links and joints of a URDF file; every error names the file, the line and the element."""

    def __init__(self, path: Path, text: bytes | None = None):
        self.path = path
        self.text = text

    def fail(self, el, what: str):
        line = f"line {el.sourceline}: " if el is not None and el.sourceline else ""
        raise RobotFileError(f"{self.path}: {line}{what}")

    def floats(self, el, attr: str, count: int, default: str, owner: str) -> np.ndarray:
        text = el.get(attr, default) if el is not None else default
        try:
            vals = [float(x) for x in text.split()]
        except ValueError:
            self.fail(el, f'{owner} <{el.tag} {attr}="{text}">: expected {count} numbers')
        if len(vals) != count or not np.isfinite(vals).all():
            self.fail(el, f'{owner} <{el.tag} {attr}="{text}">: expected {count} finite numbers')
        return np.array(vals)

    def origin(self, parent, owner: str) -> np.ndarray:
        el = parent.find("origin")
        T = np.eye(4)
        if el is not None:
            T[:3, 3] = self.floats(el, "xyz", 3, "0 0 0", owner)
            T[:3, :3] = rpy_matrix(self.floats(el, "rpy", 3, "0 0 0", owner))
        return T

    def parse(self):
        from lxml import etree

        try:
            parser = etree.XMLParser(remove_comments=True)
            if self.text is None:
                root = etree.parse(str(self.path), parser).getroot()
            else:
                root = etree.fromstring(self.text, parser)
        except etree.XMLSyntaxError as exc:
            raise RobotFileError(f"{self.path}: malformed XML: {' '.join(str(exc).split())}") from None
        except OSError as exc:
            raise RobotFileError(f"{self.path}: cannot read: {exc}") from None
        if root.tag != "robot":
            self.fail(root, f"root element is <{root.tag}>, expected <robot>")
        materials = {}
        for m in root.findall("material"):
            color = m.find("color")
            if m.get("name") and color is not None:
                materials[m.get("name")] = self.floats(color, "rgba", 4, "0.7 0.7 0.7 1", f"material {m.get('name')!r}")
        links, joints = {}, []
        for el in root.findall("link"):
            name = el.get("name")
            if not name:
                self.fail(el, "<link> without a name")
            if name in links:
                self.fail(el, f"link {name!r} defined twice (first at line {links[name].line})")
            owner = f"link {name!r}"
            links[name] = Link(
                name,
                el.sourceline,
                [g for v in el.findall("visual") if (g := self.geometry(v, owner, materials))],
                [g for v in el.findall("collision") if (g := self.geometry(v, owner, {}))],
            )
        names = set()
        for el in root.findall("joint"):
            joints.append(self.joint(el, links, names))
        if not links:
            self.fail(root, "no <link> elements")
        return root.get("name", self.path.stem), links, joints

    def joint(self, el, links, names) -> Joint:
        name = el.get("name")
        if not name:
            self.fail(el, "<joint> without a name")
        if name in names:
            self.fail(el, f"joint {name!r} defined twice")
        names.add(name)
        owner = f"joint {name!r}"
        jt = el.get("type")
        if jt not in KNOWN:
            self.fail(el, f"{owner}: unknown joint type {jt!r} (URDF types: {', '.join(KNOWN)})")
        ends = []
        for tag in ("parent", "child"):
            e = el.find(tag)
            link = e.get("link") if e is not None else None
            if not link:
                self.fail(el, f"{owner}: missing <{tag} link=...>")
            if link not in links:
                self.fail(e, f"{owner}: <{tag} link={link!r}> names no link in the file")
            ends.append(link)
        axis_el = el.find("axis")
        axis = self.floats(axis_el, "xyz", 3, "1 0 0", owner) if axis_el is not None else np.array([1.0, 0, 0])
        if jt in MOVABLE and np.linalg.norm(axis) < tolerances.ZERO_ROTATION:
            self.fail(axis_el, f"{owner}: <axis xyz> is zero")
        lo, hi = -np.inf, np.inf
        lim = el.find("limit")
        if lim is not None and jt in ("revolute", "prismatic"):
            for attr in ("lower", "upper"):
                text = lim.get(attr, "0")  # the URDF spec's default; lint then reports a joint that cannot move
                try:
                    value = float(text)
                except ValueError:
                    value = np.nan
                if np.isnan(value):
                    self.fail(lim, f'{owner} <limit {attr}="{text}">: expected a number')
                if attr == "lower":
                    lo = value
                else:
                    hi = value
        mimic = el.find("mimic")
        return Joint(
            name,
            jt,
            el.sourceline,
            ends[0],
            ends[1],
            self.origin(el, owner),
            axis,
            (lo, hi),
            mimic.get("joint", "?") if mimic is not None else None,
        )

    def geometry(self, el, owner: str, materials) -> Geometry | None:
        g = el.find("geometry")
        if g is None or len(g) == 0:
            return None
        shape = g[0]
        origin = self.origin(el, owner)
        rgba = None
        mat = el.find("material")
        if mat is not None:
            color = mat.find("color")
            if color is not None:
                rgba = self.floats(color, "rgba", 4, "0.7 0.7 0.7 1", owner)
            else:
                rgba = materials.get(mat.get("name"))
        if shape.tag == "mesh":
            fname = shape.get("filename")
            if not fname:
                self.fail(shape, f"{owner}: <mesh> without a filename")
            return Geometry("mesh", origin, fname, self.floats(shape, "scale", 3, "1 1 1", owner), rgba=rgba)
        if shape.tag == "box":
            return Geometry("box", origin, size=self.floats(shape, "size", 3, "", owner), rgba=rgba)
        if shape.tag == "cylinder":
            r = self.floats(shape, "radius", 1, "", owner)[0]
            length = self.floats(shape, "length", 1, "", owner)[0]
            return Geometry("cylinder", origin, size=np.array([r, length, 0.0]), rgba=rgba)
        if shape.tag == "sphere":
            r = self.floats(shape, "radius", 1, "", owner)[0]
            return Geometry("sphere", origin, size=np.array([r, 0.0, 0.0]), rgba=rgba)
        return None


def tree(path: Path, links: dict, joints: list):
    """(root, parent joint of each link, child joints of each link); RobotFileError on loops or several roots."""
    parent_joint = {}
    for j in joints:
        if j.parent == j.child:
            raise RobotFileError(f"{path}: line {j.line}: joint {j.name!r}: loop: link {j.child!r} is its own parent")
        if j.child in parent_joint:
            first = parent_joint[j.child]
            raise RobotFileError(
                f"{path}: line {j.line}: joint {j.name!r}: loop: link {j.child!r} is already the child of "
                f"joint {first.name!r} (line {first.line}); a URDF must be a tree"
            )
        parent_joint[j.child] = j
    roots = [n for n in links if n not in parent_joint]
    if len(roots) > 1:
        shown = ", ".join(repr(r) for r in roots[:6]) + (", ..." if len(roots) > 6 else "")
        raise RobotFileError(f"{path}: several root links ({shown}): a URDF must be one tree with one root")
    children = {n: [] for n in links}
    for j in joints:
        children[j.parent].append(j)
    reached, stack = set(), roots[:]
    while stack:
        n = stack.pop()
        reached.add(n)
        stack += [j.child for j in children[n]]
    if len(reached) != len(links):
        cyc = [n for n in links if n not in reached]
        j = parent_joint[cyc[0]]
        raise RobotFileError(
            f"{path}: line {j.line}: joint {j.name!r}: loop: links {', '.join(map(repr, cyc[:6]))} form a cycle "
            "not connected to the root"
        )
    return roots[0], parent_joint, children


def path_joints(parent_joint: dict, base: str, tip: str) -> list | None:
    """Joints from base down to tip, or None if tip is not below base."""
    out, n = [], tip
    while n != base:
        j = parent_joint.get(n)
        if j is None:
            return None
        out.append(j)
        n = j.parent
    return out[::-1]


def refused(j: Joint) -> str | None:
    if j.mimic is not None:
        return f"a mimic joint (it follows {j.mimic!r})"
    return f"a {j.type} joint" if j.type in ("floating", "planar") else None


def default_tip(base: str, links: dict, children: dict) -> str:
    """The tip of the default chain below base: the arm's flange, not a gripper's finger (chains.default_tip)."""
    return chains.default_tip(base, list(links), children, moving=lambda j: int(j.type in MOVABLE), refused=refused)


def robot_from_urdf(path: Path, base_link=None, tip_link=None, meshes=True) -> Robot:
    """Robot for the chain base_link → tip_link of a URDF (defaults: the root, and the arm's flange:
    chains.default_tip)."""
    return UrdfFile(path).robot(base_link, tip_link, meshes=meshes)


class UrdfFile:
    """A URDF parsed once (from its path, or from `text`, e.g. a xacro expansion, shown as `shown` in errors):
    its links in file order, its tree and home poses. robot(base, tip) takes any chain of it; the meshes are
    read once per file and kept, so taking another chain reads no file again."""

    def __init__(self, path: Path, text: bytes | None = None, shown: str | None = None, source: str = "URDF"):
        self.path = Path(path)
        self.shown = Path(shown) if shown else self.path
        self.text = text
        self.source = source
        self.name, self.links, self.joints = Parser(self.shown, text).parse()
        self.root, self.parent_joint, self.children = tree(self.shown, self.links, self.joints)
        self.poses = zero_poses(self.root, self.children)
        self.mesh_cache: dict = {}

    @property
    def link_names(self) -> list[str]:
        return list(self.links)

    @property
    def default_base(self) -> str:
        return self.root

    def default_tip(self, base: str | None = None) -> str:
        return default_tip(self.root if base is None else base, self.links, self.children)

    def robot(self, base_link=None, tip_link=None, meshes=True) -> Robot:
        path, links, parent_joint, children = self.shown, self.links, self.parent_joint, self.children
        base = self.root if base_link is None else str(base_link)
        for which, link in (("base_link", base), ("tip_link", tip_link)):
            if link is not None and link not in links:
                some = ", ".join(list(links)[:8]) + (", ..." if len(links) > 8 else "")
                raise RobotFileError(f"{path}: {which} {link!r}: no such link (links: {some})")
        tip = default_tip(base, links, children) if tip_link is None else str(tip_link)
        chain = path_joints(parent_joint, base, tip)
        if chain is None:
            raise RobotFileError(f"{path}: tip_link {tip!r} is not below base_link {base!r}")
        for j in chain:
            why = refused(j)
            if why:
                raise RobotFileError(
                    f"{path}: line {j.line}: joint {j.name!r} on the chain {base} → {tip} is {why}, which is not "
                    f"supported; choose tip_link above it (e.g. {j.parent!r}) or base_link below it (e.g. {j.child!r})"
                )
        if not any(j.type in MOVABLE for j in chain):
            raise RobotFileError(
                f"{path}: the chain {base} → {tip} has no revolute, continuous or prismatic joint; "
                "choose another tip_link"
            )
        poses = self.poses
        to_base = np.linalg.inv(poses[base])
        screws, frames, jnames, jtypes, cont, limits, lnames, warnings = [], [], [], [], [], [], [], []
        for j in chain:
            if j.type not in MOVABLE:
                continue
            P = to_base @ poses[j.child]
            norm = np.linalg.norm(j.axis)
            if abs(norm - 1) > tolerances.LINT:
                warnings.append(f"{path}: line {j.line}: joint {j.name!r}: axis {j.axis} is not unit; normalized")
            w = P[:3, :3] @ (j.axis / norm)
            p = P[:3, 3]
            prismatic = j.type == "prismatic"
            screws.append(joint_screw(w, p, prismatic))
            frames.append(P)
            jnames.append(j.name)
            jtypes.append("prismatic" if j.type == "prismatic" else "revolute")
            cont.append(j.type == "continuous")
            limits.append(j.limits)
            lnames.append(j.child)
        M = to_base @ poses[tip]
        frames.append(M)
        lnames.append(tip)
        robot = Robot(
            name=f"{self.name} ({base} → {tip})",
            screws=np.array(screws).reshape(-1, 6),
            home=M,
            joint_names=jnames,
            joint_types=jtypes,
            limits=np.array(limits, dtype=np.float64).reshape(-1, 2),
            joint_frames=np.array(frames),
            source=f"{self.source} {self.path.name}",
            path=str(self.path),
            warnings=warnings,
            continuous=cont,
            link_names=lnames,
            tree=self,
            base_link=base,
        )
        document = self.path if self.text is None else self.text
        robot.reference_fk, robot.reference = yourdfpy_reference(path, document, base, tip, jnames, warnings)
        if meshes:
            from .meshes import attach_meshes

            chain_children = [j.child for j in chain if j.type in MOVABLE]
            attach_meshes(robot, self.path, links, parent_joint, poses, to_base, chain_children, self.mesh_cache)
        return robot


def zero_poses(root: str, children: dict) -> dict:
    """Pose of every link in the root frame with every joint at 0."""
    poses, stack = {root: np.eye(4)}, [root]
    while stack:
        n = stack.pop()
        for j in children[n]:
            poses[j.child] = poses[n] @ j.origin
            stack.append(j.child)
    return poses


def yourdfpy_reference(path: Path, document, base: str, tip: str, joint_names: list, warnings: list):
    """(θ ↦ T_base_tip(θ) from yourdfpy's own forward kinematics of `document` (a path, or the URDF's bytes),
    "yourdfpy"), or (None, "") with a warning naming `path`."""
    try:
        import yourdfpy

        logging.getLogger("yourdfpy").setLevel(logging.ERROR)
        source = io.BytesIO(document) if isinstance(document, bytes) else str(document)
        model = yourdfpy.URDF.load(source, build_scene_graph=True, load_meshes=False)
        model.get_transform(tip, base)
    except Exception as exc:  # the reference is optional; say why it is missing
        warnings.append(f"{path}: yourdfpy could not load the file for the reference FK: {exc}")
        return None, ""
    lock = threading.Lock()
    quiet = logging.getLogger("yourdfpy")  # it logs every mimic joint whose master is not actuated

    def reference_fk(theta) -> np.ndarray:
        theta = np.asarray(theta, dtype=np.float64)
        n = len(joint_names)
        if theta.shape[-1:] != (n,):
            raise ValueError(f"theta must have shape (..., {n}), got {theta.shape}")
        flat = theta.reshape(int(np.prod(theta.shape[:-1])), n)
        out = np.empty((flat.shape[0], 4, 4))
        with lock:
            level = quiet.level
            quiet.setLevel(logging.ERROR)
            try:
                for k, row in enumerate(flat):
                    model.update_cfg({j: float(t) for j, t in zip(joint_names, row)})
                    out[k] = model.get_transform(tip, base)
            finally:
                quiet.setLevel(level)
        return out.reshape(theta.shape[:-1] + (4, 4))

    return reference_fk, "yourdfpy"
