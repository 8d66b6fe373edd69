#include "dart/deploy/policy_streamer.h"

#include <mujoco/mujoco.h>

#include <cmath>

#include "dart/core/error.h"
#include "dart/robot/joint_table.h"

namespace dart::deploy {
namespace {

constexpr double kPolicyHz = 50.0;

double Heading(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q.normalized().toRotationMatrix().col(0);
  return std::atan2(x.y(), x.x());
}

}  // namespace

PolicyStreamer::PolicyStreamer(policy::MlpPolicy policy, const motion::Clip& clip,
                               const mjModel* model)
    : policy_(std::move(policy)), model_(model) {
  if (policy_.observation_set() != policy::ObservationSet::kNoStateEstimation) {
    Fail(
        "deploy: the policy reads the '{}' observation; on the robot only no_state_estimation "
        "can be built (no state estimator: no anchor position, no base linear velocity)",
        policy::ToString(policy_.observation_set()));
  }
  if (std::abs(clip.fps - kPolicyHz) > 1e-9) {
    Fail("deploy: the clip runs at {} fps; the policy acts at {} Hz (dart import --fps 50)",
         clip.fps, kPolicyHz);
  }
  original_ = policy::ReferenceTrack(clip, model);
  reference_ = original_;
  const int free = [&] {
    for (int j = 0; j < model->njnt; ++j) {
      if (model->jnt_type[j] == mjJNT_FREE) return j;
    }
    Fail("deploy: the robot model has no free joint");
  }();
  free_qpos_ = model->jnt_qposadr[free];
  for (auto name : robot::kJointNames) {
    const int id = mj_name2id(model, mjOBJ_JOINT, std::string(name).c_str());
    if (id < 0) Fail("deploy: the robot model has no joint '{}'", name);
    joint_qpos_.push_back(model->jnt_qposadr[id]);
  }
  torso_ = mj_name2id(model, mjOBJ_BODY, policy::kAnchorBody);
  if (torso_ < 0) Fail("deploy: the robot model has no body '{}'", policy::kAnchorBody);
  data_ = mj_makeData(model);
  obs_.assign(static_cast<size_t>(policy_.observation_size()), 0.0f);
  action_.assign(static_cast<size_t>(policy_.action_size()), 0.0f);
}

PolicyStreamer::~PolicyStreamer() {
  if (data_) mj_deleteData(data_);
}

Eigen::Quaterniond PolicyStreamer::AnchorQuat(const RobotState& state) {
  for (int i = 0; i < 3; ++i) data_->qpos[free_qpos_ + i] = 0;
  for (int i = 0; i < 4; ++i) data_->qpos[free_qpos_ + 3 + i] = state.quat[static_cast<size_t>(i)];
  for (size_t j = 0; j < joint_qpos_.size(); ++j) data_->qpos[joint_qpos_[j]] = state.q[j];
  mj_kinematics(model_, data_);
  const double* q = data_->xquat + static_cast<ptrdiff_t>(4) * torso_;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

void PolicyStreamer::Start(const RobotState& state) {
  yaw_ = Heading(AnchorQuat(state)) - Heading(original_.anchor_quat(0));
  reference_ = original_;  // a copy of the same size: no allocation
  reference_.RotateYaw(yaw_);
  std::fill(action_.begin(), action_.end(), 0.0f);
  steps_ = 0;
  last_frame_ = -1;
}

void PolicyStreamer::Step(int frame, const RobotState& state) {
  snapshot_.anchor_quat = AnchorQuat(state);
  snapshot_.base_ang_vel = Eigen::Vector3d(state.gyro[0], state.gyro[1], state.gyro[2]);
  for (int j = 0; j < sim::kNumJoints; ++j) {
    snapshot_.q[j] = state.q[static_cast<size_t>(j)];
    snapshot_.dq[j] = state.dq[static_cast<size_t>(j)];
  }
  policy::BuildObservation(policy_.observation_set(), reference_, frame, snapshot_,
                           policy_.default_q(), action_, obs_);
  policy_.Act(obs_, action_);
  const sim::PdCommand cmd = policy_.Command(action_);
  for (size_t j = 0; j < kNumMotors; ++j) {
    const int i = static_cast<int>(j);
    held_.q[j] = cmd.q[i];
    held_.dq[j] = 0;
    held_.kp[j] = cmd.kp[i];
    held_.kd[j] = cmd.kd[i];
    held_.tau[j] = 0;
  }
  ++steps_;
}

void PolicyStreamer::Targets(double t, const RobotState& state, MotorTargets& out) {
  // The step whose command moves the robot towards frame + 1 (the rollout's convention: the
  // command held during the step from frame f - 1 to f targets frame f).
  const int frame = static_cast<int>(std::floor(t * kPolicyHz + 1e-9)) + 1;
  if (frame != last_frame_) {
    Step(frame, state);
    last_frame_ = frame;
  }
  out = held_;
}

}  // namespace dart::deploy
