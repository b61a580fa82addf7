; ADL with action costs: either types, domain constants, imply, forall over
; effects, a cost per road from the initial state.
(define (domain delivery)
  (:requirements :typing :adl :action-costs)
  (:types vehicle item place - object truck van - vehicle parcel letter - item)
  (:constants depot - place)
  (:predicates (at ?v - vehicle ?p - place) (item-at ?i - item ?p - place) (loaded ?i - item ?v - vehicle)
               (road ?a ?b - place) (fragile ?i - item) (careful ?v - vehicle))
  (:functions (total-cost) - number (dist ?a ?b - place) - number)
  (:action drive
    :parameters (?v - vehicle ?a ?b - place)
    :precondition (and (at ?v ?a) (road ?a ?b)
                       (forall (?i - item) (imply (and (loaded ?i ?v) (fragile ?i)) (careful ?v))))
    :effect (and (not (at ?v ?a)) (at ?v ?b) (increase (total-cost) (dist ?a ?b))))
  (:action load
    :parameters (?i - (either parcel letter) ?v - vehicle ?p - place)
    :precondition (and (item-at ?i ?p) (at ?v ?p))
    :effect (and (loaded ?i ?v) (not (item-at ?i ?p)) (increase (total-cost) 1)))
  (:action unload-all
    :parameters (?v - vehicle ?p - place)
    :precondition (at ?v ?p)
    :effect (and (forall (?i - item) (when (loaded ?i ?v) (and (item-at ?i ?p) (not (loaded ?i ?v)))))
                 (increase (total-cost) 1)))
  (:action train
    :parameters (?v - vehicle)
    :precondition (at ?v depot)
    :effect (and (careful ?v) (increase (total-cost) 5))))
