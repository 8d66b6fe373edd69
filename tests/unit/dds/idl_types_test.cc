// The wire types: exact type names (unitree_sdk2 compatibility), struct layout and the CRC.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "archivePubSubTypes.h"
#include "dart/dds/unitree_crc.h"
#include "evalPubSubTypes.h"
#include "goalPubSubTypes.h"
#include "modelPubSubTypes.h"
#include "motionPubSubTypes.h"
#include "pipelinePubSubTypes.h"
#include "statusPubSubTypes.h"
#include "unitree_hgPubSubTypes.h"

namespace dart::dds {
namespace {

namespace hg = unitree_hg::msg::dds_;

TEST(IdlTypes, UnitreeTypeNamesMatchUnitreeSdk2) {
  EXPECT_EQ(hg::LowCmd_PubSubType().getName(), std::string("unitree_hg::msg::dds_::LowCmd_"));
  EXPECT_EQ(hg::LowState_PubSubType().getName(), std::string("unitree_hg::msg::dds_::LowState_"));
  EXPECT_EQ(hg::MotorCmd_PubSubType().getName(), std::string("unitree_hg::msg::dds_::MotorCmd_"));
  EXPECT_EQ(hg::MotorState_PubSubType().getName(),
            std::string("unitree_hg::msg::dds_::MotorState_"));
  EXPECT_EQ(hg::IMUState_PubSubType().getName(), std::string("unitree_hg::msg::dds_::IMUState_"));
  // No keys on the robot's types.
  EXPECT_FALSE(hg::LowCmd_::isKeyDefined());
  EXPECT_FALSE(hg::LowState_::isKeyDefined());
}

TEST(IdlTypes, UnitreeArraySizes) {
  hg::LowCmd_ cmd;
  hg::LowState_ state;
  EXPECT_EQ(cmd.motor_cmd().size(), 35u);
  EXPECT_EQ(cmd.reserve().size(), 4u);
  EXPECT_EQ(state.motor_state().size(), 35u);
  EXPECT_EQ(state.wireless_remote().size(), 40u);
  EXPECT_EQ(state.version().size(), 2u);
  EXPECT_EQ(state.imu_state().quaternion().size(), 4u);
  EXPECT_EQ(state.motor_state()[0].temperature().size(), 2u);
  // CDR aligns to the stream, not per struct: motor_cmd[0].mode directly follows the two
  // octets, so the wire form is 1000 bytes while the C struct the CRC covers is 1004.
  EXPECT_EQ(hg::LowCmd_::getCdrSerializedSize(cmd), 1000u);
}

TEST(IdlTypes, DartTypeNamesAndKeys) {
  EXPECT_EQ(dart::msg::ServiceStatusPubSubType().getName(),
            std::string("dart::msg::ServiceStatus"));
  EXPECT_EQ(dart::msg::PipelineCommandPubSubType().getName(),
            std::string("dart::msg::PipelineCommand"));
  EXPECT_EQ(dart::msg::PipelineStatePubSubType().getName(),
            std::string("dart::msg::PipelineState"));
  EXPECT_EQ(dart::msg::GoalBatchPubSubType().getName(), std::string("dart::msg::GoalBatch"));
  EXPECT_EQ(dart::msg::MotionClipPubSubType().getName(), std::string("dart::msg::MotionClip"));
  EXPECT_EQ(dart::msg::EvalJobPubSubType().getName(), std::string("dart::msg::EvalJob"));
  EXPECT_EQ(dart::msg::EvalResultPubSubType().getName(), std::string("dart::msg::EvalResult"));
  EXPECT_EQ(dart::msg::ArchiveStatsPubSubType().getName(), std::string("dart::msg::ArchiveStats"));
  EXPECT_EQ(dart::msg::ModelUpdatePubSubType().getName(), std::string("dart::msg::ModelUpdate"));
  EXPECT_TRUE(dart::msg::ServiceStatus::isKeyDefined());
  EXPECT_TRUE(dart::msg::EvalJob::isKeyDefined());
  EXPECT_TRUE(dart::msg::EvalResult::isKeyDefined());
  EXPECT_TRUE(dart::msg::EvalAck::isKeyDefined());
  EXPECT_EQ(dart::msg::EvalAckPubSubType().getName(), std::string("dart::msg::EvalAck"));
  EXPECT_FALSE(dart::msg::GoalBatch::isKeyDefined());
  EXPECT_FALSE(dart::msg::GoalRequest::isKeyDefined());
  EXPECT_FALSE(dart::msg::TrainRequest::isKeyDefined());
  // Keyed by task and by model kind: keep-last 1 per task and per kind for late readers.
  EXPECT_TRUE(dart::msg::ArchiveStats::isKeyDefined());
  EXPECT_TRUE(dart::msg::ModelUpdate::isKeyDefined());
}

// The archive's summary carries coverage with its three counts (docs/curriculum.md) through CDR.
TEST(IdlTypes, ArchiveStatsCarriesCoverageCounts) {
  dart::msg::ArchiveStats stats;
  stats.task("pick_place");
  stats.bins_total(120000);
  stats.target_bins(120000);
  stats.covered_bins(151);
  stats.occupied_bins(4);
  stats.coverage(151.0 / 120000.0);
  stats.out_of_grid(3);
  dart::msg::ArchiveStatsPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&stats)());
  ASSERT_TRUE(type.serialize(&stats, &payload));
  dart::msg::ArchiveStats back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back.task(), "pick_place");
  EXPECT_EQ(back.target_bins(), 120000u);
  EXPECT_EQ(back.covered_bins(), 151u);
  EXPECT_EQ(back.occupied_bins(), 4u);
  EXPECT_DOUBLE_EQ(back.coverage(), 151.0 / 120000.0);
  EXPECT_EQ(back.out_of_grid(), 3u);
}

// Reference CRC written independently of the library: bit by bit over a byte buffer, each
// byte most significant bit first (CRC-32/MPEG-2).
uint32_t ReferenceCrc(const std::vector<uint8_t>& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (uint8_t byte : bytes) {
    for (int bit = 7; bit >= 0; --bit) {
      const bool in = ((byte >> bit) & 1u) != 0;
      const bool top = (crc & 0x80000000u) != 0;
      crc <<= 1;
      if (in != top) crc ^= 0x04C11DB7u;
    }
  }
  return crc;
}

// The words of a struct as bytes, each word big-endian (how the robot's CRC consumes them).
template <typename Plain>
std::vector<uint8_t> WordBytesBigEndian(const Plain& plain, std::size_t words) {
  std::vector<uint32_t> w(sizeof(Plain) / 4);
  std::memcpy(w.data(), &plain, sizeof(Plain));
  std::vector<uint8_t> bytes;
  for (std::size_t i = 0; i < words; ++i) {
    for (int shift = 24; shift >= 0; shift -= 8) bytes.push_back((w[i] >> shift) & 0xFFu);
  }
  return bytes;
}

TEST(UnitreeCrc, ReferenceImplementationIsCrc32Mpeg2) {
  const std::string check = "123456789";
  EXPECT_EQ(ReferenceCrc(std::vector<uint8_t>(check.begin(), check.end())), 0x0376E6E7u);
}

TEST(UnitreeCrc, StructSizes) {
  EXPECT_EQ(sizeof(unitree_layout::LowCmd), 1004u);
  EXPECT_EQ(sizeof(unitree_layout::LowState), 2092u);
  EXPECT_EQ(offsetof(unitree_layout::LowCmd, motor_cmd), 4u);
  EXPECT_EQ(offsetof(unitree_layout::LowCmd, crc), 1000u);
  EXPECT_EQ(offsetof(unitree_layout::LowState, imu_state), 16u);
  EXPECT_EQ(offsetof(unitree_layout::LowState, crc), 2088u);
}

TEST(UnitreeCrc, Crc32WordsKnownAnswer) {
  // One word 0x31323334 = bytes "1234" MSB first.
  const uint32_t word = 0x31323334u;
  EXPECT_EQ(Crc32Words(&word, 1), ReferenceCrc({'1', '2', '3', '4'}));
  EXPECT_EQ(Crc32Words(nullptr, 0), 0xFFFFFFFFu);
}

TEST(UnitreeCrc, LowCmdMatchesReference) {
  hg::LowCmd_ cmd;
  cmd.mode_pr(0);
  cmd.mode_machine(5);
  for (std::size_t i = 0; i < 35; ++i) {
    auto& m = cmd.motor_cmd()[i];
    m.mode(i < 29 ? 1 : 0);
    m.q(0.01f * static_cast<float>(i));
    m.dq(-0.5f);
    m.tau(0.25f * static_cast<float>(i % 3));
    m.kp(40.18f);
    m.kd(2.558f);
  }
  cmd.reserve()[2] = 0xDEADBEEFu;
  SetCrc(cmd);
  const auto plain = unitree_layout::ToLayout(cmd);
  EXPECT_EQ(plain.mode_machine, 5);
  EXPECT_FLOAT_EQ(plain.motor_cmd[7].q, 0.07f);
  EXPECT_EQ(cmd.crc(), ReferenceCrc(WordBytesBigEndian(plain, 250)));
  // Changing a field changes the CRC.
  hg::LowCmd_ other = cmd;
  other.motor_cmd()[28].q(other.motor_cmd()[28].q() + 0.001f);
  EXPECT_NE(ComputeCrc(other), cmd.crc());
  // Padding bytes are zero: mode_machine sits at byte 1, motor_cmd[0].mode at byte 4.
  uint8_t bytes[1004];
  std::memcpy(bytes, &plain, sizeof(bytes));
  EXPECT_EQ(bytes[2], 0);
  EXPECT_EQ(bytes[3], 0);
  EXPECT_EQ(bytes[5], 0);
}

TEST(UnitreeCrc, LowStateMatchesReference) {
  hg::LowState_ state;
  state.version()[0] = 1;
  state.tick(123456);
  state.imu_state().quaternion()[0] = 1.0f;
  state.imu_state().temperature(41);
  for (std::size_t i = 0; i < 35; ++i) {
    state.motor_state()[i].q(0.1f * static_cast<float>(i));
    state.motor_state()[i].temperature()[1] = static_cast<int16_t>(30 + i);
  }
  state.wireless_remote()[39] = 0xAB;
  const auto plain = unitree_layout::ToLayout(state);
  state.crc(ReferenceCrc(WordBytesBigEndian(plain, 522)));
  EXPECT_TRUE(CrcMatches(state));
  state.tick(123457);
  EXPECT_FALSE(CrcMatches(state));
}

}  // namespace
}  // namespace dart::dds
