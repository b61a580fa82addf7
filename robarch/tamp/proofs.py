"""Proofs that no plan exists — the only way the TAMP loop says "unsolvable".

A sampler that finds nothing has not proven anything: more gantry positions,
grasps or IK branches may still find a motion. What is proven here holds for
every sample any sampler could draw:

* **no clamp placement** (:func:`clamp_placement_proofs`): the clamp a joint
  needs, sitting on the joint in either of its two placements, already
  overlaps the static cell (the platform, a rack post, the pickup table) —
  the pose is fixed by the joint, so no robot configuration changes that;
* **out of reach** (:func:`reach_proofs`): a pose the robot's flange must
  take (a beam's final pose in every grasp robarch models; a clamp's pose on
  its joint) has its wrist centre farther from every shoulder position the
  gantry travel allows than the arm can stretch — a bound from the
  kinematic parameters, no sampling;
* **no symbolic plan** (checked by the loop): the task has no plan even with
  every motion assumed collision-free (one motion per sampler instance, no
  collision facts), so no amount of sampling can help.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robarch.deadline import NO_DEADLINE, Deadline
from robarch.geometry import Workcell
from robarch.geometry.collision import obb_penetration
from robarch.geometry.motions import flange_for_interface
from robarch.geometry.transforms import inverse

#: overlaps smaller than this (mm) are contact, not penetration
PENETRATION_MM = 1.0
#: reach proofs leave this margin (mm) to the arm's stretch
REACH_MARGIN_MM = 1.0


@dataclass(frozen=True, slots=True)
class Proof:
    """Why no plan exists: ``kind`` (no clamp placement | out of reach | no symbolic plan), the element and why."""

    kind: str
    element: str
    message: str
    #: the motion that cannot exist ("assemble b3", "clamp b0-b1"), if one
    motion: str = ""

    def to_dict(self) -> dict:
        return {"kind": self.kind, "element": self.element, "motion": self.motion, "message": self.message}


def _overlap(a, b) -> float:
    """Largest penetration (mm) between the boxes of scene objects ``a`` and ``b`` (negative: apart)."""
    _, ca, Ra, ha = a.world_arrays()
    _, cb, Rb, hb = b.world_arrays()
    if not len(ca) or not len(cb):
        return -np.inf
    i, j = np.meshgrid(np.arange(len(ca)), np.arange(len(cb)), indexing="ij")
    i, j = i.ravel(), j.ravel()
    return float(obb_penetration(ca[i], Ra[i], ha[i], cb[j], Rb[j], hb[j]).max())


def clamp_placement_proofs(cell: Workcell, joints=None, *, deadline: Deadline = NO_DEADLINE) -> list[Proof]:
    """Clamped joints whose clamp overlaps the static cell in every placement (or whose clamp type has no tool).
    Raises :class:`~robarch.deadline.TimeLimitReached` once ``deadline`` passes (looked at per joint)."""
    from robarch.geometry.scene import SceneObject

    design = cell.design
    env = cell.environment()
    out = []
    for j in (joints if joints is not None else design.clamped_joints()):
        deadline.check("proving clamp placements")
        cids = cell.tools_of_type(j.clamp_type)
        name = f"{j.earlier}-{j.later}"
        if not cids:
            out.append(Proof("no clamp placement", name, f"joint {name} needs a {j.clamp_type} clamp and the design has no tool of that type",
                             f"clamp {name}"))
            continue
        tm = cell.tool_model(cids[0])
        worst = []
        for pl in cell.clamp_placements(j):
            obj = SceneObject("clamp", "tool", "at_joint", pl.jaw @ tm.attach_in_jaw, tm.boxes, j.clamp_type, j.key)
            depth, what = max(((_overlap(obj, e), e.id) for e in env), default=(-np.inf, ""))
            if depth <= PENETRATION_MM:
                break
            worst.append(f"side {pl.side:+d}: {depth:.0f} mm into the {what}")
        else:
            out.append(Proof("no clamp placement", name, f"the {j.clamp_type} clamp on joint {name} overlaps the static cell "
                             f"in both placements ({'; '.join(worst)})", f"clamp {name}"))
    return out


def _shoulder_region(kin):
    """(origin, axes (3, G), lower, upper, stretch): the J1-frame origins the gantry reaches are
    ``origin + axes @ g`` for ``lower <= g <= upper``; the wrist centre is at most ``stretch`` from one."""
    o_j1 = kin.base_rotation @ kin.T_base_j1[:3, 3]
    origin = kin.base_offset + o_j1
    a1, d1 = kin.shoulder
    stretch = float(np.hypot(a1, d1)) + kin.reach
    if not kin.gantry_joints:
        return origin, np.zeros((3, 0)), np.zeros(0), np.zeros(0), stretch
    g = list(kin.gantry_joints)
    return origin, kin.base_jacobian, kin.model.lower[g], kin.model.upper[g], stretch


def _distance_to_region(p: np.ndarray, region) -> float | None:
    """Distance from ``p`` to the gantry's set of J1 origins; None when the gantry's axes are not
    orthogonal (no exact projection here: then no proof)."""
    origin, J, lo, hi, _ = region
    if J.shape[1] == 0:
        return float(np.linalg.norm(p - origin))
    G = J.T @ J
    if not np.allclose(G, np.diag(np.diag(G)), atol=1e-9) or np.any(np.diag(G) < 1e-12):
        return None
    g = np.clip((J.T @ (p - origin)) / np.diag(G), lo, hi)
    return float(np.linalg.norm(origin + J @ g - p))


def reach_proofs(cell: Workcell, *, grasp_offsets=(0.0, 250.0, -250.0, 500.0, -500.0), clamps: bool = True,
                 deadline: Deadline = NO_DEADLINE) -> list[Proof]:
    """Beams none of whose grasps puts the wrist centre within the arm's stretch of any gantry position,
    and clamped joints whose clamp pose is out of reach in both placements. Raises
    :class:`~robarch.deadline.TimeLimitReached` once ``deadline`` passes (looked at per beam and joint)."""
    kin = cell.kin
    region = _shoulder_region(kin)
    stretch = region[4]
    design = cell.design
    out = []

    def far(target) -> float | None:
        d = _distance_to_region(kin.wrist_centre(target), region)
        return None if d is None else d - stretch

    for b in design.beams:
        deadline.check("proving reach")
        try:
            grasps = cell.grasps(b.id, b.gripper_type, offsets=grasp_offsets)
        except (KeyError, ValueError):
            continue
        if not grasps:
            continue
        TB = cell.beam_pose(b.id)
        gaps = [far(flange_for_interface(kin, TB @ inverse(g.beam_in_tool))) for g in grasps]
        if all(x is not None and x > REACH_MARGIN_MM for x in gaps):
            out.append(Proof("out of reach", b.id, f"beam {b.id} in its final pose is out of reach in all {len(grasps)} grasps: "
                             f"the wrist centre stays {min(gaps):.0f} mm beyond the arm's stretch ({stretch:.0f} mm) "
                             f"from every gantry position", f"assemble {b.id}"))
    if clamps:
        for j in design.clamped_joints():
            deadline.check("proving reach")
            cids = cell.tools_of_type(j.clamp_type)
            if not cids:
                continue
            tm = cell.tool_model(cids[0])
            gaps = [far(flange_for_interface(kin, pl.jaw @ tm.attach_in_jaw)) for pl in cell.clamp_placements(j)]
            if gaps and all(x is not None and x > REACH_MARGIN_MM for x in gaps):
                out.append(Proof("out of reach", f"{j.earlier}-{j.later}", f"the clamp on joint {j.earlier}-{j.later} is out "
                                 f"of reach in both placements (wrist centre {min(gaps):.0f} mm beyond the arm's stretch)",
                                 f"clamp {j.earlier}-{j.later}"))
    return out + station_proofs(cell, grasp_offsets=grasp_offsets, clamps=clamps, deadline=deadline)


def station_proofs(cell: Workcell, *, grasp_offsets=(0.0, 250.0, -250.0, 500.0, -500.0), clamps: bool = True,
                   deadline: Deadline = NO_DEADLINE) -> list[Proof]:
    """(B, geometry-cert) Beams that cannot be picked up at the pickup station in any grasp, and tool types a
    plan needs (a beam's gripper type, a clamped joint's clamp type) none of whose tools' storage is within
    reach (:func:`robarch.geometry.reach.station_proofs`)."""
    from robarch.geometry.reach import station_proofs as unreachable

    design = cell.design
    found = unreachable(cell, grasp_offsets=grasp_offsets, deadline=deadline)
    beams = {b.id for b in design.beams}
    out = [Proof("out of reach", e, m, f"pick up {e}") for e, m in found if e in beams]
    far = {e: m for e, m in found if e not in beams}
    needed = {b.gripper_type for b in design.beams}
    if clamps:
        needed |= {j.clamp_type for j in design.clamped_joints()}
    for ttype in sorted(needed):
        tids = cell.tools_of_type(ttype)
        if tids and all(t in far for t in tids):
            out.append(Proof("out of reach", tids[0], "; ".join(far[t] for t in tids) + f" (every {ttype} a plan could use)",
                             f"storage of {tids[0]}"))
    return out


__all__ = ["PENETRATION_MM", "Proof", "REACH_MARGIN_MM", "clamp_placement_proofs", "reach_proofs", "station_proofs"]
