// LowCmd_ as the G1 takes it (facts.md): every field, the CRC, the disabled motor slots.
#include "dart/deploy/low_cmd.h"

#include <gtest/gtest.h>

#include "dart/dds/unitree_crc.h"

namespace dart::deploy {
namespace {

TEST(LowCmd, EnablesTheTwentyNineMotorsAndSetsTheCrc) {
  MotorTargets t;
  for (size_t j = 0; j < kNumMotors; ++j) {
    t.q[j] = 0.01 * static_cast<double>(j);
    t.dq[j] = -0.5;
    t.kp[j] = 40 + static_cast<double>(j);
    t.kd[j] = 2;
    t.tau[j] = 0.25;
  }
  unitree_hg::msg::dds_::LowCmd_ cmd;
  cmd.motor_cmd()[33].kp(99);  // a reused sample: stale values are cleared
  BuildLowCmd(t, 5, cmd);
  EXPECT_EQ(cmd.mode_pr(), 0);
  EXPECT_EQ(cmd.mode_machine(), 5);
  for (size_t i = 0; i < 35; ++i) {
    const auto& m = cmd.motor_cmd()[i];
    if (i < 29) {
      EXPECT_EQ(m.mode(), 1);
      EXPECT_FLOAT_EQ(m.q(), static_cast<float>(0.01 * static_cast<double>(i)));
      EXPECT_FLOAT_EQ(m.kp(), static_cast<float>(40 + i));
      EXPECT_FLOAT_EQ(m.kd(), 2.0f);
      EXPECT_FLOAT_EQ(m.dq(), -0.5f);
      EXPECT_FLOAT_EQ(m.tau(), 0.25f);
    } else {
      EXPECT_EQ(m.mode(), 0);
      EXPECT_EQ(m.kp(), 0.0f);
      EXPECT_EQ(m.kd(), 0.0f);
    }
  }
  EXPECT_TRUE(LowCmdCrcOk(cmd));
  EXPECT_EQ(cmd.crc(), dds::ComputeCrc(cmd));
  cmd.motor_cmd()[4].q(cmd.motor_cmd()[4].q() + 1e-3f);
  EXPECT_FALSE(LowCmdCrcOk(cmd)) << "a changed field no longer matches";
}

TEST(LowCmd, ReadsLowState) {
  unitree_hg::msg::dds_::LowState_ s;
  s.tick(1234);
  s.mode_machine(5);
  s.motor_state()[3].q(0.5f);
  s.motor_state()[3].dq(-1.0f);
  s.motor_state()[3].tau_est(7.0f);
  s.imu_state().quaternion() = {0.5f, 0.5f, 0.5f, 0.5f};
  s.imu_state().gyroscope() = {1, 2, 3};
  RobotState r;
  ReadLowState(s, r);
  EXPECT_EQ(r.tick, 1234u);
  EXPECT_EQ(r.mode_machine, 5);
  EXPECT_DOUBLE_EQ(r.q[3], 0.5);
  EXPECT_DOUBLE_EQ(r.dq[3], -1.0);
  EXPECT_DOUBLE_EQ(r.tau_est[3], 7.0);
  EXPECT_DOUBLE_EQ(r.quat[1], 0.5);
  EXPECT_DOUBLE_EQ(r.gyro[2], 3.0);
}

}  // namespace
}  // namespace dart::deploy
