// The seeds panel as a library (dart/seeds/seed_panel.h), without the binary: its grids and one
// kick made, tracked by the real wbc tracker in MuJoCo and scored.
#include "dart/seeds/seed_panel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/render/panel_figure.h"
#include "dart/tasks/task_registry.h"

namespace dart::seeds {
namespace {

namespace fs = std::filesystem;

PanelGridOptions Grid(std::vector<double> distances, std::vector<double> angles,
                      std::vector<double> heights = {}) {
  PanelGridOptions o;
  o.distances = std::move(distances);
  o.angles = std::move(angles);
  o.heights = std::move(heights);
  return o;
}

TEST(SeedPanel, GridsFollowTheScriptsGoalForm) {
  const auto kick = tasks::LoadTask("kick");
  EXPECT_EQ(PanelGrid(*kick, {}).size(), 18u);  // 6 distances x 3 angles
  const auto grid = PanelGrid(*kick, Grid({1.2, 1.8}, {0}));
  ASSERT_EQ(grid.size(), 2u);
  EXPECT_EQ(grid[1], Eigen::Vector2d(1.8, 0.0));
  const auto handoff = tasks::LoadTask("handoff");
  EXPECT_EQ(PanelGrid(*handoff, {}).size(), 9u);  // 3 heights x 3 distances
  EXPECT_THROW(PanelGrid(*handoff, Grid({}, {0})), Error);
  EXPECT_THROW(PanelGrid(*kick, Grid({}, {}, {1.0})), Error);
}

TEST(SeedPanel, MakesTracksAndScoresAKick) {
  const auto task = tasks::LoadTask("kick");
  const robot::RobotModel robot = robot::RobotModel::Load();
  const std::unique_ptr<tracking::Tracker> tracker = tracking::MakeTracker("wbc");
  const fitness::FitnessFunction fit(
      fitness::FitnessOptions::Load(ConfigPath("fitness/default.yaml").string()));
  const SeedPanel p = RunSeedPanel(*task, SeedOptions::Load(), PanelGrid(*task, Grid({1.5}, {0})),
                                   *tracker, fit, robot, PanelOptions{0.2, true});
  ASSERT_EQ(p.report["rows"].size(), 1u);
  const nlohmann::json& row = p.report["rows"][0];
  ASSERT_FALSE(row.contains("error")) << row.dump(2);
  // Measured (2026-12-17): tracked to the end (2.82 s), the box 1.54 m from the seed origin for
  // 1.5 m requested, 0.095 m from the goal; bounds: 85-115 % of the distance, the 0.2 m
  // tolerance.
  EXPECT_TRUE(row["completed"].get<bool>()) << row.dump(2);
  EXPECT_NEAR(row["requested_distance_m"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(row["achieved_distance_m"].get<double>() / 1.5, 1.0, 0.15) << row.dump(2);
  EXPECT_TRUE(row["reached"].get<bool>()) << row.dump(2);
  EXPECT_EQ(p.report["summary"]["reached"], 1);
  ASSERT_EQ(p.seeds.size(), 1u);
  EXPECT_EQ(p.seeds[0].name, "kick_00");
  // The picture of the panel.
  const fs::path png = fs::temp_directory_path() / fmt::format("dart_panel_{}.png", ::getpid());
  render::WritePanelFigure(p.report, *task, png);
  EXPECT_GT(fs::file_size(png), 5000u);
  fs::remove(png);
  EXPECT_THROW(render::WritePanelFigure(p.report, *task, "/nonexistent-dart/panel.png"), Error);
}

}  // namespace
}  // namespace dart::seeds
