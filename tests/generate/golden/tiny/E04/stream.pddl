; robarch 0.1.0: E04 assembly stream, streams
; design Tiny: 5 beams, 5 joints
(define (stream robarch_e04_assembly_stream_streams)
  (:stream sample_assembly_motion
    :inputs (?beam ?grippertype)
    :domain (and (beam ?beam) (beam_needs_gripper ?beam ?grippertype))
    :outputs (?traj)
    :certified (and (traj ?traj) (assembly_traj ?beam ?grippertype ?traj)))
  (:stream test_traj_collides_beam
    :inputs (?traj ?other)
    :domain (and (traj ?traj) (beam ?other))
    :certified (traj_collides_beam ?traj ?other))
)
