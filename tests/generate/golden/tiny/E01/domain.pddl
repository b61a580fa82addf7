; robarch 0.1.0: E01 beam assembly, domain
; design Tiny: 5 beams, 5 joints
(define (domain robarch_e01_beam_assembly)
  (:requirements :strips :typing)
  (:types element)
  (:predicates
    (beam_at_storage ?b - element)
    (beam_assembled ?b - element)
  )
  (:action assemble_beam
    :parameters (?beam - element)
    :precondition (and
      (beam_at_storage ?beam)
    )
    :effect (and
      (not (beam_at_storage ?beam))
      (beam_assembled ?beam)
    )
  )
)
