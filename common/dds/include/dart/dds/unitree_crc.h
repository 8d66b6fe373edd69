// The unitree_sdk2 CRC of LowCmd_ / LowState_ (facts.md "Unitree G1 low-level DDS"): CRC-32 with
// polynomial 0x04C11DB7, initial value 0xFFFFFFFF, no reflection, no final XOR, over the 32-bit
// words (most significant bit first) of the in-memory C struct with natural alignment and zeroed
// padding, excluding the final crc word. The IDL classes are not that C struct, so the fields are
// copied into a plain mirror (unitree_layout), which is memcpy'd into a uint32_t array: reading
// the struct through a uint32_t* would break strict aliasing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "unitree_hg.h"

namespace dart::dds {

// Plain C mirrors of the unitree_hg structs, in the robot's memory layout.
namespace unitree_layout {

struct MotorCmd {
  uint8_t mode;
  float q, dq, tau, kp, kd;
  uint32_t reserve;
};

struct LowCmd {
  uint8_t mode_pr;
  uint8_t mode_machine;
  MotorCmd motor_cmd[35];
  uint32_t reserve[4];
  uint32_t crc;
};

struct MotorState {
  uint8_t mode;
  float q, dq, ddq, tau_est;
  int16_t temperature[2];
  float vol;
  uint32_t sensor[2];
  uint32_t motorstate;
  uint32_t reserve[4];
};

struct IMUState {
  float quaternion[4];
  float gyroscope[3];
  float accelerometer[3];
  float rpy[3];
  int16_t temperature;
};

struct LowState {
  uint32_t version[2];
  uint8_t mode_pr;
  uint8_t mode_machine;
  uint32_t tick;
  IMUState imu_state;
  MotorState motor_state[35];
  uint8_t wireless_remote[40];
  uint32_t reserve[4];
  uint32_t crc;
};

static_assert(sizeof(MotorCmd) == 28);
static_assert(sizeof(LowCmd) == 1004, "LowCmd_ is 1004 bytes on the robot");
static_assert(sizeof(MotorState) == 56);
static_assert(sizeof(IMUState) == 56);
static_assert(sizeof(LowState) == 2092, "LowState_ is 2092 bytes on the robot");

// Copies the IDL sample into its C mirror; every padding byte is zero.
LowCmd ToLayout(const unitree_hg::msg::dds_::LowCmd_& cmd);
LowState ToLayout(const unitree_hg::msg::dds_::LowState_& state);

}  // namespace unitree_layout

// CRC of n 32-bit words, each taken most significant bit first.
uint32_t Crc32Words(const uint32_t* words, std::size_t n);

// The CRC of a sample as the robot computes it (all words but the final crc word).
uint32_t ComputeCrc(const unitree_hg::msg::dds_::LowCmd_& cmd);
uint32_t ComputeCrc(const unitree_hg::msg::dds_::LowState_& state);

// Sets cmd.crc() to ComputeCrc(cmd): call last, after every other field is set.
void SetCrc(unitree_hg::msg::dds_::LowCmd_& cmd);
// True when state.crc() matches its content.
bool CrcMatches(const unitree_hg::msg::dds_::LowState_& state);

}  // namespace dart::dds
