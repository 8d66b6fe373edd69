// The compact clip form: lossless for float32, smaller than raw float32, and clear errors on
// damaged blobs.
#include "dart/archive/clip_codec.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "archive_test_util.h"
#include "dart/motion/clip_io.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::archive {
namespace {

using test_support::ExpectError;

void ExpectFloat32Equal(const motion::RowMatrix& a, const motion::RowMatrix& b, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      ASSERT_EQ(static_cast<double>(static_cast<float>(a(i, j))), b(i, j)) << what << " " << i;
    }
  }
}

TEST(ClipCodec, RoundTripIsExactInFloat32) {
  const motion::Clip clip = testing::SmoothClip(300, 0.4);
  const motion::Clip back = DecodeClip(EncodeClip(clip), "test");
  EXPECT_EQ(back.fps, clip.fps);
  ExpectFloat32Equal(clip.root_pos, back.root_pos, "root_pos");
  ExpectFloat32Equal(clip.root_quat, back.root_quat, "root_quat");
  ExpectFloat32Equal(clip.joint_pos, back.joint_pos, "joint_pos");
  ExpectFloat32Equal(clip.object_pos, back.object_pos, "object_pos");
  ExpectFloat32Equal(clip.object_quat, back.object_quat, "object_quat");
  ExpectFloat32Equal(clip.contacts, back.contacts, "contacts");
  EXPECT_EQ(back.contact_names, clip.contact_names);
  EXPECT_EQ(back.metadata, clip.metadata);
  // Encoding what was decoded gives the same bytes.
  EXPECT_EQ(EncodeClip(back), EncodeClip(clip));
}

TEST(ClipCodec, WithoutObjectOrContacts) {
  motion::Clip clip = testing::SmoothClip(10, 0, 1, 0, /*with_box=*/false);
  clip.contacts.resize(0, 0);
  clip.contact_names.clear();
  const motion::Clip back = DecodeClip(EncodeClip(clip), "test");
  EXPECT_FALSE(back.has_object());
  EXPECT_FALSE(back.has_contacts());
  EXPECT_EQ(back.frames(), 10);
}

TEST(ClipCodec, TheSharedDemoShrinks) {
  if (!std::filesystem::exists(test_support::DemoNpz())) GTEST_SKIP() << "no shared demo";
  const motion::Clip demo = motion::ReadClipNpz(test_support::DemoNpz());
  const size_t floats = static_cast<size_t>(demo.frames()) * (3 + 4 + 29 + 3 + 4);
  const std::vector<uint8_t> blob = EncodeClip(demo);
  const double ratio = static_cast<double>(blob.size()) / (4.0 * static_cast<double>(floats));
  std::printf("shared demo: %zu bytes for %zu float32 values: %.3f of raw\n", blob.size(), floats,
              ratio);
  // Measured 0.627 of raw float32 (mocap noise keeps the low bytes random); margin to 0.72.
  EXPECT_LT(ratio, 0.72) << blob.size() << " bytes for " << floats << " floats";
  ExpectFloat32Equal(demo.joint_pos, DecodeClip(blob, "demo").joint_pos, "joint_pos");
}

TEST(ClipCodec, DamagedBlobsAreErrors) {
  std::vector<uint8_t> blob = EncodeClip(testing::SmoothClip(50));
  ExpectError([&] { DecodeClip(std::span(blob).first(5), "elite 3 rollout"); },
              {"elite 3 rollout", "not an encoded clip"});
  std::vector<uint8_t> wrong = blob;
  wrong[0] = 'X';
  ExpectError([&] { DecodeClip(wrong, "x"); }, {"not an encoded clip"});
  std::vector<uint8_t> version = blob;
  version[3] = 9;
  ExpectError([&] { DecodeClip(version, "x"); }, {"version 9"});
  std::vector<uint8_t> cut(blob.begin(), blob.end() - 20);
  ExpectError([&] { DecodeClip(cut, "x"); }, {"does not inflate"});
  std::vector<uint8_t> flipped = blob;
  flipped[blob.size() / 2] ^= 0xff;
  ExpectError([&] { DecodeClip(flipped, "x"); }, {"x:"});
}

}  // namespace
}  // namespace dart::archive
