#include "dart/dds/unitree_crc.h"

#include <array>
#include <cstring>

namespace dart::dds {
namespace {

constexpr uint32_t kPolynomial = 0x04C11DB7u;

constexpr std::array<uint32_t, 256> MakeTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t byte = 0; byte < 256; ++byte) {
    uint32_t crc = byte << 24;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80000000u) ? (crc << 1) ^ kPolynomial : crc << 1;
    }
    table[byte] = crc;
  }
  return table;
}

constexpr std::array<uint32_t, 256> kTable = MakeTable();

// The CRC of all words of a trivially copyable struct except the last (the crc field).
template <typename Plain>
uint32_t CrcOfPlain(const Plain& plain) {
  static_assert(sizeof(Plain) % 4 == 0);
  std::array<uint32_t, sizeof(Plain) / 4> words;
  std::memcpy(words.data(), &plain, sizeof(Plain));
  return Crc32Words(words.data(), words.size() - 1);
}

}  // namespace

uint32_t Crc32Words(const uint32_t* words, std::size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    for (int shift = 24; shift >= 0; shift -= 8) {
      const uint32_t byte = (words[i] >> shift) & 0xFFu;
      crc = (crc << 8) ^ kTable[((crc >> 24) ^ byte) & 0xFFu];
    }
  }
  return crc;
}

namespace unitree_layout {

LowCmd ToLayout(const unitree_hg::msg::dds_::LowCmd_& cmd) {
  LowCmd plain;
  std::memset(&plain, 0, sizeof(plain));
  plain.mode_pr = cmd.mode_pr();
  plain.mode_machine = cmd.mode_machine();
  for (std::size_t i = 0; i < 35; ++i) {
    const auto& m = cmd.motor_cmd()[i];
    MotorCmd& p = plain.motor_cmd[i];
    p.mode = m.mode();
    p.q = m.q();
    p.dq = m.dq();
    p.tau = m.tau();
    p.kp = m.kp();
    p.kd = m.kd();
    p.reserve = m.reserve();
  }
  for (std::size_t i = 0; i < 4; ++i) plain.reserve[i] = cmd.reserve()[i];
  plain.crc = cmd.crc();
  return plain;
}

LowState ToLayout(const unitree_hg::msg::dds_::LowState_& state) {
  LowState plain;
  std::memset(&plain, 0, sizeof(plain));
  plain.version[0] = state.version()[0];
  plain.version[1] = state.version()[1];
  plain.mode_pr = state.mode_pr();
  plain.mode_machine = state.mode_machine();
  plain.tick = state.tick();
  const auto& imu = state.imu_state();
  for (std::size_t i = 0; i < 4; ++i) plain.imu_state.quaternion[i] = imu.quaternion()[i];
  for (std::size_t i = 0; i < 3; ++i) {
    plain.imu_state.gyroscope[i] = imu.gyroscope()[i];
    plain.imu_state.accelerometer[i] = imu.accelerometer()[i];
    plain.imu_state.rpy[i] = imu.rpy()[i];
  }
  plain.imu_state.temperature = imu.temperature();
  for (std::size_t i = 0; i < 35; ++i) {
    const auto& m = state.motor_state()[i];
    MotorState& p = plain.motor_state[i];
    p.mode = m.mode();
    p.q = m.q();
    p.dq = m.dq();
    p.ddq = m.ddq();
    p.tau_est = m.tau_est();
    p.temperature[0] = m.temperature()[0];
    p.temperature[1] = m.temperature()[1];
    p.vol = m.vol();
    p.sensor[0] = m.sensor()[0];
    p.sensor[1] = m.sensor()[1];
    p.motorstate = m.motorstate();
    for (std::size_t k = 0; k < 4; ++k) p.reserve[k] = m.reserve()[k];
  }
  for (std::size_t i = 0; i < 40; ++i) plain.wireless_remote[i] = state.wireless_remote()[i];
  for (std::size_t i = 0; i < 4; ++i) plain.reserve[i] = state.reserve()[i];
  plain.crc = state.crc();
  return plain;
}

}  // namespace unitree_layout

uint32_t ComputeCrc(const unitree_hg::msg::dds_::LowCmd_& cmd) {
  return CrcOfPlain(unitree_layout::ToLayout(cmd));
}

uint32_t ComputeCrc(const unitree_hg::msg::dds_::LowState_& state) {
  return CrcOfPlain(unitree_layout::ToLayout(state));
}

void SetCrc(unitree_hg::msg::dds_::LowCmd_& cmd) { cmd.crc(ComputeCrc(cmd)); }

bool CrcMatches(const unitree_hg::msg::dds_::LowState_& state) {
  return state.crc() == ComputeCrc(state);
}

}  // namespace dart::dds
