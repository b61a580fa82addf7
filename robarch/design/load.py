"""Read a design file: JSON syntax (file:line:col), schema (JSON paths), then
semantics — every problem collected before anything is raised."""

from __future__ import annotations

import dataclasses
import json
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.design.model import (
    Beam,
    Design,
    Frame,
    Joint,
    Robot,
    Tool,
    ToolType,
    derive_clamp_type,
    joint_angle_deg,
    norm,
    unit,
)
from robarch.errors import InputError, Problem
from robarch.io import DEFAULT_JSON_LIMITS, json_path, nonfinite_problems, read_json
from robarch.io import parse_json as _parse_json

#: the built-in cell's pickup station (the case study's: x along +Y, z down), reachable by the built-in gantry; the
#: world frame (the old default) is not, so a design without a station could plan but never export
DEFAULT_PICKUP = Frame((8500.0, 3000.0, 900.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0))


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """The design JSON Schema shipped with the package."""
    return json.loads(resources.files("robarch.design").joinpath("schema.json").read_text())


def parse_json(text: str, source: str) -> Any:
    """JSON through robarch's safe reader (robarch.io.parse_json); value problems by bare JSON path."""
    return _parse_json(text, source, path_prefix="")


#: the largest absolute coordinate, length or section size of a design (mm): 1 km, well beyond any cell
#: and far inside what float64 geometry (FCL, numpy) computes with sub-micrometre precision
COORD_LIMIT = 1e6


def _number_problems(data: Any) -> list[Problem]:
    """Non-finite numbers and too deep nesting by JSON path (a document built in code may hold
    them; jsonschema lets NaN through every bound and recurses once per level)."""
    return nonfinite_problems(data, max_depth=DEFAULT_JSON_LIMITS.max_depth)


def _strict_pattern(validator, pattern, instance, schema):
    """JSON Schema's ``pattern`` with ECMA-262 semantics for ``$``: the end of the string. Python's
    ``$`` also matches before a final newline, which let ids like ``"b1\\n"`` through."""
    import re

    from jsonschema.exceptions import ValidationError

    if not isinstance(instance, str):
        return
    rx = pattern[:-1] + r"\Z" if pattern.endswith("$") and not pattern.endswith("\\$") else pattern
    if not re.search(rx, instance):
        yield ValidationError(f"expected a name matching {pattern}, found {instance!r}")


def _range_message(err) -> str:
    v = err.instance
    shown = f"{v:g}" if isinstance(v, float) else (str(v) if len(str(v)) <= 24 else f"an integer of {len(str(v))} digits")
    lo = err.schema.get("minimum", err.schema.get("exclusiveMinimum"))
    hi = err.schema.get("maximum")
    if lo is not None and hi is not None:
        return f"expected a number within [{lo:g}, {hi:g}], found {shown}"
    if hi is not None:
        return f"expected a number <= {hi:g}, found {shown}"
    op = ">" if "exclusiveMinimum" in err.schema else ">="
    return f"expected a number {op} {lo:g}, found {shown}"


@lru_cache(maxsize=1)
def _validator_class():
    import jsonschema

    return jsonschema.validators.extend(jsonschema.Draft202012Validator, {"pattern": _strict_pattern})


#: top-level arrays validated item by item, so the deadline is checked while a large design is validated
_ARRAYS = ("beams", "tools", "joints", "assembly_order")


def _schema_errors(data: Any, deadline: Deadline):
    """(absolute path, error) of every schema violation."""
    cls = _validator_class()
    root = schema()
    if not isinstance(data, dict):
        yield from ((list(e.absolute_path), e) for e in cls(root).iter_errors(data))
        return
    arrays = {k: data[k] for k in _ARRAYS if isinstance(data.get(k), list) and len(data[k]) > 1}
    skeleton = {**data, **{k: v[:1] for k, v in arrays.items()}}  # array-level rules still see >= 1 item
    yield from ((list(e.absolute_path), e) for e in cls(root).iter_errors(skeleton))
    for key, items in arrays.items():
        item = cls({**root["properties"][key]["items"], "$defs": root["$defs"]})
        for i in range(1, len(items)):
            if i % 128 == 0:
                deadline.check("validating the design (schema)")
            yield from (([key, i, *e.absolute_path], e) for e in item.iter_errors(items[i]))


def _schema_problems(data: Any, deadline: Deadline = NO_DEADLINE) -> list[Problem]:
    errors = sorted(_schema_errors(data, deadline), key=lambda pe: (list(map(str, pe[0])), pe[1].message))
    renamed = _renamed_keys(errors)
    problems = []
    for path, err in errors:
        where = json_path(path)
        if err.validator == "required" and (tuple(path), _missing_key(err)) in renamed:
            continue  # said once, at the misspelt key
        if err.validator == "oneOf" and where.startswith("beams"):
            msg = "expected either 'start' and 'end' (optional 'up') or 'frame' and 'length'"
        elif err.validator in ("minimum", "maximum", "exclusiveMinimum"):
            msg = _range_message(err)
        elif err.validator == "additionalProperties":
            extras = _extra_keys(err)
            guesses = {k: _close_key(k, err) for k in extras}
            for k in (k for k in extras if guesses[k]):
                problems.append(Problem(json_path([*path, k]), f"unknown key; did you mean {guesses[k]}?"))
            rest = [k for k in extras if not guesses[k]]
            if not rest:
                continue
            msg = err.message.replace("Additional properties are not allowed", "unknown key")
            if len(rest) != len(extras):
                msg = f"unknown key ({', '.join(repr(k) for k in rest)} {'was' if len(rest) == 1 else 'were'} unexpected)"
        else:
            msg = err.message
        problems.append(Problem(where, msg))
    return problems


def _extra_keys(err) -> list[str]:
    allowed = set(err.schema.get("properties", {}))
    return [k for k in err.instance if k not in allowed] if isinstance(err.instance, dict) else []


def _close_key(key: str, err) -> str | None:
    """The schema key an unknown ``key`` is most likely a misspelling of, if any."""
    import difflib

    known = [k for k in err.schema.get("properties", {}) if k not in err.instance]
    hit = difflib.get_close_matches(key, known, n=1, cutoff=0.75)
    return hit[0] if hit else None


def _missing_key(err) -> str | None:
    import re

    m = re.match(r"'(.*)' is a required property", err.message)
    return m.group(1) if m else None


def _renamed_keys(errors) -> set[tuple[tuple, str]]:
    """(path, required key) pairs whose 'required' error a did-you-mean at the same path replaces."""
    out = set()
    for path, err in errors:
        if err.validator == "additionalProperties":
            for k in _extra_keys(err):
                guess = _close_key(k, err)
                if guess and guess in err.schema.get("required", ()):
                    out.add((tuple(path), guess))
    return out


def _vec(v: list[float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _frame(d: dict[str, Any], where: str, problems: list[Problem]) -> Frame:
    x, y = _vec(d["xaxis"]), _vec(d["yaxis"])
    if norm(x) < 1e-9 or norm(y) < 1e-9:
        problems.append(Problem(where, "expected non-zero xaxis and yaxis"))
        return DEFAULT_PICKUP
    xu, yu = unit(x), unit(y)
    if abs(sum(a * b for a, b in zip(xu, yu))) > 0.999:
        problems.append(Problem(where, "expected xaxis and yaxis not parallel"))
        return DEFAULT_PICKUP
    return Frame.from_axes(_vec(d["origin"]), x, y)


def _beam(d: dict[str, Any], where: str, problems: list[Problem]) -> Beam | None:
    if "start" in d:
        start, end = _vec(d["start"]), _vec(d["end"])
        axis = (end[0] - start[0], end[1] - start[1], end[2] - start[2])
        length = norm(axis)
        if length < 1e-6:
            problems.append(Problem(f"{where}.end", "expected an end point different from start"))
            return None
        up = _vec(d.get("up", (0.0, 0.0, 1.0)))
        xu = unit(axis)
        if norm(up) < 1e-9 or abs(sum(a * b for a, b in zip(xu, unit(up)))) > 0.999:
            up = (0.0, 1.0, 0.0) if abs(xu[2]) > 0.9 else (0.0, 0.0, 1.0)
            if "up" in d:
                problems.append(Problem(f"{where}.up", "expected a vector not parallel to the centerline"))
        # section height along 'up': the frame's y (width) is up × x
        z = up
        y = (z[1] * xu[2] - z[2] * xu[1], z[2] * xu[0] - z[0] * xu[2], z[0] * xu[1] - z[1] * xu[0])
        frame = Frame.from_axes(start, xu, y)
    else:
        frame = _frame(d["frame"], f"{where}.frame", problems)
        length = float(d["length"])
    direction = None
    if "assembly_direction" in d:
        v = _vec(d["assembly_direction"])
        if norm(v) < 1e-9:
            problems.append(Problem(f"{where}.assembly_direction", "expected a non-zero vector"))
        else:
            direction = unit(v)
    return Beam(
        id=d["id"],
        frame=frame,
        length=float(length),
        section=(float(d["section"][0]), float(d["section"][1])),
        method=d["method"],
        gripper_type=d["gripper_type"],
        assembly_direction=direction,
    )


def build_design(data: dict[str, Any], source: str | None = None, *, deadline: Deadline = NO_DEADLINE) -> Design:
    """Validate a parsed design document and build the :class:`Design`.

    Raises :class:`InputError` listing every error; warnings are kept on
    ``Design.warnings``. :class:`~robarch.deadline.TimeLimitReached` once ``deadline`` passes.
    """
    from robarch.design.validate import check_design

    deadline.check("validating the design")
    problems = _number_problems(data) or _schema_problems(data, deadline)
    if problems:
        raise InputError(problems, source)

    tool_types = tuple(
        ToolType(
            id=k,
            kind=v["kind"],
            angle_range_deg=tuple(float(a) for a in v["angle_range_deg"]) if "angle_range_deg" in v else None,
        )
        for k, v in data["tool_types"].items()
    )
    tools = tuple(
        Tool(t["id"], t["type"], _frame(t["storage"], f"tools[{i}].storage", problems))
        for i, t in enumerate(data["tools"])
    )
    beams = tuple(
        b for b in (_beam(d, f"beams[{i}]", problems) for i, d in enumerate(data["beams"])) if b is not None
    )
    by_id = {b.id: b for b in beams}
    joints = []
    for j in data["joints"]:
        a, b = by_id.get(j["earlier"]), by_id.get(j["later"])
        angle = joint_angle_deg(a, b) if a is not None and b is not None else 0.0
        if "clamp_type" in j:
            ct, derived = j["clamp_type"], False
        elif b is not None and b.method == "clamped":
            ct, derived = derive_clamp_type(angle, tool_types), True
        else:
            ct, derived = None, False
        joints.append(Joint(j["earlier"], j["later"], ct, derived, round(angle, 6)))
    robot_d = data.get("robot", {"builtin": "gantry-irb4600"})
    robot = Robot(builtin=robot_d.get("builtin"), urdf=robot_d.get("urdf"), mount=robot_d.get("mount"),
                  arm=robot_d.get("arm"), flange=robot_d.get("flange"))
    if robot.urdf:
        urdf = Path(robot.urdf)
        if not urdf.is_absolute() and source:
            urdf = Path(source).parent / urdf
        robot = dataclasses.replace(robot, builtin=None, urdf=str(urdf.resolve()))
        if not urdf.is_file():
            problems.append(Problem("robot.urdf", f"expected a URDF file, found no file at {urdf}"))
    pickup = _frame(data["pickup_station"], "pickup_station", problems) if "pickup_station" in data else DEFAULT_PICKUP
    design = Design(
        name=data["name"],
        beams=beams,
        joints=tuple(joints),
        tool_types=tool_types,
        tools=tools,
        robot=robot,
        pickup_station=pickup,
        assembly_order=tuple(data["assembly_order"]) if "assembly_order" in data else None,
        units=data.get("units", "mm"),
        source=source,
    )
    problems.extend(check_design(design, data, deadline=deadline))
    errors = [p for p in problems if p.severity == "error"]
    if errors:
        raise InputError(problems, source)
    return _with_warnings(design, tuple(problems))


def _with_warnings(design: Design, warnings: tuple[Problem, ...]) -> Design:
    return dataclasses.replace(design, warnings=warnings)


def load_design(path: str | Path, *, mapping: dict[str, Any] | None = None, deadline: Deadline = NO_DEADLINE) -> Design:
    """Read, validate and build a design from a JSON file.

    A compas_timber ``TimberModel`` file (told by its ``dtype``) is converted
    first (:mod:`robarch.design.compas`; ``mapping`` overrides its defaults).
    """
    path = Path(path)
    data = read_json(path, what="design file", path_prefix="")
    deadline.check("reading the design")
    if not isinstance(data, dict):
        raise InputError([Problem("$", f"expected a JSON object, found {type(data).__name__}")], str(path))
    from robarch.design import compas

    if compas.is_model(data):
        return compas.build_from_model(data, source=str(path), mapping=mapping)
    return build_design(data, str(path), deadline=deadline)
