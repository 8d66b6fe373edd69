#include "dart/deploy/low_cmd.h"

#include "dart/dds/unitree_crc.h"

namespace dart::deploy {

void BuildLowCmd(const MotorTargets& targets, uint8_t mode_machine,
                 unitree_hg::msg::dds_::LowCmd_& cmd) {
  cmd.mode_pr(0);
  cmd.mode_machine(mode_machine);
  auto& motors = cmd.motor_cmd();
  for (int i = 0; i < kNumMotorSlots; ++i) {
    auto& m = motors[static_cast<size_t>(i)];
    if (i < kNumMotors) {
      const auto j = static_cast<size_t>(i);
      m.mode(1);
      m.q(static_cast<float>(targets.q[j]));
      m.dq(static_cast<float>(targets.dq[j]));
      m.kp(static_cast<float>(targets.kp[j]));
      m.kd(static_cast<float>(targets.kd[j]));
      m.tau(static_cast<float>(targets.tau[j]));
    } else {
      m.mode(0);
      m.q(0);
      m.dq(0);
      m.kp(0);
      m.kd(0);
      m.tau(0);
    }
    m.reserve(0);
  }
  cmd.reserve().fill(0);
  dds::SetCrc(cmd);
}

bool LowCmdCrcOk(const unitree_hg::msg::dds_::LowCmd_& cmd) {
  return dds::ComputeCrc(cmd) == cmd.crc();
}

void ReadLowState(const unitree_hg::msg::dds_::LowState_& state, RobotState& out) {
  out.tick = state.tick();
  out.mode_machine = state.mode_machine();
  const auto& motors = state.motor_state();
  for (size_t j = 0; j < kNumMotors; ++j) {
    out.q[j] = motors[j].q();
    out.dq[j] = motors[j].dq();
    out.tau_est[j] = motors[j].tau_est();
  }
  const auto& imu = state.imu_state();
  for (size_t i = 0; i < 4; ++i) out.quat[i] = imu.quaternion()[i];
  for (size_t i = 0; i < 3; ++i) out.gyro[i] = imu.gyroscope()[i];
}

}  // namespace dart::deploy
