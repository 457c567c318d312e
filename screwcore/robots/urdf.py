"""URDF → POE: a serial chain of a URDF tree as space-frame screws.

The file is parsed here (lxml, so errors name the line); yourdfpy parses the chain's part of it again
independently to give reference_fk. Along the chain base → tip, with P_j the home pose (base frame) of joint
j's child link, P_j = P_parent · origin_j (origin = Trans(xyz) Rot_z(yaw) Rot_y(pitch) Rot_x(roll)), and the
joint axis a_j (unit, in the child frame): ω = R_j a_j, S = (ω, -ω × p_j) for revolute/continuous joints,
S = (0, R_j a_j) for prismatic ones; fixed joints only carry P along. M = P_tip.

The file is read with bounded work (see file_limits): its size and its counts of links, joints and
geometries are checked before the tree is built, a <!DOCTYPE> is refused (no entity, external reference or
DTD default attribute is ever expanded), and numbers follow one ASCII grammar.
"""

from __future__ import annotations

import copy
import io
import logging
import threading
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import tolerances
from . import chains, file_limits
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
        shown = text if len(text) <= 80 else f"{text[:40]}…"
        try:
            vals = [file_limits.parse_float(x) for x in text.split()]
        except ValueError:
            self.fail(el, f'{owner} <{el.tag} {attr}="{shown}">: expected {count} numbers')
        if len(vals) != count or not np.isfinite(vals).all():
            self.fail(el, f'{owner} <{el.tag} {attr}="{shown}">: expected {count} finite numbers')
        return np.array(vals)

    def name(self, el, what: str) -> str | None:
        value = el.get("name")
        if value:
            file_limits.check_name(value, self.path, f"line {el.sourceline}: <{what} name>")
        return value

    def origin(self, parent, owner: str) -> np.ndarray:
        el = parent.find("origin")
        T = np.eye(4)
        if el is not None:
            T[:3, 3] = self.floats(el, "xyz", 3, "0 0 0", owner)
            T[:3, :3] = rpy_matrix(self.floats(el, "rpy", 3, "0 0 0", owner))
        return T

    def parse(self):
        from lxml import etree

        if self.text is None:
            self.text = file_limits.read_bytes(self.path, file_limits.MAX_FILE_BYTES)
        elif len(self.text) > file_limits.MAX_FILE_BYTES:
            raise RobotFileError(
                f"{self.path}: the URDF has {len(self.text)} bytes, more than the {file_limits.MAX_FILE_BYTES} allowed"
            )
        data = self.text
        parser = etree.XMLParser(
            remove_comments=True, remove_pis=True, resolve_entities=False, load_dtd=False, no_network=True
        )
        refused = RobotFileError(
            f"{self.path}: the file has a <!DOCTYPE>: a URDF needs none, and its entities and default "
            "attributes are not read"
        )
        try:
            root = etree.fromstring(data, parser)
        except etree.XMLSyntaxError as exc:
            try:  # an entity the parser would not expand: say that the DTD is the problem
                lenient = etree.XMLParser(recover=True, resolve_entities=False, load_dtd=False, no_network=True)
                recovered = etree.fromstring(data, lenient)
            except etree.XMLSyntaxError:
                recovered = None
            if recovered is not None and recovered.getroottree().docinfo.doctype:
                raise refused from None
            raise RobotFileError(f"{self.path}: malformed XML: {' '.join(str(exc).split())[:200]}") from None
        docinfo = root.getroottree().docinfo
        if docinfo.doctype or docinfo.internalDTD is not None or next(root.iter(etree.Entity), None) is not None:
            raise refused
        if root.tag != "robot":
            self.fail(root, f"root element is <{str(root.tag)[:40]}>, expected <robot>")
        for tag, limit in (("link", file_limits.MAX_URDF_LINKS), ("joint", file_limits.MAX_URDF_JOINTS)):
            file_limits.check_count(len(root.findall(tag)), limit, self.path, f"<{tag}> elements")
        geometries = sum(1 for _ in root.iter("visual", "collision"))
        limit = file_limits.MAX_URDF_GEOMETRIES
        file_limits.check_count(geometries, limit, self.path, "<visual> and <collision> elements")
        materials = {}
        for m in root.findall("material"):
            color = m.find("color")
            if self.name(m, "material") and color is not None:
                materials[m.get("name")] = self.floats(color, "rgba", 4, "0.7 0.7 0.7 1", f"material {m.get('name')!r}")
        links, joints = {}, []
        for el in root.findall("link"):
            name = self.name(el, "link")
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
        return (self.name(root, "robot") or self.path.stem), links, joints

    def joint(self, el, links, names) -> Joint:
        name = self.name(el, "joint")
        if not name:
            self.fail(el, "<joint> without a name")
        if name in names:
            self.fail(el, f"joint {name!r} defined twice")
        names.add(name)
        owner = f"joint {name!r}"
        jt = el.get("type")
        if jt not in KNOWN:
            shown = jt if jt is None or len(jt) <= 40 else jt[:40] + "…"
            self.fail(el, f"{owner}: unknown joint type {shown!r} (URDF types: {', '.join(KNOWN)})")
        ends = []
        for tag in ("parent", "child"):
            e = el.find(tag)
            link = e.get("link") if e is not None else None
            if not link:
                self.fail(el, f"{owner}: missing <{tag} link=...>")
            if link not in links:
                shown = link if len(link) <= 80 else link[:40] + "…"
                self.fail(e, f"{owner}: <{tag} link={shown!r}> names no link in the file")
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
                    value = file_limits.parse_float(text.strip())
                except ValueError:
                    value = np.nan
                if not np.isfinite(value):
                    shown = text if len(text) <= 40 else text[:40] + "…"
                    self.fail(
                        lim,
                        f'{owner} <limit {attr}="{shown}">: expected a finite number (an unlimited revolute joint '
                        'is type="continuous")',
                    )
                if attr == "lower":
                    lo = value
                else:
                    hi = value
        mimic = el.find("mimic")
        if mimic is not None and mimic.get("joint"):
            file_limits.check_name(mimic.get("joint"), self.path, f"line {mimic.sourceline}: <mimic joint>")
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


def robot_from_urdf(path: Path, base_link=None, tip_link=None, meshes=True, mesh_files: bool = True) -> Robot:
    """Robot for the chain base_link → tip_link of a URDF (defaults: the root, and the arm's flange:
    chains.default_tip). mesh_files=False reads no mesh file (an upload's URDF comes without them): every
    mesh is drawn as the link's collision primitive or a small box, for this chain and any other taken later."""
    return UrdfFile(path, mesh_files=mesh_files).robot(base_link, tip_link, meshes=meshes)


def unit_axis(axis: np.ndarray) -> np.ndarray:
    """axis / |axis|, computed after scaling by the largest entry so that huge or tiny axes do not overflow."""
    scaled = axis / np.abs(axis).max()
    return scaled / np.linalg.norm(scaled)


class UrdfFile:
    """A URDF parsed once (from its path, or from `text`, e.g. a xacro expansion, shown as `shown` in errors):
    its links in file order, its tree and home poses. robot(base, tip) takes any chain of it; the meshes are
    read once per file and kept, so taking another chain reads no file again."""

    def __init__(
        self,
        path: Path,
        text: bytes | None = None,
        shown: str | None = None,
        source: str = "URDF",
        mesh_files: bool = True,
    ):
        self.path = Path(path)
        self.shown = Path(shown) if shown else self.path
        self.source = source
        self.mesh_files = mesh_files  # False: no mesh file is ever opened for this file (see robot_from_urdf)
        parser = Parser(self.shown, text)
        self.name, self.links, self.joints = parser.parse()
        self.text = parser.text  # the file's bytes, read once (bounded): the chain documents come from them
        self.root, self.parent_joint, self.children = tree(self.shown, self.links, self.joints)
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused just below, naming the link
            self.poses = zero_poses(self.root, self.children)
        far = next((n for n, P in self.poses.items() if not np.isfinite(P).all()), None)
        if far is not None:
            j = self.parent_joint.get(far)
            where = f"line {j.line}: joint {j.name!r}: " if j is not None else ""
            raise RobotFileError(
                f"{self.shown}: {where}the home pose of link {far!r} overflows: an <origin> is far too large"
            )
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
        movable = sum(j.type in MOVABLE for j in chain)
        file_limits.check_count(movable, file_limits.MAX_JOINTS, path, f"movable joints on the chain {base} → {tip}")
        poses = self.poses
        to_base = np.linalg.inv(poses[base])
        screws, frames, jnames, jtypes, cont, limits, lnames, warnings = [], [], [], [], [], [], [], []
        for j in chain:
            if j.type not in MOVABLE:
                continue
            P = to_base @ poses[j.child]
            with np.errstate(over="ignore"):
                norm = np.linalg.norm(j.axis)
            if not abs(norm - 1) <= tolerances.LINT:
                warnings.append(f"{path}: line {j.line}: joint {j.name!r}: axis {j.axis} is not unit; normalized")
            w = P[:3, :3] @ unit_axis(j.axis)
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
        from .parsing import robot_from_fields

        robot = robot_from_fields(
            path,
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
        document = chain_document(self.text, base, chain)
        robot.reference_fk, robot.reference = yourdfpy_reference(path, document, base, tip, jnames, warnings)
        if meshes:
            from .meshes import attach_meshes

            chain_children = [j.child for j in chain if j.type in MOVABLE]
            attach_meshes(
                robot,
                self.path,
                links,
                parent_joint,
                poses,
                to_base,
                chain_children,
                self.mesh_cache,
                files=self.mesh_files,
            )
        return robot


def chain_document(text: bytes, base: str, chain: list) -> bytes:
    """The URDF reduced to the chain base → tip: its <link> and <joint> elements (copied as the file has them)
    and the top-level <material>s. yourdfpy's forward kinematics costs about n³ in the joints of the whole
    file (0.2 s a call for 128 joints); on the chain alone it stays small."""
    from lxml import etree

    parser = etree.XMLParser(remove_comments=True, resolve_entities=False, load_dtd=False, no_network=True)
    root = etree.fromstring(text, parser)
    keep_links = {base, *(j.child for j in chain)}
    keep_joints = {j.name for j in chain}
    out = etree.Element("robot", name=root.get("name", "robot"))
    for el in root:
        if (
            el.tag == "material"
            or (el.tag == "link" and el.get("name") in keep_links)
            or (el.tag == "joint" and el.get("name") in keep_joints)
        ):
            out.append(copy.deepcopy(el))
    return etree.tostring(out, xml_declaration=True, encoding="utf-8")


def zero_poses(root: str, children: dict) -> dict:
    """Pose of every link in the root frame with every joint at 0."""
    poses, stack = {root: np.eye(4)}, [root]
    while stack:
        n = stack.pop()
        for j in children[n]:
            poses[j.child] = poses[n] @ j.origin
            stack.append(j.child)
    return poses


class YourdfpyReference:
    """θ ↦ T_base_tip(θ) from yourdfpy's own forward kinematics of a URDF document (see chain_document). The
    model is built on first use; the reference pickles as its document (a Robot crosses a process boundary)."""

    def __init__(self, document: bytes, base: str, tip: str, joint_names: list):
        self.document, self.base, self.tip, self.joint_names = document, base, tip, list(joint_names)
        self._model = None
        self._lock = threading.Lock()

    def __getstate__(self) -> dict:
        return {"document": self.document, "base": self.base, "tip": self.tip, "joint_names": self.joint_names}

    def __setstate__(self, state: dict) -> None:
        self.__init__(**state)

    def model(self):
        with self._lock:
            if self._model is None:
                import yourdfpy

                logging.getLogger("yourdfpy").setLevel(logging.ERROR)
                model = yourdfpy.URDF.load(io.BytesIO(self.document), build_scene_graph=True, load_meshes=False)
                model.get_transform(self.tip, self.base)
                self._model = model
            return self._model

    def __call__(self, theta) -> np.ndarray:
        theta = np.asarray(theta, dtype=np.float64)
        n = len(self.joint_names)
        if theta.shape[-1:] != (n,):
            raise ValueError(f"theta must have shape (..., {n}), got {theta.shape}")
        model = self.model()
        flat = theta.reshape(int(np.prod(theta.shape[:-1])), n)
        out = np.empty((flat.shape[0], 4, 4))
        quiet = logging.getLogger("yourdfpy")  # it logs every mimic joint whose master is not actuated
        with self._lock:
            level = quiet.level
            quiet.setLevel(logging.ERROR)
            try:
                for k, row in enumerate(flat):
                    model.update_cfg({j: float(t) for j, t in zip(self.joint_names, row)})
                    out[k] = model.get_transform(self.tip, self.base)
            finally:
                quiet.setLevel(level)
        return out.reshape(theta.shape[:-1] + (4, 4))


def yourdfpy_reference(path: Path, document: bytes, base: str, tip: str, joint_names: list, warnings: list):
    """(YourdfpyReference of the chain's document, "yourdfpy"), or (None, "") with a warning naming `path`."""
    reference = YourdfpyReference(document, base, tip, joint_names)
    try:
        reference.model()
    except Exception as exc:  # the reference is optional; say why it is missing
        why = " ".join(str(exc).split())[:200] or type(exc).__name__
        warnings.append(f"{path}: yourdfpy could not load the file for the reference FK: {why}")
        return None, ""
    return reference, "yourdfpy"
