// Contact schedules: hysteresis, flicker removal, segments, the blended corrections and the
// segment fade weights.
#include "dart/filter/contact_schedule.h"

#include <gtest/gtest.h>

namespace dart::filter {
namespace {

std::vector<bool> Flags(const std::string& s) {
  std::vector<bool> out;
  for (char c : s) out.push_back(c == '1');
  return out;
}

TEST(ContactSchedule, HysteresisKeepsStanceBetweenThresholds) {
  Eigen::VectorXd height(6), speed = Eigen::VectorXd::Zero(6);
  height << 0.04, 0.02, 0.04, 0.045, 0.06, 0.04;
  // Enters at 0.02 (< 0.03), stays while < 0.05, leaves at 0.06, does not re-enter at 0.04.
  EXPECT_EQ(HysteresisFlags(height, speed, 0.03, 0.05, 0.25, 0.4), Flags("011100"));
  speed[2] = 0.5;  // too fast to stay
  EXPECT_EQ(HysteresisFlags(height, speed, 0.03, 0.05, 0.25, 0.4), Flags("010000"));
}

TEST(ContactSchedule, CleanFlagsRemovesFlicker) {
  // A 1-frame gap is filled (min_off 3), then the 2-frame blip is dropped (min_on 3).
  EXPECT_EQ(CleanFlags(Flags("1111011110000110000"), 3, 3), Flags("1111111110000000000"));
  EXPECT_EQ(CleanFlags(Flags("0001100"), 1, 0), Flags("0001100"));
}

TEST(ContactSchedule, SegmentsAreHalfOpen) {
  const std::vector<Segment> s = Segments(Flags("0110011"));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].begin, 1);
  EXPECT_EQ(s[0].end, 3);
  EXPECT_EQ(s[1].begin, 5);
  EXPECT_EQ(s[1].end, 7);
}

TEST(ContactSchedule, BlendCorrectionsHoldsAndFades) {
  const int frames = 30;
  const std::vector<Segment> segments = {{0, 5}, {25, 30}};
  Eigen::MatrixXd corr = Eigen::MatrixXd::Zero(frames, 1);
  corr.middleRows(0, 5).setConstant(1.0);
  corr.middleRows(25, 5).setConstant(-2.0);
  const Eigen::MatrixXd b = BlendCorrections(segments, corr, 4);
  for (int t = 0; t < 5; ++t) EXPECT_DOUBLE_EQ(b(t, 0), 1.0);
  for (int t = 25; t < 30; ++t) EXPECT_DOUBLE_EQ(b(t, 0), -2.0);
  // The middle of the long gap is uncorrected; the fades are monotone and never jump by more
  // than half the step.
  for (int t = 9; t < 21; ++t) EXPECT_DOUBLE_EQ(b(t, 0), 0.0);
  for (int t = 1; t < frames; ++t) EXPECT_LT(std::abs(b(t, 0) - b(t - 1, 0)), 0.75);
  // A short gap goes straight from one correction to the next.
  const Eigen::MatrixXd c = BlendCorrections({{0, 5}, {8, 30}}, corr.setConstant(1.0), 4);
  for (int t = 0; t < frames; ++t) EXPECT_DOUBLE_EQ(c(t, 0), 1.0);
}

TEST(ContactSchedule, SegmentFadesNeverOverlapAndReachTheSegments) {
  const int frames = 30;
  // A long gap (5..20), a short one (22..25) and a tail after the last segment.
  const std::vector<Segment> segments = {{0, 5}, {20, 22}, {25, 27}};
  const FadeWeights f = SegmentFades(segments, frames, 4);
  for (int t : {0, 4, 20, 21, 25, 26}) {
    EXPECT_DOUBLE_EQ(f.w_prev[static_cast<size_t>(t)], 1.0) << t;
    EXPECT_EQ(f.next[static_cast<size_t>(t)], -1) << t;
  }
  EXPECT_EQ(f.prev[5], 0);
  EXPECT_EQ(f.next[5], 1);
  for (int t = 5; t < 20; ++t) {
    const size_t u = static_cast<size_t>(t);
    // The fades never overlap: one of the weights is zero; the gap's middle is the reference.
    EXPECT_EQ(f.w_prev[u] * f.w_next[u], 0.0) << t;
    if (t >= 9 && t < 16) {
      EXPECT_EQ(f.w_prev[u] + f.w_next[u], 0.0) << t;
    }
  }
  // Near the segment ends the weight is close to 1 (smoothstep: zero slope at the segment).
  EXPECT_GT(f.w_prev[5], 0.85);
  EXPECT_GT(f.w_next[19], 0.85);
  EXPECT_DOUBLE_EQ(f.w_prev[5], f.w_next[19]);
  // The 3-frame gap fades over one frame on each side.
  EXPECT_DOUBLE_EQ(f.w_prev[22], 0.5);
  EXPECT_DOUBLE_EQ(f.w_prev[23] + f.w_next[23], 0.0);
  EXPECT_DOUBLE_EQ(f.w_next[24], 0.5);
  // After the last segment only the fade-out.
  EXPECT_EQ(f.next[28], -1);
  EXPECT_GT(f.w_prev[27], f.w_prev[29]);
}

}  // namespace
}  // namespace dart::filter
