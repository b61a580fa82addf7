"""Designed contacts and the safety clearance (geometry/contacts.py): a pair closer than the clearance is
rejected, a designed contact is held to the contact tolerance instead, and a plan at ``--clearance 10``
keeps every certified non-allowed distance at 10 mm or more, as its certificate says (per task pair and
per process motion: asked for and achieved)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from robarch.geometry import CollisionChecker, Scene, SceneObject, builtin_robot
from robarch.geometry.collision import Attached
from robarch.geometry.contacts import achieved_clearance, certify_motion, robot_self_contacts
from robarch.geometry.sweep import SweepBound
from robarch.geometry.tools import Box
from tests.geometry.conftest import gantry_q




def _beside(m, q, gap: float, *, attached=(), part="link_1", oid="wall"):
    """A 100 mm cube ``gap`` mm beside ``part``'s (first) box at ``q``, along that box's x axis (negative: inside)."""
    W = CollisionChecker(m, Scene(()), attached=attached).robot_world_boxes(q)
    _, _, ext, T = next(x for x in W if x[0] == part)
    P = T.copy()
    P[:3, 3] = T[:3, 3] + T[:3, 0] * (ext[0] / 2 + gap + 50.0)
    return SceneObject(oid, "beam", "assembled", P, (Box("box", np.full(3, 100.0), np.eye(4)),))


def _path(m):
    """A short joint-space motion (the wrist turns; link_1 and what hangs at the flange barely move)."""
    return np.stack([gantry_q(m, joint_1=0.3, joint_6=0.0), gantry_q(m, joint_1=0.3, joint_6=0.02)])


@pytest.mark.parametrize("gap", [4.0, 7.0])
def test_a_pair_closer_than_the_clearance_is_rejected_naming_it(gap):
    m = builtin_robot()
    Q = _path(m)
    checker = CollisionChecker(m, Scene((_beside(m, Q[0], gap),)))
    r = certify_motion(checker, SweepBound(m), Q, clearance=5.0)
    if gap < 5.0:
        assert not r.ok and r.hit is not None and r.hit.obstacle == "wall"
        assert r.distance == pytest.approx(gap, abs=0.5)
    else:
        assert r.ok and r.clearance == 5.0
        assert achieved_clearance(checker, Q, 5.0) == pytest.approx(gap, abs=0.5)


def test_a_designed_contact_is_held_to_the_contact_tolerance_not_the_clearance():
    """A carried clamp 2 mm from its joint's beam: fine as a designed contact at 10 mm, rejected as any other pair;
    a designed contact that penetrates more than the tolerance is rejected all the same."""
    m = builtin_robot()
    at = np.eye(4)
    at[2, 3] = 400.0  # 400 mm into the tool, clear of the tool changer
    clamp = Attached("c1", (Box("guide0", np.array([60.0, 60.0, 60.0]), at),), "tool")
    Q = _path(m)
    sweep = SweepBound(m, (clamp,))
    near = _beside(m, Q[0], 2.0, attached=(clamp,), part="c1", oid="b1")
    checker = CollisionChecker(m, Scene((near,)), attached=(clamp,))
    assert not certify_motion(checker, sweep, Q, clearance=10.0).ok
    r = certify_motion(checker, sweep, Q, clearance=10.0, contacts=[("c1", "b1")])
    assert r.ok and r.clearance == 10.0
    deep = _beside(m, Q[0], -3.0, attached=(clamp,), part="c1", oid="b1")
    r = certify_motion(CollisionChecker(m, Scene((deep,)), attached=(clamp,)), sweep, Q, clearance=10.0,
                       contacts=[("c1", "b1")])
    assert not r.ok and r.hit is not None and r.hit.obstacle == "b1" and r.distance < -1.0
    # every other robot part still keeps the clearance from that beam: link_1 2 mm from b1 is rejected
    other = _beside(m, Q[0], 2.0, attached=(clamp,), part="link_1", oid="b1")
    r = certify_motion(CollisionChecker(m, Scene((other,)), attached=(clamp,)), sweep, Q, clearance=10.0,
                       contacts=[("c1", "b1")])
    assert not r.ok and r.hit is not None and r.hit.robot == "link_1"


def test_the_robot_s_own_links_are_designed_contacts():
    m = builtin_robot()
    pairs = robot_self_contacts(m)
    assert pairs and all(a in {s.link for s in m.shapes} and b in {s.link for s in m.shapes} for a, b in pairs)


def test_a_plan_at_clearance_10_keeps_every_certified_distance(tmp_path):
    """The export tests' Mini cell (two sills, a clamped cross beam) planned at --clearance 10: every non-allowed,
    non-designed task pair and every process motion's achieved clearance is >= 10 mm in the certificate."""
    from robarch_cli.main import main
    from tests.export.conftest import mini_doc

    design = tmp_path / "mini.json"
    design.write_text(json.dumps(mini_doc()))
    out = tmp_path / "mini.plan.json"
    r = CliRunner().invoke(main, ["plan", str(design), "-e", "E06", "--clearance", "10", "--timeout", "120",
                                  "--out", str(out)], catch_exceptions=False)
    assert r.exit_code == 0, r.output
    cert = json.loads(out.read_text())["certificate"]
    assert cert["guarantee"]["clearance_mm"] == 10.0
    pairs = cert["pairs"]
    checked = [p for p in pairs if not p["contact_allowed"] and not p.get("designed_contact")]
    assert checked and min(p["clearance_mm"] for p in checked) >= 10.0
    designed = [p for p in pairs if p.get("designed_contact")]
    assert designed and min(p["clearance_mm"] for p in designed) < 10.0  # the clamps' guides, by design
    proc = cert["process"]
    assert proc["clearance_mm"] == 10.0 and proc["achieved_min_mm"] >= 10.0
    per = proc["per_motion"]
    assert len(per) == proc["motions"]
    assert {m["kind"] for m in per} >= {"free", "pickup", "storage", "retract"}
    assert all(m["clearance_mm"] == 10.0 and m["achieved_mm"] >= 10.0 for m in per)


def test_designed_contacts_with_the_platform_only_where_the_beam_rests_on_it():
    from robarch.design import load_design
    from robarch.geometry.contacts import clamp_contacts, gripper_contacts, rests_on_platform
    from tests.fuzz.harness import ROOT

    left = load_design(ROOT / "fixtures" / "designs" / "CantiBoxLeft.json")
    on = [b.id for b in left.beams if rests_on_platform(left, b.id)]
    off = [b.id for b in left.beams if not rests_on_platform(left, b.id)]
    assert on and off
    j = next(j for j in left.clamped_joints() if j.earlier in on or j.later in on)
    assert ("c1", "platform") in clamp_contacts("c1", j.key, left)
    assert clamp_contacts("c1", j.key) == (("c1", j.earlier), ("c1", j.later))  # without the design: the beams only
    assert gripper_contacts("g3", on[0], left) == (("g3", "platform"),)
    assert gripper_contacts("g3", off[0], left) == ()
    assert gripper_contacts("g3", off[0], left, at_pickup=True) == (("g3", "pickup_table"),)
