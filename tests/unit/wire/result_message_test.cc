// archive::ResultRecord (+ clips) <-> EvalResult, zones and sources <-> their enums, goals, and
// the checkpoint bytes of a ModelUpdate with their SHA-256.
#include "dart/wire/result_message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/model_message.h"

namespace dart::wire {
namespace {

using test_support::ExpectError;

motion::Clip Short() {
  motion::Clip c;
  c.root_pos = motion::RowMatrix::Zero(3, 3);
  c.root_quat = motion::RowMatrix::Zero(3, 4);
  c.root_quat.col(0).setOnes();
  c.joint_pos = motion::RowMatrix::Constant(3, 29, 0.25);
  return c;
}

archive::ResultRecord Record() {
  archive::ResultRecord r;
  r.job_id = "run/g1/i2/e1/c0007";
  r.attempt = 2;
  r.worker = "run/evaluator-1";
  r.task = "pick_place";
  r.tracker = "wbc";
  r.requested_goal = {1.5, -0.25};
  r.achieved_goal = {1.25, -0.5};
  r.zone = curriculum::Zone::kExplore;
  r.fitness = 0.125;
  r.product = 0.125;
  r.gate = 1;
  r.terms = {0.5, 0.75, 1, 0.875, 0.9375, 0.625, 0.5};
  r.fell = false;
  r.tracked_s = 4.5;
  r.clip_s = 4.5;
  r.generation = 1;
  r.iteration = 2;
  r.generator_version = 3;
  r.tracker_version = 0;
  r.wall_s = 2.25;
  return r;
}

TEST(ResultMessage, RoundTripKeepsEveryFieldTheArchiveNeeds) {
  const archive::ResultRecord r = Record();
  const motion::Clip rollout = Short(), reference = Short();
  const ResultWithClips back =
      FromMessage(ToMessage(r, archive::EliteSource::kGenerated, &rollout, &reference));
  const archive::ResultRecord& b = back.record;
  EXPECT_EQ(b.job_id, r.job_id);
  EXPECT_EQ(b.attempt, 2);
  EXPECT_EQ(b.worker, r.worker);
  EXPECT_EQ(b.task, r.task);
  EXPECT_EQ(b.tracker, r.tracker);
  EXPECT_EQ(b.requested_goal, r.requested_goal);
  EXPECT_EQ(b.achieved_goal, r.achieved_goal);
  EXPECT_EQ(b.zone, r.zone);
  EXPECT_EQ(b.fitness, r.fitness);
  EXPECT_EQ(b.product, r.product);
  EXPECT_EQ(b.gate, r.gate);
  EXPECT_EQ(b.terms, r.terms);
  EXPECT_EQ(b.tracked_s, r.tracked_s);
  EXPECT_EQ(b.generation, 1);
  EXPECT_EQ(b.iteration, 2);
  EXPECT_EQ(b.generator_version, 3);
  EXPECT_EQ(b.wall_s, r.wall_s);
  EXPECT_TRUE(b.evaluated);
  EXPECT_EQ(back.source, archive::EliteSource::kGenerated);
  ASSERT_TRUE(back.rollout && back.reference);
  EXPECT_EQ(back.rollout->joint_pos, rollout.joint_pos);
  // Without clips and for every zone and source.
  for (const auto zone :
       {std::optional<curriculum::Zone>(), std::optional(curriculum::Zone::kRefine),
        std::optional(curriculum::Zone::kFrontier)}) {
    archive::ResultRecord z = r;
    z.zone = zone;
    EXPECT_EQ(FromMessage(ToMessage(z, archive::EliteSource::kSeed, nullptr, nullptr)).record.zone,
              zone);
  }
  for (const auto source : {archive::EliteSource::kSeed, archive::EliteSource::kGenerated,
                            archive::EliteSource::kImported}) {
    EXPECT_EQ(FromMessage(ToMessage(r, source, nullptr, nullptr)).source, source);
  }
  EXPECT_FALSE(FromMessage(ToMessage(r, archive::EliteSource::kSeed, nullptr, nullptr)).rollout);
}

TEST(ResultMessage, RejectsResultsTheArchiveCannotTrust) {
  archive::ResultRecord r = Record();
  r.achieved_goal[1] = NAN;
  ExpectError([&] { FromMessage(ToMessage(r, archive::EliteSource::kSeed, nullptr, nullptr)); },
              {"result of job run/g1/i2/e1/c0007", "achieved_goal", "non-finite"});
  r = Record();
  r.terms[3] = INFINITY;
  ExpectError([&] { FromMessage(ToMessage(r, archive::EliteSource::kSeed, nullptr, nullptr)); },
              {"non-finite"});
  r = Record();
  r.job_id = "";
  ExpectError([&] { FromMessage(ToMessage(r, archive::EliteSource::kSeed, nullptr, nullptr)); },
              {"without a job id"});
  r = Record();
  dart::msg::EvalResult m = ToMessage(r, archive::EliteSource::kSeed, nullptr, nullptr);
  m.rollout().push_back(ToMessage(Short()));
  m.rollout()[0].num_frames(4);
  ExpectError([&] { FromMessage(m); }, {"rollout", "root_pos has 9 values"});
}

TEST(GoalMessage, RoundTripAndChecks) {
  curriculum::SampledGoal g;
  g.goal = Eigen::Vector2d(0.5, -1.25);
  g.bin = 1234;
  g.zone = curriculum::Zone::kRefine;
  const curriculum::SampledGoal back = GoalFromMessage(ToMessage(g), 2, "goal 3");
  EXPECT_EQ(back.goal, g.goal);
  EXPECT_EQ(back.bin, 1234);
  EXPECT_EQ(back.zone, curriculum::Zone::kRefine);
  ExpectError([&] { GoalFromMessage(ToMessage(g), 3, "goal 3"); },
              {"goal 3", "2 values, the goal space has 3 axes"});
  dart::msg::Goal bad = ToMessage(g);
  bad.goal()[0] = NAN;
  ExpectError([&] { GoalFromMessage(bad, 2, "goal 4"); }, {"goal 4", "non-finite"});
}

TEST(ModelMessage, Sha256OfKnownInputs) {
  // FIPS 180-2 test vectors.
  EXPECT_EQ(Sha256Hex(std::vector<uint8_t>{}),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string abc = "abc";
  EXPECT_EQ(Sha256Hex(reinterpret_cast<const uint8_t*>(abc.data()), abc.size()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(ModelMessage, BytesAreCheckedBeforeTheyAreWritten) {
  const auto dir = test_support::MakeTempDir("wire_model");
  const auto src = dir / "gen.pt";
  {
    std::ofstream out(src, std::ios::binary);
    for (int i = 0; i < 100000; ++i) out.put(static_cast<char>(i * 7));
  }
  dart::msg::ModelUpdate u;
  u.version(4);
  SetModelBytes(src, u);
  EXPECT_EQ(u.bytes().size(), 100000u);
  WriteVerifiedModel(u, dir / "copy" / "gen_v4.pt");
  EXPECT_EQ(ReadFileBytes(dir / "copy" / "gen_v4.pt"), u.bytes());
  u.bytes()[500] ^= 1;  // one flipped bit
  ExpectError([&] { WriteVerifiedModel(u, dir / "bad.pt"); },
              {"model update 4", "does not match the announced"});
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.pt"));
}

}  // namespace
}  // namespace dart::wire
