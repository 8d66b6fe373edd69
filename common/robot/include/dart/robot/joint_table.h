// The G1's 29 actuated joints as one table read from the MuJoCo model: order and names from the
// actuators, limits from jnt_range, effort from actuator_ctrlrange, armature from dof_armature,
// velocity limits and motor classes from <custom>, the default pose from keyframe "default" (or,
// in a scene without that key, from the numeric default_joint_pos).
// Gains follow BeyondMimic: kp = armature w^2, kd = 2 zeta armature w (w = 2 pi 10 Hz, zeta 2).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dart::robot {

inline constexpr int kNumJoints = 29;
inline constexpr double kNaturalFrequencyHz = 10.0;
inline constexpr double kDampingRatio = 2.0;
// Action convention: target q = default q + scale a, scale = kActionScaleFactor effort / kp.
inline constexpr double kActionScaleFactor = 0.25;

// The canonical joint order (unitree_sdk2 motor indices 0..28, MuJoCo qpos after the free joint,
// BeyondMimic and LAFAN1 CSV columns): the one list in the project. The model must name its
// actuators in this order (JointTable::FromModel checks it); files are mapped onto it by name.
inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "left_hip_pitch_joint",      "left_hip_roll_joint",        "left_hip_yaw_joint",
    "left_knee_joint",           "left_ankle_pitch_joint",     "left_ankle_roll_joint",
    "right_hip_pitch_joint",     "right_hip_roll_joint",       "right_hip_yaw_joint",
    "right_knee_joint",          "right_ankle_pitch_joint",    "right_ankle_roll_joint",
    "waist_yaw_joint",           "waist_roll_joint",           "waist_pitch_joint",
    "left_shoulder_pitch_joint", "left_shoulder_roll_joint",   "left_shoulder_yaw_joint",
    "left_elbow_joint",          "left_wrist_roll_joint",      "left_wrist_pitch_joint",
    "left_wrist_yaw_joint",      "right_shoulder_pitch_joint", "right_shoulder_roll_joint",
    "right_shoulder_yaw_joint",  "right_elbow_joint",          "right_wrist_roll_joint",
    "right_wrist_pitch_joint",   "right_wrist_yaw_joint"};
const std::array<std::string_view, kNumJoints>& CanonicalJointNames();

struct JointInfo {
  std::string name;
  int index = 0;      // 0..28, canonical order
  int joint_id = -1;  // MuJoCo joint id
  int qpos_adr = -1;  // into mjData::qpos
  int dof_adr = -1;   // into mjData::qvel / qfrc_*
  int actuator_id = -1;
  double lower = 0.0;       // rad
  double upper = 0.0;       // rad
  double effort = 0.0;      // N m, symmetric torque limit
  double velocity = 0.0;    // rad/s
  double armature = 0.0;    // kg m^2 (reflected rotor inertia)
  double kp = 0.0;          // N m / rad
  double kd = 0.0;          // N m s / rad
  double default_q = 0.0;   // rad, keyframe "default"
  std::string motor_class;  // 5020, 7520-14, 7520-22, 4010, 2x5020

  // kActionScaleFactor * effort / kp (rad per unit action).
  double ActionScale() const { return kActionScaleFactor * effort / kp; }
};

class JointTable {
 public:
  // Reads the table from a compiled model; `source` (the file) names the model in errors.
  // Throws dart::Error if the actuators are not the 29 canonical joints in order, or if a custom
  // field or the "default" keyframe is missing or malformed.
  static JointTable FromModel(const mjModel* m, const std::string& source);

  int size() const { return static_cast<int>(joints_.size()); }
  const JointInfo& operator[](int i) const { return joints_.at(static_cast<size_t>(i)); }
  std::vector<JointInfo>::const_iterator begin() const { return joints_.begin(); }
  std::vector<JointInfo>::const_iterator end() const { return joints_.end(); }

  // Index 0..28 of a joint name; throws dart::Error naming the nearest valid name.
  int IndexOf(const std::string& name) const;
  std::optional<int> Find(const std::string& name) const;
  const JointInfo& Get(const std::string& name) const { return (*this)[IndexOf(name)]; }

  std::vector<std::string> Names() const;
  Eigen::VectorXd DefaultQ() const;
  Eigen::VectorXd Kp() const;
  Eigen::VectorXd Kd() const;
  Eigen::VectorXd Effort() const;
  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  Eigen::VectorXd ActionScale() const;

 private:
  std::vector<JointInfo> joints_;
};

}  // namespace dart::robot
