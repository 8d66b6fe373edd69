// The tracking policy on the robot (issue 21): while the deploy streams, the policy (the
// `no_state_estimation` observation: what the G1's IMU and encoders give, no state estimator)
// acts at 50 Hz on the streamed clip and its joint targets are held between its steps, at the
// policy's own gains (its kp / kd, dq* = 0, no feed-forward), as in training.
//
// The observation from a LowState: the pelvis IMU's orientation and angular velocity (body
// frame), the joints' positions and velocities; the robot's anchor (torso_link) orientation by
// forward kinematics of the waist on the robot's model from the IMU's orientation. The reference's
// heading is turned onto the robot's at Start (the IMU's yaw is arbitrary), as
// HybridRobotics/motion_tracking_controller does. No allocation after construction.
#pragma once

#include <memory>
#include <vector>

#include "dart/deploy/low_cmd.h"
#include "dart/motion/clip.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy/observation.h"

struct mjModel_;
typedef struct mjModel_ mjModel;
struct mjData_;
typedef struct mjData_ mjData;

namespace dart::deploy {

class PolicyStreamer {
 public:
  // Throws dart::Error for a policy of another observation set than no_state_estimation, a clip
  // not at the policy's 50 Hz, or a model without the G1's joints or torso_link. `model` must
  // outlive the streamer.
  PolicyStreamer(policy::MlpPolicy policy, const motion::Clip& clip, const mjModel* model);
  ~PolicyStreamer();
  PolicyStreamer(const PolicyStreamer&) = delete;
  PolicyStreamer& operator=(const PolicyStreamer&) = delete;

  // The stream begins with the robot in `state`: the heading alignment, the last action zeroed.
  void Start(const RobotState& state);
  // The command at `t` seconds into the stream: a new policy step when t reaches the next 50 Hz
  // step, else the held targets of the last one.
  void Targets(double t, const RobotState& state, MotorTargets& out);

  int steps() const { return steps_; }            // policy steps since Start
  double heading_offset() const { return yaw_; }  // rad, applied to the reference at Start
  const policy::MlpPolicy& policy() const { return policy_; }

 private:
  // The robot's anchor orientation (world, the IMU's frame) from its state.
  Eigen::Quaterniond AnchorQuat(const RobotState& state);
  void Step(int frame, const RobotState& state);

  policy::MlpPolicy policy_;
  policy::ReferenceTrack reference_, original_;
  const mjModel* model_;
  mjData* data_ = nullptr;
  int free_qpos_ = 0, torso_ = 0;
  std::vector<int> joint_qpos_;
  double yaw_ = 0;
  int steps_ = 0, last_frame_ = -1;
  policy::RobotSnapshot snapshot_;
  std::vector<float> obs_, action_;
  MotorTargets held_{};
};

}  // namespace dart::deploy
