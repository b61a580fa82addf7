"""The PDDL domains of the six experiments, built incrementally as in the paper.

Each experiment adds predicates and conditions to the previous one:

E01 assemble only · E02 + joint partial order · E03 + grippers ·
E04 = E03 + assembly motion/collision streams · E05 + assembly methods and
clamps · E06 = E05 + fixed order + streams on assembly, clamp attach, detach.

Action names are the paper's Table 2 names in snake case, so counts by name
read like its Table 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field

EXPERIMENTS = ("E01", "E02", "E03", "E04", "E05", "E06")
STREAM_EXPERIMENTS = ("E04", "E06")

TITLES = {
    "E01": "beam assembly",
    "E02": "joint partial order",
    "E03": "gripper switch",
    "E04": "assembly stream",
    "E05": "clamp transfer",
    "E06": "clamp stream",
}


@dataclass
class ActionSpec:
    name: str
    parameters: list[tuple[str, str]]  # (variable without '?', type)
    pre: list[str] = field(default_factory=list)
    eff: list[str] = field(default_factory=list)
    comment: str = ""

    def render(self) -> str:
        params = " ".join(f"?{v} - {t}" for v, t in self.parameters)
        lines = []
        if self.comment:
            lines.append(f"  ; {self.comment}")
        lines.append(f"  (:action {self.name}")
        lines.append(f"    :parameters ({params})")
        lines.append("    :precondition (and")
        lines.extend(f"      {c}" for c in self.pre)
        lines.append("    )")
        lines.append("    :effect (and")
        lines.extend(f"      {e}" for e in self.eff)
        lines.append("    )")
        lines.append("  )")
        return "\n".join(lines)


# -- building blocks -------------------------------------------------------

EARLIER_ASSEMBLED = "(forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))"
ASSEMBLE_EFFECT = ["(not (beam_at_storage ?beam))", "(beam_assembled ?beam)"]
HOLDS_GRIPPER = [
    "(gripper_at_robot ?gripper)",
    "(gripper_of_type ?gripper ?grippertype)",
    "(beam_needs_gripper ?beam ?grippertype)",
]
GRIPPER_PARAMS = [("beam", "element"), ("gripper", "gripper"), ("grippertype", "gripper_type")]


def _free_of_beams(traj: str) -> str:
    return f"(not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam {traj} ?o))))"


def _free_of_clamps(traj: str) -> str:
    return (
        f"(not (exists (?j1 ?j2 - element) (and (joint_clamped ?j1 ?j2) (traj_collides_clamp {traj} ?j1 ?j2))))"
    )


def _gripper_actions() -> list[ActionSpec]:
    return [
        ActionSpec(
            "pick_gripper_from_storage",
            [("gripper", "gripper")],
            ["(gripper_at_storage ?gripper)", "(robot_empty)"],
            ["(not (gripper_at_storage ?gripper))", "(gripper_at_robot ?gripper)", "(not (robot_empty))"],
            "the robot holds at most one tool",
        ),
        ActionSpec(
            "place_gripper_to_storage",
            [("gripper", "gripper")],
            ["(gripper_at_robot ?gripper)"],
            ["(not (gripper_at_robot ?gripper))", "(gripper_at_storage ?gripper)", "(robot_empty)"],
        ),
    ]


def _clamp_actions(streams: bool) -> list[ActionSpec]:
    attach = ActionSpec(
        "attach_clamp_to_joint",
        [("clamp", "clamp"), ("beam1", "element"), ("beam2", "element"), ("clamptype", "clamp_type")],
        [
            "(clamp_at_robot ?clamp)",
            "(clamp_of_type ?clamp ?clamptype)",
            "(joint_needs_clamp ?beam1 ?beam2 ?clamptype)",
            "(beam_assembled ?beam1)",
            "(beam_at_storage ?beam2)",
            "(not (joint_clamped ?beam1 ?beam2))",
        ],
        [
            "(not (clamp_at_robot ?clamp))",
            "(clamp_at_joint ?clamp ?beam1 ?beam2)",
            "(joint_clamped ?beam1 ?beam2)",
            "(robot_empty)",
        ],
        "a clamp goes on a joint whose earlier beam is built and later beam is not",
    )
    detach = ActionSpec(
        "detach_clamp_from_joint",
        [("beam1", "element"), ("beam2", "element"), ("clamp", "clamp")],
        [
            "(clamp_at_joint ?clamp ?beam1 ?beam2)",
            "(beam_assembled ?beam2)",
            "(robot_empty)",
        ],
        [
            "(not (clamp_at_joint ?clamp ?beam1 ?beam2))",
            "(not (joint_clamped ?beam1 ?beam2))",
            "(clamp_at_robot ?clamp)",
            "(not (robot_empty))",
        ],
        "a clamp comes off once both beams of its joint are built",
    )
    if streams:
        attach.parameters.append(("traj", "trajectory"))
        attach.pre += [
            "(attach_traj ?clamptype ?beam1 ?beam2 ?traj)",
            _free_of_beams("?traj"),
            _free_of_clamps("?traj"),
        ]
        detach.parameters += [("clamptype", "clamp_type"), ("traj", "trajectory")]
        detach.pre += [
            "(clamp_of_type ?clamp ?clamptype)",
            "(detach_traj ?clamptype ?beam1 ?beam2 ?traj)",
            _free_of_beams("?traj"),
            _free_of_clamps("?traj"),
        ]
    return [
        ActionSpec(
            "pick_clamp_from_storage",
            [("clamp", "clamp")],
            ["(clamp_at_storage ?clamp)", "(robot_empty)"],
            ["(not (clamp_at_storage ?clamp))", "(clamp_at_robot ?clamp)", "(not (robot_empty))"],
            "clamps move only while the robot holds no gripper",
        ),
        ActionSpec(
            "place_clamp_to_storage",
            [("clamp", "clamp")],
            ["(clamp_at_robot ?clamp)"],
            ["(not (clamp_at_robot ?clamp))", "(clamp_at_storage ?clamp)", "(robot_empty)"],
        ),
        attach,
        detach,
    ]


def _method_actions(streams: bool, fixed_order: bool) -> list[ActionSpec]:
    out = []
    for name, method, comment in (
        ("assemble_beam_by_clamping_method", "method_clamped",
         "every joint to an earlier beam that needs a clamp holds one"),
        ("assemble_beam_by_screwing_method", "method_screwed", "screwdrivers are attached by the operator"),
        ("assemble_beam_by_ground_connection", "method_ground", "fixed to the platform by the operator"),
    ):
        a = ActionSpec(name, list(GRIPPER_PARAMS), ["(beam_at_storage ?beam)", f"({method} ?beam)", *HOLDS_GRIPPER,
                                                     EARLIER_ASSEMBLED], list(ASSEMBLE_EFFECT), comment)
        if method == "method_clamped":
            a.pre.append("(forall (?e - element) (imply (clamped_joint ?e ?beam) (joint_clamped ?e ?beam)))")
        if fixed_order:
            a.pre.append("(forall (?p - element) (imply (sequence ?p ?beam) (beam_assembled ?p)))")
        if streams:
            a.parameters.append(("traj", "trajectory"))
            a.pre += ["(assembly_traj ?beam ?grippertype ?traj)", _free_of_beams("?traj"), _free_of_clamps("?traj")]
        out.append(a)
    return out


# -- the six domains ---------------------------------------------------------


@dataclass(frozen=True)
class DomainSpec:
    experiment: str
    requirements: tuple[str, ...]
    types: tuple[str, ...]
    predicates: tuple[str, ...]
    actions: tuple[ActionSpec, ...]


BASE_PRED = ("(beam_at_storage ?b - element)", "(beam_assembled ?b - element)")
JOINT_PRED = ("(joint ?b1 ?b2 - element)",)
GRIPPER_PRED = (
    "(beam_needs_gripper ?b - element ?gt - gripper_type)",
    "(gripper_of_type ?g - gripper ?gt - gripper_type)",
    "(gripper_at_storage ?g - gripper)",
    "(gripper_at_robot ?g - gripper)",
    "(robot_empty)",
)
CLAMP_PRED = (
    "(method_clamped ?b - element)",
    "(method_screwed ?b - element)",
    "(method_ground ?b - element)",
    "(clamped_joint ?b1 ?b2 - element)",
    "(joint_needs_clamp ?b1 ?b2 - element ?ct - clamp_type)",
    "(clamp_of_type ?c - clamp ?ct - clamp_type)",
    "(clamp_at_storage ?c - clamp)",
    "(clamp_at_robot ?c - clamp)",
    "(clamp_at_joint ?c - clamp ?b1 ?b2 - element)",
    "(joint_clamped ?b1 ?b2 - element)",
)
STREAM_PRED_E04 = (
    "(beam ?b - element)",
    "(traj ?t - trajectory)",
    "(assembly_traj ?b - element ?gt - gripper_type ?t - trajectory)",
    "(traj_collides_beam ?t - trajectory ?o - element)",
)
STREAM_PRED_E06 = STREAM_PRED_E04 + (
    "(attach_traj ?ct - clamp_type ?b1 ?b2 - element ?t - trajectory)",
    "(detach_traj ?ct - clamp_type ?b1 ?b2 - element ?t - trajectory)",
    "(traj_collides_clamp ?t - trajectory ?j1 ?j2 - element)",
)

ADL = (":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions", ":universal-preconditions")


def domain_spec(experiment: str) -> DomainSpec:
    if experiment == "E01":
        act = ActionSpec("assemble_beam", [("beam", "element")], ["(beam_at_storage ?beam)"], list(ASSEMBLE_EFFECT))
        return DomainSpec("E01", (":strips", ":typing"), ("element",), BASE_PRED, (act,))
    if experiment == "E02":
        act = ActionSpec("assemble_beam", [("beam", "element")], ["(beam_at_storage ?beam)", EARLIER_ASSEMBLED],
                         list(ASSEMBLE_EFFECT), "a joint's earlier beam is assembled first")
        return DomainSpec("E02", ADL, ("element",), BASE_PRED + JOINT_PRED, (act,))
    if experiment in ("E03", "E04"):
        streams = experiment == "E04"
        act = ActionSpec("assemble_beam", list(GRIPPER_PARAMS),
                         ["(beam_at_storage ?beam)", *HOLDS_GRIPPER, EARLIER_ASSEMBLED], list(ASSEMBLE_EFFECT),
                         "the beam is held with a gripper of its type")
        preds = BASE_PRED + JOINT_PRED + GRIPPER_PRED
        types = ("element", "gripper", "gripper_type")
        reqs = ADL
        if streams:
            act.parameters.append(("traj", "trajectory"))
            act.pre += ["(assembly_traj ?beam ?grippertype ?traj)", _free_of_beams("?traj")]
            preds += STREAM_PRED_E04
            types += ("trajectory",)
            reqs = ADL + (":existential-preconditions",)
        return DomainSpec(experiment, reqs, types, preds, (act, *_gripper_actions()))
    if experiment in ("E05", "E06"):
        streams = experiment == "E06"
        preds = BASE_PRED + JOINT_PRED + GRIPPER_PRED + CLAMP_PRED
        types = ("element", "gripper", "gripper_type", "clamp", "clamp_type")
        reqs = ADL
        if streams:
            preds += ("(sequence ?p ?b - element)",) + STREAM_PRED_E06
            types += ("trajectory",)
            reqs = ADL + (":existential-preconditions",)
        actions = (*_method_actions(streams, fixed_order=streams), *_gripper_actions(), *_clamp_actions(streams))
        return DomainSpec(experiment, reqs, types, preds, actions)
    raise ValueError(f"unknown experiment {experiment!r}")


def render_domain(spec: DomainSpec, header: str) -> str:
    lines = [header, f"(define (domain {domain_name(spec.experiment)})", f"  (:requirements {' '.join(spec.requirements)})",
             f"  (:types {' '.join(spec.types)})", "  (:predicates"]
    lines.extend(f"    {p}" for p in spec.predicates)
    lines.append("  )")
    for a in spec.actions:
        lines.append(a.render())
    lines.append(")")
    return "\n".join(lines) + "\n"


def domain_name(experiment: str) -> str:
    return f"robarch_{experiment.lower()}_{TITLES[experiment].replace(' ', '_')}"
