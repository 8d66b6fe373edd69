// WbcTracker ("wbc"): the tracker that needs no training. Reset prepares the reference (stance
// schedule, CoM path, velocities and smoothed accelerations of pelvis and joints, the box's
// acceleration); Act runs the whole-body controller of dart::control on the current state:
// inverse dynamics with contact forces in friction pyramids at the stance soles' corners, CoM
// and pelvis-orientation feedback through the contact forces, and the unitree PD around the
// reference joints. While the reference holds the box and both hands touch it, the box's weight
// and inertia enter the inverse dynamics as known hand loads.
#pragma once

#include <memory>
#include <vector>

#include "dart/control/whole_body_controller.h"
#include "dart/feasibility/clip_feasibility.h"
#include "dart/filter/dynamics_filter.h"
#include "dart/tracking/tracker.h"

namespace dart::tracking {

struct WbcTrackerOptions {
  control::WbcOptions controller;
  // Accelerations of the reference are averaged over a centred window of this length (s).
  double acceleration_window = 0.1;
  // Scales the reference's joint and pelvis accelerations in the inverse dynamics (0: ignore
  // them, feedback and gravity only).
  double acceleration_scale = 1.0;
  // Stance detection when the reference has no left/right_foot_floor contact columns (the
  // feasibility score's rule: lowest sole corner below the height, slower than the speed).
  double stance_height = 0.03;
  double stance_speed = 0.25;
  // A sole's load ramps from 0 to 1 over this time after touch-down and back to 0 before
  // lift-off (0: switch at once).
  double load_ramp = 0.1;  // s
  bool hand_loads = true;  // box load on the hands while the reference holds it
  // How the hand loads are known: "model" (the box's weight and inertia shared by two gripping
  // hands, plus the grip force) or "measured" (the hand-box contact forces of the last physics
  // step, as a wrist force sensor would give them: pushing, gripping and carrying alike).
  std::string hand_forces = "model";
  // While both hands touch the box (in the reference and in physics), each presses on it with
  // this force (N) along the line from the hand to the box centre: the grip that friction needs.
  double grip_force = 30.0;
  // While the reference holds the box, the hands are driven to their reference places relative
  // to the box where it actually is, pressed this much further into it (m).
  double grip_depth = 0.02;
  // Where those places are taken from: "box" (the box where it actually is: a box that slid or
  // dropped is still gripped) or "reference" (the box where the reference has it, while the
  // reference carries it and it is off the floor: hands that carry a sagging or tilting box lift
  // it back to its reference pose; where the box is otherwise) or "path" (the box where the
  // reference has it, always: hands that push a box that lags its reference path press it on
  // towards where it should be, and leave a box that ran ahead; the pushes').
  std::string hand_anchor = "reference";
  // Correct the reference with the dynamics filter (docs/filter.md) before tracking it; the
  // rollout is still scored against the reference as given. filter_config: a YAML file (under
  // configs/ when relative) with the filter's options.
  bool filter = true;
  std::string filter_config = "filter/default.yaml";
  // With the filter: the physics starts from the filtered reference's first frame (soles flat on
  // the floor) rather than the reference's own.
  bool start_filtered = true;
  filter::FilterOptions filter_options;  // read from filter_config

  // Keys: every WbcOptions key plus acceleration_window, stance_height, stance_speed,
  // load_ramp, hand_loads, grip_force, grip_depth, hand_anchor, filter, filter_config,
  // start_filtered.
  static WbcTrackerOptions FromConfig(const Config& section);
};

// Per-step diagnostics, kept for the last rollout (dart eval --json reports summaries).
struct WbcStepLog {
  int frame = 0;
  int contact_points = 0;
  double residual_force = 0.0;   // N
  double residual_moment = 0.0;  // N m
  double ff_saturation = 0.0;
  int ff_saturation_joint = -1;
  double com_error = 0.0;  // m, measured vs reference CoM
  // The horizontal CoM error (measured - reference, after the feet anchoring) in the heading
  // frame of the pelvis: forward, left (m); the capture-point error likewise.
  Eigen::Vector2d com_error_heading = Eigen::Vector2d::Zero();
  Eigen::Vector2d cp_error_heading = Eigen::Vector2d::Zero();
  bool zmp_clamped = false;  // the balance law wanted a ZMP outside the support
  bool left_contact = false, right_contact = false;  // soles used as contacts
  bool hand_load = false;                            // box load applied on the hands
  double hand_error = 0.0;  // m, the farther hand from its box target (0: no targets)
};

class WbcTracker : public Tracker {
 public:
  WbcTracker();  // the defaults, the filter's from configs/filter/default.yaml
  explicit WbcTracker(WbcTrackerOptions options);
  std::string name() const override { return "wbc"; }
  void Reset(const motion::Clip& reference, int start_frame, const sim::Scene& scene) override;
  sim::PdCommand Act(const sim::Scene& scene, int frame) override;
  // The filtered reference when filtering (the physics starts from its feasible first frame).
  const motion::Clip* StartReference() const override {
    return options_.filter && options_.start_filtered ? &tracked_ : nullptr;
  }
  // Summary of the last rollout (means and maxima of the step log) and per-frame series.
  nlohmann::json Diagnostics() const override;

  const std::vector<WbcStepLog>& log() const { return log_; }
  // The stance schedule used (per reference frame).
  const std::vector<bool>& left_stance() const { return left_stance_; }
  const std::vector<bool>& right_stance() const { return right_stance_; }
  // The reference actually tracked in the last Reset (the filtered one when filtering).
  const motion::Clip& tracked_reference() const { return tracked_; }

 private:
  WbcTrackerOptions options_;
  std::unique_ptr<control::WholeBodyController> controller_;
  const mjModel* model_ = nullptr;  // the scene model the controller was built for
  std::vector<control::WbcReference> refs_;
  std::vector<bool> left_stance_, right_stance_, hands_on_box_;
  motion::RowMatrix box_acc_;  // T x 3 (empty without an object)
  // Per frame: the reference hands (geom centres) in the reference box's frame.
  std::vector<std::array<Eigen::Vector3d, 2>> hands_in_box_;
  motion::RowMatrix box_pos_;                 // T x 3: the reference box centre
  std::vector<Eigen::Quaterniond> box_quat_;  // per frame: the reference box orientation
  std::vector<bool> box_airborne_;            // per frame: the reference box off the floor
  double box_mass_ = 0.0;
  std::vector<WbcStepLog> log_;
  motion::Clip tracked_;
  nlohmann::json filter_report_;
};

}  // namespace dart::tracking
