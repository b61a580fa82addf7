; Two-handed robot moving balls between rooms (plain STRIPS, untyped).
(define (domain gripper-f)
  (:requirements :strips)
  (:predicates (room ?r) (ball ?b) (hand ?h) (robot-at ?r) (ball-at ?b ?r) (free ?h) (holding ?h ?b))
  (:action go
    :parameters (?from ?to)
    :precondition (and (room ?from) (room ?to) (robot-at ?from))
    :effect (and (robot-at ?to) (not (robot-at ?from))))
  (:action grab
    :parameters (?b ?r ?h)
    :precondition (and (ball ?b) (room ?r) (hand ?h) (ball-at ?b ?r) (robot-at ?r) (free ?h))
    :effect (and (holding ?h ?b) (not (ball-at ?b ?r)) (not (free ?h))))
  (:action release
    :parameters (?b ?r ?h)
    :precondition (and (ball ?b) (room ?r) (hand ?h) (holding ?h ?b) (robot-at ?r))
    :effect (and (ball-at ?b ?r) (free ?h) (not (holding ?h ?b)))))
