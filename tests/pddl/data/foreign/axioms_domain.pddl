; Derived predicates: rooms are reachable through open doors (recursive rule),
; a room nobody can reach is isolated (a negated derived fact: a second layer).
(define (domain doors)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :equality :existential-preconditions :derived-predicates)
  (:types room door)
  (:predicates (at ?r - room) (open ?d - door) (links ?d - door ?a ?b - room)
               (reachable ?r - room) (isolated ?r - room) (visited ?r - room) (key-at ?d - door ?r - room))
  (:derived (reachable ?r - room) (at ?r))
  (:derived (reachable ?r - room)
    (exists (?d - door ?q - room) (and (reachable ?q) (open ?d) (or (links ?d ?q ?r) (links ?d ?r ?q)))))
  (:derived (isolated ?r - room) (not (reachable ?r)))
  (:action walk
    :parameters (?from ?to - room)
    :precondition (and (at ?from) (reachable ?to) (not (= ?from ?to)))
    :effect (and (not (at ?from)) (at ?to) (visited ?to)))
  (:action unlock
    :parameters (?d - door ?r - room)
    :precondition (and (at ?r) (key-at ?d ?r) (not (open ?d)))
    :effect (open ?d)))
