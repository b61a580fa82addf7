; ADL: couriers with bags; a fragile item needs a padded bag (imply under
; forall), 'empty-bag' drops every item of a bag at once (forall over
; effects), a disjunctive precondition, a constant depot, 'either' in a
; predicate declaration.
(define (domain delivery-adl-f)
  (:requirements :adl)
  (:types courier bag item spot)
  (:constants depot - spot)
  (:predicates (at ?c - (either courier item) ?s - spot) (carries ?c - courier ?b - bag) (inbag ?i - item ?b - bag)
               (link ?a ?b - spot) (fragile ?i - item) (padded ?b - bag) (express ?s - spot))
  (:action move
    :parameters (?c - courier ?a ?b - spot)
    :precondition (and (at ?c ?a) (or (link ?a ?b) (link ?b ?a)))
    :effect (and (not (at ?c ?a)) (at ?c ?b)))
  (:action pack
    :parameters (?c - courier ?b - bag ?i - item ?s - spot)
    :precondition (and (at ?c ?s) (carries ?c ?b) (at ?i ?s) (imply (fragile ?i) (padded ?b)))
    :effect (and (inbag ?i ?b) (not (at ?i ?s))))
  (:action empty-bag
    :parameters (?c - courier ?b - bag ?s - spot)
    :precondition (and (at ?c ?s) (carries ?c ?b) (exists (?i - item) (inbag ?i ?b)))
    :effect (forall (?i - item) (when (inbag ?i ?b) (and (at ?i ?s) (not (inbag ?i ?b))))))
  (:action swap-bag
    :parameters (?c ?d - courier ?b ?e - bag ?s - spot)
    :precondition (and (at ?c ?s) (at ?d ?s) (carries ?c ?b) (carries ?d ?e) (not (= ?c ?d))
                       (forall (?i - item) (and (not (inbag ?i ?b)) (not (inbag ?i ?e)))))
    :effect (and (carries ?c ?e) (carries ?d ?b) (not (carries ?c ?b)) (not (carries ?d ?e)))))
