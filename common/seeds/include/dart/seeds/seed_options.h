// Options of the seed demonstrations (seed_maker.h), read from YAML: configs/seeds/default.yaml
// documents every key, docs/seeds.md the keyframe scripts they parameterise.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/filter/filter_options.h"

namespace dart::seeds {

// The walking gait: footsteps of at most step_length (m) each, feet parallel at step_width,
// ZMP preview control on the cart-table model for the CoM.
struct GaitOptions {
  double step_length = 0.3;      // m, largest advance of the gait centre per step
  double step_width = 0.0;       // m, lateral distance of the soles; 0: as in the default pose
  double double_support = 0.15;  // s, ZMP moves to the next stance sole
  double single_support = 0.35;  // s, one foot swings
  double swing_height = 0.05;    // m, swing-foot clearance (sine profile)
  double weight_shift = 0.3;     // s, ZMP from the middle to the first stance sole (and back)
  double preview_time = 1.6;     // s, preview window of the ZMP preview controller
};

// Whole-body IK of every frame (dart::kinematics::WholeBodyIk) and its tolerances.
struct SeedIkOptions {
  int max_iterations = 200;
  double foot_weight = 1000.0;
  double foot_position_tolerance = 2e-3;     // m
  double foot_orientation_tolerance = 1e-2;  // rad
  double com_weight = 100.0;
  double com_tolerance = 5e-3;        // m, CoM x-y
  double com_height_weight = 1.0;     // CoM height (the crouch), a preference
  double com_height_tolerance = 0.3;  // m
  double hand_weight = 10.0;          // hands on the box
  double hand_tolerance = 0.02;       // m, hands on the box
  double free_hand_weight = 0.3;      // hands away from the box, towards their default place
  double free_hand_tolerance = 0.25;  // m
  double pelvis_weight = 0.1;         // pelvis upright at the heading
  // Pelvis towards the script's hinge pitch (bending over the box from the hips): the
  // weight reached at the full hinge (blended in with it).
  double hinge_weight = 2.0;
  double palm_orientation_weight = 0.0;  // palms towards their default orientation (a preference)
  // The posture term pulls towards the previous frame's solution (continuity), moved by
  // default_pull (fraction) towards the default pose.
  double posture_weight = 0.02;
  double default_pull = 0.05;
};

// The robot and the box.
struct BodyOptions {
  double crouch = 0.10;       // m, CoM lowered for reaching the box on the floor
  double push_crouch = 0.08;  // m, CoM lowered while pushing
  // m above the floor: hands on the side faces at this height (the box centre's: no gravity
  // torque about the line between the palms)
  double grasp_height = 0.15;
  double push_height = 0.28;   // m above the floor: hands on the rear face at this height
  double push_spread = 0.09;   // m, hands this far left / right of the rear face's centre
  double hand_offset = 0.0;    // m, palm site outside the face (hand half-thickness - squeeze)
  double reach = 0.4;          // m, gait centre to box centre when the hands are on it
  double carry_height = 0.75;  // m, box centre height while carried (pick-and-place)
  double carry_reach = 0.36;   // m, gait centre to box centre while carried
  double lean = 0.04;          // m, ZMP moved towards the toes while reaching low
  double hinge = 1.0;          // rad, pelvis pitched forward while reaching low (hip hinge)
  double push_hinge = 0.8;     // rad, pelvis pitched forward while pushing
  double pregrasp = 0.08;      // m, palms this far outside the face half-way in / out
};

// The phases' durations (s) and distances (m) of the keyframe scripts.
struct ScriptOptions {
  double stand = 0.2;         // s, still at the start
  double approach = 0.0;      // m, walked towards the box before reaching (0: none)
  double reach = 0.8;         // s, crouch and hands to the box
  double grip = 0.2;          // s, hands held on the box before it moves
  double lift = 0.8;          // s, box from the floor to the carry / presenting pose
  double lower = 1.0;         // s, box back to the floor
  double release = 1.0;       // s, hands off the box and back up
  double push_release = 0.7;  // s, push: hands off the rear face and back up
  // s, pick-and-place: the carry walk starts this long before the lift ends, and the lowering
  // this long before the walk ends (at most lift and lower)
  double carry_overlap = 0.7;
  double settle = 0.5;        // s, still at the end
  double present_hold = 1.0;  // s, hand-off: box held at the goal at the end
  // Hand-off: the fraction of the lift during which the box only rises before it also moves
  // towards its presenting place (0: straight from the floor to the goal).
  double present_rise = 0.3;
  // Kick: the right foot swings back, strikes the rear face fast enough for the box to slide to
  // the goal on the floor's friction (launch speed v0 = sqrt(2 mu g D), mu the box's friction,
  // D the goal distance), follows through and returns; the box slides along a straight line
  // decelerating at mu g (docs/seeds.md).
  double kick_back = 0.5;          // s, foot swings back
  double kick_return = 0.6;        // s, foot back to its place
  double kick_backswing = 0.15;    // m, how far back the foot swings
  double kick_height = 0.06;       // m, sole height at the strike
  double kick_standoff = 0.06;     // m, toe to rear face before the kick
  double kick_foot_yaw = 0.0;      // rad, the kicking sole turns toes-out by this (0: toe kick)
  double kick_speed_ratio = 0.95;  // foot speed at contact / the box's launch speed v0
  double kick_follow = 0.2;        // m, the strike goes on this far past the contact point
};

// The default seed goals: per seed task a list of pairs in the form its script declares
// (dart/seeds/seed_scripts.h: push, kick, pick_place: distance from the seed origin (m) and angle
// (deg, 0 = the x axis / start heading); handoff: height and distance).
struct DefaultGoals {
  std::map<std::string, std::vector<Eigen::Vector2d>> by_task;
  // The task's pairs (empty for a task without any).
  const std::vector<Eigen::Vector2d>& Of(const std::string& task) const;
};

// A task's gait, body and script: the shared ones with the task's overrides applied.
struct TaskPhases {
  GaitOptions gait;
  BodyOptions body;
  ScriptOptions script;
};

struct SeedOptions {
  double fps = 50.0;
  GaitOptions gait;  // shared by every task, unless tasks.<task> overrides a key
  SeedIkOptions ik;
  BodyOptions body;
  ScriptOptions script;
  DefaultGoals goals;
  // Per seed task: gait, body and script with its overrides (tasks.<task>.{gait,body,script} and
  // the built-in ones) applied; filled for every seed task by FromConfig.
  std::map<std::string, TaskPhases> tasks;
  // Run the dynamics filter (dart::filter::FilterReference, `filter_config`) over the IK clip.
  bool filter = true;
  std::string filter_config;     // "" = configs/filter/default.yaml
  double goal_tolerance = 0.03;  // m: the clip's achieved goal must be this close to the goal
  int goal_iterations = 5;       // hand-off: re-solves that correct the presenting distance

  // Reads every key (all optional, defaults as above); throws dart::Error naming the file and
  // the key for a bad value or an unknown key.
  static SeedOptions FromConfig(const Config& section);
  // These options with the task's gait, body and script (its overrides applied).
  SeedOptions ForTask(const std::string& task) const;
  // configs/seeds/default.yaml, or `path` when not empty.
  static SeedOptions Load(const std::string& path = "");
};

}  // namespace dart::seeds
