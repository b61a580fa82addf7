; A representative clamp-transfer domain (in the style of experiment E05),
; written by hand for the reader and grounder tests.
(define (domain clamp_transfer)
  (:requirements :strips :typing :negative-preconditions
                 :universal-preconditions :disjunctive-preconditions :equality)
  (:types element gripper clamp gripper_type clamp_type)
  (:predicates
    (beam_at_storage ?b - element) (beam_assembled ?b - element)
    (joint ?b1 ?b2 - element) (clamped_joint ?b1 ?b2 - element)
    (joint_needs_clamp ?b1 ?b2 - element ?ct - clamp_type)
    (beam_needs_gripper ?b - element ?gt - gripper_type)
    (gripper_of_type ?g - gripper ?gt - gripper_type)
    (clamp_of_type ?c - clamp ?ct - clamp_type)
    (gripper_at_storage ?g - gripper) (gripper_at_robot ?g - gripper)
    (clamp_at_storage ?c - clamp) (clamp_at_robot ?c - clamp)
    (clamp_at_joint ?c - clamp ?b1 ?b2 - element)
    (joint_clamped ?b1 ?b2 - element)
    (robot_empty)
    (method_clamped ?b - element) (method_screwed ?b - element) (method_ground ?b - element))

  (:action assemble_beam_by_clamping_method
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type)
    :precondition (and (beam_at_storage ?beam) (method_clamped ?beam)
      (beam_needs_gripper ?beam ?grippertype) (gripper_of_type ?gripper ?grippertype)
      (gripper_at_robot ?gripper)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
      (forall (?e - element) (imply (clamped_joint ?e ?beam) (joint_clamped ?e ?beam))))
    :effect (and (not (beam_at_storage ?beam)) (beam_assembled ?beam)))

  (:action assemble_beam_by_screwing_method
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type)
    :precondition (and (beam_at_storage ?beam) (method_screwed ?beam)
      (beam_needs_gripper ?beam ?grippertype) (gripper_of_type ?gripper ?grippertype)
      (gripper_at_robot ?gripper)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e))))
    :effect (and (not (beam_at_storage ?beam)) (beam_assembled ?beam)))

  (:action assemble_beam_by_ground_connection
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type)
    :precondition (and (beam_at_storage ?beam) (method_ground ?beam)
      (beam_needs_gripper ?beam ?grippertype) (gripper_of_type ?gripper ?grippertype)
      (gripper_at_robot ?gripper)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e))))
    :effect (and (not (beam_at_storage ?beam)) (beam_assembled ?beam)))

  (:action pick_gripper_from_storage
    :parameters (?gripper - gripper)
    :precondition (and (gripper_at_storage ?gripper) (robot_empty))
    :effect (and (not (gripper_at_storage ?gripper)) (gripper_at_robot ?gripper) (not (robot_empty))))

  (:action place_gripper_to_storage
    :parameters (?gripper - gripper)
    :precondition (gripper_at_robot ?gripper)
    :effect (and (gripper_at_storage ?gripper) (not (gripper_at_robot ?gripper)) (robot_empty)))

  (:action pick_clamp_from_storage
    :parameters (?clamp - clamp)
    :precondition (and (clamp_at_storage ?clamp) (robot_empty))
    :effect (and (not (clamp_at_storage ?clamp)) (clamp_at_robot ?clamp) (not (robot_empty))))

  (:action place_clamp_to_storage
    :parameters (?clamp - clamp)
    :precondition (clamp_at_robot ?clamp)
    :effect (and (clamp_at_storage ?clamp) (not (clamp_at_robot ?clamp)) (robot_empty)))

  (:action attach_clamp_to_joint
    :parameters (?clamp - clamp ?beam1 ?beam2 - element ?clamptype - clamp_type)
    :precondition (and (clamp_at_robot ?clamp) (clamp_of_type ?clamp ?clamptype)
      (joint_needs_clamp ?beam1 ?beam2 ?clamptype) (beam_assembled ?beam1)
      (beam_at_storage ?beam2) (not (joint_clamped ?beam1 ?beam2)))
    :effect (and (clamp_at_joint ?clamp ?beam1 ?beam2) (joint_clamped ?beam1 ?beam2)
      (not (clamp_at_robot ?clamp)) (robot_empty)))

  (:action detach_clamp_from_joint
    :parameters (?beam1 ?beam2 - element ?clamp - clamp)
    :precondition (and (clamp_at_joint ?clamp ?beam1 ?beam2) (beam_assembled ?beam2) (robot_empty))
    :effect (and (not (clamp_at_joint ?clamp ?beam1 ?beam2)) (not (joint_clamped ?beam1 ?beam2))
      (clamp_at_robot ?clamp) (not (robot_empty))))
)
