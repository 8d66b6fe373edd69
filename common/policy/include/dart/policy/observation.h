// The tracking policy's actor observation (issue 21), in the layout of BeyondMimic / mjlab's G1
// tracking task (facts.md "BeyondMimic / mjlab tracking"), so that a policy trained here reads
// what theirs reads:
//   command (the reference's joint positions 29 and velocities 29), motion_anchor_pos_b (3),
//   motion_anchor_ori_b (6), base_lin_vel (3), base_ang_vel (3), joint_pos (29, relative to the
//   default pose), joint_vel (29), actions (29, the last action)  = 160 values.
// The anchor is torso_link; "_b" is the robot's anchor frame; the 6D orientation is the first two
// columns of the rotation matrix, row-major (r00, r01, r10, r11, r20, r21); base velocities are
// the pelvis's in its own frame. Three sets:
//   kBeyondMimic        exactly those 160 values;
//   kNoStateEstimation  without motion_anchor_pos_b and base_lin_vel (154): what the real robot
//                       gives without a state estimator (the maintainers' advice for contact-rich
//                       motions);
//   kHorizon            kBeyondMimic plus the paper's actor inputs: a 5-step reference horizon
//                       (joint positions and the anchor pose of frames t+1..t+5 in the robot's
//                       anchor frame, 5 x 38) and the object pose in that frame (9): 359 values.
// No noise is added here (training adds it).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/sim/scene.h"

namespace dart::policy {

enum class ObservationSet { kBeyondMimic, kNoStateEstimation, kHorizon };

inline constexpr int kHorizonSteps = 5;
inline constexpr const char* kAnchorBody = "torso_link";

const char* ToString(ObservationSet set);
// "beyondmimic", "no_state_estimation", "horizon"; throws dart::Error naming `what` otherwise.
ObservationSet ParseObservationSet(const std::string& name, const std::string& what);

// One named block of the observation, in order (the names BeyondMimic's exporter writes).
struct ObservationTerm {
  std::string name;
  int size = 0;
};
std::vector<ObservationTerm> ObservationTerms(ObservationSet set);
int ObservationSize(ObservationSet set);

// The 6D orientation of a rotation: first two columns, row-major.
void Rotation6D(const Eigen::Matrix3d& r, double* out6);

// The reference side of the observation, computed once per clip: joint positions and their
// central-difference velocities, and the anchor's world pose per frame by forward kinematics on
// the scene's model.
class ReferenceTrack {
 public:
  ReferenceTrack() = default;
  // Throws dart::Error when the clip has no frames or the wrong number of joints. The anchor by
  // forward kinematics on `model` (the scene's, or the robot's MJCF on the deploy).
  ReferenceTrack(const motion::Clip& clip, const sim::Scene& scene);
  ReferenceTrack(const motion::Clip& clip, const mjModel* model);

  int frames() const { return static_cast<int>(q_.rows()); }
  // Frame t clamped to [0, frames - 1].
  int Clamp(int t) const;
  // Rows of the clip (no copy: BuildObservation reads them every control step).
  motion::RowMatrix::ConstRowXpr q(int t) const { return q_.row(Clamp(t)); }
  motion::RowMatrix::ConstRowXpr dq(int t) const { return dq_.row(Clamp(t)); }
  Eigen::Vector3d anchor_pos(int t) const { return anchor_pos_.row(Clamp(t)).transpose(); }
  Eigen::Quaterniond anchor_quat(int t) const;
  // Turns the reference's anchor poses by `yaw` (rad) about the world z axis through the origin:
  // the deploy aligns the reference's heading with the robot's at the start of a stream.
  void RotateYaw(double yaw);

 private:
  motion::RowMatrix q_, dq_, anchor_pos_, anchor_quat_;
};

// The robot's side of the observation: what a scene holds, or what the real robot's LowState
// gives (IMU and encoders; then the anchor's position and the base's linear velocity are unknown
// and only kNoStateEstimation can be built).
struct RobotSnapshot {
  Eigen::Vector3d anchor_pos = Eigen::Vector3d::Zero();             // world
  Eigen::Quaterniond anchor_quat = Eigen::Quaterniond::Identity();  // world
  Eigen::Vector3d base_lin_vel = Eigen::Vector3d::Zero();           // pelvis, in its own frame
  Eigen::Vector3d base_ang_vel = Eigen::Vector3d::Zero();           // pelvis, in its own frame
  sim::JointVector q = sim::JointVector::Zero(), dq = sim::JointVector::Zero();
  bool has_box = false;  // the box pose (kHorizon's object term; zeros without)
  Eigen::Vector3d box_pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond box_quat = Eigen::Quaterniond::Identity();
};
RobotSnapshot Snapshot(const sim::Scene& scene);

// Writes the observation of `set` for control step `frame` (the reference frame the command
// targets) into `out` (ObservationSize(set) values). `last_action` is the policy's previous
// output (zeros after Reset); joint positions are observed relative to `default_q`.
void BuildObservation(ObservationSet set, const ReferenceTrack& reference, int frame,
                      const RobotSnapshot& robot, const sim::JointVector& default_q,
                      std::span<const float> last_action, std::span<float> out);
// The same from a scene (its joint table's default pose).
void BuildObservation(ObservationSet set, const ReferenceTrack& reference, int frame,
                      const sim::Scene& scene, std::span<const float> last_action,
                      std::span<float> out);

}  // namespace dart::policy
