; PDDLStream-style stream declarations (inputs, domain, outputs, certified)
(define (stream assembly-streams)
  (:stream plan_beam_assembly
    :inputs (?beam)
    :domain (element ?beam)
    :outputs (?traj)
    :certified (and (traj ?traj) (beam_traj ?beam ?traj)))
  (:stream test_traj_collision
    :inputs (?traj ?beam ?other)
    :domain (and (beam_traj ?beam ?traj) (element ?other))
    :certified (collision_free ?traj ?beam ?other)))
