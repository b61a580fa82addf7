; Airport-like: a forall effect whose 'when' condition is static, true for
; some objects only (their effect atoms are the only ones reachable).
(define (domain taxi)
  (:requirements :typing :conditional-effects :negative-preconditions)
  (:types segment plane)
  (:predicates (at ?p - plane ?s - segment) (next ?a ?b - segment) (blocks ?s ?t - segment)
               (blocked ?s - segment) (parked ?p - plane))
  (:action move
    :parameters (?p - plane ?a ?b - segment)
    :precondition (and (at ?p ?a) (next ?a ?b) (not (blocked ?b)))
    :effect (and (not (at ?p ?a)) (at ?p ?b)
                 (forall (?s - segment) (when (blocks ?a ?s) (not (blocked ?s))))
                 (forall (?s - segment) (when (blocks ?b ?s) (blocked ?s)))))
  (:action park
    :parameters (?p - plane ?s - segment)
    :precondition (at ?p ?s)
    :effect (parked ?p)))
