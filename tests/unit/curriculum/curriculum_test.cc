// Goal sampling (P(b) = w_b / sum w, uniform inside the bin, deterministic per seed) and the
// curriculum YAML.
#include "dart/curriculum/curriculum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"

namespace dart::curriculum {
namespace {

using test_support::ExpectError;

std::unique_ptr<tasks::Task> Push() { return tasks::LoadTask("push"); }

CurriculumOptions Options(double wr, double we, double wf) {
  CurriculumOptions o;
  o.delta_ref = 0.02;
  o.delta_exp = 0.1;
  o.w_ref = wr;
  o.w_exp = we;
  o.w_frontier = wf;
  return o;
}

TEST(Curriculum, BeforeAnyEliteEveryGoalIsFrontierAndUniform) {
  const auto task = Push();
  Curriculum cur(*task, Options(0.1, 1.0, 0.002));
  std::mt19937_64 rng(1);
  const auto goals = cur.Sample(2000, rng);
  double mean_x = 0;
  for (const auto& g : goals) {
    EXPECT_EQ(g.zone, Zone::kFrontier);
    mean_x += g.goal[0] / 2000.0;
  }
  EXPECT_NEAR(mean_x, 1.0, 0.06);  // x uniform on [-0.5, 2.5]: mean 1.0, sd of the mean 0.019
}

TEST(Curriculum, ZoneFrequenciesFollowTheWeights) {
  const auto task = Push();
  Curriculum cur(*task, Options(0.3, 1.0, 0.01));
  for (const Eigen::Vector2d& g : {Eigen::Vector2d(1.4, 0.3), Eigen::Vector2d(1.6, -0.7)}) {
    cur.AddElite(g);
  }
  const auto p = cur.ZoneProbabilities();
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
  // Probability() of one bin is its zone's weight over the total.
  const int64_t refine_bin = cur.field().BinsIn(Zone::kRefine).front();
  EXPECT_NEAR(cur.Probability(refine_bin) * static_cast<double>(cur.counts().zone_bins[0]), p[0],
              1e-12);
  constexpr int kN = 20000;
  std::mt19937_64 rng(9);
  std::array<int, kZones> seen{};
  for (const auto& g : cur.Sample(kN, rng)) {
    ++seen[static_cast<size_t>(g.zone)];
    EXPECT_EQ(cur.field().ZoneOf(g.bin), g.zone);
    EXPECT_EQ(task->bins().BinIndex(g.goal), g.bin);  // the goal lies in its bin
  }
  for (size_t z = 0; z < kZones; ++z) {
    const double sd = std::sqrt(kN * p[z] * (1 - p[z]));
    EXPECT_NEAR(seen[z], kN * p[z], 4 * sd + 1) << ToString(static_cast<Zone>(z));
  }
}

TEST(Curriculum, GoalsAreUniformInsideTheirBin) {
  const auto task = Push();
  Curriculum cur(*task, Options(1.0, 1.0, 1.0));
  std::mt19937_64 rng(4);
  double mean = 0, var = 0;
  constexpr int kN = 20000;
  for (const auto& g : cur.Sample(kN, rng)) {
    const Eigen::VectorXd c = task->bins().Centre(g.bin);
    const double u = (g.goal[0] - c[0]) / 0.02;  // in [-0.5, 0.5)
    EXPECT_GE(u, -0.5 - 1e-9);
    EXPECT_LT(u, 0.5 + 1e-9);
    mean += u / kN;
    var += u * u / kN;
  }
  EXPECT_NEAR(mean, 0.0, 0.01);  // sd of the mean: 0.289 / sqrt(20000) = 0.002
  EXPECT_NEAR(var, 1.0 / 12.0, 0.005);
}

TEST(Curriculum, DeterministicForASeed) {
  const auto task = Push();
  Curriculum a(*task, Options(0.1, 1.0, 0.002)), b(*task, Options(0.1, 1.0, 0.002));
  for (Curriculum* c : {&a, &b}) c->AddElite(Eigen::Vector2d(1.2, 0.1));
  std::mt19937_64 r1(42), r2(42), r3(43);
  const auto s1 = a.Sample(500, r1), s2 = b.Sample(500, r2), s3 = a.Sample(500, r3);
  bool differs = false;
  for (size_t i = 0; i < s1.size(); ++i) {
    EXPECT_EQ(s1[i].goal, s2[i].goal);
    EXPECT_EQ(s1[i].bin, s2[i].bin);
    differs = differs || s1[i].bin != s3[i].bin;
  }
  EXPECT_TRUE(differs);
}

TEST(Curriculum, ZeroWeightsAreAnError) {
  const auto task = Push();
  Curriculum cur(*task, Options(1.0, 1.0, 0.0));  // no elite yet: only frontier bins, weight 0
  std::mt19937_64 rng(1);
  ExpectError([&] { cur.Sample(1, rng); }, {"every bin has weight 0", "22500 frontier"});
  EXPECT_TRUE(cur.Sample(0, rng).empty());
  cur.AddElite(Eigen::Vector2d(1.0, 0.0));
  for (const auto& g : cur.Sample(200, rng)) EXPECT_NE(g.zone, Zone::kFrontier);
}

class OptionsFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    const auto path = test_support::MakeTempDir("curriculum_options") / "c.yaml";
    std::ofstream(path) << text;
    return path.string();
  }
};

TEST_F(OptionsFile, ShippedDefaultsAndTaskOverrides) {
  const CurriculumOptions push = CurriculumOptions::LoadDefault("push");
  EXPECT_DOUBLE_EQ(push.delta_ref, 0.01);
  EXPECT_GT(push.w_exp, push.w_ref);  // explore the highest, refine smaller but not 0,
  EXPECT_GT(push.w_ref, 0.0);
  EXPECT_GT(push.w_ref, push.w_frontier);  // frontier small
  EXPECT_GT(push.w_frontier, 0.0);
  const CurriculumOptions handoff = CurriculumOptions::LoadDefault("handoff");
  EXPECT_DOUBLE_EQ(handoff.delta_ref, 0.05);
  EXPECT_DOUBLE_EQ(handoff.w_exp, push.w_exp);  // not overridden: the shared value
  const std::string f = Write("delta_ref: 0.02\ntasks: {kick: {weights: {frontier: 0.5}}}\n");
  EXPECT_DOUBLE_EQ(CurriculumOptions::Load(f, "kick").w_frontier, 0.5);
  EXPECT_DOUBLE_EQ(CurriculumOptions::Load(f, "kick").delta_ref, 0.02);
  EXPECT_DOUBLE_EQ(CurriculumOptions::Load(f, "push").w_frontier, 0.001);
}

TEST_F(OptionsFile, BadFilesNameTheKey) {
  std::string f = Write("delta_ref: 0.2\ndelta_exp: 0.1\n");
  ExpectError([&] { CurriculumOptions::Load(f, "push"); },
              {f, "delta_ref", "0 < delta_ref < delta_exp", "0.2"});
  f = Write("weights: {explore: -1}\n");
  ExpectError([&] { CurriculumOptions::Load(f, "push"); }, {f, "weights.explore"});
  f = Write("weights: {refine: 0, explore: 0, frontier: 0}\n");
  ExpectError([&] { CurriculumOptions::Load(f, "push"); }, {"at least one weight"});
  f = Write("weights: {explor: 1}\n");
  ExpectError([&] { CurriculumOptions::Load(f, "push"); },
              {"unknown key 'weights.explor'", "did you mean 'weights.explore'"});
  f = Write("tasks: {pick_plce: {delta_ref: 0.02}}\n");
  ExpectError([&] { CurriculumOptions::Load(f, "push"); },
              {"tasks.pick_plce", "did you mean 'pick_place'"});
  // A bad section of another task is still an error.
  f = Write("tasks: {kick: {delta_exp: 0.001}}\n");
  ExpectError([&] { CurriculumOptions::Load(f, "push"); }, {"tasks.kick.delta_ref"});
}

}  // namespace
}  // namespace dart::curriculum
