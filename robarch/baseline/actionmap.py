"""Action map: plan action names -> the primitive action kinds that are priced.

robarch's own plans use the paper's Table 2 actions (the primitive kinds). Plans
from other tools may use composite actions (one clamp move storage -> joint is a
pick plus an attach) or other spellings; the map says what each name stands for.
Names match ignoring case and every character that is not a letter or digit, so
``MoveClampFromJointToJoint``, ``move-clamp-from-joint-to-joint`` and
``move_clamp_from_joint_to_joint`` are one name.

An action-map file is JSON, either ``{"format": "robarch.action-map/1",
"actions": {name: [kind, ...]}}`` or the bare ``{name: [kind, ...]}``. Its
entries take precedence over the primitives and the built-in names below.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robarch.errors import InputError, Problem, located
from robarch.plans import ACTION_GROUPS

FORMAT = "robarch.action-map/1"

#: the priced kinds: the paper's Table 2 actions, in its order, with their Table 3 group
#: (the generic ``assemble_beam`` of E01-E04 is priced by the beam's method, see BY_METHOD)
PRIMITIVES: dict[str, str] = {name: group for name, group in ACTION_GROUPS.items() if name != "assemble_beam"}

#: a map target meaning "the assemble action of the beam's method" (first argument names the beam)
BY_METHOD = "assemble_beam"

METHOD_KIND = {
    "ground_connection": "assemble_beam_by_ground_connection",
    "clamped": "assemble_beam_by_clamping_method",
    "screwed": "assemble_beam_by_screwing_method",
}

_PICK_ATTACH = ("pick_clamp_from_storage", "attach_clamp_to_joint")
_DETACH_ATTACH = ("detach_clamp_from_joint", "attach_clamp_to_joint")
_DETACH_PLACE = ("detach_clamp_from_joint", "place_clamp_to_storage")

#: common names used by other tools, built in (see docs/compare.md)
BUILTIN: dict[str, tuple[str, ...]] = {
    # composite clamp moves (Table 3 counts each as two primitive actions)
    "move_clamp_from_storage_to_joint": _PICK_ATTACH,
    "move_clamp_storage_to_joint": _PICK_ATTACH,
    "transfer_clamp_from_storage_to_joint": _PICK_ATTACH,
    "attach_clamp_from_storage": _PICK_ATTACH,
    "move_clamp_from_joint_to_joint": _DETACH_ATTACH,
    "move_clamp_joint_to_joint": _DETACH_ATTACH,
    "transfer_clamp_from_joint_to_joint": _DETACH_ATTACH,
    "transfer_clamp_between_joints": _DETACH_ATTACH,
    "move_clamp_from_joint_to_storage": _DETACH_PLACE,
    "move_clamp_joint_to_storage": _DETACH_PLACE,
    "transfer_clamp_from_joint_to_storage": _DETACH_PLACE,
    "detach_clamp_to_storage": _DETACH_PLACE,
    # a tool change: put the held gripper away, take another
    "change_gripper": ("place_gripper_to_storage", "pick_gripper_from_storage"),
    "switch_gripper": ("place_gripper_to_storage", "pick_gripper_from_storage"),
    # E01-E04 plans: one assemble action, priced by the beam's method in the design
    "assemble_beam": (BY_METHOD,),
    # the robot-action names of the ITJ process (the measured robot actions)
    "PickGripperFromStorageAction": ("pick_gripper_from_storage",),
    "PlaceGripperToStorageAction": ("place_gripper_to_storage",),
    "PickClampFromStorageAction": ("pick_clamp_from_storage",),
    "PlaceClampToStructureAction": ("attach_clamp_to_joint",),
    "PickClampFromStructureAction": ("detach_clamp_from_joint",),
    "PlaceClampToStorageAction": ("place_clamp_to_storage",),
}

_TARGETS = (*PRIMITIVES, BY_METHOD)


def normalise(name: str) -> str:
    """The form names are matched in: lower case, letters and digits only."""
    return re.sub(r"[^a-z0-9]", "", name.lower())


@dataclass(frozen=True, slots=True)
class ActionMap:
    """User entries over the primitives over the built-in names; keys normalised."""

    entries: tuple[tuple[str, tuple[str, ...]], ...] = ()
    source: str | None = field(default=None, compare=False)

    def kinds(self, name: str) -> tuple[str, ...] | None:
        key = normalise(name)
        for k, v in self.entries:
            if k == key:
                return v
        for p in PRIMITIVES:
            if normalise(p) == key:
                return (p,)
        for k2, v in BUILTIN.items():
            if normalise(k2) == key:
                return v
        return None


def parse_action_map(data: Any, source: str = "<action map>") -> ActionMap:
    """Check an action-map document: every target must be a primitive kind (or ``assemble_beam``)."""
    problems: list[Problem] = []
    prefix = ""
    if isinstance(data, dict) and "format" in data:
        if data["format"] != FORMAT:
            problems.append(located("format", f"'{FORMAT}'", json.dumps(data["format"])))
        for k in sorted(set(data) - {"format", "actions", "description"}):
            problems.append(Problem(k, "unknown key (expected format, actions, description)"))
        data = data.get("actions")
        prefix = "actions"
    if not isinstance(data, dict):
        raise InputError([Problem(f"{source}: {prefix or '$'}",
                                  f"expected an object of action name -> list of kinds, found {type(data).__name__}")],
                         source)
    entries: dict[str, tuple[str, ...]] = {}
    seen: set[str] = set()
    for name, kinds in data.items():
        where = f"{prefix}.{name}" if prefix else str(name)
        key = normalise(name)
        if key in seen:
            problems.append(Problem(where, "same name as another entry (names ignore case, '_' and '-')"))
            continue
        seen.add(key)
        if not isinstance(kinds, list) or not all(isinstance(k, str) for k in kinds):
            problems.append(located(where, "a list of action kinds", json.dumps(kinds)))
            continue
        bad = [k for k in kinds if k not in _TARGETS]
        for i, k in enumerate(kinds):
            if k in bad:
                problems.append(located(f"{where}[{i}]", f"one of {', '.join(_TARGETS)}", f"'{k}'"))
        if not bad:
            entries[key] = tuple(kinds)
    if problems:
        raise InputError([Problem(f"{source}: {p.where}", p.message) for p in problems], source)
    return ActionMap(tuple(sorted(entries.items())), source)


def load_action_map(path: str | Path) -> ActionMap:
    """Read and check an action-map file (through :func:`robarch.io.read_json`: a missing, unreadable,
    oversized or too deeply nested file is an input error naming it)."""
    from robarch.io import read_json

    return parse_action_map(read_json(path, what="JSON action-map file"), str(Path(path)))
