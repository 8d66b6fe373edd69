// The real `dart seeds panel`: seeds made for a grid of goals and each tracked in MuJoCo, its
// JSON report and written clips, and the errors a user sees for a bad grid.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "dart/motion/clip_io.h"
#include "dart/test_support/run_dart.h"

namespace {

namespace fs = std::filesystem;

using Result = dart::test_support::DartResult;
using dart::test_support::ReadText;

Result Dart(const std::string& args, const fs::path& dir) {
  return dart::test_support::RunDart(DART_BIN, args, dir);
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SeedPanelCli, MakesAndTracksEveryGoalOfTheGrid) {
  const fs::path dir = TempDir("dart_seed_panel");
  const fs::path out = dir / "panel";
  const Result r = Dart(
      "seeds panel --task kick --distances 1.2,1.8 --angles=-20,0 --json -o " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["task"], "kick");
  ASSERT_EQ(j["rows"].size(), 4u);
  // Measured (2026-12-17): every kick tracked to the end (2.74, 2.74, 2.92, 2.92 s), fitness
  // 0.792, 0.816, 0.624 and 0.602 in row order; bounds +-0.03 for numerical differences between
  // builds.
  const double measured[] = {0.792, 0.816, 0.624, 0.602};
  const double duration[] = {2.74, 2.74, 2.92, 2.92};
  int completed = 0, elite = 0, reached = 0;
  for (size_t i = 0; i < j["rows"].size(); ++i) {
    const nlohmann::json& row = j["rows"][i];
    ASSERT_FALSE(row.contains("error")) << row.dump();
    EXPECT_NEAR(row["fitness"].get<double>(), measured[i], 0.03) << row.dump();
    EXPECT_NEAR(row["duration_s"].get<double>(), duration[i], 0.02);
    EXPECT_TRUE(row["completed"].get<bool>()) << row.dump();
    completed += row["completed"].get<bool>() ? 1 : 0;
    elite += row["elite"].get<bool>() ? 1 : 0;
    // The kick's distances from the seed origin: the requested one, and the one the box went in
    // physics (measured 2026-12-17: 101-103 % of the requested; bound 85-115 %).
    const double requested = row["requested_distance_m"].get<double>();
    EXPECT_NEAR(requested, i < 2 ? 1.2 : 1.8, 1e-9) << row.dump();
    EXPECT_NEAR(row["achieved_distance_m"].get<double>() / requested, 1.0, 0.15) << row.dump();
    reached += row["reached"].get<bool>() ? 1 : 0;
    EXPECT_EQ(row["reached"].get<bool>(),
              row["completed"].get<bool>() && row["goal_error"].get<double>() <= 0.2)
        << row.dump();
  }
  // Goals in the kick's world axes: the seed origin (0.5, 0) + distance (cos a, sin a).
  EXPECT_NEAR(j["rows"][0]["goal"][0].get<double>(), 0.5 + 1.2 * std::cos(-20 * M_PI / 180), 1e-9);
  EXPECT_NEAR(j["rows"][3]["goal"][0].get<double>(), 2.3, 1e-9);
  const nlohmann::json& s = j["summary"];
  EXPECT_EQ(s["goals"], 4);
  EXPECT_EQ(s["made"], 4);
  EXPECT_EQ(s["completed"], completed);
  EXPECT_EQ(s["elite"], elite);
  EXPECT_EQ(s["reached"], reached);
  EXPECT_EQ(s["tolerance"], 0.2);
  // The clips and the report are written.
  EXPECT_EQ(nlohmann::json::parse(ReadText(out / "panel.json"))["summary"], s);
  ASSERT_TRUE(fs::exists(out / "panel.png"));
  EXPECT_GT(fs::file_size(out / "panel.png"), 5000u);  // the grid drawn, not an empty image
  for (const auto& row : j["rows"]) EXPECT_EQ(row["achieved_goal"].size(), 2u) << row.dump();
  for (int i = 0; i < 4; ++i) {
    const fs::path clip = out / ("kick_0" + std::to_string(i) + ".npz");
    ASSERT_TRUE(fs::exists(clip)) << clip;
    EXPECT_EQ(dart::motion::ReadClipNpz(clip).metadata.at("task"), "kick");
  }
  fs::remove_all(dir);
}

TEST(SeedPanelCli, BadGridsAreErrors) {
  const fs::path dir = TempDir("dart_seed_panel_bad");
  Result r = Dart("seeds panel --task push --distances 0.5 --angles 0", dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("outside the seed distance range"), std::string::npos) << r.err;
  r = Dart("seeds panel --task handoff --angles 0", dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("angles are for the tasks whose goals are a distance and an angle"),
            std::string::npos)
      << r.err;
  r = Dart("seeds panel --task pick_place --heights 1.0", dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("heights are for the hand-off"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
