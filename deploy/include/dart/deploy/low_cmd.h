// LowCmd_ as the G1 takes it (facts.md "Unitree G1 low-level DDS"): mode_pr 0 (pitch/roll ankle
// and waist), mode_machine copied from the robot's LowState, motors 0..28 enabled (mode 1) with
// q, dq, kp, kd, tau, motors 29..34 disabled (mode 0, everything 0), the CRC set last. And the
// robot's view of itself from LowState_, copied into fixed arrays (no allocation).
#pragma once

#include <array>
#include <cstdint>

#include "unitree_hg.h"

namespace dart::deploy {

inline constexpr int kNumMotors = 29;      // the G1's 29 joints, unitree_sdk2 motor order
inline constexpr int kNumMotorSlots = 35;  // LowCmd_/LowState_ carry 35
inline constexpr int kNumLegMotors = 15;   // legs 0..11 and waist 12..14

using MotorArray = std::array<double, kNumMotors>;

// One command for the 29 joints.
struct MotorTargets {
  MotorArray q{}, dq{}, kp{}, kd{}, tau{};
};

// Fills `cmd` (every field, so a reused sample carries nothing stale) and sets its CRC.
void BuildLowCmd(const MotorTargets& targets, uint8_t mode_machine,
                 unitree_hg::msg::dds_::LowCmd_& cmd);

// True when cmd's CRC matches its content (the guard before every write).
bool LowCmdCrcOk(const unitree_hg::msg::dds_::LowCmd_& cmd);

// What the deploy reads from one LowState_.
struct RobotState {
  uint32_t tick = 0;
  uint8_t mode_machine = 0;
  MotorArray q{}, dq{}, tau_est{};
  std::array<double, 4> quat{1, 0, 0, 0};  // IMU, w x y z
  std::array<double, 3> gyro{};            // rad/s, body frame
};

// Copies a LowState_ into `out` (no allocation).
void ReadLowState(const unitree_hg::msg::dds_::LowState_& state, RobotState& out);

}  // namespace dart::deploy
