; Sandwiches made in a kitchen, carried on trays and served; children who
; cannot eat gluten need a sandwich of gluten-free bread and filling.
(define (domain snacks-f)
  (:requirements :typing :negative-preconditions)
  (:types child bread filling sandwich tray table)
  (:constants kitchen - table)
  (:predicates (bread-at ?b - bread) (filling-at ?f - filling) (gf-bread ?b - bread) (gf-filling ?f - filling)
               (allergic ?c - child) (waiting ?c - child ?t - table) (served ?c - child)
               (free ?s - sandwich) (made ?s - sandwich) (gf ?s - sandwich) (in-kitchen ?s - sandwich)
               (on-tray ?s - sandwich ?r - tray) (tray-at ?r - tray ?t - table))
  (:action make
    :parameters (?s - sandwich ?b - bread ?f - filling)
    :precondition (and (free ?s) (bread-at ?b) (filling-at ?f))
    :effect (and (not (free ?s)) (made ?s) (in-kitchen ?s) (not (bread-at ?b)) (not (filling-at ?f))))
  (:action make-gf
    :parameters (?s - sandwich ?b - bread ?f - filling)
    :precondition (and (free ?s) (bread-at ?b) (filling-at ?f) (gf-bread ?b) (gf-filling ?f))
    :effect (and (not (free ?s)) (made ?s) (gf ?s) (in-kitchen ?s) (not (bread-at ?b)) (not (filling-at ?f))))
  (:action load-tray
    :parameters (?s - sandwich ?r - tray)
    :precondition (and (in-kitchen ?s) (tray-at ?r kitchen))
    :effect (and (not (in-kitchen ?s)) (on-tray ?s ?r)))
  (:action move-tray
    :parameters (?r - tray ?a ?b - table)
    :precondition (tray-at ?r ?a)
    :effect (and (not (tray-at ?r ?a)) (tray-at ?r ?b)))
  (:action serve
    :parameters (?s - sandwich ?c - child ?r - tray ?t - table)
    :precondition (and (on-tray ?s ?r) (tray-at ?r ?t) (waiting ?c ?t) (not (allergic ?c)))
    :effect (and (not (on-tray ?s ?r)) (served ?c)))
  (:action serve-gf
    :parameters (?s - sandwich ?c - child ?r - tray ?t - table)
    :precondition (and (on-tray ?s ?r) (tray-at ?r ?t) (waiting ?c ?t) (allergic ?c) (gf ?s))
    :effect (and (not (on-tray ?s ?r)) (served ?c))))
