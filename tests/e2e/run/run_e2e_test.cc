// `dart run` on configs/pipeline/ci.yaml, embedded, into a temporary run folder on its own DDS
// domain, checked against the run's archive: every job issued is accounted for exactly once,
// every elite passes the elite rule in its bin, coverage grows beyond the seeds', the report is
// there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "dart/archive/archive.h"
#include "dart/archive/task_settings.h"
#include "dart/report/coverage_history.h"
#include "dart/test_support/temp_dir.h"

namespace {
namespace fs = std::filesystem;

std::string Read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Domain() { return static_cast<int>(getpid() % 90) + 30; }

TEST(DartRun, CiLoopAccountsForEveryJobAndGrowsCoverage) {
  const fs::path dir = dart::test_support::MakeTempDir("run_e2e");
  const fs::path log = dir / "dart_run.log";
  const std::string command =
      std::string(DART_BIN) + " run -c " + DART_SOURCE_DIR +
      "/configs/pipeline/ci.yaml --no-progress --set run.dir=" + dir.string() +
      " --set dds.domain=" + std::to_string(Domain()) + " > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << Read(log);
  const fs::path run = dir / "ci";
  const dart::archive::Archive archive = dart::archive::Archive::Open(run / "archive.sqlite");
  EXPECT_EQ(archive.IntegrityCheck(), "ok");

  // Every job issued has exactly one result: the kick seeds (content ids) and 2 iterations x 6
  // candidates (<run>/g0/i<k>/e1/c<n>).
  const auto results = archive.Results();
  std::map<std::string, int> per_job;
  int seeds = 0;
  for (const auto& r : results) {
    ++per_job[r.job_id];
    seeds += r.job_id.rfind("seed:", 0) == 0;
  }
  for (const auto& [id, n] : per_job) EXPECT_EQ(n, 1) << id;
  EXPECT_EQ(seeds, 4);
  for (int k = 0; k < 2; ++k) {
    for (int c = 0; c < 6; ++c) {
      char id[64];
      std::snprintf(id, sizeof(id), "ci/g0/i%d/e1/c%04d", k, c);
      EXPECT_EQ(per_job.count(id), 1u) << id;
    }
  }
  EXPECT_EQ(results.size(), 16u);

  // Every elite passed the rule: fitness >= tau_f, and its achieved goal lies in its bin.
  const auto settings = dart::archive::LoadTaskSettings(archive, "kick");
  ASSERT_TRUE(settings.has_value());
  const dart::tasks::BinGrid grid = settings->Grid();
  const auto elites = archive.Elites();
  ASSERT_FALSE(elites.empty());
  for (const auto& e : elites) {
    if (e.evaluated) {
      EXPECT_GE(e.fitness, settings->tau_f) << e.job_id;
    }
    const Eigen::Map<const Eigen::VectorXd> goal(e.goal.data(),
                                                 static_cast<Eigen::Index>(e.goal.size()));
    EXPECT_EQ(grid.BinIndex(goal), e.bin) << e.job_id;
  }

  // Coverage after the loop against the seeds' alone (the seeds are the first elites).
  const dart::report::CoverageHistory h = dart::report::ReplayCoverage(archive, "kick");
  ASSERT_GT(h.seeds.size(), 0u);
  const double seed_coverage = h.points[h.seeds.size() - 1].coverage;
  const double coverage = h.counts.Coverage();
  std::printf("coverage: seeds alone %.4f %%, after the loop %.4f %% (%lld elites, %zu seeds)\n",
              100 * seed_coverage, 100 * coverage, static_cast<long long>(h.elites),
              h.seeds.size());
  EXPECT_GT(coverage, seed_coverage);

  // The report, rebuilt after every iteration and at the end.
  EXPECT_TRUE(fs::exists(run / "report" / "coverage.png"));
  const nlohmann::json metrics = nlohmann::json::parse(Read(run / "report" / "metrics.json"));
  EXPECT_TRUE(metrics.contains("tasks")) << metrics.dump(2);
  EXPECT_TRUE(fs::exists(run / "logs" / "run.log"));
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "generator_v3.pt"));  // pretraining + 2 iterations
  EXPECT_TRUE(fs::exists(run / "config.yaml"));
  // A second `dart run` of the same run name refuses; --resume of a finished run says so.
  const std::string again =
      std::string(DART_BIN) + " run -c " + DART_SOURCE_DIR +
      "/configs/pipeline/ci.yaml --no-progress --set run.dir=" + dir.string() + " > " +
      (dir / "again.log").string() + " 2>&1";
  EXPECT_NE(std::system(again.c_str()), 0);
  EXPECT_NE(Read(dir / "again.log").find("--resume"), std::string::npos) << Read(dir / "again.log");
}

// A typo in the pipeline config stops the job before it does anything, naming the key.
TEST(DartRun, UnknownKeyIsReportedWithTheNearestKey) {
  const fs::path dir = dart::test_support::MakeTempDir("run_e2e_bad");
  const fs::path log = dir / "log";
  const std::string command = std::string(DART_BIN) +
                              " run --set dds.profle=loopback --set run.dir=/nonexistent-dart > " +
                              log.string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()) >> 8, 1);
  EXPECT_NE(Read(log).find("unknown key 'dds.profle'; did you mean 'dds.profile'?"),
            std::string::npos)
      << Read(log);
  EXPECT_FALSE(fs::exists("/nonexistent-dart"));
}

}  // namespace
