; Robots paint the cells of a grid; a painted cell can no longer be stood
; on, a robot paints the cell above or below it, with the colour it holds.
(define (domain tiles-f)
  (:requirements :typing :action-costs)
  (:types robot cell colour)
  (:predicates (robot-at ?r - robot ?c - cell) (up ?a ?b - cell) (right ?a ?b - cell) (clear ?c - cell)
               (painted ?c - cell ?k - colour) (holds ?r - robot ?k - colour) (available ?k - colour))
  (:functions (total-cost) - number)
  (:action change-colour
    :parameters (?r - robot ?k ?k2 - colour)
    :precondition (and (holds ?r ?k) (available ?k2))
    :effect (and (not (holds ?r ?k)) (holds ?r ?k2) (increase (total-cost) 5)))
  (:action paint-up
    :parameters (?r - robot ?c ?x - cell ?k - colour)
    :precondition (and (robot-at ?r ?x) (up ?c ?x) (clear ?c) (holds ?r ?k))
    :effect (and (not (clear ?c)) (painted ?c ?k) (increase (total-cost) 2)))
  (:action paint-down
    :parameters (?r - robot ?c ?x - cell ?k - colour)
    :precondition (and (robot-at ?r ?x) (up ?x ?c) (clear ?c) (holds ?r ?k))
    :effect (and (not (clear ?c)) (painted ?c ?k) (increase (total-cost) 2)))
  (:action move-up
    :parameters (?r - robot ?x ?y - cell)
    :precondition (and (robot-at ?r ?x) (up ?y ?x) (clear ?y))
    :effect (and (robot-at ?r ?y) (not (robot-at ?r ?x)) (clear ?x) (not (clear ?y)) (increase (total-cost) 3)))
  (:action move-down
    :parameters (?r - robot ?x ?y - cell)
    :precondition (and (robot-at ?r ?x) (up ?x ?y) (clear ?y))
    :effect (and (robot-at ?r ?y) (not (robot-at ?r ?x)) (clear ?x) (not (clear ?y)) (increase (total-cost) 1)))
  (:action move-right
    :parameters (?r - robot ?x ?y - cell)
    :precondition (and (robot-at ?r ?x) (right ?x ?y) (clear ?y))
    :effect (and (robot-at ?r ?y) (not (robot-at ?r ?x)) (clear ?x) (not (clear ?y)) (increase (total-cost) 1)))
  (:action move-left
    :parameters (?r - robot ?x ?y - cell)
    :precondition (and (robot-at ?r ?x) (right ?y ?x) (clear ?y))
    :effect (and (robot-at ?r ?y) (not (robot-at ?r ?x)) (clear ?x) (not (clear ?y)) (increase (total-cost) 1))))
