; robarch 0.1.0: E02 joint partial order, domain
; design Tiny: 5 beams, 5 joints
(define (domain robarch_e02_joint_partial_order)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :universal-preconditions)
  (:types element)
  (:predicates
    (beam_at_storage ?b - element)
    (beam_assembled ?b - element)
    (joint ?b1 ?b2 - element)
  )
  ; a joint's earlier beam is assembled first
  (:action assemble_beam
    :parameters (?beam - element)
    :precondition (and
      (beam_at_storage ?beam)
      (forall (?e - element) (imply (joint ?e ?beam) (beam_assembled ?e)))
    )
    :effect (and
      (not (beam_at_storage ?beam))
      (beam_assembled ?beam)
    )
  )
)
