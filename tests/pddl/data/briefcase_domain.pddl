; Briefcase world: conditional effects, forall effects, action costs,
; typed constants and a disjunctive precondition.
(define (domain briefcase)
  (:requirements :typing :conditional-effects :disjunctive-preconditions
                 :action-costs :equality :negative-preconditions)
  (:types location portable - object)
  (:constants briefcase-keys - portable)
  (:predicates (at-bc ?l - location) (at ?p - portable ?l - location)
               (in ?p - portable) (road ?from ?to - location))
  (:functions (total-cost) - number (distance ?from ?to - location) - number)
  (:action move
    :parameters (?from ?to - location)
    :precondition (and (at-bc ?from) (not (= ?from ?to))
                       (or (road ?from ?to) (road ?to ?from)))
    :effect (and (at-bc ?to) (not (at-bc ?from))
                 (forall (?p - portable)
                   (when (in ?p) (and (at ?p ?to) (not (at ?p ?from)))))
                 (increase (total-cost) (distance ?from ?to))))
  (:action put-in
    :parameters (?p - portable ?l - location)
    :precondition (and (at ?p ?l) (at-bc ?l) (not (in ?p)))
    :effect (and (in ?p) (increase (total-cost) 1)))
  (:action take-out
    :parameters (?p - portable)
    :precondition (in ?p)
    :effect (and (not (in ?p)) (increase (total-cost) 1))))
