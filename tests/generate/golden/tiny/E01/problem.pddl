; robarch 0.1.0: E01 beam assembly, problem
; design Tiny: 5 beams, 5 joints
(define (problem tiny_e01)
  (:domain robarch_e01_beam_assembly)
  (:objects
    b0 b1 b2 b3 b4 - element
  )
  (:init
    (beam_at_storage b0)
    (beam_at_storage b1)
    (beam_at_storage b2)
    (beam_at_storage b3)
    (beam_at_storage b4)
  )
  (:goal (and
    (beam_assembled b0)
    (beam_assembled b1)
    (beam_assembled b2)
    (beam_assembled b3)
    (beam_assembled b4)
  ))
)
