// The real `dart archive add|show|export` and `dart report` on the shared demo: imported as a
// dynamically feasible seed, exported as an npz that dart eval, dart render and dart generator
// train accept; tracked with --evaluate (playback: a fall, recorded but no elite).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "dart/motion/clip_io.h"
#include "dart/test_support/run_dart.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/temp_dir.h"

namespace {

namespace fs = std::filesystem;

using Result = dart::test_support::DartResult;

Result Dart(const std::string& args, const fs::path& dir) {
  return dart::test_support::RunDart(DART_BIN, args, dir);
}

TEST(ArchiveCli, ImportShowExportReport) {
  if (!fs::exists(dart::test_support::DemoNpz())) GTEST_SKIP() << "no shared demo";
  const fs::path dir = dart::test_support::MakeTempDir("archive_cli");
  const fs::path run = dir / "run";
  const std::string demo = dart::test_support::DemoNpz().string();

  Result r = Dart("archive add " + run.string() + " " + demo + " --task pick_place --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["clips"].size(), 1u);
  EXPECT_TRUE(j["clips"][0]["elite"].get<bool>());
  EXPECT_TRUE(j["clips"][0]["new"].get<bool>());
  // docs/tasks.md: the demo's box goes 1.41 m forward and 0.33 m right in its start heading.
  EXPECT_NEAR(j["clips"][0]["achieved_goal"][0].get<double>(), 1.41, 0.01);
  EXPECT_NEAR(j["clips"][0]["achieved_goal"][1].get<double>(), -0.33, 0.01);

  r = Dart("archive add " + run.string() + " " + demo + " --task pick_place", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("already in the archive"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 new elites"), std::string::npos) << r.out;

  r = Dart("archive show " + run.string() + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["elites"], 1);
  EXPECT_EQ(j["tasks"]["pick_place"]["elites_per_source"]["imported"], 1);
  EXPECT_EQ(j["tasks"]["pick_place"]["occupied_bins"], 1);
  EXPECT_GT(j["tasks"]["pick_place"]["covered_bins"].get<int>(), 30);
  EXPECT_GT(j["bytes_per_elite"].get<double>(), 1000);

  const fs::path out = dir / "elites";
  r = Dart("archive export " + run.string() + " -o " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path clip = out / "pick_place_e000001.npz";
  ASSERT_TRUE(fs::exists(clip)) << r.out;
  const dart::motion::Clip back = dart::motion::ReadClipNpz(clip);
  EXPECT_EQ(back.frames(), 325);
  EXPECT_TRUE(back.has_object());
  EXPECT_TRUE(back.has_bodies());  // forward kinematics filled
  EXPECT_EQ(back.metadata.at("task"), "pick_place");
  double gx = 0, gy = 0;
  ASSERT_EQ(std::sscanf(back.metadata.at("goal").c_str(), "(%lf, %lf)", &gx, &gy), 2)
      << back.metadata.at("goal");
  EXPECT_NEAR(gx, 1.41, 0.01);
  EXPECT_NEAR(gy, -0.33, 0.01);

  // The exported clip is a valid input of the other tools.
  r = Dart("eval " + clip.string() + " --task pick_place --max-frames 25 --json", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = Dart("render " + clip.string() + " -o " + (dir / "elite.png").string(), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "elite.png"));
  r = Dart("generator train --clips " + out.string() + " --task pick_place -o " +
               (dir / "gen.pt").string() +
               " --steps 2 --no-progress --set window.history=4 --set window.horizon=8 --set "
               "model.width=32 --set model.heads=2 --set model.global_layers=1 --set "
               "model.local_layers=1 --set train.batch=4 --set diffusion.train_steps=50",
           dir);
  EXPECT_EQ(r.code, 0) << r.err << r.out;

  r = Dart("report " + run.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"coverage.png", "coverage_over_time.png", "metrics.json", "summary.md"}) {
    EXPECT_TRUE(fs::exists(run / "report" / f)) << f;
  }
}

TEST(ArchiveCli, EvaluatedSeedThatFallsIsRecordedButNoElite) {
  if (!fs::exists(dart::test_support::DemoNpz())) GTEST_SKIP() << "no shared demo";
  const fs::path dir = dart::test_support::MakeTempDir("archive_cli_eval");
  const fs::path run = dir / "run";
  // PD playback of the demo falls after about a second (facts.md).
  Result r = Dart("archive add " + run.string() + " " + dart::test_support::DemoNpz().string() +
                      " --task pick_place --evaluate --tracker playback --json",
                  dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["clips"][0]["elite"].get<bool>());
  EXPECT_EQ(j["clips"][0]["not_elite"].get<std::string>().substr(0, 4), "fell");
  r = Dart("archive show " + run.string() + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["tasks"]["pick_place"]["fell"], 1);
  EXPECT_EQ(s["tasks"]["pick_place"]["elites"], 0);
}

TEST(ArchiveCli, ClearErrors) {
  const fs::path dir = dart::test_support::MakeTempDir("archive_cli_errors");
  Result r = Dart("archive show " + (dir / "none").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no archive"), std::string::npos) << r.err;
  r = Dart("report " + (dir / "none").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no archive"), std::string::npos) << r.err;
  r = Dart("archive add " + (dir / "run").string() + " " + (dir / "missing.npz").string() +
               " --task pick_place",
           dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.npz"), std::string::npos) << r.err;
  // A walk has no box: as a pick-and-place seed it is an error naming the clip.
  if (fs::exists(dart::test_support::LafanWalkCsv())) {
    r = Dart("archive add " + (dir / "run").string() + " " +
                 dart::test_support::LafanWalkCsv().string() + " --task pick_place",
             dir);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("lafan1_g1_walk2_subject1.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no object"), std::string::npos) << r.err;
  }
}

}  // namespace
