;; Blocks world in an old-fashioned style: upper case, untyped,
;;   odd	whitespace, and features used without being declared.
(DEFINE (DOMAIN BLOCKS)
  (:REQUIREMENTS :STRIPS)   ; exists and not are used below anyway
  (:PREDICATES (ON ?X ?Y) (ONTABLE ?X) (CLEAR ?X) (HANDEMPTY) (HOLDING ?X))
  (:ACTION PICK-UP
     :PARAMETERS (?X)
     :PRECONDITION (AND (CLEAR ?X) (ONTABLE ?X) (HANDEMPTY))
     :EFFECT (AND (NOT (ONTABLE ?X)) (NOT (CLEAR ?X)) (NOT (HANDEMPTY)) (HOLDING ?X)))
  (:ACTION PUT-DOWN
     :PARAMETERS (?X)
     :PRECONDITION (HOLDING ?X)
     :EFFECT (AND (NOT (HOLDING ?X)) (CLEAR ?X) (HANDEMPTY) (ONTABLE ?X)))
  (:ACTION STACK
     :PARAMETERS (?X ?Y)
     :PRECONDITION (AND (HOLDING ?X) (CLEAR ?Y) (NOT (= ?X ?Y)))
     :EFFECT (AND (NOT (HOLDING ?X)) (NOT (CLEAR ?Y)) (CLEAR ?X) (HANDEMPTY) (ON ?X ?Y)))
  (:ACTION UNSTACK
     :PARAMETERS (?X ?Y)
     :PRECONDITION (AND (ON ?X ?Y) (CLEAR ?X) (HANDEMPTY)
                        (not (exists (?z) (holding ?z))))
     :EFFECT (AND (HOLDING ?X) (CLEAR ?Y) (NOT (CLEAR ?X)) (NOT (HANDEMPTY)) (NOT (ON ?X ?Y)))))
