#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "dart/motion/clip_io.h"
#include "dart/motion/resample.h"
#include "test_util.h"

namespace dart::motion {
namespace {

using testing::LafanCsv;

// The first line of the shared CSV, parsed here independently of the reader.
std::vector<double> FirstLine() {
  std::ifstream in(LafanCsv());
  std::string line;
  std::getline(in, line);
  std::stringstream ss(line);
  std::vector<double> v;
  std::string field;
  while (std::getline(ss, field, ',')) v.push_back(std::stod(field));
  return v;
}

TEST(LafanCsv, ReadsTheWholeWalk) {
  const Clip clip = ReadLafanCsv(LafanCsv());
  EXPECT_EQ(clip.frames(), 7146);
  EXPECT_DOUBLE_EQ(clip.fps, 30);
  const std::vector<double> first = FirstLine();
  ASSERT_EQ(first.size(), 36u);
  // xyzw in the file becomes wxyz.
  const Eigen::Vector4d q_file(first[6], first[3], first[4], first[5]);
  const Eigen::Vector4d q = clip.root_quat.row(0).transpose();
  EXPECT_LT((q - q_file.normalized()).norm(), 1e-9);
  EXPECT_NEAR(clip.root_quat(0, 0), 0.999481, 1e-4);  // w of the first frame
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(clip.root_pos(0, k), first[k]);
  for (int j = 0; j < 29; ++j) EXPECT_DOUBLE_EQ(clip.joint_pos(0, j), first[7 + j]);
  for (int t = 0; t < clip.frames(); ++t) ASSERT_NEAR(clip.RootQuat(t).norm(), 1.0, 1e-12);
  EXPECT_NEAR(clip.root_pos(0, 2), 0.7986, 1e-3);  // standing pelvis height
  EXPECT_EQ(clip.metadata.at("source_format"), "lafan1_g1_csv");
}

TEST(LafanCsv, FirstTenSecondsAt50Fps) {
  ImportOptions cut30;
  cut30.fps_out = 30;
  cut30.start_s = 0;
  cut30.end_s = 10;
  const Clip at30 = ImportClip(LafanCsv(), cut30);
  EXPECT_EQ(at30.frames(), 300);

  ImportOptions options;
  options.start_s = 0;
  options.end_s = 10;
  const Clip at50 = ImportClip(LafanCsv(), options);
  EXPECT_EQ(at50.frames(), 500);
  EXPECT_DOUBLE_EQ(at50.fps, 50);
  EXPECT_EQ(at50.metadata.at("frame_range"), "0:300");
  for (int t = 0; t < at50.frames(); ++t) ASSERT_NEAR(at50.RootQuat(t).norm(), 1.0, 1e-9);
  // Frames that fall on a 30 fps frame (every third at 50 fps = every fifth) match it exactly.
  for (int k = 0; k < 500; k += 5) {
    const int src = k / 5 * 3;
    EXPECT_LT((at50.joint_pos.row(k) - at30.joint_pos.row(src)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(at50.RootQuat(k).angularDistance(at30.RootQuat(src)), 1e-9);
  }
  // In between, frame 1 (t = 0.02 s) is 60 % of the way from frame 0 to frame 1 at 30 fps.
  for (int j = 0; j < 29; ++j) {
    EXPECT_NEAR(at50.joint_pos(1, j), 0.4 * at30.joint_pos(0, j) + 0.6 * at30.joint_pos(1, j),
                1e-12);
  }

  // --frames selects the same window.
  ImportOptions by_frames;
  by_frames.first_frame = 0;
  by_frames.last_frame = 300;
  EXPECT_EQ(ImportClip(LafanCsv(), by_frames).frames(), 500);
}

TEST(LafanCsv, FpsOverride) {
  ImportOptions options;
  options.fps_in = 60;
  options.fps_out = 60;
  options.end_s = 1.0;
  const Clip clip = ImportClip(LafanCsv(), options);
  EXPECT_DOUBLE_EQ(clip.fps, 60);
  EXPECT_EQ(clip.frames(), 60);
}

}  // namespace
}  // namespace dart::motion
