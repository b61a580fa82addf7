; People flown between cities by aircraft with discrete fuel levels (typed STRIPS).
(define (domain zeno-f)
  (:requirements :typing)
  (:types movable city flevel - object aircraft person - movable)
  (:predicates (at ?x - movable ?c - city) (in ?p - person ?a - aircraft)
               (fuel ?a - aircraft ?l - flevel) (next ?l1 ?l2 - flevel))
  (:action board
    :parameters (?p - person ?a - aircraft ?c - city)
    :precondition (and (at ?p ?c) (at ?a ?c))
    :effect (and (in ?p ?a) (not (at ?p ?c))))
  (:action debark
    :parameters (?p - person ?a - aircraft ?c - city)
    :precondition (and (in ?p ?a) (at ?a ?c))
    :effect (and (not (in ?p ?a)) (at ?p ?c)))
  (:action fly
    :parameters (?a - aircraft ?c1 ?c2 - city ?l1 ?l2 - flevel)
    :precondition (and (at ?a ?c1) (fuel ?a ?l1) (next ?l2 ?l1))
    :effect (and (not (at ?a ?c1)) (at ?a ?c2) (not (fuel ?a ?l1)) (fuel ?a ?l2)))
  (:action refuel
    :parameters (?a - aircraft ?c - city ?l ?l1 - flevel)
    :precondition (and (fuel ?a ?l) (next ?l ?l1) (at ?a ?c))
    :effect (and (fuel ?a ?l1) (not (fuel ?a ?l)))))
