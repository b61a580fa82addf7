"""Robot models from URDF (read with yourdfpy) and vectorised forward kinematics.

Units inside robarch.geometry are millimetres and radians. URDF files are in
metres; :func:`load_robot` scales every length by ``scale`` (1000 by default),
so prismatic joint values, link poses and collision shapes are in millimetres.

A configuration ``q`` is a vector over the model's actuated joints, in the
order of :attr:`RobotModel.joint_names` (yourdfpy's actuated order, which is the
file order). For the built-in cell that is ``gantry_x, gantry_y, gantry_z``
(mm, world position of the arm mount) then ``joint_1 … joint_6`` (rad).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from functools import lru_cache, wraps
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar, cast

import numpy as np

from robarch.errors import InputError, Problem

BUILTIN_ROBOTS = {"gantry-irb4600": "gantry_irb4600.urdf"}
#: RobotModel fields that are caches, not inputs (not pickled)
_CACHES = ("fk_cache", "fk_memo", "fcl_cache", "segment_memo", "sweep_cache")
#: FK answers remembered: calls of at most this many configurations, this many calls
FK_MEMO_POINTS = 64
FK_MEMO_CALLS = 64


@dataclass(frozen=True, slots=True, eq=False)
class LinkShape:
    """One collision primitive of a link.

    ``local`` is the pose of the primitive's centre in the link frame and
    ``extents`` the full sizes of its (oriented) bounding box in that pose; for a
    box that box is the shape. ``kind`` is ``box``, ``cylinder`` (``params`` =
    radius, length; axis z), ``sphere`` (radius) or ``mesh`` (``vertices``: the
    convex hull's vertices in the primitive frame).
    """

    link: str
    link_index: int
    kind: str
    extents: np.ndarray
    local: np.ndarray
    params: tuple[float, ...] = ()
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None


@dataclass(frozen=True, slots=True)
class _FkPlan:
    """What :meth:`RobotModel.fk` needs per link: ``links`` (link, parent, slot of its joint matrix or -1),
    per slot the joint, axis; the slots of prismatic joints, of revolute joints per coordinate axis, of others."""

    links: tuple[tuple[int, int, int], ...]
    moving: np.ndarray
    joint: np.ndarray
    axis: np.ndarray
    prismatic: np.ndarray
    by_code: tuple[tuple[int, np.ndarray], ...]
    general: tuple[int, ...]


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class RobotModel:
    """A kinematic tree with collision primitives, ready for batched FK.

    Links are stored in topological order (every parent before its children);
    ``link_joint[i]`` is the index into ``joint_names`` of the joint that moves
    link ``i`` (-1 for fixed joints and the root).
    """

    name: str
    source: str
    link_names: tuple[str, ...]
    link_parent: np.ndarray  # (L,) int, -1 for the root
    link_origin: np.ndarray  # (L, 4, 4) joint origin in the parent frame (mm)
    link_joint: np.ndarray  # (L,) int
    link_axis: np.ndarray  # (L, 3) unit joint axis in the joint frame
    link_prismatic: np.ndarray  # (L,) bool
    joint_names: tuple[str, ...]
    joint_prismatic: np.ndarray  # (J,) bool
    lower: np.ndarray  # (J,) mm or rad
    upper: np.ndarray
    shapes: tuple[LinkShape, ...]
    self_pairs: tuple[tuple[int, int], ...]  # shape index pairs checked for self-collision
    flange: str
    tool_interface: str
    #: per link, which coordinate axis its joint turns about (0, 1, 2; -1 for another axis): derived
    axis_code: tuple[int, ...] = field(default=(), repr=False)
    #: the FK's per-link plan (built on first use; not an input: a copy made with ``replace`` builds its own)
    fk_cache: list = field(default_factory=list, init=False, repr=False, compare=False)
    #: the last few small FK answers by their configurations (oldest dropped first)
    fk_memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    #: FCL geometries of the shapes by shape index (collision.py builds them on first use, once per model)
    fcl_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    #: free-move segment results by checker content (geometry/transit.py; pure functions of their keys)
    segment_memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    #: the swept-distance radii of the model's own shapes (geometry/sweep.py SweepBound; built on first use)
    sweep_cache: list = field(default_factory=list, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.axis_code:
            object.__setattr__(self, "axis_code", tuple(_axis_code(a) for a in self.link_axis))

    def __getstate__(self) -> list:
        # the caches stay behind (FCL geometries do not pickle); a copy builds its own
        return [getattr(self, f.name) for f in fields(self) if f.name not in _CACHES]

    def __setstate__(self, state: list) -> None:
        names = [f.name for f in fields(self) if f.name not in _CACHES]
        for name, value in zip(names, state):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "fk_cache", [])
        object.__setattr__(self, "fk_memo", {})
        object.__setattr__(self, "fcl_cache", {})
        object.__setattr__(self, "segment_memo", {})
        object.__setattr__(self, "sweep_cache", [])

    def __repr__(self) -> str:
        return f"RobotModel({self.name!r}, {self.dof} joints, {len(self.link_names)} links, {len(self.shapes)} shapes)"

    # -- look-ups
    @property
    def dof(self) -> int:
        return len(self.joint_names)

    def link_index(self, name: str) -> int:
        try:
            return self.link_names.index(name)
        except ValueError:
            raise KeyError(f"robot {self.name!r} has no link {name!r}") from None

    def joint_index(self, name: str) -> int:
        return self.joint_names.index(name)

    def within_limits(self, q: np.ndarray, *, tol: float = 1e-9) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        return np.all((q >= self.lower - tol) & (q <= self.upper + tol), axis=-1)

    # -- kinematics
    def fk(self, q: np.ndarray) -> np.ndarray:
        """Poses of every link: ``q`` (N, J) or (J,) → (N, L, 4, 4) or (L, 4, 4), mm.

        The joint matrices of all links are built in a few array operations (grouped by the axis each
        joint turns about), then composed down the tree: two matrix products per link, the same
        products, in the same order, as building each link's joint matrix on its own."""
        q = np.asarray(q, dtype=float)
        single = q.ndim == 1
        Q = q[None] if single else q
        n = Q.shape[0]
        memo = self.fk_memo
        key = (q.shape, q.tobytes()) if n <= FK_MEMO_POINTS else None
        if key is not None and (hit := memo.get(key)) is not None:
            return hit.copy()
        L = len(self.link_names)
        plan = self._fk_plan()
        M = np.zeros((n, len(plan.moving), 4, 4))
        M[:, :, 3, 3] = 1.0
        if plan.prismatic.size:
            k = plan.prismatic
            M[:, k, 0, 0] = M[:, k, 1, 1] = M[:, k, 2, 2] = 1.0
            for kk in k:
                M[:, kk, :3, 3] = Q[:, plan.joint[kk], None] * plan.axis[kk][None]
        for code, k in plan.by_code:  # revolute joints about a coordinate axis
            ang = Q[:, plan.joint[k]]
            c, s = np.cos(ang), np.sin(ang)
            a, b = (code + 1) % 3, (code + 2) % 3  # the plane it turns in
            M[:, k, code, code] = 1.0
            M[:, k, a, a] = c
            M[:, k, a, b] = -s
            M[:, k, b, a] = s
            M[:, k, b, b] = c
        for k in plan.general:
            M[:, k, :3, :3] = _axis_rotations(plan.axis[k], Q[:, plan.joint[k]], -1)
        T = np.empty((n, L, 4, 4))
        for i, p, k in plan.links:
            base = self.link_origin[i] if p < 0 else T[:, p] @ self.link_origin[i]
            T[:, i] = base if k < 0 else base @ M[:, k]
        out = T[0] if single else T
        if key is not None:  # the same few configurations are asked for again and again (a segment's ends, a coarse pass)
            if len(memo) >= FK_MEMO_CALLS:
                del memo[next(iter(memo))]
            memo[key] = out.copy()
        return out

    def _fk_plan(self) -> _FkPlan:
        plan = self.fk_cache
        if not plan:
            moving = [i for i in range(len(self.link_names)) if self.link_joint[i] >= 0]
            slot = {i: k for k, i in enumerate(moving)}
            joint = np.asarray([int(self.link_joint[i]) for i in moving], dtype=int)
            axis = np.asarray([self.link_axis[i] for i in moving], dtype=float).reshape(-1, 3)
            prism = np.asarray([bool(self.link_prismatic[i]) for i in moving], dtype=bool)
            codes = np.asarray([self.axis_code[i] for i in moving], dtype=int)
            by_code = tuple((c, np.flatnonzero(~prism & (codes == c))) for c in range(3) if np.any(~prism & (codes == c)))
            plan.append(_FkPlan(tuple((i, int(self.link_parent[i]), slot.get(i, -1)) for i in range(len(self.link_names))),
                                np.asarray(moving, dtype=int), joint, axis, np.flatnonzero(prism), by_code,
                                tuple(int(k) for k in np.flatnonzero(~prism & (codes < 0)))))
        return plan[0]

    def link_pose(self, name: str, q: np.ndarray) -> np.ndarray:
        return self.fk(q)[..., self.link_index(name), :, :]


def _axis_code(axis: np.ndarray) -> int:
    """0, 1, 2 for the x, y, z axis (to 12 decimals), -1 for any other."""
    ax = tuple(np.round(axis, 12))
    return {(1.0, 0.0, 0.0): 0, (0.0, 1.0, 0.0): 1, (0.0, 0.0, 1.0): 2}.get(ax, -1)


def _axis_rotations(axis: np.ndarray, angle: np.ndarray, code: int | None = None) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    n = angle.shape[0]
    R = np.zeros((n, 3, 3))
    code = _axis_code(axis) if code is None else code
    if code == 0:
        R[:, 0, 0] = 1.0
        R[:, 1, 1] = c
        R[:, 1, 2] = -s
        R[:, 2, 1] = s
        R[:, 2, 2] = c
    elif code == 1:
        R[:, 1, 1] = 1.0
        R[:, 0, 0] = c
        R[:, 0, 2] = s
        R[:, 2, 0] = -s
        R[:, 2, 2] = c
    elif code == 2:
        R[:, 2, 2] = 1.0
        R[:, 0, 0] = c
        R[:, 0, 1] = -s
        R[:, 1, 0] = s
        R[:, 1, 1] = c
    else:
        k = axis
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        R[:] = np.eye(3)[None] + s[:, None, None] * K[None] + (1.0 - c)[:, None, None] * (K @ K)[None]
    return R


# ---------------------------------------------------------------------------------------------
# loading


def builtin_urdf_path(name: str) -> Path:
    if name not in BUILTIN_ROBOTS:
        raise InputError([Problem("robot.builtin", f"expected one of {sorted(BUILTIN_ROBOTS)}, found {name!r}")])
    return Path(str(resources.files("robarch") / "data" / "robots" / BUILTIN_ROBOTS[name]))


def builtin_robot(name: str = "gantry-irb4600") -> RobotModel:
    """The project's own model of a built-in cell (cached: the model is immutable)."""
    return _builtin(name)


@lru_cache(maxsize=4)
def _builtin(name: str) -> RobotModel:
    return load_robot(builtin_urdf_path(name), name=name, reader=_read_own_urdf)


def _read_own_urdf(path: Path):
    """The project's own URDF (boxes, no meshes) read with the standard library, as yourdfpy reads it
    (the same numbers, to the bit: tests/geometry/test_fast_certify.py). yourdfpy pulls in trimesh,
    scipy and networkx, about half a second of every command's start-up; user URDFs still go through it."""
    import xml.etree.ElementTree as ET
    from types import SimpleNamespace as NS

    def origin(el):
        if el is None:
            return None
        xyz = np.array(list(map(float, el.get("xyz", "0 0 0").split())))
        rpy = np.array(list(map(float, el.get("rpy", "0 0 0").split())))
        T = np.identity(4)
        T[:3, 3] = xyz[:3]
        return np.dot(np.dot(np.identity(4), T), _euler_sxyz(rpy[0], rpy[1], rpy[2]))

    def num(v):
        return None if v is None else float(v)

    root = ET.parse(path).getroot()
    links = []
    for lk in root.findall("link"):
        cols = []
        for c in lk.findall("collision"):
            g = c.find("geometry")[0]
            if g.tag != "box":
                raise ValueError(f"{path}: the built-in reader takes boxes only, found {g.tag}")
            cols.append(NS(geometry=NS(box=NS(size=np.array(g.attrib["size"].replace(",", " ").split(), dtype=np.float64)),
                                       cylinder=None, sphere=None, mesh=None),
                           origin=origin(c.find("origin"))))
        links.append(NS(name=lk.attrib["name"], collisions=cols))
    joints = []
    for j in root.findall("joint"):
        ax = j.find("axis")
        lim = j.find("limit")
        if j.find("mimic") is not None:
            raise ValueError(f"{path}: the built-in reader takes no mimic joints")
        joints.append(NS(name=j.attrib["name"], type=j.get("type"), parent=j.find("parent").get("link"),
                         child=j.find("child").get("link"), origin=origin(j.find("origin")),
                         axis=np.array([1.0, 0, 0]) if ax is None else np.array(list(map(float, ax.get("xyz", "1 0 0").split()))),
                         limit=None if lim is None else NS(lower=num(lim.get("lower")), upper=num(lim.get("upper"))),
                         mimic=None))
    return NS(robot=NS(name=root.get("name"), links=links, joints=joints),
              actuated_joint_names=[j.name for j in joints if j.type != "fixed"])


def _euler_sxyz(ai, aj, ak) -> np.ndarray:
    """Rotation about static x, y, z by ``ai``, ``aj``, ``ak`` (trimesh.transformations.euler_matrix 'sxyz', the
    same arithmetic)."""
    si, sj, sk = np.sin(ai), np.sin(aj), np.sin(ak)
    ci, cj, ck = np.cos(ai), np.cos(aj), np.cos(ak)
    cc, cs = ci * ck, ci * sk
    sc, ss = si * ck, si * sk
    M = np.eye(4)
    M[0, 0] = cj * ck
    M[0, 1] = sj * sc - cs
    M[0, 2] = sj * cc + ss
    M[1, 0] = cj * sk
    M[1, 1] = sj * ss + cc
    M[1, 2] = sj * cs - sc
    M[2, 0] = -sj
    M[2, 1] = cj * si
    M[2, 2] = cj * ci
    return M


def robot_for_design(design) -> RobotModel:
    """The robot a :class:`~robarch.design.Design` names: built-in, a URDF, a URDF arm on the built-in
    gantry (``mount``), or one arm of a multi-arm URDF (``arm``)."""
    r = design.robot
    if r.urdf:
        path = Path(r.urdf)
        if not path.is_absolute() and design.source:
            path = Path(design.source).parent / path
        return _user_robot(str(path), getattr(r, "mount", None), getattr(r, "arm", None), getattr(r, "flange", None))
    return builtin_robot(r.builtin or "gantry-irb4600")


@lru_cache(maxsize=8)
def _user_robot(path: str, mount: str | None, arm: str | None, flange: str | None) -> RobotModel:
    # models are immutable; a path names the file as it was when first loaded in this process
    if mount:
        text = arm_on_gantry(path, gantry=mount, flange=flange or "tool0")
        return load_robot(path, text=text, flange=flange or "tool0")
    return load_robot(path, arm=arm, flange=flange or "tool0")


def resolve_package_path(
    uri: str, *, urdf_dir: Path, package_dirs: Mapping[str, Path] | Sequence[Path] = ()
) -> Path:
    """Resolve ``package://pkg/rel``, ``file://…`` or a relative path against the URDF's folder.

    ``package_dirs`` is either a mapping package name → folder or a list of
    folders that contain package folders; the URDF's folder and its ancestors are
    searched last (a package folder named ``pkg`` beside or above the URDF).
    """
    if uri.startswith("file://"):
        return Path(uri[len("file://") :])
    if not uri.startswith("package://"):
        p = Path(uri)
        return p if p.is_absolute() else urdf_dir / p
    pkg, _, rel = uri[len("package://") :].partition("/")
    candidates: list[Path] = []
    if isinstance(package_dirs, Mapping):
        if pkg in package_dirs:
            candidates.append(Path(package_dirs[pkg]))
    else:
        candidates.extend(Path(d) / pkg for d in package_dirs)
    for anc in (urdf_dir, *urdf_dir.parents):
        if anc.name == pkg:
            candidates.append(anc)
        candidates.append(anc / pkg)
    for c in candidates:
        if (c / rel).exists():
            return c / rel
    raise InputError([Problem(uri, f"expected a file inside package {pkg!r}, found none in {[str(c) for c in candidates[:4]]}")])


_F = TypeVar("_F", bound=Callable[..., Any])


def _quiet_overflow(fn: _F) -> _F:
    """Run ``fn`` with numpy's overflow and invalid-value warnings off: a hostile URDF's huge numbers overflow
    while they are scaled, and the finiteness checks that follow report them as located input errors
    (exit 2, the message alone; the warnings were printed before it)."""
    @wraps(fn)
    def quiet(*args, **kwargs):
        with np.errstate(over="ignore", invalid="ignore"):
            return fn(*args, **kwargs)
    return cast(_F, quiet)


@_quiet_overflow
def load_robot(
    path: str | Path,
    *,
    name: str | None = None,
    scale: float = 1000.0,
    package_dirs: Mapping[str, Path] | Sequence[Path] = (),
    flange: str = "tool0",
    tool_interface: str = "tool_interface",
    arm: str | None = None,
    text: str | None = None,
    reader=None,
) -> RobotModel:
    """Load any URDF with yourdfpy into a :class:`RobotModel` (lengths × ``scale``).

    ``flange`` and ``tool_interface`` name the flange frame and the frame where a
    tool's attachment frame sits; when the URDF lacks them the deepest link is
    used for both. Mesh collision geometry is loaded with trimesh (convex hull).
    ``arm`` (a multi-arm cell such as compas_fab's RFL model): the arm whose
    flange is the link ``<arm>_tool0`` (or ``flange``) is planned with; every
    actuated joint off the path from the root to that flange is parked at 0
    (clipped to its limits) and its links stay in the model as fixed obstacles;
    the links fixed to the root in the URDF (the hall: floor, columns, rails)
    get no collision shapes, the design's own cell stands in for them.
    ``text``: the URDF itself (``path`` then only names it and anchors relative
    mesh paths). ``reader``: reads ``path`` in yourdfpy's place (the built-in cell's own reader).
    """
    import io

    path = Path(path)
    if text is None and not path.exists():
        raise InputError([Problem(str(path), "expected a URDF file, found nothing")])
    urdf_dir = path.parent.resolve()

    def handler(fname: str) -> str:
        return str(resolve_package_path(fname, urdf_dir=urdf_dir, package_dirs=package_dirs))

    try:
        if reader is not None and text is None:
            urdf = reader(path)
        else:
            import yourdfpy

            source = io.StringIO(text) if text is not None else str(path)
            urdf = yourdfpy.URDF.load(source, build_scene_graph=False, load_meshes=False, filename_handler=handler)
    except InputError:
        raise
    except Exception as exc:  # yourdfpy raises assorted errors on malformed files
        raise InputError([Problem(str(path), f"expected a readable URDF, found: {exc}")]) from None
    robot = urdf.robot
    problems: list[Problem] = []
    joints_by_child = {j.child: j for j in robot.joints}
    children: dict[str, list] = {}
    for j in robot.joints:
        children.setdefault(j.parent, []).append(j)
    link_names_all = [lk.name for lk in robot.links]
    roots = [n for n in link_names_all if n not in joints_by_child]
    if len(roots) != 1:
        raise InputError([Problem(str(path), f"expected one root link, found {roots}")])
    order: list[str] = []
    stack = [roots[0]]
    while stack:
        n = stack.pop(0)
        order.append(n)
        stack.extend(j.child for j in children.get(n, []))
    actuated = list(urdf.actuated_joint_names)
    parked: dict[str, float] = {}
    if arm is not None:
        fl_name = flange if flange in order and flange != "tool0" else f"{arm}_tool0"
        if fl_name not in order:
            raise InputError([Problem("robot.arm", f"expected the arm's flange link '{fl_name}' in {path.name}, found "
                                                   f"no such link (arms: {_arm_prefixes(link_names_all)})")])
        flange = fl_name
        active: set[str] = set()
        n = fl_name
        while n in joints_by_child:
            active.add(joints_by_child[n].name)
            n = joints_by_child[n].parent
        parked = _park(robot, order, joints_by_child, [a for a in actuated if a not in active], fl_name)
        actuated = [a for a in actuated if a in active]
    L = len(order)
    parent = np.full(L, -1, dtype=int)
    origin = np.tile(np.eye(4), (L, 1, 1))
    ljoint = np.full(L, -1, dtype=int)
    axis = np.zeros((L, 3))
    prism = np.zeros(L, dtype=bool)
    jpris = np.zeros(len(actuated), dtype=bool)
    lower = np.zeros(len(actuated))
    upper = np.zeros(len(actuated))
    for i, n in enumerate(order):
        j = joints_by_child.get(n)
        if j is None:
            continue
        parent[i] = order.index(j.parent)
        o = np.array(j.origin if j.origin is not None else np.eye(4), dtype=float)
        o[:3, 3] *= scale
        origin[i] = o
        if j.name in parked:  # another arm's joint: fixed where it is parked
            a = _unit_axis(j, path, problems)
            if a is not None:
                origin[i] = o @ _joint_motion(a, parked[j.name], j.type == "prismatic", scale)
            continue
        if j.type == "fixed":
            continue
        if j.type not in ("revolute", "continuous", "prismatic"):
            problems.append(Problem(f"{path.name}: joint {j.name}", f"expected a fixed, revolute, continuous or prismatic joint, found {j.type}"))
            continue
        if getattr(j, "mimic", None) is not None:
            problems.append(Problem(f"{path.name}: joint {j.name}", "expected no mimic joints, found one"))
            continue
        k = actuated.index(j.name)
        ljoint[i] = k
        a = _unit_axis(j, path, problems)
        axis[i] = a if a is not None else (1.0, 0.0, 0.0)
        prism[i] = j.type == "prismatic"
        jpris[k] = prism[i]
        lim = j.limit
        if j.type == "continuous" or lim is None or (lim.lower is None and lim.upper is None):
            lower[k], upper[k] = (-np.inf, np.inf) if j.type != "prismatic" else (0.0, 0.0)
        else:  # the URDF spec: a missing lower or upper limit (the other given) is 0
            f = scale if prism[i] else 1.0
            lower[k], upper[k] = (lim.lower or 0.0) * f, (lim.upper or 0.0) * f
    problems.extend(_number_problems(path, order, origin, axis, actuated, lower, upper, jpris))
    if problems:
        raise InputError(problems, str(path))

    links_by_name = {lk.name: lk for lk in robot.links}
    shapes: list[LinkShape] = []
    for i, n in enumerate(order):
        if arm is not None and _fixed_to_root(n, joints_by_child):
            continue  # a multi-arm cell's hall (floor, columns, rails): the design's own cell stands in for it
        for c in links_by_name[n].collisions:
            shapes.extend(_shapes(n, i, c, scale, urdf_dir, package_dirs, problems, path))
    if problems:
        raise InputError(problems, str(path))

    deepest = max(range(L), key=lambda i: _depth(parent, i))
    fl = flange if flange in order else order[deepest]
    ti = tool_interface if tool_interface in order else fl
    model = RobotModel(
        name=name or robot.name,
        source=str(path),
        link_names=tuple(order),
        link_parent=_ro(parent),
        link_origin=_ro(origin),
        link_joint=_ro(ljoint),
        link_axis=_ro(axis),
        link_prismatic=_ro(prism),
        joint_names=tuple(actuated),
        joint_prismatic=_ro(jpris),
        lower=_ro(lower),
        upper=_ro(upper),
        shapes=tuple(shapes),
        self_pairs=_self_pairs(order, parent, ljoint, prism, shapes, _srdf_disabled(path)),
        flange=fl,
        tool_interface=ti,
    )
    return model


def _park(robot, order, joints_by_child, joints: list[str], flange: str) -> dict[str, float]:
    """Parking values of the other arms' joints: revolute joints at 0 (clipped to their limits); a prismatic
    joint at the end of its travel that lifts its link highest when its axis is mostly vertical, else at the end
    farthest from the active arm's flange (all measured with every joint at 0) — out of the active arm's way."""
    by_name = {j.name: j for j in robot.joints}
    world: dict[str, np.ndarray] = {}
    for n in order:  # link frames with every joint at 0 (URDF metres)
        j = joints_by_child.get(n)
        world[n] = np.eye(4) if j is None else world[j.parent] @ np.array(j.origin if j.origin is not None else np.eye(4), dtype=float)
    ref = world[flange][:3, 3]
    out: dict[str, float] = {}
    for name in joints:
        j = by_name[name]
        lim = j.limit
        lo = lim.lower if lim is not None and lim.lower is not None else 0.0
        hi = lim.upper if lim is not None and lim.upper is not None else 0.0
        if j.type != "prismatic":
            out[name] = min(max(0.0, lo), hi)
            continue
        a = world[j.child][:3, :3] @ np.array(j.axis if j.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        p = world[j.child][:3, 3]
        if abs(a[2]) > 0.7:
            out[name] = lo if a[2] * lo > a[2] * hi else hi
        else:
            out[name] = lo if np.linalg.norm(p + a * lo - ref) > np.linalg.norm(p + a * hi - ref) else hi
    return out


def _fixed_to_root(link: str, joints_by_child) -> bool:
    """True when no movable joint of the URDF lies between ``link`` and the root."""
    while link in joints_by_child:
        j = joints_by_child[link]
        if j.type != "fixed":
            return False
        link = j.parent
    return True


def _joint_motion(axis: np.ndarray, value: float, prismatic: bool, scale: float) -> np.ndarray:
    """The child frame's motion for a joint value (a rotation about or a translation along ``axis``)."""
    T = np.eye(4)
    if prismatic:
        T[:3, 3] = axis * value * scale
        return T
    x, y, z = axis
    c, s_, C = np.cos(value), np.sin(value), 1.0 - np.cos(value)
    T[:3, :3] = [[c + x * x * C, x * y * C - z * s_, x * z * C + y * s_],
                 [y * x * C + z * s_, c + y * y * C, y * z * C - x * s_],
                 [z * x * C - y * s_, z * y * C + x * s_, c + z * z * C]]
    return T


def _arm_prefixes(links: Sequence[str]) -> str:
    names = sorted(n[: -len("_tool0")] for n in links if n.endswith("_tool0"))
    return ", ".join(names) if names else "none with a '<arm>_tool0' link"


#: links of the built-in gantry kept when a user's arm is mounted on it (world → gantry_z_link), and the tool changer
#: hung on the arm's flange (tool_changer → tool_interface)
_GANTRY_LINKS = ("world", "gantry_x_link", "gantry_y_link", "gantry_z_link")
_GANTRY_JOINTS = ("gantry_x", "gantry_y", "gantry_z", "arm_mount")
_CHANGER_LINKS = ("tool_changer", "tool_interface")
_CHANGER_JOINTS = ("tool_changer_mount", "tool_changer_tip")


def arm_on_gantry(arm_urdf: str | Path, *, gantry: str = "gantry-irb4600", flange: str = "tool0",
                  package_dirs: Mapping[str, Path] | Sequence[Path] = ()) -> str:
    """URDF text of a user's arm (a URDF of the arm alone, e.g. compas_fab's ``abb_irb4600_40_255``) hung under
    robarch's built-in gantry in place of the built-in arm, with the built-in tool changer on its ``flange``.

    Mesh file names are resolved to absolute paths, so the text loads from anywhere. Name clashes between the
    arm's links and joints and the kept gantry parts are errors.
    """
    import xml.etree.ElementTree as ET

    arm_urdf = Path(arm_urdf)
    try:
        arm_root = ET.parse(arm_urdf).getroot()
        base = ET.parse(builtin_urdf_path(gantry)).getroot()
    except (OSError, ET.ParseError) as exc:
        raise InputError([Problem(str(arm_urdf), f"expected a readable URDF, found: {exc}")]) from None
    links = [e.get("name") for e in arm_root.findall("link")]
    joints = arm_root.findall("joint")
    children = {j.find("child").get("link") for j in joints if j.find("child") is not None}
    roots = [n for n in links if n not in children]
    if len(roots) != 1:
        raise InputError([Problem(str(arm_urdf), f"expected one root link, found {roots}")])
    if flange not in links:
        raise InputError([Problem("robot.flange", f"expected a link '{flange}' in {arm_urdf.name}, found {links}")])
    clash = sorted(set(links) & set(_GANTRY_LINKS + _CHANGER_LINKS)
                   | {j.get("name") for j in joints} & set(_GANTRY_JOINTS + _CHANGER_JOINTS))
    if clash:
        raise InputError([Problem(str(arm_urdf), f"expected no links or joints named like the gantry's, found {clash}")])
    urdf_dir = arm_urdf.parent.resolve()
    out = ET.Element("robot", {"name": f"{gantry}+{arm_root.get('name', 'arm')}"})
    for e in base:
        name = e.get("name")
        if (e.tag == "link" and name in _GANTRY_LINKS + _CHANGER_LINKS) or (e.tag == "joint" and name in _GANTRY_JOINTS + _CHANGER_JOINTS):
            out.append(e)
    for e in out.findall("joint"):
        if e.get("name") == "arm_mount":
            e.find("child").set("link", roots[0])
        if e.get("name") == "tool_changer_mount":
            e.find("parent").set("link", flange)
    for e in arm_root:
        if e.tag in ("link", "joint", "material"):
            for mesh in e.iter("mesh"):
                fname = mesh.get("filename")
                if fname:
                    mesh.set("filename", str(resolve_package_path(fname, urdf_dir=urdf_dir, package_dirs=package_dirs)))
            out.append(e)
    return ET.tostring(out, encoding="unicode")


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def _depth(parent: np.ndarray, i: int) -> int:
    d = 0
    while parent[i] >= 0:
        i = parent[i]
        d += 1
    return d


#: a mesh of at most this many separate pieces gets one convex hull per piece (a hall's floor and columns,
#: a pair of rails), more pieces one hull for the whole
MAX_MESH_PIECES = 32


#: the largest length a URDF may give (mm, after ``scale``), the design's coordinate range
URDF_LIMIT_MM = 1e6


def _unit_axis(j, path, problems) -> np.ndarray | None:
    """The joint's axis as a unit vector (URDF default x), or None with a problem for an axis that
    is not three finite numbers of non-zero length."""
    a = np.array(j.axis if j.axis is not None else (1.0, 0.0, 0.0), dtype=float).ravel()
    n = float(np.linalg.norm(a)) if a.shape == (3,) and np.all(np.isfinite(a)) else 0.0
    if n < 1e-12 or n > URDF_LIMIT_MM:
        problems.append(Problem(f"{path.name}: joint {j.name}", f"expected an axis of three finite numbers, not all 0, "
                                                               f"found ({', '.join(f'{v:g}' for v in a)})"))
        return None
    return a / n


def _number_problems(path, order, origin, axis, actuated, lower, upper, prismatic) -> list[Problem]:
    """Joint origins and axes finite and within range, limits not NaN, a prismatic joint's limits finite and
    within range (a revolute one may be unbounded: continuous): nothing else reaches the kinematics, FCL or
    pybullet (a NaN origin was an OverflowError, exit 1; an infinite gantry travel was planned with)."""
    out = []
    for i, n in enumerate(order):
        o = origin[i]
        if not np.all(np.isfinite(o)) or np.abs(o[:3, 3]).max() > URDF_LIMIT_MM:
            out.append(Problem(f"{path.name}: link {n}", f"expected a finite joint origin within ±{URDF_LIMIT_MM:g} mm, "
                                                         f"found xyz ({', '.join(f'{v:g}' for v in o[:3, 3])})"))
        if not np.all(np.isfinite(axis[i])):
            out.append(Problem(f"{path.name}: link {n}", "expected a non-zero, finite joint axis"))
    for k, name in enumerate(actuated):
        if np.isnan(lower[k]) or np.isnan(upper[k]) or lower[k] > upper[k]:
            out.append(Problem(f"{path.name}: joint {name}", f"expected limits lower <= upper, found {lower[k]} and {upper[k]}"))
        elif prismatic[k] and max(abs(lower[k]), abs(upper[k])) > URDF_LIMIT_MM:
            out.append(Problem(f"{path.name}: joint {name}", f"expected a prismatic joint's limits finite and within "
                                                             f"±{URDF_LIMIT_MM:g} mm, found {lower[k]:g} and {upper[k]:g}"))
    return out


def _shapes(link, index, collision, scale, urdf_dir, package_dirs, problems, path) -> list[LinkShape]:
    """Collision primitives of one ``<collision>`` element: a box, cylinder or sphere as it is; a mesh as the
    convex hull of each of its connected pieces (so a floor with columns is not one hull over the hall)."""
    g = collision.geometry
    local = np.array(collision.origin if collision.origin is not None else np.eye(4), dtype=float)
    local[:3, 3] *= scale
    sizes = [g.box.size] if g.box is not None else [[g.cylinder.radius, g.cylinder.length]] if g.cylinder is not None \
        else [[g.sphere.radius]] if g.sphere is not None else []
    bad = [v for v in (*local.ravel(), *(float(x) * scale for s in sizes for x in np.ravel(s)))
           if not np.isfinite(v) or abs(v) > URDF_LIMIT_MM]
    if bad or any(float(x) < 0 for s in sizes for x in np.ravel(s)):
        problems.append(Problem(f"{path.name}: link {link}", f"expected a collision origin and sizes finite, >= 0 and within "
                                                             f"±{URDF_LIMIT_MM:g} mm, found {bad[0] if bad else 'a negative size'}"))
        return []
    if g.box is not None:
        ext = np.asarray(g.box.size, dtype=float) * scale
        return [LinkShape(link, index, "box", _ro(ext), _ro(local))]
    if g.cylinder is not None:
        r, h = g.cylinder.radius * scale, g.cylinder.length * scale
        return [LinkShape(link, index, "cylinder", _ro(np.array([2 * r, 2 * r, h])), _ro(local), (r, h))]
    if g.sphere is not None:
        r = g.sphere.radius * scale
        return [LinkShape(link, index, "sphere", _ro(np.array([2 * r] * 3)), _ro(local), (r,))]
    if g.mesh is None:
        return []
    import trimesh

    try:
        fname = resolve_package_path(g.mesh.filename, urdf_dir=urdf_dir, package_dirs=package_dirs)
        mesh = trimesh.load(str(fname), force="mesh")
    except InputError as exc:
        problems.extend(exc.problems)
        return []
    except Exception as exc:
        problems.append(Problem(f"{path.name}: link {link}", f"expected a readable mesh {g.mesh.filename}, found: {exc}"))
        return []
    s = np.asarray(g.mesh.scale if g.mesh.scale is not None else (1.0, 1.0, 1.0), dtype=float) * scale
    if len(mesh.vertices) == 0 or not np.all(np.isfinite(mesh.vertices)):
        problems.append(Problem(f"{path.name}: link {link}", f"expected a mesh with finite vertices in {g.mesh.filename}"))
        return []
    pieces = mesh.split(only_watertight=False) if len(mesh.faces) else [mesh]
    if not 1 < len(pieces) <= MAX_MESH_PIECES:
        pieces = [mesh]
    out = []
    for piece in pieces:
        v = np.asarray(piece.vertices) * s
        if len(v) < 4:
            continue
        lo, hi = v.min(axis=0), v.max(axis=0)
        c = (lo + hi) / 2
        box_local = local @ np.array([[1, 0, 0, c[0]], [0, 1, 0, c[1]], [0, 0, 1, c[2]], [0, 0, 0, 1.0]])
        try:
            hull = trimesh.Trimesh(v - c, process=True).convex_hull
        except Exception:  # a flat piece has no 3-D hull: keep its bounding box
            out.append(LinkShape(link, index, "box", _ro(np.maximum(hi - lo, 1e-3)), _ro(box_local)))
            continue
        out.append(LinkShape(link, index, "mesh", _ro(hi - lo), _ro(box_local), (),
                             _ro(np.asarray(hull.vertices)), _ro(np.asarray(hull.faces))))
    return out


def _srdf_disabled(urdf_path: Path) -> frozenset[frozenset[str]]:
    """Link pairs a MoveIt SRDF beside the URDF (its folder or the one above) disables for self-collision.

    Robot packages with mesh geometry (ROS-Industrial, compas_fab's robot library) ship one: its
    ``disable_collisions`` lists the pairs that touch by design (adjacent links, links whose convex hulls
    overlap at the wrist) or never meet. Unreadable files are ignored (the SRDF is optional)."""
    import xml.etree.ElementTree as ET

    pairs: set[frozenset[str]] = set()
    folder = urdf_path.parent
    for d in (folder, folder.parent):
        try:
            candidates = sorted(d.glob("*.srdf"))
        except OSError:
            continue
        for f in candidates:
            try:
                root = ET.parse(f).getroot()
            except (OSError, ET.ParseError):
                continue
            for e in root.iter("disable_collisions"):
                a, b = e.get("link1"), e.get("link2")
                if a and b:
                    pairs.add(frozenset((a, b)))
        if pairs:
            break
    return frozenset(pairs)


def _self_pairs(order, parent, ljoint, prism, shapes, disabled=frozenset()) -> tuple[tuple[int, int], ...]:
    """Shape pairs to test for self-collision.

    Excluded: shapes of the same link; a link and its nearest ancestor that has
    collision shapes (adjacent links, skipping shapeless frames); pairs of
    links that are both moved by prismatic joints only (the gantry structure,
    designed to slide through itself); and link pairs an SRDF disables.
    """
    has_shape = {s.link_index for s in shapes}

    def collision_parent(i: int) -> int:
        p = parent[i]
        while p >= 0 and p not in has_shape:
            p = parent[p]
        return p

    def structural(i: int) -> bool:
        while i >= 0:
            if ljoint[i] >= 0 and not prism[i]:
                return False
            i = parent[i]
        return True

    pairs = []
    for a in range(len(shapes)):
        for b in range(a + 1, len(shapes)):
            la, lb = shapes[a].link_index, shapes[b].link_index
            if la == lb or collision_parent(la) == lb or collision_parent(lb) == la:
                continue
            if structural(la) and structural(lb):
                continue
            if frozenset((order[la], order[lb])) in disabled:
                continue
            pairs.append((a, b))
    return tuple(pairs)
