// Tokens, noise plans and schedules of the generator (no network).
#include "dart/generator/tokens.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "dart/generator/generator.h"
#include "dart/generator/options.h"
#include "dart/test_support/expect_error.h"

namespace dart::generator {
namespace {

using test_support::ExpectError;

TEST(GeneratorTokens, GroupsSplitIntoStreams) {
  const motion::FeatureLayout with(true), without(false);
  const TokenLayout a(with, 12), b(without, 12);
  EXPECT_EQ(a.groups, 7);
  EXPECT_EQ(a.global_groups, (std::vector<int>{0, 1, 2, 5, 6}));  // root_xy..yaw, object pos/rot
  EXPECT_EQ(a.local_groups, (std::vector<int>{3, 4}));            // joints, root_tilt6d
  EXPECT_EQ(a.GlobalTokens(), 60);
  EXPECT_EQ(a.LocalTokens(), 24);
  EXPECT_EQ(b.groups, 5);
  EXPECT_EQ(b.global_groups, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(static_cast<int>(a.group_of_dim.size()), 48);
  for (int g = 0; g < a.groups; ++g) {
    const motion::GroupSpan& s = with.groups()[g];
    for (int d = 0; d < s.size; ++d) EXPECT_EQ(a.group_of_dim[s.offset + d], g);
  }
  ExpectError([&] { TokenLayout bad(with, 0); }, {"rows"});
}

TEST(GeneratorTokens, NoisePlanKeepsHistoryCleanAndRevealsFutureGroups) {
  const TokenLayout tokens(motion::FeatureLayout(true), 20);
  DiffusionOptions o;
  o.unmask_prob = 1.0;
  o.unmask_fraction = 0.3;
  o.goal_drop_prob = 0.25;
  std::mt19937_64 rng(3);
  int revealed = 0, future = 0, dropped = 0;
  const int trials = 400;
  for (int i = 0; i < trials; ++i) {
    const NoisePlan p = SampleNoisePlan(tokens, 5, 1000, o, rng);
    ASSERT_GE(p.main_level, 1);
    ASSERT_LE(p.main_level, 1000);
    dropped += p.drop_goal;
    for (int r = 0; r < tokens.rows; ++r) {
      for (int g = 0; g < tokens.groups; ++g) {
        if (r < 5) {
          ASSERT_EQ(p.level(r, g), 0);
          ASSERT_EQ(p.revealed(r, g), 0);
          continue;
        }
        ++future;
        if (p.revealed(r, g)) {
          ++revealed;
          ASSERT_LT(p.level(r, g), p.main_level);  // revealed tokens are less noised
          ASSERT_GE(p.level(r, g), 0);
        } else {
          ASSERT_EQ(p.level(r, g), p.main_level);
        }
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(revealed) / future, 0.3, 0.02);
  EXPECT_NEAR(static_cast<double>(dropped) / trials, 0.25, 0.06);

  o.unmask_prob = 0.0;
  for (int i = 0; i < 50; ++i) {
    const NoisePlan p = SampleNoisePlan(tokens, 5, 1000, o, rng);
    EXPECT_EQ(p.revealed.sum(), 0);
    EXPECT_EQ(p.level.bottomRows(15).minCoeff(), p.main_level);
  }
  ExpectError([&] { SampleNoisePlan(tokens, 20, 1000, o, rng); }, {"history 20"});
}

TEST(GeneratorTokens, CosineScheduleAndDdimLevels) {
  const std::vector<double> ab = CosineAlphaBar(1000);
  ASSERT_EQ(ab.size(), 1001u);
  EXPECT_EQ(ab[0], 1.0);
  EXPECT_LT(ab[1000], 1e-6);
  for (size_t k = 1; k < ab.size(); ++k) EXPECT_LE(ab[k], ab[k - 1]);
  EXPECT_EQ(DdimLevels(1000, 10),
            (std::vector<int>{1000, 900, 800, 700, 600, 500, 400, 300, 200, 100, 0}));
  ExpectError([] { DdimLevels(10, 11); }, {"ddim_steps"});
}

TEST(GeneratorOptions, DefaultYamlReadsAndRoundTrips) {
  const Config cfg = Config::Load(std::string(DART_SOURCE_DIR) + "/configs/generator/default.yaml");
  const GeneratorOptions o = GeneratorOptions::FromConfig(cfg);
  const GeneratorOptions d;
  EXPECT_EQ(o.history, d.history);
  EXPECT_EQ(o.model.width, d.model.width);
  EXPECT_EQ(o.diffusion.ddim_steps, 10);
  EXPECT_EQ(o.train.lr, d.train.lr);
  const GeneratorOptions back = GeneratorOptions::FromConfig(Config::Parse(o.ToYaml(), "yaml"));
  EXPECT_EQ(back.ToYaml(), o.ToYaml());
  ExpectError([] { GeneratorOptions::FromConfig(Config::Parse("model: {widht: 3}", "t")); },
              {"widht", "width"});
  ExpectError(
      [] { GeneratorOptions::FromConfig(Config::Parse("model: {width: 30, heads: 4}", "t")); },
      {"multiple"});
  ExpectError([] { GeneratorOptions::FromConfig(Config::Parse("device: tpu", "t")); }, {"device"});
}

TEST(GeneratorPlots, LossCurveAndHeatmapAreWritten) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dart_generator_plots_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  TrainReport report;
  for (int i = 1; i <= 10; ++i) {
    report.loss_steps.push_back(10 * i);
    report.losses.push_back(1.0 / i);
  }
  report.first_loss = 1.0;
  report.last_loss = 0.1;
  WriteLossCurvePng(report, dir / "loss.png", "loss");
  EXPECT_GT(std::filesystem::file_size(dir / "loss.png"), 1000u);
  const Eigen::MatrixXd att = Eigen::MatrixXd::Constant(2, 3, 1.0 / 3);
  WriteAttentionPng(att, {"a", "b"}, {"x", "y", "z"}, dir / "att.png", "att");
  EXPECT_GT(std::filesystem::file_size(dir / "att.png"), 1000u);
  ExpectError(
      [&] {
        WriteAttentionPng(att, {"a"}, {"x", "y", "z"}, dir / "bad.png", "t");
      },
      {"2x3 values for 1 row"});
  ExpectError([&] { WriteLossCurvePng(report, dir / "missing_dir" / "loss.png", "t"); },
              {"cannot write"});
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dart::generator
