# Fitness function of the evaluator (docs/fitness.md). Every key is optional; these are the
# paper's values (Humanoid-DART, Physics-Based Motion Evaluator).
sigma:
  key_body_pos: 0.05   # m, R_pos: the 14 tracked bodies, positions in the root frame
  link_vel: 1.0        # m/s, R_vel: linear velocities of the same bodies, world frame
  root_pos: 0.05       # m, R_root,pos: pelvis position
  root_ori: 0.4        # rad, R_root,ori: pelvis geodesic angle
  leg_joints: 0.04     # rad, R_leg: the 12 leg joints
  object_pose: 1.0     # R_obj: e^2 = |dp|^2 (m^2) + object_orientation_weight * angle^2 (rad^2)
object_orientation_weight: 1.0
# Elite threshold (no value in the paper): a rollout joins the archive when it did not fall and
# fitness >= tau_f. 1e-3 sits below the paper's average elite fitness (Table I 3.2-19.8 x 1e-3,
# Table III 1.37-4.9 x 1e-3); on our seeds, panels and walks it rejects the two pushes that left
# the box > 0.8 m from where the reference put it and admits every other rollout that stayed up
# (docs/archive.md, "Choosing tau_f").
tau_f: 0.001
# Per-task thresholds override tau_f, e.g. tau_f_tasks: {handoff: 0.2}. None is needed today.
tau_f_tasks: {}
time_aggregation: mean_of_kernels   # mean_of_kernels | kernel_of_mean
key_body_frame: root                # root | world
forward_kinematics: missing         # missing | always
# key_bodies: [pelvis, ...]         # default: the 14 BeyondMimic bodies (TrackedBodyNames)
contact:
  mode: all_per_frame               # all_per_frame | per_contact
  threshold: 0.5
  slack_frames: 1                   # an expected contact is made if the rollout makes it within this many frames
