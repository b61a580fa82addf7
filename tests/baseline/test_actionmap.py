import json

import pytest

from robarch.baseline import BUILTIN, PRIMITIVES, ActionMap, load_action_map, parse_action_map
from robarch.baseline.actionmap import BY_METHOD, normalise
from robarch.errors import InputError


def test_primitives_map_to_themselves_in_any_spelling():
    m = ActionMap()
    assert m.kinds("attach_clamp_to_joint") == ("attach_clamp_to_joint",)
    assert m.kinds("AttachClampToJoint") == ("attach_clamp_to_joint",)
    assert m.kinds("ATTACH-CLAMP-TO-JOINT") == ("attach_clamp_to_joint",)
    assert m.kinds("fly_to_the_moon") is None


@pytest.mark.parametrize("name, kinds", [
    ("move_clamp_from_storage_to_joint", ("pick_clamp_from_storage", "attach_clamp_to_joint")),
    ("MoveClampJointToJoint", ("detach_clamp_from_joint", "attach_clamp_to_joint")),
    ("move-clamp-from-joint-to-storage", ("detach_clamp_from_joint", "place_clamp_to_storage")),
    ("PickClampFromStructureAction", ("detach_clamp_from_joint",)),
    ("assemble_beam", (BY_METHOD,)),
])
def test_builtin_composites(name, kinds):
    assert ActionMap().kinds(name) == kinds


def test_every_builtin_target_is_priced():
    for kinds in BUILTIN.values():
        assert kinds and all(k in PRIMITIVES or k == BY_METHOD for k in kinds)
    assert len({normalise(k) for k in BUILTIN}) == len(BUILTIN)


def test_user_entries_override_builtins_and_accept_both_forms():
    bare = parse_action_map({"MoveClampJointToJoint": ["detach_clamp_from_joint"], "Fly": []})
    assert bare.kinds("move_clamp_joint_to_joint") == ("detach_clamp_from_joint",)
    assert bare.kinds("fly") == ()
    wrapped = parse_action_map({"format": "robarch.action-map/1", "actions": {"hop": ["pick_gripper_from_storage"]}})
    assert wrapped.kinds("HOP") == ("pick_gripper_from_storage",)


def test_bad_map_every_problem_located(tmp_path):
    path = tmp_path / "m.json"
    path.write_text(json.dumps({"format": "robarch.action-map/1",
                                "actions": {"a": ["pick_clamp", "attach_clamp_to_joint"], "b": "detach", "A": []}}))
    with pytest.raises(InputError) as exc:
        load_action_map(path)
    got = [str(p) for p in exc.value.problems]
    assert got[0].startswith(f"{path}: actions.a[0]: expected one of assemble_beam_by_clamping_method")
    assert got[0].endswith("found 'pick_clamp'")
    assert got[1] == f"{path}: actions.b: expected a list of action kinds, found \"detach\""
    assert got[2] == f"{path}: actions.A: same name as another entry (names ignore case, '_' and '-')"
