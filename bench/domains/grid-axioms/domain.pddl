; Derived predicates: a node is powered when a chain of closed lines links it
; to a source (a recursive rule); a dark node (not powered: a second layer)
; may be repaired, after which it must be powered again.
(define (domain grid-axioms-f)
  (:requirements :typing :negative-preconditions :disjunctive-preconditions :existential-preconditions :derived-predicates)
  (:types node tech)
  (:predicates (source ?n - node) (line ?a ?b - node) (closed ?a ?b - node) (tech-at ?t - tech ?n - node)
               (road ?a ?b - node) (broken ?n - node) (repaired ?n - node) (powered ?n - node) (dark ?n - node))
  (:derived (powered ?n - node)
    (or (source ?n) (exists (?m - node) (and (powered ?m) (or (closed ?m ?n) (closed ?n ?m))))))
  (:derived (dark ?n - node) (not (powered ?n)))
  (:action open-line
    :parameters (?t - tech ?a ?b - node)
    :precondition (and (tech-at ?t ?a) (closed ?a ?b))
    :effect (not (closed ?a ?b)))
  (:action close-line
    :parameters (?t - tech ?a ?b - node)
    :precondition (and (tech-at ?t ?a) (line ?a ?b) (not (closed ?a ?b)))
    :effect (closed ?a ?b))
  (:action repair
    :parameters (?t - tech ?n - node)
    :precondition (and (tech-at ?t ?n) (broken ?n) (dark ?n))
    :effect (and (not (broken ?n)) (repaired ?n)))
  (:action walk
    :parameters (?t - tech ?a ?b - node)
    :precondition (and (tech-at ?t ?a) (road ?a ?b))
    :effect (and (not (tech-at ?t ?a)) (tech-at ?t ?b))))
