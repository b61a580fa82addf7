; Vehicles with a capacity carry packages over roads of given lengths
; (action costs: the metric is the total road length plus one per handling).
(define (domain transport-costs-f)
  (:requirements :typing :action-costs)
  (:types site vehicle package level)
  (:predicates (road ?a ?b - site) (at ?x - (either vehicle package) ?s - site) (in ?p - package ?v - vehicle)
               (cap ?v - vehicle ?l - level) (less ?l1 ?l2 - level))
  (:functions (total-cost) - number (length ?a ?b - site) - number)
  (:action drive
    :parameters (?v - vehicle ?a ?b - site)
    :precondition (and (at ?v ?a) (road ?a ?b))
    :effect (and (not (at ?v ?a)) (at ?v ?b) (increase (total-cost) (length ?a ?b))))
  (:action pick
    :parameters (?v - vehicle ?s - site ?p - package ?l1 ?l2 - level)
    :precondition (and (at ?v ?s) (at ?p ?s) (less ?l1 ?l2) (cap ?v ?l2))
    :effect (and (not (at ?p ?s)) (in ?p ?v) (cap ?v ?l1) (not (cap ?v ?l2)) (increase (total-cost) 1)))
  (:action drop
    :parameters (?v - vehicle ?s - site ?p - package ?l1 ?l2 - level)
    :precondition (and (at ?v ?s) (in ?p ?v) (less ?l1 ?l2) (cap ?v ?l1))
    :effect (and (not (in ?p ?v)) (at ?p ?s) (cap ?v ?l2) (not (cap ?v ?l1)) (increase (total-cost) 1))))
