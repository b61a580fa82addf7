; robarch 0.1.0: E03 gripper switch, domain
; design Tiny: 5 beams, 5 joints
(define (domain robarch_e03_gripper_switch)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :universal-preconditions)
  (:types element gripper gripper_type)
  (:predicates
    (beam_at_storage ?b - element)
    (beam_assembled ?b - element)
    (joint ?b1 ?b2 - element)
    (beam_needs_gripper ?b - element ?gt - gripper_type)
    (gripper_of_type ?g - gripper ?gt - gripper_type)
    (gripper_at_storage ?g - gripper)
    (gripper_at_robot ?g - gripper)
    (robot_empty)
  )
  ; the beam is held with a gripper of its type
  (:action assemble_beam
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type)
    :precondition (and
      (beam_at_storage ?beam)
      (gripper_at_robot ?gripper)
      (gripper_of_type ?gripper ?grippertype)
      (beam_needs_gripper ?beam ?grippertype)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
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
