# The dynamics filter (dart filter, dart::filter::FilterOptions; docs/filter.md). Every key is
# optional; the values here are the defaults.

clean_feet: true     # stage 1: flat, fixed stance feet; smooth swing blends
correct_zmp: true    # stages 2-3: ZMP into the support polygon by preview control on the CoM
hands_on_box: true   # stage 4: holding hands on the box faces (clips with an object path only)

stance:
  enter_height: 0.03   # m, a foot enters stance when its lowest sole corner is below this ...
  enter_speed: 0.25    # m/s ... and moves slower than this horizontally (see speed_of)
  exit_height: 0.05    # m, it stays in stance while below this (>= enter_height) ...
  exit_speed: 0.4      # m/s ... and slower than this (>= enter_speed)
  speed_of: lowest_corner  # the speed is the lowest sole corner's (as dart feasibility measures
                       # it) or the fastest corner's (fastest_corner: pivoting feet are swing)
  min_stance_frames: 5 # stance segments shorter than this become swing (flicker)
  min_swing_frames: 3  # swings shorter than this between two stances are merged into stance
  anchor: mean         # stance sole xy and yaw: mean over the segment (mean) or its first frame
  blend_frames: 8      # swing frames over which a stance correction fades out / in
  swing_clearance: 0.0 # m, a swing foot's lowest sole corner is kept at or above this height
  max_tilt: 0.25       # rad, a frame whose reference sole is tilted more (heel strike, toe-off)
                       # is not stance (flattening it would ask too much of the ankles)
  ankle_limited: true  # flatten a stance sole only as far as the ankle pitch / roll joints reach
                       # from their reference angles; keep the rest of the tilt, lowest corner on
                       # the floor
  ankle_margin: 0.02   # rad, ankle_limited: stay this far inside the ankle joint limits

zmp:
  support_margin: 0.02 # m, the support polygon (cleaned stance soles) is shrunk by this
  smooth_frames: 5     # centred moving-average window of the ZMP correction (1: none)
  max_correction: 0.1  # m, a frame's ZMP correction is clipped to this (near-zero vertical force
                       # puts the ZMP metres away)

preview:
  preview_time: 1.6    # s, preview horizon of the ZMP preview controller
  qe: 1.0              # weight of the ZMP tracking error
  r: 1.0e-6            # weight of the CoM jerk (larger: smoother, slower CoM offsets)
  com_height: 0.0      # m, cart-table height; 0: the clip's mean CoM height
  iterations: 3        # preview + IK passes after the feet-only pass (the best pass is kept)
  gain: 1.0            # fraction of each pass's CoM offset applied
  max_com_shift: 0.1   # m, the CoM xy target stays within this of the reference CoM

ik:
  mode: whole_body                # whole_body: one IK with a CoM xy target; pelvis_shift: the
                                  # CoM offset moves the pelvis (root x, y, orientation locked,
                                  # legs reach the feet, arms the hands)
  lock_waist: false               # pelvis_shift: keep the waist at the reference
  max_iterations: 200             # per frame
  foot_weight: 100.0              # sole position and orientation targets
  foot_position_tolerance: 0.001  # m
  foot_orientation_tolerance: 0.01  # rad
  com_weight: 10.0                # whole_body: CoM xy target
  com_tolerance: 0.005            # m
  hand_weight: 1.0                # free hands: at their reference positions
  hand_tolerance: 0.05            # m
  hold_weight: 10.0               # holding hands: on the box faces
  hold_tolerance: 0.01            # m
  hand_orientation_weight: 1.0    # hands at their reference orientations (0: none)
  orientation_weight: 0.0         # whole_body: pelvis and torso at their reference orientations
  orientation_tolerance: 0.3      # rad
  posture_weight: 0.05            # pull of every dof towards the posture reference
  posture_memory: 0.9             # posture reference = this x (previous frame's solution moved by
                                  # the reference's motion) + (1 - this) x the reference frame
                                  # (0: the reference frame; continuity of the IK solutions)

hands:
  hold_distance: 0.05  # m, a hand holds while its reference collision-box centre is this close
                       # to the reference box (metadata object_size, else the target box)
  squeeze: 0.01        # m, the hand's surface is targeted this far inside the box face
  face_margin: 0.01    # m, the whole hand (its collision box) stays this far inside the
                       # face's edges
  min_hold_frames: 5   # shorter holds (and gaps) are dropped (filled)
  blend_frames: 10     # frames over which a hand moves to / from the face

smoothing:             # of every pass's IK solutions (ik.mode whole_body)
  window: 5            # frames of each centred moving average over qpos (1: no smoothing)
  repeat: 2            # how many times it is applied (2: a triangular window)
  posture_weight: 0.5  # then every frame is re-solved from its smoothed pose (feet, CoM, hands
                       # back on target) with this pull towards the smoothed pose

scoring:               # the feasibility score used before, between and after passes
  stance_height: 0.03  # m (dart feasibility --stance-height)
  stance_speed: 0.25   # m/s (--stance-speed)
  mu: 0.8              # foot friction coefficient (--mu)
  acceleration_window: 0.1  # s (--window)
  hand_distance: 0.05  # m, a hand touches the box within this
  max_zmp_outside: 0.02     # m, a frame is infeasible beyond this (--max-zmp-outside)
