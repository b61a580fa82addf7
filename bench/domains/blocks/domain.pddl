; Blocks on a table, one arm (STRIPS, four operators).
(define (domain blocks-f)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x ?y - block) (on-table ?x - block) (clear ?x - block) (arm-empty) (held ?x - block))
  (:action pick-up
    :parameters (?x - block)
    :precondition (and (clear ?x) (on-table ?x) (arm-empty))
    :effect (and (held ?x) (not (on-table ?x)) (not (clear ?x)) (not (arm-empty))))
  (:action put-down
    :parameters (?x - block)
    :precondition (held ?x)
    :effect (and (on-table ?x) (clear ?x) (arm-empty) (not (held ?x))))
  (:action stack
    :parameters (?x ?y - block)
    :precondition (and (held ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (arm-empty) (not (held ?x)) (not (clear ?y))))
  (:action unstack
    :parameters (?x ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (arm-empty))
    :effect (and (held ?x) (clear ?y) (not (on ?x ?y)) (not (clear ?x)) (not (arm-empty)))))
