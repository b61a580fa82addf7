; robarch 0.1.0: E06 clamp stream, streams
; design Tiny: 5 beams, 5 joints
(define (stream robarch_e06_clamp_stream_streams)
  (:stream sample_assembly_motion
    :inputs (?beam ?grippertype)
    :domain (and (beam ?beam) (beam_needs_gripper ?beam ?grippertype))
    :outputs (?traj)
    :certified (and (traj ?traj) (assembly_traj ?beam ?grippertype ?traj)))
  (:stream sample_attach_motion
    :inputs (?clamptype ?beam1 ?beam2)
    :domain (joint_needs_clamp ?beam1 ?beam2 ?clamptype)
    :outputs (?traj)
    :certified (and (traj ?traj) (attach_traj ?clamptype ?beam1 ?beam2 ?traj)))
  (:stream sample_detach_motion
    :inputs (?clamptype ?beam1 ?beam2)
    :domain (joint_needs_clamp ?beam1 ?beam2 ?clamptype)
    :outputs (?traj)
    :certified (and (traj ?traj) (detach_traj ?clamptype ?beam1 ?beam2 ?traj)))
  (:stream test_traj_collides_beam
    :inputs (?traj ?other)
    :domain (and (traj ?traj) (beam ?other))
    :certified (traj_collides_beam ?traj ?other))
  (:stream test_traj_collides_clamp
    :inputs (?traj ?beam1 ?beam2)
    :domain (and (traj ?traj) (clamped_joint ?beam1 ?beam2))
    :certified (traj_collides_clamp ?traj ?beam1 ?beam2))
)
