; Conditional effects: one 'flip-row' action toggles every lamp of a row
; (two conditional effects per lamp); with twelve lamps a row, splitting the
; action into one operator per combination of conditions would need 4096.
(define (domain lamps)
  (:requirements :typing :conditional-effects :negative-preconditions)
  (:types lamp row)
  (:predicates (on ?l - lamp) (in-row ?l - lamp ?r - row) (done ?l - lamp))
  (:action flip-row
    :parameters (?r - row)
    :precondition (and)
    :effect (forall (?l - lamp) (when (in-row ?l ?r) (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l))))))
  (:action flip
    :parameters (?l - lamp)
    :precondition (not (done ?l))
    :effect (and (done ?l) (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l)))))
