// Options of the dynamics filter (dynamics_filter.h), read from YAML (configs/filter/default.yaml
// documents every key; docs/filter.md explains the stages).
#pragma once

#include <string>

#include "dart/core/config.h"
#include "dart/feasibility/clip_feasibility.h"

namespace dart::filter {

// Stage 1: which frames a foot is in stance, and how its pose is cleaned.
struct StanceOptions {
  // Hysteresis: a foot enters stance when its lowest sole corner is below enter_height and its
  // sole moves slower than enter_speed horizontally; it stays in stance while below exit_height
  // and slower than exit_speed (exit >= enter).
  double enter_height = 0.03;  // m
  double exit_height = 0.05;   // m
  double enter_speed = 0.25;   // m/s
  double exit_speed = 0.4;     // m/s
  // The speed is that of the lowest sole corner (as dart feasibility measures it) or, with
  // fastest_corner, of the fastest corner (stricter: a foot pivoting on one corner is swing).
  bool fastest_corner = false;
  int min_stance_frames = 5;     // shorter stance segments are dropped (swing)
  int min_swing_frames = 3;      // shorter swings between two stances are merged into stance
  bool anchor_mean = true;       // stance xy/yaw: segment mean (true) or its first frame (false)
  int blend_frames = 8;          // swing frames over which a stance correction fades out / in
  double swing_clearance = 0.0;  // m, a swing foot's lowest sole corner stays at or above this
  // A frame whose reference sole is tilted (roll/pitch) by more than this is not stance (heel
  // strike, toe-off): flattening it would ask more of the ankles than their joint limits allow
  // and make the IK jump between solutions.
  double max_tilt = 0.25;  // rad
  // A stance sole is flattened only as far as the ankle pitch and roll joints reach from their
  // reference angles (ankle_margin inside their limits); the rest of the reference tilt is kept
  // and the sole's lowest corner is put on the floor.
  bool ankle_limited = true;
  double ankle_margin = 0.02;  // rad
};

// Stage 2: the ZMP target.
struct ZmpOptions {
  double support_margin = 0.02;  // m, the support polygon is shrunk by this
  int smooth_frames = 5;         // centred moving-average window of the ZMP correction (1: none)
  // A frame's correction (target - ZMP) is clipped to this length before smoothing: where the
  // vertical force nearly vanishes the ZMP is metres away, and its correction would make the CoM
  // target jump.
  double max_correction = 0.1;  // m
};

// Stage 3: the preview controller (dart::balance::PreviewParams) and the iterations.
struct PreviewOptions {
  double preview_time = 1.6;  // s
  double qe = 1.0;
  double r = 1e-6;
  double com_height = 0.0;  // m; 0: the mean CoM height of the clip
  int iterations = 3;       // preview + IK passes
  // Each pass applies this fraction of its CoM offset (1: the full Kajita correction).
  double gain = 1.0;
  // The CoM xy target stays within this of the reference CoM (the iterations cannot run away
  // where the IK cannot follow).
  double max_com_shift = 0.1;  // m
};

// Whole-body IK weights (per squared residual unit, m or rad) and tolerances.
struct IkWeights {
  // false (default): whole-body IK with a CoM xy target; true: the CoM offset moves the pelvis
  // (root x, y and orientation locked there, the legs reach the cleaned feet, the arms the
  // hands). pelvis_shift was measured worse on the demo (docs/filter.md).
  bool pelvis_shift = false;
  bool lock_waist = false;  // pelvis_shift: the waist stays at the reference
  int max_iterations = 200;
  double foot_weight = 100.0;
  double foot_position_tolerance = 1e-3;     // m
  double foot_orientation_tolerance = 1e-2;  // rad
  double com_weight = 10.0;
  double com_tolerance = 5e-3;           // m
  double hand_weight = 1.0;              // free hands at their reference positions
  double hand_tolerance = 0.05;          // m
  double hold_weight = 10.0;             // holding hands on the box faces
  double hold_tolerance = 0.01;          // m
  double hand_orientation_weight = 1.0;  // hands at their reference orientations (0: none)
  // Whole-body mode: pelvis and torso at their reference orientations (0: none, the posture
  // term decides).
  double orientation_weight = 0.0;
  double orientation_tolerance = 0.3;  // rad
  double posture_weight = 0.05;
  // Continuity: the posture reference of frame t is posture_memory x (the previous frame's
  // solution moved by the reference's motion from t-1 to t) + (1 - posture_memory) x the
  // reference frame (0: the reference frame alone). It keeps the IK on one solution branch.
  double posture_memory = 0.9;
};

// Stage 4: hands on the box.
struct HandOptions {
  // A hand holds when its reference collision-geom centre is within this of the reference box
  // (the clip's metadata object_size when present, otherwise the target box).
  double hold_distance = 0.05;  // m
  double squeeze = 0.01;        // m, the hand surface is targeted this far inside the face
  double face_margin = 0.01;    // m, the whole hand stays this far inside the face's edges
  int min_hold_frames = 5;      // shorter holds are dropped
  int blend_frames = 10;        // frames over which the hand moves to / from the face
};

// Smoothing of each pass's IK solutions (whole-body mode): `repeat` centred moving averages of
// `window` frames over the joint trajectories (and the root), then every frame re-solved from
// its smoothed pose (posture reference = the smoothed pose, `posture_weight`) so that the
// feet, CoM and hands are back on their targets. It removes the single-frame jumps the IK makes
// where a target is at the edge of its reach (e.g. an ankle at its limit).
struct SmoothingOptions {
  int window = 5;  // frames (1: no smoothing)
  int repeat = 2;
  double posture_weight = 0.5;
};

struct FilterOptions {
  bool clean_feet = true;    // stage 1
  bool correct_zmp = true;   // stages 2-3
  bool hands_on_box = true;  // stage 4
  StanceOptions stance;
  ZmpOptions zmp;
  PreviewOptions preview;
  IkWeights ik;
  HandOptions hands;
  SmoothingOptions smoothing;
  // How the filter scores (before, after and between passes): dart feasibility's options.
  feasibility::FeasibilityOptions scoring;

  // Reads every key (all optional, defaults as above); throws dart::Error naming the file and
  // the key for a bad value or an unknown key.
  static FilterOptions FromConfig(const Config& section);
};

}  // namespace dart::filter
