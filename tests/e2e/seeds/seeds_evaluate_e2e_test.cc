// `dart seeds evaluate` on configs/pipeline/seeds.yaml (what `dart run` did before the loop ran
// as services) into a temporary run folder on its own DDS domain: every stage leaves its files
// and the metrics say what happened.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <utility>
#include <nlohmann/json.hpp>
#include <string>

#include "dart/test_support/domain_id.h"
#include "dart/test_support/run_dart.h"
#include "dart/test_support/temp_dir.h"

namespace {
namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

TEST(SeedsEvaluate, WritesEveryStage) {
  const fs::path dir = dart::test_support::MakeTempDir("seeds_e2e");
  const int domain = dart::dds::testing::TestDomain();
  const dart::test_support::DartResult r = dart::test_support::RunDart(
      DART_BIN,
      "seeds evaluate --set run.name=e2e --set run.dir=" + dir.string() +
          " --set dds.domain=" + std::to_string(domain) + " --set 'authored_seeds.tasks=[kick]'",
      dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;

  const fs::path run = dir / "e2e";
  const nlohmann::json metrics = ReadJson(run / "report" / "metrics.json");
  EXPECT_EQ(metrics["run"], "e2e");
  EXPECT_TRUE(metrics["robot"]["urdf_check"]["agrees"].get<bool>());
  ASSERT_EQ(metrics["seeds"].size(), 2u);
  for (const auto& seed : metrics["seeds"]) {
    const std::string name = seed["name"];
    EXPECT_TRUE(fs::exists(run / "seeds" / (name + ".npz"))) << name;
    EXPECT_TRUE(fs::exists(run / "report" / ("feasibility_" + name + ".json"))) << name;
    EXPECT_DOUBLE_EQ(seed["fps"].get<double>(), 50.0);
    EXPECT_GT(seed["frames"].get<int>(), 300);
    EXPECT_GT(seed["zmp_outside_fraction"].get<double>(), 0.0) << name;
  }
  // The kick seed set was authored (4 clips), passed its checks and joined the evaluation.
  ASSERT_EQ(metrics["authored_seeds"].size(), 4u);
  for (const auto& seed : metrics["authored_seeds"]) {
    EXPECT_EQ(seed["task"], "kick");
    EXPECT_TRUE(seed["checks_passed"].get<bool>()) << seed["failures"];
    EXPECT_TRUE(fs::exists(seed["file"].get<std::string>()));
  }
  EXPECT_TRUE(fs::exists(run / "seeds" / "kick_seeds.json"));
  EXPECT_EQ(ReadJson(run / "report" / "seeds_check.json").size(), 4u);
  ASSERT_EQ(metrics["eval"].size(), 6u);
  for (const auto& eval : metrics["eval"]) {
    const std::string name = eval["seed"];
    EXPECT_TRUE(fs::exists(run / "rollouts" / (name + ".npz"))) << name;
    EXPECT_TRUE(fs::exists(run / "report" / ("eval_" + name + ".png"))) << name;
    const nlohmann::json report = ReadJson(run / "report" / ("eval_" + name + ".json"));
    EXPECT_EQ(report["fitness"]["fitness"].get<double>(), eval["fitness"].get<double>());
    // Every seed is tracked to the end: the demo with the box (6.48 s), 10 s of the LAFAN1 walk
    // and the four kicks (2.66-2.96 s, docs/seeds.md).
    EXPECT_TRUE(eval["completed"].get<bool>()) << name << ": " << eval["reason"];
    if (name.rfind("kick_", 0) == 0) {
      // Measured 2.66, 2.78, 2.88, 2.96 s and fitness 0.832, 0.750, 0.691, 0.600 (docs/seeds.md);
      // +-0.03 between builds.
      const std::map<std::string, std::pair<double, double>> kick = {{"kick_00", {2.66, 0.832}},
                                                                     {"kick_01", {2.78, 0.750}},
                                                                     {"kick_02", {2.88, 0.691}},
                                                                     {"kick_03", {2.96, 0.600}}};
      EXPECT_NEAR(eval["tracked_duration_s"].get<double>(), kick.at(name).first, 0.02) << name;
      EXPECT_NEAR(eval["fitness"].get<double>(), kick.at(name).second, 0.03) << name;
    } else {
      EXPECT_GT(eval["tracked_duration_s"].get<double>(), 6.0) << name;
    }
  }
  // The embedded services (the stand-ins of services/demo: an echo evaluator and a
  // probe dispatcher) joined the bus, and the monitor saw both and their topics.
  EXPECT_EQ(metrics["dds"]["services"].get<int>(), 2);
  const nlohmann::json graph = ReadJson(run / "report" / "dds_graph.json");
  bool jobs = false, results = false;
  for (const auto& topic : graph["topics"]) {
    jobs |= topic["name"] == "dart/eval/jobs";
    results |= topic["name"] == "dart/eval/results";
  }
  EXPECT_TRUE(jobs && results) << graph.dump(2);
  EXPECT_TRUE(fs::exists(run / "logs" / "run.log"));
}

}  // namespace
