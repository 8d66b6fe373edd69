// Clip sources of the deploy: a clip file, an elite of a real run archive (SQLite) by id, the
// best elite nearest a goal, and clear errors for what does not fit.
#include <gtest/gtest.h>

#include "../archive/archive_test_util.h"
#include "dart/archive/archive.h"
#include "dart/deploy/reference.h"
#include "dart/motion/clip_io.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"

namespace dart::deploy {
namespace {

using archive::testing::Result;
using archive::testing::SmoothClip;

archive::Entry Elite(const std::string& job, const motion::Clip& rollout,
                     const motion::Clip* reference, int64_t bin, std::vector<double> goal,
                     double fitness) {
  archive::Entry e;
  e.result = Result(job, "kick");
  e.result.elite = true;
  e.result.bin = bin;
  e.result.achieved_goal = std::move(goal);
  e.result.fitness = fitness;
  e.result.zone = curriculum::Zone::kExplore;
  e.rollout = &rollout;
  e.reference = reference;
  return e;
}

TEST(ClipSource, ElitesById_NearestGoal_AndClipFiles) {
  const auto dir = test_support::MakeTempDir("deploy_clip_source");
  const motion::Clip roll_a = SmoothClip(20, 0.0), ref_a = SmoothClip(30, 0.5);
  const motion::Clip roll_b = SmoothClip(40, 1.0), roll_c = SmoothClip(50, 2.0);
  std::vector<int64_t> ids;
  {
    archive::Archive a = archive::Archive::Open(dir / "archive.sqlite");
    ids.push_back(a.Insert(Elite("a", roll_a, &ref_a, 1, {1.0, 0.0}, 0.4)).elite_id);
    ids.push_back(a.Insert(Elite("b", roll_b, nullptr, 2, {2.0, 0.0}, 0.3)).elite_id);
    ids.push_back(a.Insert(Elite("c", roll_c, nullptr, 2, {2.0, 0.0}, 0.6)).elite_id);
  }
  ClipSource by_id{dir, ids[0], {}, ""};
  const LoadedClip a = LoadClipSource(by_id);
  EXPECT_EQ(a.clip.frames(), 30) << "an elite streams its reference";
  EXPECT_NE(a.description.find("reference"), std::string::npos) << a.description;
  // Nearest goal: b and c tie at (2, 0); c has the higher fitness.
  const LoadedClip c = LoadClipSource({dir, std::nullopt, {1.8, 0.1}, ""});
  EXPECT_EQ(c.clip.frames(), 50) << c.description;
  EXPECT_NE(c.description.find("rollout"), std::string::npos);

  test_support::ExpectError([&] { LoadClipSource({dir, 999, {}, ""}); }, {"no elite 999"});
  test_support::ExpectError(
      [&] {
        LoadClipSource({dir, std::nullopt, {}, ""});
      },
      {"exactly one of --elite ID or --goal"});
  test_support::ExpectError(
      [&] {
        LoadClipSource({dir, std::nullopt, {1, 2, 3}, ""});
      },
      {"3 values"});
  test_support::ExpectError(
      [&] {
        LoadClipSource({dir, std::nullopt, {1, 0}, "push"});
      },
      {"no elites of task push"});
  const auto file = dir / "clip.npz";
  motion::WriteClipNpz(roll_b, file);
  EXPECT_EQ(LoadClipSource({file, std::nullopt, {}, ""}).clip.frames(), 40);
  test_support::ExpectError([&] { LoadClipSource({file, 1, {}, ""}); }, {"need a run folder"});
  test_support::ExpectError(
      [&] {
        LoadClipSource({dir / "none.npz", std::nullopt, {}, ""});
      },
      {"does not exist"});
}

}  // namespace
}  // namespace dart::deploy
