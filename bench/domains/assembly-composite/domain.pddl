; Timber assembly in the composite style of hand-written assembly domains:
; a clamp moves in one action from the rack to a link, from one link straight
; to the next, or back to the rack, while the arm holds no hand (gripper);
; members go in once every link to an earlier member is placed and, for a
; clamped member, every clamped link to it holds a clamp. The same task as
; robarch's E05 in other words and with other action names.
(define (domain assembly-composite)
  (:requirements :strips :typing :negative-preconditions :universal-preconditions :disjunctive-preconditions)
  (:types member hand jaw handkind jawkind)
  (:predicates
    (stored ?m - member) (placed ?m - member)
    (link ?a ?b - member) (clamped-link ?a ?b - member) (link-needs ?a ?b - member ?k - jawkind)
    (member-needs ?m - member ?k - handkind) (hand-kind ?h - hand ?k - handkind) (jaw-kind ?j - jaw ?k - jawkind)
    (hand-home ?h - hand) (hand-held ?h - hand) (arm-free)
    (jaw-home ?j - jaw) (jaw-on ?j - jaw ?a ?b - member) (link-held ?a ?b - member)
    (fix-by-clamps ?m - member) (fix-by-screws ?m - member) (fix-on-ground ?m - member))
  (:action place_member_clamped
    :parameters (?m - member ?h - hand ?k - handkind)
    :precondition (and (stored ?m) (fix-by-clamps ?m) (hand-held ?h) (hand-kind ?h ?k) (member-needs ?m ?k)
      (forall (?e - member) (imply (link ?e ?m) (placed ?e)))
      (forall (?e - member) (imply (clamped-link ?e ?m) (link-held ?e ?m))))
    :effect (and (not (stored ?m)) (placed ?m)))
  (:action place_member_unclamped
    :parameters (?m - member ?h - hand ?k - handkind)
    :precondition (and (stored ?m) (or (fix-by-screws ?m) (fix-on-ground ?m)) (hand-held ?h) (hand-kind ?h ?k) (member-needs ?m ?k)
      (forall (?e - member) (imply (link ?e ?m) (placed ?e))))
    :effect (and (not (stored ?m)) (placed ?m)))
  (:action take_hand
    :parameters (?h - hand)
    :precondition (and (hand-home ?h) (arm-free))
    :effect (and (not (hand-home ?h)) (hand-held ?h) (not (arm-free))))
  (:action return_hand
    :parameters (?h - hand)
    :precondition (hand-held ?h)
    :effect (and (not (hand-held ?h)) (hand-home ?h) (arm-free)))
  (:action clamp_from_rack_to_link
    :parameters (?j - jaw ?a ?b - member ?k - jawkind)
    :precondition (and (arm-free) (jaw-home ?j) (jaw-kind ?j ?k) (link-needs ?a ?b ?k) (placed ?a) (stored ?b) (not (link-held ?a ?b)))
    :effect (and (not (jaw-home ?j)) (jaw-on ?j ?a ?b) (link-held ?a ?b)))
  (:action clamp_from_link_to_link
    :parameters (?j - jaw ?a ?b ?c ?d - member ?k - jawkind)
    :precondition (and (arm-free) (jaw-on ?j ?a ?b) (placed ?b) (jaw-kind ?j ?k) (link-needs ?c ?d ?k) (placed ?c) (stored ?d)
      (not (link-held ?c ?d)))
    :effect (and (not (jaw-on ?j ?a ?b)) (not (link-held ?a ?b)) (jaw-on ?j ?c ?d) (link-held ?c ?d)))
  (:action clamp_from_link_to_rack
    :parameters (?j - jaw ?a ?b - member)
    :precondition (and (arm-free) (jaw-on ?j ?a ?b) (placed ?b))
    :effect (and (not (jaw-on ?j ?a ?b)) (not (link-held ?a ?b)) (jaw-home ?j))))
