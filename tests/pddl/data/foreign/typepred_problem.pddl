(define (problem z1) (:domain zeno-ish)
  (:objects p1 p2 - person a1 - aircraft c1 c2 c3 - city f0 f1 f2 - flevel)
  (:init (at p1 c1) (at p2 c2) (at a1 c1) (fuel-level a1 f1) (next f0 f1) (next f1 f2))
  (:goal (and (at p1 c3) (at p2 c1))))
