"""Designed contacts: the pairs a motion touches by design, and certification that treats them apart.

A safety clearance (``--clearance MM``) asks every pair of bodies to stay at least that far apart.
Some pairs touch by design, and no clearance can hold for them: the clamp's guides slide about 2 mm
from the two beams of the joint it is put on (its jaws close on them), a gripper closes on the beam it
holds, a placed beam sits on the beams it is joined to. robarch names them in two classes:

* **allowed** pairs (``CollisionChecker(allowed=...)``) are not checked at all: the held beam with the
  beams it joins and with the clamps on its joints (it ends pressed against them), the held beam with
  the platform (a beam that rests on it) and with the pickup table, the tool that just let go of an
  object with that object (the open gripper slides off the beam, the tool changer off the clamp it
  unlocked). These are the contacts of the motions' own definition; the collision checker has always
  ignored them.
* **designed contacts** (this module) are checked, but at the box models' contact tolerance instead of
  the clearance: touching is fine, penetrating more than :data:`~robarch.geometry.sweep.CONTACT_TOLERANCE`
  (1 mm) is not, anywhere along the motion. They are

  - the clamp a clamp motion carries with the two beams of its joint (:func:`clamp_contacts`): its guides
    slide about 2 mm from them by the clamp model's design; and with the platform where one of those beams
    rests on it (the clamp closes around a beam lying on the platform);
  - the gripper holding a beam (placing it, the retract after letting go) with the platform where that beam
    rests on it, and with the pickup table at the pick-up (:func:`gripper_contacts`): its fingers hold the beam
    down to near the face it rests on;
  - the robot's own links with each other (the self-collision pairs of the robot model, not the carried
    tool or beam): the arm's design keeps them apart, and their boxes, which enclose the real links, come
    within a few mm of each other at the wrist (``link_4`` and ``link_6`` 4.6 mm apart on CantiBoxMid's
    pick-ups) without the links touching (:func:`robot_self_contacts`).

Every other pair is certified at the clearance: robot links, the tool and the held beam against every
beam, clamp, stored tool and the static cell, and the carried tool and beam against the robot's links.
:func:`certify_motion` does it in passes of :func:`~robarch.geometry.sweep.certify_path`: the whole scene
at the clearance with the designed contacts left out, then the objects named in designed contacts, and
the robot's self pairs, at the contact tolerance (a pair in both, e.g. a robot link with a joint beam, is
held to the stricter clearance by the first). At clearance 0 (the default) both classes of checked pair
ask the same and one pass is run, exactly as before designed contacts existed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from robarch.geometry.collision import CollisionChecker
from robarch.geometry.scene import Scene, beam_pose
from robarch.geometry.sweep import CONTACT_TOLERANCE, PathCheck, SweepBound, certify_path, effective_clearance

#: the cap (mm) of the achieved clearance: a motion farther than this from everything reports this value
ACHIEVED_CAP = 200.0


#: a beam whose lowest corner is at most this high (mm) rests on the platform (z = 0)
ON_PLATFORM_MM = 10.0


def rests_on_platform(design, beam_id: str, *, tolerance: float = ON_PLATFORM_MM) -> bool:
    """Whether ``beam_id``'s final box reaches down to within ``tolerance`` of the platform top (z = 0)."""
    b = design.beam(beam_id)
    T = beam_pose(b)
    lowest = T[2, 3] - float(np.abs(T[2, :3]) @ (np.asarray(b.extents, float) / 2))
    return lowest <= tolerance


def clamp_contacts(clamp_id: str, joint: Sequence[str], design=None) -> tuple[tuple[str, str], ...]:
    """The designed contacts of a clamp motion: the carried clamp with each beam of its joint, and with the
    platform where one of them rests on it (the clamp closes around a beam lying on the platform; ``design``
    given)."""
    out = tuple((clamp_id, b) for b in joint)
    if design is not None and any(rests_on_platform(design, b) for b in joint):
        out += ((clamp_id, "platform"),)
    return out


def gripper_contacts(gripper_id: str, beam_id: str, design, *, at_pickup: bool = False) -> tuple[tuple[str, str], ...]:
    """The designed contacts of a gripper holding ``beam_id`` (placing it, or the retract after): the gripper with
    the platform where the beam rests on it; at the pickup station (``at_pickup``) with the pickup table. Its
    fingers hold the beam down to near the face the beam rests on."""
    if at_pickup:
        return ((gripper_id, "pickup_table"),)
    return ((gripper_id, "platform"),) if rests_on_platform(design, beam_id) else ()


def robot_self_contacts(model) -> tuple[tuple[str, str], ...]:
    """The robot model's own self-collision pairs (link names), designed contacts at every clearance."""
    names = [s.link for s in model.shapes]
    return tuple(dict.fromkeys((names[i], names[j]) for i, j in np.asarray(model.self_pairs, dtype=int).reshape(-1, 2)))


def clearance_checker(checker: CollisionChecker, contacts: Iterable[tuple[str, str]] = ()) -> CollisionChecker:
    """``checker`` less the designed contacts (``contacts`` and the robot's self pairs): the pairs a clearance applies to."""
    allowed = [tuple(p) for p in checker._allowed] + [tuple(p) for p in contacts] + list(robot_self_contacts(checker.model))
    return CollisionChecker(checker.model, checker.scene, attached=checker.attached, allowed=allowed,
                            self_collision=checker.self_collision, tolerance=checker.tolerance)


def achieved_clearance(checker: CollisionChecker, Q: np.ndarray, clearance: float, *, contacts: Iterable[tuple[str, str]] = (),
                       cap: float = ACHIEVED_CAP) -> float:
    """The smallest distance (mm) between a pair certified at the clearance (``checker``'s pairs less the designed
    contacts, :func:`clearance_checker`; all of them at clearance 0), over the waypoints ``Q``: the separating-axis
    lower bound, and FCL's exact distance where that bound is below the clearance (or is the smallest). A carried
    object and a robot link count ``(gap + c) / 2`` (each moving body's share, as certification measures them;
    ``>= c`` iff the gap is). Capped at ``cap``. The value is at the waypoints; certification guarantees ``>= c``
    between them."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    c = effective_clearance(clearance)
    if c > -CONTACT_TOLERANCE:
        checker = clearance_checker(checker, contacts)
    e = checker.slack(Q, clearance=c, cap=cap)
    look = set(np.flatnonzero(e < 0).tolist()) | {int(np.argmin(e))}
    for i in sorted(look):
        e[i] = max(e[i], checker.exact_slack(Q[i], clearance=c, cap=cap)[0])
    return float(c + e.min())


def certify_motion(checker: CollisionChecker, sweep: SweepBound, Q: np.ndarray, *, clearance: float,
                   contacts: Iterable[tuple[str, str]] = ()) -> PathCheck:
    """:func:`certify_path` of the joint-space path ``Q`` at the requested ``clearance`` (mm; 0: the contact
    tolerance) for every pair ``checker`` checks except the designed ``contacts``, which are held to the contact
    tolerance only (see the module text)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    contacts = tuple(tuple(p) for p in contacts)
    c = effective_clearance(clearance)
    if c <= -CONTACT_TOLERANCE:
        return certify_path(checker, sweep, Q, clearance=c)
    pc = certify_path(clearance_checker(checker, contacts), sweep, Q, clearance=c)
    if not pc.ok:
        return pc
    allowed = [tuple(p) for p in checker._allowed]
    named = {x for p in contacts for x in p}
    near = Scene(tuple(o for o in checker.scene.objects if o.id in named))
    passes = []
    if near.objects:  # the designed contacts' objects (every robot part and carried object) at the contact tolerance
        passes.append((CollisionChecker(checker.model, near, attached=checker.attached, allowed=allowed, self_collision=False,
                                        tolerance=checker.tolerance), sweep))
    if checker.self_collision and len(robot_self_contacts(checker.model)):  # the robot's own links at the contact tolerance
        passes.append((CollisionChecker(checker.model, Scene(()), allowed=allowed, tolerance=checker.tolerance),
                       SweepBound(checker.model)))
    for ch, sw in passes:
        pt = certify_path(ch, sw, Q, clearance=-CONTACT_TOLERANCE)
        if not pt.ok:
            return pt
        pc = PathCheck(True, c, max(pc.bound, pt.bound), pc.waypoints + pt.waypoints)
    return pc


__all__ = ["ACHIEVED_CAP", "ON_PLATFORM_MM", "achieved_clearance", "certify_motion", "clamp_contacts", "clearance_checker",
           "gripper_contacts", "rests_on_platform", "robot_self_contacts"]
