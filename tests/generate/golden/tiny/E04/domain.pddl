; robarch 0.1.0: E04 assembly stream, domain
; design Tiny: 5 beams, 5 joints
(define (domain robarch_e04_assembly_stream)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :universal-preconditions :existential-preconditions)
  (:types element gripper gripper_type trajectory)
  (:predicates
    (beam_at_storage ?b - element)
    (beam_assembled ?b - element)
    (joint ?b1 ?b2 - element)
    (beam_needs_gripper ?b - element ?gt - gripper_type)
    (gripper_of_type ?g - gripper ?gt - gripper_type)
    (gripper_at_storage ?g - gripper)
    (gripper_at_robot ?g - gripper)
    (robot_empty)
    (beam ?b - element)
    (traj ?t - trajectory)
    (assembly_traj ?b - element ?gt - gripper_type ?t - trajectory)
    (traj_collides_beam ?t - trajectory ?o - element)
  )
  ; the beam is held with a gripper of its type
  (:action assemble_beam
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type ?traj - trajectory)
    :precondition (and
      (beam_at_storage ?beam)
      (gripper_at_robot ?gripper)
      (gripper_of_type ?gripper ?grippertype)
      (beam_needs_gripper ?beam ?grippertype)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
      (assembly_traj ?beam ?grippertype ?traj)
      (not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))
    )
    :effect (and
      (not (beam_at_storage ?beam))
      (beam_assembled ?beam)
    )
  )
  ; the robot holds at most one tool
  (:action pick_gripper_from_storage
    :parameters (?gripper - gripper)
    :precondition (and
      (gripper_at_storage ?gripper)
      (robot_empty)
    )
    :effect (and
      (not (gripper_at_storage ?gripper))
      (gripper_at_robot ?gripper)
      (not (robot_empty))
    )
  )
  (:action place_gripper_to_storage
    :parameters (?gripper - gripper)
    :precondition (and
      (gripper_at_robot ?gripper)
    )
    :effect (and
      (not (gripper_at_robot ?gripper))
      (gripper_at_storage ?gripper)
      (robot_empty)
    )
  )
)
