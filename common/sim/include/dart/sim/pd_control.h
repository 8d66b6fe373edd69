// Joint PD actuation with the fields of unitree_sdk2's MotorCmd_ (q, dq, tau, kp, kd):
//   tau_j = clamp(kp (q* - q) + kd (dq* - dq) + tau_ff, -effort, +effort)
// computed from the current state at EVERY physics step (dt 0.005) while one command is held for
// a control step (decimation 4: 50 Hz), as the robot's motor drivers and unitree_mujoco do. The
// torque goes to the <motor> actuators (gear 1), so the damping is explicit: kd dt over the
// joint's effective inertia must stay below about 2 (docs/robot.md).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <string>

#include "dart/robot/joint_table.h"

namespace dart::sim {

inline constexpr int kNumJoints = robot::kNumJoints;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

// One command for the 29 joints, canonical order (unitree_sdk2 motor index).
struct PdCommand {
  JointVector q = JointVector::Zero();    // target position (rad)
  JointVector dq = JointVector::Zero();   // target velocity (rad/s)
  JointVector tau = JointVector::Zero();  // feed-forward torque (N m)
  JointVector kp = JointVector::Zero();   // N m / rad
  JointVector kd = JointVector::Zero();   // N m s / rad

  // Hold `q` with the table's gains (BeyondMimic: kp = armature w^2, kd = 2 zeta armature w).
  static PdCommand Hold(const robot::JointTable& joints, const JointVector& q);
  // Hold the table's default pose with its gains.
  static PdCommand HoldDefault(const robot::JointTable& joints);
};

// The clamped PD torque for state (q, dq); `saturated` (if given) counts clamped joints.
JointVector PdTorque(const PdCommand& cmd, const JointVector& q, const JointVector& dq,
                     const JointVector& effort, int* saturated = nullptr);

// Empty string when every field is finite and the gains are >= 0; otherwise what is wrong
// ("kp[3] = -1", "q[0] = nan").
std::string ValidatePdCommand(const PdCommand& cmd);

// Maps the 29 joints onto a model's qpos/qvel/actuators and applies a command to mjData::ctrl.
class PdController {
 public:
  PdController() = default;
  explicit PdController(const robot::JointTable& joints);

  JointVector JointPositions(const mjData* d) const;
  JointVector JointVelocities(const mjData* d) const;
  // Computes the torque from d's current state, writes it to d->ctrl and returns it.
  const JointVector& Apply(const PdCommand& cmd, mjData* d);

  const JointVector& effort() const { return effort_; }
  const JointVector& last_torque() const { return last_torque_; }
  // Joints clamped at +-effort in the last Apply.
  int last_saturated() const { return last_saturated_; }

 private:
  std::array<int, kNumJoints> qpos_adr_{};
  std::array<int, kNumJoints> dof_adr_{};
  std::array<int, kNumJoints> actuator_{};
  JointVector effort_ = JointVector::Zero();
  JointVector last_torque_ = JointVector::Zero();
  int last_saturated_ = 0;
};

}  // namespace dart::sim
