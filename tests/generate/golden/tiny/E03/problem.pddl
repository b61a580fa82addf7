; robarch 0.1.0: E03 gripper switch, problem
; design Tiny: 5 beams, 5 joints
(define (problem tiny_e03)
  (:domain robarch_e03_gripper_switch)
  (:objects
    b0 b1 b2 b3 b4 - element
    g1 g2 - gripper
    pg1000 pg1500 - gripper_type
  )
  (:init
    (beam_at_storage b0)
    (beam_at_storage b1)
    (beam_at_storage b2)
    (beam_at_storage b3)
    (beam_at_storage b4)
    (joint b0 b2)
    (joint b1 b2)
    (joint b2 b3)
    (joint b2 b4)
    (joint b3 b4)
    (beam_needs_gripper b0 pg1500)
    (beam_needs_gripper b1 pg1500)
    (beam_needs_gripper b2 pg1500)
    (beam_needs_gripper b3 pg1500)
    (beam_needs_gripper b4 pg1000)
    (gripper_of_type g1 pg1000)
    (gripper_of_type g2 pg1500)
    (gripper_at_storage g1)
    (gripper_at_storage g2)
    (robot_empty)
  )
  (:goal (and
    (beam_assembled b0)
    (beam_assembled b1)
    (beam_assembled b2)
    (beam_assembled b3)
    (beam_assembled b4)
    (gripper_at_storage g1)
    (gripper_at_storage g2)
  ))
)
