// motion::Clip <-> dart::msg::MotionClip: the round trip, the checks on the way in, and a long
// converted clip crossing real DDS participants intact.
#include "dart/wire/clip_message.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/motion/clip_io.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/synthetic_clip.h"
#include "dart/test_support/test_domain.h"
#include "evalPubSubTypes.h"

namespace dart::wire {
namespace {

using test_support::ExpectError;

using test_support::ExpectSameClip;
using test_support::TestClip;

TEST(ClipMessage, RoundTripKeepsEveryArrayAndTheMetadata) {
  for (const bool object : {false, true}) {
    for (const bool contacts : {false, true}) {
      const motion::Clip clip = TestClip(37, object, contacts);
      const dart::msg::MotionClip m = ToMessage(clip);
      EXPECT_EQ(m.num_frames(), 37u);
      EXPECT_EQ(m.num_joints(), 29u);
      EXPECT_EQ(m.joint_pos().size(), 37u * 29u);
      EXPECT_EQ(m.object_pos().size(), object ? 37u * 3u : 0u);
      EXPECT_EQ(m.contacts().size(), contacts ? 37u * 4u : 0u);
      const motion::Clip back = FromMessage(m, "test");
      ExpectSameClip(clip, back);
      EXPECT_TRUE(ToMessage(back) == m);
    }
  }
}

TEST(ClipMessage, SharedDemoComesBackWithinFloat32) {
  const motion::Clip demo = motion::ReadClip(test_support::DemoNpz());
  const motion::Clip back = FromMessage(ToMessage(demo), "demo");
  ASSERT_EQ(back.frames(), demo.frames());
  ASSERT_TRUE(back.has_object());
  // float32 keeps about 7 digits: positions of a few metres to 1e-6 m, angles to 1e-6 rad.
  EXPECT_LT((back.root_pos - demo.root_pos).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((back.joint_pos - demo.joint_pos).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((back.root_quat - demo.root_quat).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((back.object_pos - demo.object_pos).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(back.metadata, demo.metadata);
  EXPECT_FALSE(back.has_bodies());  // body poses are recomputed by receivers, not sent
}

TEST(ClipMessage, RejectsMessagesThatDoNotHoldWhatTheyClaim) {
  const dart::msg::MotionClip good = ToMessage(TestClip(10, true, true));
  auto bad = [&](const std::function<void(dart::msg::MotionClip&)>& edit,
                 const std::vector<std::string>& fragments) {
    dart::msg::MotionClip m = good;
    edit(m);
    ExpectError([&] { FromMessage(m, "job 7 clip"); }, fragments);
  };
  bad([](auto& m) { m.num_frames(0); }, {"job 7 clip", "0 frames"});
  bad([](auto& m) { m.num_frames(4'000'000'000u); }, {"frames, more than"});
  bad([](auto& m) { m.num_frames(11); }, {"root_pos has 30 values, expected 11 frames x 3"});
  bad([](auto& m) { m.num_joints(23); }, {"23 joints, expected the G1's 29"});
  bad([](auto& m) { m.fps(0); }, {"frame rate 0"});
  bad([](auto& m) { m.fps(NAN); }, {"frame rate"});
  bad([](auto& m) { m.joint_pos().pop_back(); }, {"joint_pos has 289 values"});
  bad([](auto& m) { m.object_quat().clear(); }, {"object_quat has 0 values"});
  bad([](auto& m) { m.contact_names().pop_back(); }, {"contacts has 40 values"});
  bad([](auto& m) { m.contact_names().clear(); }, {"40 contact values without contact names"});
  bad([](auto& m) { m.contact_names(std::vector<std::string>(65, "c")); }, {"65 contact names"});
  bad([](auto& m) { m.joint_pos()[5] = INFINITY; }, {"non-finite"});
  bad(
      [](auto& m) {
        m.root_quat()[0] = m.root_quat()[1] = m.root_quat()[2] = m.root_quat()[3] = 0;
      },
      {"zero quaternion"});
  bad([](auto& m) { m.metadata_json("{not json"); }, {"metadata_json is not JSON"});
  bad([](auto& m) { m.metadata_json("[1, 2]"); }, {"not a JSON object"});
  bad([](auto& m) { m.metadata_json(R"({"goal": 3})"); }, {"metadata 'goal' is not a string"});
  bad([](auto& m) { m.metadata_json(R"({"object_size": "big"})"); }, {"object_size"});
}

// The longest clip a stitched generator run makes by default (sample.max_frames 1500, 30 s):
// 282 KB as a MotionClip with the object and four contact columns, fragmented by Fast DDS.
TEST(ClipMessage, LongClipCrossesDdsIntact) {
  auto writer_side = dds::testing::LoopbackParticipant("writer");
  auto reader_side = dds::testing::LoopbackParticipant("reader");
  dds::Subscriber<dart::msg::EvalJobPubSubType> sub(reader_side, dds::topics::kEvalJobs,
                                                    dds::TopicClass::kWork);
  dds::Publisher<dart::msg::EvalJobPubSubType> pub(writer_side, dds::topics::kEvalJobs,
                                                   dds::TopicClass::kWork);
  ASSERT_TRUE(pub.WaitForReaders(1, std::chrono::milliseconds(10000)));

  const motion::Clip clip = TestClip(1500, true, true);
  dart::msg::EvalJob job;
  job.job_id("run/g0/i0/e0/c1");
  job.worker_id("evaluator-0");
  job.task("pick_place");
  job.attempt(2);
  job.goal({0.3, -0.9});
  job.clip(ToMessage(clip));
  const size_t bytes = dart::msg::EvalJob::getCdrSerializedSize(job);
  EXPECT_GT(bytes, 280'000u);  // 1500 frames x 47 floats x 4 bytes = 282 KB
  pub.Write(job);

  ASSERT_TRUE(sub.WaitForData(std::chrono::milliseconds(10000)));
  auto got = sub.Take();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->job_id(), job.job_id());
  EXPECT_EQ(got->worker_id(), job.worker_id());
  EXPECT_EQ(got->attempt(), 2u);
  EXPECT_EQ(got->goal(), job.goal());
  ExpectSameClip(clip, FromMessage(got->clip(), "received"));
}

}  // namespace
}  // namespace dart::wire
