"""Diagnosis when the loop finds no plan: which element has no motion and why,
and which motions were blocked by what.

The paragraph names, for every beam or clamped joint whose sampler produced
no motion at all, the most informative failure the geometry reported (out
of reach, IK branch limits, collision of which robot link with which
object); then the collisions found between sampled motions and objects,
i.e. the orders the planner tried and had to give up.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from robarch.tamp.streams import Failure, GeometryStreams

_RANK = {"invalid request": 0, "unreachable": 1, "IK branch limits": 2, "collision": 3, "no path": 3}


@dataclass(frozen=True, slots=True)
class MissingMotion:
    """A stream instance that never produced a motion."""

    element: str  # a beam id, or "earlier-later" for a joint
    motion: str  # e.g. "assemble b5", "attach clamp b2-b3"
    reason: str  # unreachable | IK branch limits | collision | invalid request
    message: str
    robot_part: str | None
    obstacle: str | None
    attempts: int

    def to_dict(self) -> dict:
        return {"element": self.element, "motion": self.motion, "reason": self.reason, "message": self.message,
                "robot_part": self.robot_part, "obstacle": self.obstacle, "attempts": self.attempts}


@dataclass(frozen=True, slots=True)
class Blocked:
    """A sampled motion that collides with a movable object."""

    trajectory: str
    motion: str
    obstacle: str
    robot_part: str | None

    def to_dict(self) -> dict:
        return {"trajectory": self.trajectory, "motion": self.motion, "obstacle": self.obstacle, "robot_part": self.robot_part}


@dataclass(frozen=True, slots=True)
class Diagnosis:
    status: str
    missing: tuple[MissingMotion, ...]
    blocked: tuple[Blocked, ...]
    level: int
    searches: int
    text: str
    #: why no plan exists, when that is proven (:class:`robarch.tamp.proofs.Proof`)
    proofs: tuple = ()

    def to_dict(self) -> dict:
        return {"status": self.status, "text": self.text, "level": self.level, "searches": self.searches,
                "missing_motions": [m.to_dict() for m in self.missing], "blocked": [b.to_dict() for b in self.blocked],
                "proofs": [p.to_dict() for p in self.proofs]}

    @property
    def elements(self) -> tuple[str, ...]:
        return tuple(m.element for m in self.missing)


def _element(geo: GeometryStreams, stream: str, inputs: tuple[str, ...]) -> str:
    if stream == "sample_assembly_motion":
        return geo.did(inputs[0])
    return f"{geo.did(inputs[1])}-{geo.did(inputs[2])}"


def _best(fails: Sequence[Failure]) -> Failure:
    return max(fails, key=lambda f: _RANK.get(f.reason, 0))


#: proof kind -> the reason a missing motion gets
_PROOF_REASON = {"out of reach": "unreachable", "no clamp placement": "no clamp placement"}


def diagnose(geo: GeometryStreams, insts: Sequence[tuple[str, tuple[str, ...], int, bool]], blocked, status: str,
             *, level: int, searches: int, proofs: Sequence = ()) -> Diagnosis:
    """Explain why no plan was found from the proofs (first), the samplers' failures and the collisions found."""
    if proofs:
        missing = []
        for p in proofs:
            if p.kind in _PROOF_REASON:
                missing.append(MissingMotion(p.element, p.motion, _PROOF_REASON[p.kind], p.message, None, None, 0))
        text = f"No plan ({status}). " + " ".join(f"{p.message[0].upper()}{p.message[1:]}." for p in proofs)
        return Diagnosis(status, tuple(missing), (), level, searches, text, tuple(proofs))
    by_inst: dict[tuple[str, tuple[str, ...]], list[Failure]] = {}
    for f in geo.failures:
        by_inst.setdefault((f.stream, f.inputs), []).append(f)
    missing = []
    for stream, inputs, n_out, _exhausted in insts:
        if n_out:
            continue
        fails = by_inst.get((stream, inputs), [])
        el = _element(geo, stream, inputs)
        if fails:
            f = _best(fails)
            missing.append(MissingMotion(el, f.label, f.reason, f.message, f.robot_part, f.obstacle, len(fails)))

    blk = []
    for traj, key, part in blocked:
        m = geo.motions.get(traj)
        obstacle = key[0] if len(key) == 1 else f"the clamp on joint {key[0]}-{key[1]}"
        blk.append(Blocked(traj, m.label if m else traj, obstacle, part))
    parts = []
    if missing:
        # one sentence per element; several streams of one joint are listed together
        for m in missing:
            what = f"{m.motion} has no motion: {m.reason}"
            if m.reason == "collision" and m.robot_part:
                what += f" of {m.robot_part} with {m.obstacle}"
            parts.append(f"{what} ({m.message}; {m.attempts} tries).")
    if blk:
        c = Counter((b.motion, b.obstacle) for b in blk)
        items = [f"{motion} blocked by {obs}" + (f" ({n} motions)" if n > 1 else "") for (motion, obs), n in sorted(c.items())]
        parts.append(f"{searches} searches tried other orders; collisions found: " + "; ".join(items) + ".")
    if not parts:
        done = sum(1 for _, _, n_out, _ in insts if n_out)
        if done < len(insts) or searches == 0:
            # nothing failed: the run stopped (time limit, interrupt) before sampling or searching was through
            parts.append(f"stopped after {searches} searches with {done} of {len(insts)} samplers' motions found "
                         f"(level {level}); nothing failed yet — a longer --timeout may plan.")
        else:
            parts.append(f"every element has motions and no collision was found, but no plan exists with the motions "
                         f"sampled up to level {level}.")
    text = f"No plan ({status}, level {level}, {searches} searches). " + " ".join(parts)
    return Diagnosis(status, tuple(missing), tuple(blk), level, searches, text)
