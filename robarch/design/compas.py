"""compas_timber models as designs: a ``TimberModel`` JSON file to a ``robarch.design/1`` document.

compas_timber (the COMPAS timber library) saves a model with
``compas.json_dump`` as plain JSON::

    {"dtype": "compas_timber.model/TimberModel",
     "data": {"elements": {GUID: {"dtype": "compas_timber.elements/Beam",
                                  "data": {"frame": {"data": {"point", "xaxis", "yaxis"}},
                                           "length", "width", "height"}, "guid"}},
              "joints": {GUID: {"dtype": "compas_timber.connections/TButtJoint",
                                "data": {"element_guids": [GUID, GUID], ...}}}, ...}}

This module reads that JSON directly (compas is not needed) and builds the
design document the rest of robarch reads, so every command that takes a
DESIGN takes a model file too (:func:`robarch.design.load.load_design`
detects it by its ``dtype``). The conversion rules (docs/design-format.md,
"From compas_timber"):

- **Beams**: compas_timber's beam frame is robarch's beam frame (origin at the
  centerline start, x along it, y along the width, z along the height, the
  box centred on the centerline), so a beam becomes ``frame``/``length``/
  ``section: [width, height]`` unchanged. Its id is the element's ``name``
  when that is a valid id, else ``b<k>`` by element order.
- **Which beam comes first** at a joint: the lower one (centre z, 1 mm
  tolerance); at equal height the continuous beam of a T or butt joint (the
  second of compas_timber's ``element_guids``, the cross beam), else the
  earlier element. This is a total order, so the joints cannot form a cycle;
  the design gets it as ``assembly_order`` (E06 with a fixed order).
- **Assembly method** of a beam from its joints to earlier beams: none →
  ``ground_connection``; every joint of a clamped kind (laps, notches, steps,
  tenons, dovetails) → ``clamped``; any butt or miter joint → ``screwed``.
  Overridable per joint type in the mapping file.
- **Gripper type** from the beam length: < 1200 mm PG500, < 3000 mm PG1000,
  else PG1500 (the case study's grippers; overridable).
- **Assembly direction** from the joint geometry: for a lap, the common normal
  of the two axes, pointing from the later beam towards the earlier one; for
  a butt joint, from the later beam's centre towards the earlier beam's axis;
  averaged over the beam's joints; straight down where the joints disagree or
  the later beam sits above its partner with no lateral offset.
- **Cell**: the built-in gantry, the case study's pickup station and a tool
  rack with one gripper per gripper type used, as many clamps of each type as
  one beam needs at once, and as many screwdrivers as a screwed beam has
  joints; a mapping file's ``cell`` replaces any of ``robot``,
  ``pickup_station``, ``tool_types`` and ``tools``.

A mapping file (JSON) may hold ``name``, ``joint_methods`` (compas_timber
joint type → ``clamped`` | ``screwed``), ``gripper_by_length`` (a list of
``[max_length_mm, gripper_type]``, last entry without a limit as ``null``),
``assembly_order`` (a list of beam ids, or ``null`` for free order) and
``cell``. Every problem is an :class:`~robarch.errors.InputError` problem that
names the element by its guid and name.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

from robarch.design.model import ToolType, cross, derive_clamp_type, dot, joint_angle_deg, norm, sub, unit
from robarch.errors import InputError, Problem

MODEL_DTYPE = "compas_timber.model/TimberModel"
BEAM_DTYPE = "compas_timber.elements/Beam"
_JOINT_PREFIX = "compas_timber.connections/"
_ID = re.compile(r"\A[A-Za-z][A-Za-z0-9_]*\Z")
_NAME = re.compile(r"\A[A-Za-z][A-Za-z0-9_-]*\Z")

#: compas_timber joint type -> how the later beam is fixed (the default mapping)
JOINT_METHODS: Mapping[str, str] = {
    "LLapJoint": "clamped",
    "TLapJoint": "clamped",
    "XLapJoint": "clamped",
    "LapJoint": "clamped",
    "LFrenchRidgeLapJoint": "clamped",
    "XNotchJoint": "clamped",
    "TStepJoint": "clamped",
    "TBirdsmouthJoint": "clamped",
    "TDovetailJoint": "clamped",
    "TTenonMortiseJoint": "clamped",
    "LTenonMortiseJoint": "clamped",
    "MortiseTenonJoint": "clamped",
    "TButtJoint": "screwed",
    "LButtJoint": "screwed",
    "YButtJoint": "screwed",
    "ButtJoint": "screwed",
    "LMiterJoint": "screwed",
}
#: joint types whose later beam is pushed in across both axes (assembly direction: the common normal)
_LAP_LIKE = frozenset({"LLapJoint", "TLapJoint", "XLapJoint", "LapJoint", "LFrenchRidgeLapJoint", "XNotchJoint"})
#: joint types with a main beam ending on a continuous cross beam (element_guids: [main, cross])
_T_LIKE = frozenset({"TButtJoint", "TLapJoint", "TStepJoint", "TBirdsmouthJoint", "TDovetailJoint",
                     "TTenonMortiseJoint", "YButtJoint"})
#: (upper length limit in mm or None, gripper type)
GRIPPER_BY_LENGTH: tuple[tuple[float | None, str], ...] = ((1200.0, "PG500"), (3000.0, "PG1000"), (None, "PG1500"))
METHODS = ("clamped", "screwed")

_CLAMP_TYPES = {"CL3": [25, 90], "CL3M": [90, 155]}
_RACK_ROWS = (-1500.0, -2700.0)
_RACK_X0, _RACK_DX, _RACK_PER_ROW = 300.0, 700.0, 9
_DOWN = (0.0, 0.0, -1.0)
_Z_TOL = 1.0  # mm: two beams whose centres differ by less are at the same height


def is_model(data: Any) -> bool:
    """True for a document that says it is a compas_timber ``TimberModel``."""
    return isinstance(data, dict) and data.get("dtype") == MODEL_DTYPE


class _Beam:
    __slots__ = ("guid", "id", "label", "origin", "xaxis", "yaxis", "length", "width", "height", "where")

    def __init__(self, guid, bid, label, origin, xaxis, yaxis, length, width, height, where):
        self.guid, self.id, self.label = guid, bid, label
        self.origin, self.xaxis, self.yaxis = origin, xaxis, yaxis
        self.length, self.width, self.height, self.where = length, width, height, where

    @property
    def axis(self):
        return unit(self.xaxis)

    @property
    def center(self):
        a = self.axis
        return tuple(o + 0.5 * self.length * c for o, c in zip(self.origin, a))


def _finite_vector(v: Any, where: str, problems: list[Problem]) -> tuple[float, float, float] | None:
    ok = (isinstance(v, list) and len(v) == 3
          and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v))
    if ok:
        try:
            vals = tuple(float(x) for x in v)
        except OverflowError:
            vals = (math.inf,)
        if len(vals) == 3 and all(math.isfinite(x) and abs(x) <= 1e9 for x in vals):
            return vals  # type: ignore[return-value]
    problems.append(Problem(where, f"expected 3 finite numbers, found {_show(v)}"))
    return None


def _positive(v: Any, where: str, problems: list[Problem]) -> float | None:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        try:
            x = float(v)
        except OverflowError:
            x = math.inf
        if math.isfinite(x) and 0.0 < x <= 1e9:
            return x
    problems.append(Problem(where, f"expected a positive finite number, found {_show(v)}"))
    return None


def _show(v: Any) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _beams(elements: Any, problems: list[Problem]) -> list[_Beam]:
    if not isinstance(elements, dict):
        problems.append(Problem("data.elements", f"expected an object of elements by guid, found {type(elements).__name__}"))
        return []
    out: list[_Beam] = []
    taken: set[str] = set()
    for k, (guid, el) in enumerate(elements.items()):
        where = f"data.elements.{guid}"
        if not isinstance(el, dict) or not isinstance(el.get("data"), dict):
            problems.append(Problem(where, "expected an element object with 'dtype' and 'data'"))
            continue
        if el.get("dtype") != BEAM_DTYPE:
            problems.append(Problem(f"{where}.dtype", f"expected '{BEAM_DTYPE}' (robarch assembles beams), found {_show(el.get('dtype'))}"))
            continue
        d = el["data"]
        name = next((n for n in (el.get("name"), d.get("name")) if isinstance(n, str) and n), None)
        label = f"beam {guid}" + (f" ({name})" if name else "")
        frame = d.get("frame")
        fdata = frame.get("data") if isinstance(frame, dict) else None
        if not isinstance(fdata, dict):
            problems.append(Problem(f"{where}.data.frame", f"{label}: expected a compas Frame with 'data'"))
            continue
        origin = _finite_vector(fdata.get("point"), f"{where}.data.frame.data.point", problems)
        xaxis = _finite_vector(fdata.get("xaxis"), f"{where}.data.frame.data.xaxis", problems)
        yaxis = _finite_vector(fdata.get("yaxis"), f"{where}.data.frame.data.yaxis", problems)
        length = _positive(d.get("length"), f"{where}.data.length", problems)
        width = _positive(d.get("width"), f"{where}.data.width", problems)
        height = _positive(d.get("height"), f"{where}.data.height", problems)
        if None in (origin, xaxis, yaxis, length, width, height):
            continue
        if norm(xaxis) < 1e-9 or norm(yaxis) < 1e-9 or norm(cross(unit(xaxis), unit(yaxis))) < 1e-6:
            problems.append(Problem(f"{where}.data.frame", f"{label}: expected non-zero, non-parallel frame axes"))
            continue
        bid = name if name and _ID.match(name) and name not in taken else f"b{k}"
        while bid in taken:
            bid = f"{bid}_"
        taken.add(bid)
        out.append(_Beam(guid, bid, label, origin, xaxis, yaxis, length, width, height, where))
    if not out and not problems:
        problems.append(Problem("data.elements", "expected at least one beam, found none"))
    return out


def _joints(joints: Any, by_guid: Mapping[str, _Beam], methods: Mapping[str, str], problems: list[Problem]):
    """(joint type, beam a, beam b) per joint; compas_timber's element order kept."""
    if joints is None:
        return []
    if not isinstance(joints, dict):
        problems.append(Problem("data.joints", f"expected an object of joints by guid, found {type(joints).__name__}"))
        return []
    out = []
    seen: dict[frozenset, str] = {}
    for guid, j in joints.items():
        where = f"data.joints.{guid}"
        if not isinstance(j, dict) or not isinstance(j.get("dtype"), str) or not isinstance(j.get("data"), dict):
            problems.append(Problem(where, "expected a joint object with 'dtype' and 'data'"))
            continue
        dtype = j["dtype"]
        kind = dtype[len(_JOINT_PREFIX):] if dtype.startswith(_JOINT_PREFIX) else dtype
        if kind not in methods:
            problems.append(Problem(f"{where}.dtype", f"expected a supported joint type ({', '.join(sorted(methods))}), "
                                                      f"found {_show(dtype)}; map it in a mapping file's joint_methods"))
            continue
        guids = j["data"].get("element_guids")
        if not (isinstance(guids, list) and len(guids) == 2 and all(isinstance(g, str) for g in guids)):
            problems.append(Problem(f"{where}.data.element_guids", f"{kind}: expected the guids of two beams, found {_show(guids)}"))
            continue
        missing = [g for g in guids if g not in by_guid]
        if missing:
            problems.append(Problem(f"{where}.data.element_guids", f"{kind}: expected beam guids, found {', '.join(missing)}"))
            continue
        if guids[0] == guids[1]:
            problems.append(Problem(f"{where}.data.element_guids", f"{kind}: a joint needs two different beams"))
            continue
        key = frozenset(guids)
        if key in seen:
            problems.append(Problem(where, f"{kind}: second joint between {by_guid[guids[0]].label} and "
                                           f"{by_guid[guids[1]].label} (see data.joints.{seen[key]})"))
            continue
        seen[key] = guid
        out.append((kind, by_guid[guids[0]], by_guid[guids[1]]))
    return out


def _earlier_first(kind: str, a: _Beam, b: _Beam, rank: Mapping[str, int]) -> tuple[_Beam, _Beam]:
    za, zb = a.center[2], b.center[2]
    if abs(za - zb) > _Z_TOL:
        return (a, b) if za < zb else (b, a)
    if kind in _T_LIKE:  # [main, cross]: the continuous cross beam first
        return b, a
    return (a, b) if rank[a.guid] < rank[b.guid] else (b, a)


def _direction(kind: str, earlier: _Beam, later: _Beam):
    """Unit vector the later beam moves along into this joint."""
    to_earlier = sub(earlier.center, later.center)
    if kind in _LAP_LIKE:
        n = cross(earlier.axis, later.axis)
        if norm(n) > 1e-6:
            n = unit(n)
            s = dot(n, to_earlier)
            if abs(s) > _Z_TOL:
                return n if s > 0 else (-n[0], -n[1], -n[2])
            return n if n[2] < 0 else (-n[0], -n[1], -n[2])  # centres level: come down
    # towards the earlier beam's axis, across it
    a = earlier.axis
    off = sub(to_earlier, tuple(dot(to_earlier, a) * c for c in a))
    if norm(off) > _Z_TOL:
        return unit(off)
    return _DOWN


def _gripper(length: float, table) -> str:
    for limit, g in table:
        if limit is None or length < limit:
            return g
    return table[-1][1]


def _mapping(mapping: Mapping[str, Any] | None, problems: list[Problem]):
    m = dict(mapping or {})
    known = {"name", "joint_methods", "gripper_by_length", "assembly_order", "cell"}
    for k in sorted(set(m) - known):
        problems.append(Problem(f"mapping.{k}", f"unknown key; expected one of {', '.join(sorted(known))}"))
    methods = dict(JOINT_METHODS)
    jm = m.get("joint_methods", {})
    if not isinstance(jm, dict):
        problems.append(Problem("mapping.joint_methods", f"expected an object, found {type(jm).__name__}"))
    else:
        for k, v in jm.items():
            if v not in METHODS:
                problems.append(Problem(f"mapping.joint_methods.{k}", f"expected one of {', '.join(METHODS)}, found {_show(v)}"))
            else:
                methods[k] = v
    table = GRIPPER_BY_LENGTH
    if "gripper_by_length" in m:
        g = m["gripper_by_length"]
        ok = isinstance(g, list) and g and all(
            isinstance(r, list) and len(r) == 2 and isinstance(r[1], str)
            and (r[0] is None or (isinstance(r[0], (int, float)) and not isinstance(r[0], bool) and math.isfinite(r[0])))
            for r in g)
        if ok:
            table = tuple((None if r[0] is None else float(r[0]), r[1]) for r in g)
        else:
            problems.append(Problem("mapping.gripper_by_length", "expected a list of [max_length_mm or null, gripper_type]"))
    cell = m.get("cell", {})
    if not isinstance(cell, dict):
        problems.append(Problem("mapping.cell", f"expected an object, found {type(cell).__name__}"))
        cell = {}
    for k in sorted(set(cell) - {"robot", "pickup_station", "tool_types", "tools"}):
        problems.append(Problem(f"mapping.cell.{k}", "unknown key; expected robot, pickup_station, tool_types or tools"))
    return m, methods, table, cell


def _rack(counts: list[tuple[str, int]]) -> list[dict]:
    tools = []
    slot = 0
    prefix = {"gripper": "g", "clamp": "c", "screwdriver": "s"}
    numbers: dict[str, int] = {}
    for (kind, ttype), n in counts:
        for _ in range(n):
            row, col = divmod(slot, _RACK_PER_ROW)
            if row >= len(_RACK_ROWS):
                row, col = len(_RACK_ROWS) - 1, col + _RACK_PER_ROW * (row - len(_RACK_ROWS) + 1)
            slot += 1
            p = prefix[kind]
            numbers[p] = numbers.get(p, 0) + 1
            tools.append({"id": f"{p}{numbers[p]}", "type": ttype,
                          "storage": {"origin": [_RACK_X0 + _RACK_DX * col, _RACK_ROWS[row], 900.0],
                                      "xaxis": [1.0, 0.0, 0.0], "yaxis": [0.0, -1.0, 0.0]}})
    return tools


#: the clamp types of the generated cell (the case study's), as the design declares them
_CLAMPS = tuple(ToolType(id=t, kind="clamp", angle_range_deg=(float(lo), float(hi))) for t, (lo, hi) in _CLAMP_TYPES.items())


def _clamp_type(earlier: _Beam, later: _Beam) -> str | None:
    """The clamp type the design loader will derive for this joint (None: no clamp covers the angle)."""
    return derive_clamp_type(joint_angle_deg(earlier, later), _CLAMPS)  # type: ignore[arg-type]


def to_design(model: Mapping[str, Any], *, source: str = "<model>", mapping: Mapping[str, Any] | None = None,
              name: str | None = None) -> dict:
    """The ``robarch.design/1`` document of a compas_timber model (plain JSON data).

    Raises :class:`InputError` naming each element or joint (guid and name) that
    cannot be converted. The document still goes through the design loader's
    checks (contacts, clamps, reach) when it is built.
    """
    problems: list[Problem] = []
    if not is_model(model):
        raise InputError([Problem("dtype", f"expected '{MODEL_DTYPE}', found {_show(model.get('dtype') if isinstance(model, dict) else model)}")], source)
    data = model.get("data")
    if not isinstance(data, dict):
        raise InputError([Problem("data", "expected the model's data object")], source)
    m, methods, gtable, cell = _mapping(mapping, problems)
    beams = _beams(data.get("elements"), problems)
    by_guid = {b.guid: b for b in beams}
    rank = {b.guid: k for k, b in enumerate(beams)}
    joints = _joints(data.get("joints"), by_guid, methods, problems)
    if problems:
        raise InputError(problems, source)

    into: dict[str, list[tuple[str, _Beam]]] = {b.guid: [] for b in beams}
    pairs = []
    for kind, a, b in joints:
        e, l_ = _earlier_first(kind, a, b, rank)
        pairs.append((kind, e, l_))
        into[l_.guid].append((kind, e))

    method: dict[str, str] = {}
    for b in beams:
        kinds = [methods[k] for k, _ in into[b.guid]]
        if not kinds:
            method[b.guid] = "ground_connection"
        elif all(k == "clamped" for k in kinds) and all(_clamp_type(e, b) for _, e in into[b.guid]):
            method[b.guid] = "clamped"
        else:
            method[b.guid] = "screwed"

    doc_beams = []
    for b in beams:
        dirs = [_direction(k, e, b) for k, e in into[b.guid]]
        if dirs:
            s = tuple(sum(d[i] for d in dirs) for i in range(3))
            direction = unit(s) if norm(s) > 0.5 * len(dirs) else _DOWN
        else:
            direction = _DOWN
        doc_beams.append({
            "id": b.id,
            "frame": {"origin": list(b.origin), "xaxis": list(b.xaxis), "yaxis": list(b.yaxis)},
            "length": b.length,
            "section": [b.width, b.height],
            "method": method[b.guid],
            "gripper_type": _gripper(b.length, gtable),
            "assembly_direction": [round(c, 12) + 0.0 for c in direction],
        })
    doc_joints = [{"earlier": e.id, "later": l_.id} for _, e, l_ in pairs]

    # the cell: tools the design needs at once
    grippers = sorted({d["gripper_type"] for d in doc_beams})
    clamps_at_once: dict[str, int] = {}
    screws = 0
    for b in beams:
        if method[b.guid] == "clamped":
            need: dict[str, int] = {}
            for _, e in into[b.guid]:
                t = _clamp_type(e, b)
                need[t] = need.get(t, 0) + 1
            for t, n in need.items():
                clamps_at_once[t] = max(clamps_at_once.get(t, 0), n)
        elif method[b.guid] == "screwed":
            screws = max(screws, len(into[b.guid]))
    tool_types: dict[str, dict] = {g: {"kind": "gripper"} for g in grippers}
    for t in _CLAMP_TYPES:
        tool_types[t] = {"kind": "clamp", "angle_range_deg": list(_CLAMP_TYPES[t])}
    counts = [(("gripper", g), 1) for g in grippers]
    counts += [(("clamp", t), clamps_at_once[t]) for t in _CLAMP_TYPES if t in clamps_at_once]
    if screws:
        tool_types["SL1"] = {"kind": "screwdriver"}
        counts.append((("screwdriver", "SL1"), screws))
    levels = _levels(beams, into)
    order_src = sorted(beams, key=lambda b: (levels[b.guid], rank[b.guid]))
    design_name = name or m.get("name") or _design_name(source)
    doc: dict[str, Any] = {
        "format": "robarch.design/1",
        "name": design_name,
        "units": "mm",
        "description": f"Converted from the compas_timber model {source} ({len(beams)} beams, {len(pairs)} joints).",
        "robot": {"builtin": "gantry-irb4600"},
        "pickup_station": {"origin": [8500.0, 3000.0, 900.0], "xaxis": [0.0, 1.0, 0.0], "yaxis": [1.0, 0.0, 0.0]},
        "tool_types": tool_types,
        "tools": _rack(counts),
        "beams": doc_beams,
        "joints": doc_joints,
        "assembly_order": [b.id for b in order_src],
    }
    for k, v in cell.items():
        doc[k] = v
    if "assembly_order" in m:
        if m["assembly_order"] is None:
            del doc["assembly_order"]
        else:
            doc["assembly_order"] = m["assembly_order"]
    return doc


def _levels(beams: list[_Beam], into) -> dict[str, int]:
    """Longest chain of earlier beams below each beam (a topological rank of the joint order)."""
    memo: dict[str, int] = {}
    for b in beams:
        stack = [(b.guid, False)]
        while stack:
            g, done = stack.pop()
            if g in memo:
                continue
            preds = [e.guid for _, e in into[g]]
            if done:
                memo[g] = 1 + max((memo[p] for p in preds), default=-1)
                continue
            stack.append((g, True))
            stack.extend((p, False) for p in preds if p not in memo)
    return memo


def build_from_model(model: Mapping[str, Any], *, source: str, mapping: Mapping[str, Any] | None = None):
    """The :class:`~robarch.design.model.Design` of a compas_timber model.

    Problems the design loader finds in the converted document name the beam by
    its guid and name too (``beams[3] (compas_timber beam 3e71…, name)``).
    """
    from robarch.design.load import build_design

    doc = to_design(model, source=source, mapping=mapping)
    labels = {f"beams[{k}]": f"beams[{k}] ({_beam_label(model, b['id'], k)})" for k, b in enumerate(doc["beams"])}
    # every joint converted, in the model's order: joint k is the model's k-th joint
    for k, (guid, j) in enumerate(zip(model["data"].get("joints") or {}, doc["joints"])):
        labels[f"joints[{k}]"] = f"joints[{k}] (compas_timber joint {guid}, {j['earlier']}-{j['later']})"
    try:
        return build_design(doc, source)
    except InputError as exc:
        raise InputError([_relabel(p, labels) for p in exc.problems], source) from None


def _beam_label(model, bid: str, k: int) -> str:
    # every element is a beam once the conversion succeeded, so beam k is element k
    guid = list(model["data"]["elements"])[k]
    return f"compas_timber beam {guid}" + ("" if bid == f"b{k}" else f", {bid}")


def _relabel(p: Problem, labels: Mapping[str, str]) -> Problem:
    head = re.match(r"\A(?:beams|joints)\[\d+\]", p.where)
    if head and head.group(0) in labels:
        return Problem(labels[head.group(0)] + p.where[head.end():], p.message, p.severity)
    return p


def _design_name(source: str) -> str:
    stem = re.sub(r"\.json\Z", "", source.replace("\\", "/").rsplit("/", 1)[-1])
    stem = re.sub(r"[^A-Za-z0-9_-]", "_", stem)
    if not stem or not stem[0].isalpha():
        stem = "model_" + stem
    return stem if _NAME.match(stem) else "model"


def design_document(path, *, mapping: Mapping[str, Any] | None = None) -> dict:
    """The design document robarch reads from ``path``: the file itself, or a model's converted design."""
    from robarch.io import read_json

    data = read_json(path, what="design file", path_prefix="")
    if is_model(data):
        return to_design(data, source=str(path), mapping=mapping)
    return data
