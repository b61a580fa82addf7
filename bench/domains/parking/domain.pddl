; Cars parked at curbs, at most two deep: a car stands at a curb or behind
; another car; only a car with nothing behind it may move.
(define (domain parking-f)
  (:requirements :typing :equality :negative-preconditions)
  (:types car curb)
  (:predicates (at-curb ?c - car) (at-curb-num ?c - car ?k - curb) (behind ?c1 ?c2 - car)
               (car-clear ?c - car) (curb-clear ?k - curb))
  (:action curb-to-curb
    :parameters (?c - car ?from ?to - curb)
    :precondition (and (car-clear ?c) (curb-clear ?to) (at-curb-num ?c ?from))
    :effect (and (not (curb-clear ?to)) (curb-clear ?from) (at-curb-num ?c ?to) (not (at-curb-num ?c ?from))))
  (:action curb-to-car
    :parameters (?c - car ?under - car ?from - curb)
    :precondition (and (car-clear ?c) (car-clear ?under) (at-curb ?under) (at-curb-num ?c ?from) (not (= ?c ?under)))
    :effect (and (not (car-clear ?under)) (curb-clear ?from) (behind ?c ?under) (not (at-curb-num ?c ?from)) (not (at-curb ?c))))
  (:action car-to-curb
    :parameters (?c - car ?under - car ?to - curb)
    :precondition (and (car-clear ?c) (curb-clear ?to) (behind ?c ?under))
    :effect (and (not (curb-clear ?to)) (car-clear ?under) (at-curb-num ?c ?to) (not (behind ?c ?under)) (at-curb ?c)))
  (:action car-to-car
    :parameters (?c - car ?from - car ?to - car)
    :precondition (and (car-clear ?c) (car-clear ?to) (at-curb ?to) (behind ?c ?from) (not (= ?c ?to)))
    :effect (and (not (car-clear ?to)) (car-clear ?from) (behind ?c ?to) (not (behind ?c ?from)))))
