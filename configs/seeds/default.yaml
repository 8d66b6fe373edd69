# Seed demonstrations (`dart seeds make`, common/seeds, docs/seeds.md): the keyframe scripts'
# parameters. Every key is optional; the values here are the defaults in the code.
fps: 50                 # frames per second of the seed clips
filter: true            # run the dynamics filter (common/filter) over the IK clip
filter_config: ""       # filter options file; "" = configs/filter/default.yaml
goal_tolerance: 0.03    # m: the clip's achieved goal (task metric) must be this close to the goal
goal_iterations: 5      # hand-off: IK re-solves that correct the presenting distance

gait:                   # footsteps + ZMP preview control (common/balance) for the CoM
  step_length: 0.3      # m, largest advance of the gait centre per step (swing sole ahead of stance)
  step_width: 0.0       # m, lateral distance between the soles; 0 = as in the model's default pose
  double_support: 0.15  # s, the ZMP moves from one sole to the next
  single_support: 0.35  # s, one foot swings
  swing_height: 0.05    # m, swing-sole clearance (half-sine profile)
  weight_shift: 0.3     # s, ZMP from the middle of the feet to the first stance sole and back
  preview_time: 1.6     # s, preview window of the preview controller

ik:                     # whole-body IK per frame (common/kinematics): weights and tolerances
  max_iterations: 200
  foot_weight: 1000.0   # soles: position and orientation (flat, at the heading)
  foot_position_tolerance: 0.002      # m
  foot_orientation_tolerance: 0.01    # rad
  com_weight: 100.0     # CoM x-y (preview control)
  com_tolerance: 0.005  # m
  com_height_weight: 1.0       # CoM height (the crouch): a preference
  com_height_tolerance: 0.3    # m
  hand_weight: 10.0     # palms on the box faces
  hand_tolerance: 0.02  # m, palm to its target on the box
  free_hand_weight: 0.3 # palms away from the box, towards their default place
  free_hand_tolerance: 0.25  # m
  pelvis_weight: 0.1    # pelvis upright at the heading
  hinge_weight: 2.0     # pelvis towards the script's hinge pitch: the weight at the full hinge
  palm_orientation_weight: 0.0   # palms towards their default orientation (0 = none)
  posture_weight: 0.02  # pull towards the previous frame's solution (continuity, one IK branch)
  default_pull: 0.05    # ... moved this fraction towards the default pose (no drift)

body:                   # robot and box geometry of the scripts
  crouch: 0.10          # m, CoM lowered to reach the box on the floor (pick-and-place, hand-off)
  push_crouch: 0.08     # m, CoM lowered while pushing
  grasp_height: 0.15    # m above the floor: palms on the side faces at this height (the box centre's)
  push_height: 0.28     # m above the floor: palms on the rear face at this height
  push_spread: 0.09     # m, palms this far left / right of the rear face's centre
  hand_offset: 0.0      # m, palm site outside the face (0: on it; the hand geom centre lies ~1.5 cm further)
  reach: 0.4            # m, gait centre (mid-feet) to box centre with the hands on the box
  carry_height: 0.75    # m, box centre height while carried (pick-and-place)
  carry_reach: 0.36     # m, gait centre to box centre while carried
  lean: 0.04            # m, ZMP reference moved towards the toes while reaching low / pushing
  hinge: 1.0            # rad, pelvis pitched forward while reaching low (bending from the hips)
  push_hinge: 0.8       # rad, pelvis pitched forward while pushing
  pregrasp: 0.08        # m, palms this far outside the face half-way in / out (no cutting through the box)

script:                 # phase durations (s) and distances (m)
  stand: 0.2            # s, still at the start
  approach: 0.0         # m walked to the box before reaching (0 = none)
  reach: 0.8            # s, crouch, palms to the box
  grip: 0.2             # s, palms held on the box before it moves
  lift: 0.8             # s, box from the floor to the carry / presenting pose
  lower: 1.0            # s, box back down to the floor
  release: 1.0          # s, palms off the box, stand up
  push_release: 0.7     # s, push: palms off the rear face, stand up
  carry_overlap: 0.7    # s, pick-and-place: the carry walk starts this long before the lift ends, the lowering as long before the walk ends
  settle: 0.5           # s, still at the end
  present_hold: 1.0     # s, hand-off: box held at the goal until the end
  present_rise: 0.3     # hand-off: fraction of the lift in which the box only rises (clears the thighs), then comes in
  kick_back: 0.5        # s, kicking (right) foot swings back
  kick_return: 0.6      # s, foot back to its place
  kick_backswing: 0.15  # m, how far back the foot swings
  kick_height: 0.06     # m, sole height at the strike
  kick_standoff: 0.06   # m, toe to the box's rear face in the kicking stance
  kick_foot_yaw: 0.0    # rad, the kicking sole turns toes-out by this (0: the toe meets the rear face squarely)
  kick_speed_ratio: 0.95 # foot speed at contact / the box's launch speed sqrt(2 mu g D) (docs/seeds.md)
  kick_follow: 0.2      # m, the strike goes on this far past the contact point

tasks:                  # per-task overrides of any gait / body / script key above; they win over
                        # the shared keys. These are built in (the code's defaults):
  push:                 # less forward lean (margin when the palms leave the rear face), palms
                        # nearer the edges (hold on the box's yaw), a slower step (docs/seeds.md)
    body: {lean: 0.02, push_spread: 0.12}
    gait: {single_support: 0.45, double_support: 0.25}
  kick:                 # the kick and the hand-off do not walk: the slower pace of the first
    gait: {weight_shift: 0.4}       # seeds, with which their fitness is higher (docs/seeds.md)
    script: {stand: 0.3}
  handoff:
    gait: {weight_shift: 0.4, single_support: 0.4}
    script: {stand: 0.3, reach: 1.0, lift: 1.0}

goals:                  # the default seed goals of `dart seeds make` without --goal
  push:       {distance: [1.0, 1.33, 1.67, 2.0], angle_deg: [20, -30, 10, -15]}  # from seed.origin
  kick:       {distance: [1.0, 1.33, 1.67, 2.0], angle_deg: [20, -30, 10, -15]}
  pick_place: {distance: [1.0, 1.33, 1.67, 2.0], angle_deg: [20, -30, 10, -15]}  # start heading
  handoff:    {height: [0.95, 1.05], distance: [0.35, 0.4]}   # m, m
