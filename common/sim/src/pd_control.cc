#include "dart/sim/pd_control.h"

#include <fmt/format.h>

#include <cmath>

namespace dart::sim {

PdCommand PdCommand::Hold(const robot::JointTable& joints, const JointVector& q) {
  PdCommand cmd;
  cmd.q = q;
  for (int i = 0; i < kNumJoints; ++i) {
    cmd.kp[i] = joints[i].kp;
    cmd.kd[i] = joints[i].kd;
  }
  return cmd;
}

PdCommand PdCommand::HoldDefault(const robot::JointTable& joints) {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = joints[i].default_q;
  return Hold(joints, q);
}

JointVector PdTorque(const PdCommand& cmd, const JointVector& q, const JointVector& dq,
                     const JointVector& effort, int* saturated) {
  JointVector tau = cmd.kp.cwiseProduct(cmd.q - q) + cmd.kd.cwiseProduct(cmd.dq - dq) + cmd.tau;
  int clamped = 0;
  for (int i = 0; i < kNumJoints; ++i) {
    if (tau[i] > effort[i]) {
      tau[i] = effort[i];
      ++clamped;
    } else if (tau[i] < -effort[i]) {
      tau[i] = -effort[i];
      ++clamped;
    }
  }
  if (saturated) *saturated = clamped;
  return tau;
}

std::string ValidatePdCommand(const PdCommand& cmd) {
  const std::array<std::pair<const char*, const JointVector*>, 5> fields = {
      {{"q", &cmd.q}, {"dq", &cmd.dq}, {"tau", &cmd.tau}, {"kp", &cmd.kp}, {"kd", &cmd.kd}}};
  for (const auto& [name, v] : fields) {
    for (int i = 0; i < kNumJoints; ++i) {
      const double x = (*v)[i];
      if (!std::isfinite(x)) return fmt::format("{}[{}] = {}", name, i, x);
      if ((v == &cmd.kp || v == &cmd.kd) && x < 0) return fmt::format("{}[{}] = {}", name, i, x);
    }
  }
  return "";
}

PdController::PdController(const robot::JointTable& joints) {
  for (int i = 0; i < kNumJoints; ++i) {
    qpos_adr_[static_cast<size_t>(i)] = joints[i].qpos_adr;
    dof_adr_[static_cast<size_t>(i)] = joints[i].dof_adr;
    actuator_[static_cast<size_t>(i)] = joints[i].actuator_id;
    effort_[i] = joints[i].effort;
  }
}

JointVector PdController::JointPositions(const mjData* d) const {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = d->qpos[qpos_adr_[static_cast<size_t>(i)]];
  return q;
}

JointVector PdController::JointVelocities(const mjData* d) const {
  JointVector dq;
  for (int i = 0; i < kNumJoints; ++i) dq[i] = d->qvel[dof_adr_[static_cast<size_t>(i)]];
  return dq;
}

const JointVector& PdController::Apply(const PdCommand& cmd, mjData* d) {
  last_torque_ = PdTorque(cmd, JointPositions(d), JointVelocities(d), effort_, &last_saturated_);
  for (int i = 0; i < kNumJoints; ++i) d->ctrl[actuator_[static_cast<size_t>(i)]] = last_torque_[i];
  return last_torque_;
}

}  // namespace dart::sim
