; robarch 0.1.0: E06 clamp stream, domain
; design Tiny: 5 beams, 5 joints
(define (domain robarch_e06_clamp_stream)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :universal-preconditions :existential-preconditions)
  (:types element gripper gripper_type clamp clamp_type trajectory)
  (:predicates
    (beam_at_storage ?b - element)
    (beam_assembled ?b - element)
    (joint ?b1 ?b2 - element)
    (beam_needs_gripper ?b - element ?gt - gripper_type)
    (gripper_of_type ?g - gripper ?gt - gripper_type)
    (gripper_at_storage ?g - gripper)
    (gripper_at_robot ?g - gripper)
    (robot_empty)
    (method_clamped ?b - element)
    (method_screwed ?b - element)
    (method_ground ?b - element)
    (clamped_joint ?b1 ?b2 - element)
    (joint_needs_clamp ?b1 ?b2 - element ?ct - clamp_type)
    (clamp_of_type ?c - clamp ?ct - clamp_type)
    (clamp_at_storage ?c - clamp)
    (clamp_at_robot ?c - clamp)
    (clamp_at_joint ?c - clamp ?b1 ?b2 - element)
    (joint_clamped ?b1 ?b2 - element)
    (sequence ?p ?b - element)
    (beam ?b - element)
    (traj ?t - trajectory)
    (assembly_traj ?b - element ?gt - gripper_type ?t - trajectory)
    (traj_collides_beam ?t - trajectory ?o - element)
    (attach_traj ?ct - clamp_type ?b1 ?b2 - element ?t - trajectory)
    (detach_traj ?ct - clamp_type ?b1 ?b2 - element ?t - trajectory)
    (traj_collides_clamp ?t - trajectory ?j1 ?j2 - element)
  )
  ; every joint to an earlier beam that needs a clamp holds one
  (:action assemble_beam_by_clamping_method
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type ?traj - trajectory)
    :precondition (and
      (beam_at_storage ?beam)
      (method_clamped ?beam)
      (gripper_at_robot ?gripper)
      (gripper_of_type ?gripper ?grippertype)
      (beam_needs_gripper ?beam ?grippertype)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
      (forall (?e - element) (imply (clamped_joint ?e ?beam) (joint_clamped ?e ?beam)))
      (forall (?p - element) (imply (sequence ?p ?beam) (beam_assembled ?p)))
      (assembly_traj ?beam ?grippertype ?traj)
      (not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))
      (not (exists (?j1 ?j2 - element) (and (joint_clamped ?j1 ?j2) (traj_collides_clamp ?traj ?j1 ?j2))))
    )
    :effect (and
      (not (beam_at_storage ?beam))
      (beam_assembled ?beam)
    )
  )
  ; screwdrivers are attached by the operator
  (:action assemble_beam_by_screwing_method
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type ?traj - trajectory)
    :precondition (and
      (beam_at_storage ?beam)
      (method_screwed ?beam)
      (gripper_at_robot ?gripper)
      (gripper_of_type ?gripper ?grippertype)
      (beam_needs_gripper ?beam ?grippertype)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
      (forall (?p - element) (imply (sequence ?p ?beam) (beam_assembled ?p)))
      (assembly_traj ?beam ?grippertype ?traj)
      (not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))
      (not (exists (?j1 ?j2 - element) (and (joint_clamped ?j1 ?j2) (traj_collides_clamp ?traj ?j1 ?j2))))
    )
    :effect (and
      (not (beam_at_storage ?beam))
      (beam_assembled ?beam)
    )
  )
  ; fixed to the platform by the operator
  (:action assemble_beam_by_ground_connection
    :parameters (?beam - element ?gripper - gripper ?grippertype - gripper_type ?traj - trajectory)
    :precondition (and
      (beam_at_storage ?beam)
      (method_ground ?beam)
      (gripper_at_robot ?gripper)
      (gripper_of_type ?gripper ?grippertype)
      (beam_needs_gripper ?beam ?grippertype)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
      (forall (?p - element) (imply (sequence ?p ?beam) (beam_assembled ?p)))
      (assembly_traj ?beam ?grippertype ?traj)
      (not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))
      (not (exists (?j1 ?j2 - element) (and (joint_clamped ?j1 ?j2) (traj_collides_clamp ?traj ?j1 ?j2))))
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
  ; clamps move only while the robot holds no gripper
  (:action pick_clamp_from_storage
    :parameters (?clamp - clamp)
    :precondition (and
      (clamp_at_storage ?clamp)
      (robot_empty)
    )
    :effect (and
      (not (clamp_at_storage ?clamp))
      (clamp_at_robot ?clamp)
      (not (robot_empty))
    )
  )
  (:action place_clamp_to_storage
    :parameters (?clamp - clamp)
    :precondition (and
      (clamp_at_robot ?clamp)
    )
    :effect (and
      (not (clamp_at_robot ?clamp))
      (clamp_at_storage ?clamp)
      (robot_empty)
    )
  )
  ; a clamp goes on a joint whose earlier beam is built and later beam is not
  (:action attach_clamp_to_joint
    :parameters (?clamp - clamp ?beam1 - element ?beam2 - element ?clamptype - clamp_type ?traj - trajectory)
    :precondition (and
      (clamp_at_robot ?clamp)
      (clamp_of_type ?clamp ?clamptype)
      (joint_needs_clamp ?beam1 ?beam2 ?clamptype)
      (beam_assembled ?beam1)
      (beam_at_storage ?beam2)
      (not (joint_clamped ?beam1 ?beam2))
      (attach_traj ?clamptype ?beam1 ?beam2 ?traj)
      (not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))
      (not (exists (?j1 ?j2 - element) (and (joint_clamped ?j1 ?j2) (traj_collides_clamp ?traj ?j1 ?j2))))
    )
    :effect (and
      (not (clamp_at_robot ?clamp))
      (clamp_at_joint ?clamp ?beam1 ?beam2)
      (joint_clamped ?beam1 ?beam2)
      (robot_empty)
    )
  )
  ; a clamp comes off once both beams of its joint are built
  (:action detach_clamp_from_joint
    :parameters (?beam1 - element ?beam2 - element ?clamp - clamp ?clamptype - clamp_type ?traj - trajectory)
    :precondition (and
      (clamp_at_joint ?clamp ?beam1 ?beam2)
      (beam_assembled ?beam2)
      (robot_empty)
      (clamp_of_type ?clamp ?clamptype)
      (detach_traj ?clamptype ?beam1 ?beam2 ?traj)
      (not (exists (?o - element) (and (beam_assembled ?o) (traj_collides_beam ?traj ?o))))
      (not (exists (?j1 ?j2 - element) (and (joint_clamped ?j1 ?j2) (traj_collides_clamp ?traj ?j1 ?j2))))
    )
    :effect (and
      (not (clamp_at_joint ?clamp ?beam1 ?beam2))
      (not (joint_clamped ?beam1 ?beam2))
      (clamp_at_robot ?clamp)
      (not (robot_empty))
    )
  )
)
