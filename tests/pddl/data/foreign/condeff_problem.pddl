(define (problem lamps-12) (:domain lamps)
  (:objects l0 l1 l2 l3 l4 l5 l6 l7 l8 l9 l10 l11 - lamp ra - row)
  (:init (in-row l0 ra) (in-row l1 ra) (in-row l2 ra) (in-row l3 ra) (in-row l4 ra) (in-row l5 ra) (in-row l6 ra) (in-row l7 ra) (in-row l8 ra) (in-row l9 ra) (in-row l10 ra) (in-row l11 ra) (on l0) (on l1) (on l2))
  (:goal (and (on l0) (on l1) (on l2) (on l3) (on l4) (on l5) (on l6) (on l7) (on l8) (on l9) (on l10) (not (on l11)))))
