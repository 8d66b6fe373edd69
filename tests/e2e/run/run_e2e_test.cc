// `dart run` on configs/pipeline/ci.yaml, embedded, into a temporary run folder on its own DDS
// domain, checked against the run's archive: every job issued is accounted for exactly once,
// every elite passes the elite rule in its bin, coverage grows beyond the seeds', the report is
// there. And the one-shot baseline (configs/pipeline/baseline_ci.yaml): trained once, its goals
// drawn over the whole goal space. And the loop with the tracking policy as the evaluators'
// tracker: retrained each generation (Algorithm 1, line 16), the next generation's jobs tracked
// with the new version.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "dart/archive/archive.h"
#include "dart/archive/task_settings.h"
#include "dart/curriculum/distance_field.h"
#include "dart/report/coverage_history.h"
#include "dart/test_support/domain_id.h"
#include "dart/test_support/run_dart.h"
#include "dart/test_support/temp_dir.h"

namespace {
namespace fs = std::filesystem;

using dart::test_support::DartResult;
using dart::test_support::ReadText;

int Domain() { return dart::dds::testing::TestDomain(); }

// `dart run` of configs/pipeline/<config>.yaml into `dir`, on this test's own domain.
DartResult RunLoop(const std::string& config, const fs::path& dir) {
  return dart::test_support::RunDart(DART_BIN,
                                     "run -c " + std::string(DART_SOURCE_DIR) +
                                         "/configs/pipeline/" + config +
                                         ".yaml --no-progress --set run.dir=" + dir.string() +
                                         " --set dds.domain=" + std::to_string(Domain()),
                                     dir);
}

// Every elite passed the rule: fitness >= tau_f, and its achieved goal lies in its bin.
void ExpectElitesPassTheRule(const dart::archive::Archive& archive, const std::string& task) {
  const auto settings = dart::archive::LoadTaskSettings(archive, task);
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
}

// The report's Table I columns of the task: coverage, mean elite fitness x 1e-3, stability.
void PrintTableI(const std::string& what, const fs::path& run, const std::string& task) {
  const nlohmann::json m =
      nlohmann::json::parse(ReadText(run / "report" / "metrics.json"))["tasks"][task];
  std::printf("%s: %lld results, %lld elites, coverage %.4f %%, fitness x1e-3 %s, stability %s\n",
              what.c_str(), static_cast<long long>(m["results"].get<int64_t>()),
              static_cast<long long>(m["elites"].get<int64_t>()), m["coverage_pct"].get<double>(),
              m["average_elite_fitness_e3"].dump().c_str(), m["object_stability"].dump().c_str());
}

TEST(DartRun, CiLoopAccountsForEveryJobAndGrowsCoverage) {
  const fs::path dir = dart::test_support::MakeTempDir("run_e2e");
  const DartResult r = RunLoop("ci", dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path run = dir / "ci";
  const dart::archive::Archive archive = dart::archive::Archive::Open(run / "archive.sqlite");
  EXPECT_EQ(archive.IntegrityCheck(), "ok");

  // Every job issued has exactly one result: the kick seeds (content ids) and 2 iterations x 6
  // candidates (<run>/g0/i<k>/e1/c<n>).
  const auto results = archive.Results();
  std::map<std::string, int> per_job;
  int seeds = 0;
  for (const auto& result : results) {
    ++per_job[result.job_id];
    seeds += result.job_id.rfind("seed:", 0) == 0;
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

  ExpectElitesPassTheRule(archive, "kick");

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
  const nlohmann::json metrics = nlohmann::json::parse(ReadText(run / "report" / "metrics.json"));
  EXPECT_TRUE(metrics.contains("tasks")) << metrics.dump(2);
  PrintTableI("loop (ci.yaml)", run, "kick");
  EXPECT_TRUE(fs::exists(run / "logs" / "run.log"));
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "generator_v3.pt"));  // pretraining + 2 iterations
  EXPECT_TRUE(fs::exists(run / "config.yaml"));
  // A second `dart run` of the same run name refuses; --resume of a finished run says so.
  const DartResult again = RunLoop("ci", dir);
  EXPECT_NE(again.code, 0);
  EXPECT_NE((again.out + again.err).find("--resume"), std::string::npos) << again.out << again.err;
}

// The Hierarchical Diffusion + RL baseline at ci size: pretrained once on the seed elites, no
// retraining, one draw of 12 candidates (ci.yaml's 2 x 6) over the whole goal space.
TEST(DartRun, BaselineTrainsOnceAndDrawsOverTheWholeGoalSpace) {
  const fs::path dir = dart::test_support::MakeTempDir("run_e2e_baseline");
  const DartResult r = RunLoop("baseline_ci", dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path run = dir / "ci_baseline";
  const dart::archive::Archive archive = dart::archive::Archive::Open(run / "archive.sqlite");
  std::map<std::string, int> per_job;
  std::map<std::string, int> zones;  // of the candidates' requested goals
  for (const auto& result : archive.Results()) {
    ++per_job[result.job_id];
    if (result.job_id.rfind("seed:", 0) == 0) continue;
    zones[result.zone ? dart::curriculum::ToString(*result.zone) : "none"]++;
  }
  for (const auto& [id, n] : per_job) EXPECT_EQ(n, 1) << id;
  for (int c = 0; c < 12; ++c) {
    char id[64];
    std::snprintf(id, sizeof(id), "ci_baseline/g0/i0/e1/c%04d", c);
    EXPECT_EQ(per_job.count(id), 1u) << id;
  }
  EXPECT_EQ(per_job.size(), 16u);
  ExpectElitesPassTheRule(archive, "kick");
  // Trained once: the pretraining's checkpoint and no other.
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "generator_v1.pt"));
  EXPECT_FALSE(fs::exists(run / "checkpoints" / "generator_v2.pt"));
  const dart::report::CoverageHistory h = dart::report::ReplayCoverage(archive, "kick");
  ASSERT_GT(h.seeds.size(), 0u);
  std::printf("baseline: coverage seeds alone %.4f %%, after %.4f %% (%lld elites); zones",
              100 * h.points[h.seeds.size() - 1].coverage, 100 * h.counts.Coverage(),
              static_cast<long long>(h.elites));
  for (const auto& [zone, n] : zones) std::printf(" %s %d", zone.c_str(), n);
  std::printf("\n");
  // Over the whole goal space nearly every goal lies far from the seeds (frontier zone): 12 of 12
  // measured.
  EXPECT_GE(zones["frontier"], 9);
  ASSERT_TRUE(fs::exists(run / "report" / "metrics.json"));
  PrintTableI("baseline (baseline_ci.yaml)", run, "kick");
}

// The user's path with the policy tracker: a student distilled from wbc on the kick seeds (`dart
// seeds make`, `dart tracker train`, 10 rounds of 128/128: 24 s), then the ci loop for two
// generations with it. The trainer's tracker step writes policy_v1 and policy_v2 (one DAgger round
// each, warm started), the seeds and generation 0 are tracked with the student (version 0),
// generation 1 with version 1. Measured in 3 runs (alone, a loaded ctest, a clean-clone CI run):
// generation 0 4 of 16 jobs tracked to the end, generation 1 12 of 12; bars 2 and 10.
TEST(DartRun, ThePolicyTrackerIsRetrainedEachGenerationAndTheJobsFollowIt) {
  const fs::path dir = dart::test_support::MakeTempDir("run_e2e_policy");
  const DartResult seeds =
      dart::test_support::RunDart(DART_BIN, "seeds make --task kick -o seeds", dir);
  ASSERT_EQ(seeds.code, 0) << seeds.out << seeds.err;
  const DartResult train = dart::test_support::RunDart(
      DART_BIN, "tracker train --clips seeds -o kick.npz --rounds 10 --set hidden=[128,128]", dir);
  ASSERT_EQ(train.code, 0) << train.out << train.err;
  const DartResult r = dart::test_support::RunDart(
      DART_BIN,
      "run -c " + std::string(DART_SOURCE_DIR) +
          "/configs/pipeline/ci.yaml --no-progress --set run.dir=" + dir.string() +
          " --set dds.domain=" + std::to_string(Domain()) +
          " --set loop.generations=2 --set eval.tracker=policy --set "
          "eval.tracker_options.checkpoint=" +
          (dir / "kick.npz").string() + " --set trainer.policy.rounds=1",
      dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path run = dir / "ci";
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "policy_v1.npz"));
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "policy_v2.npz"));
  const dart::archive::Archive archive = dart::archive::Archive::Open(run / "archive.sqlite");
  std::map<int, int> jobs, to_end;
  for (const auto& result : archive.Results()) {
    EXPECT_EQ(result.tracker, "policy") << result.job_id;
    EXPECT_EQ(result.error, "") << result.job_id;
    EXPECT_EQ(result.tracker_version, result.generation) << result.job_id;
    ++jobs[result.generation];
    to_end[result.generation] += !result.fell;
  }
  std::printf(
      "policy loop: generation 0: %d of %d jobs tracked to the end, generation 1: %d of %d\n",
      to_end[0], jobs[0], to_end[1], jobs[1]);
  EXPECT_EQ(jobs[0], 16);  // 4 seeds + 2 x 6 candidates
  EXPECT_EQ(jobs[1], 12);
  EXPECT_GE(to_end[0], 2);
  EXPECT_GE(to_end[1], 10);
  ExpectElitesPassTheRule(archive, "kick");
  EXPECT_NE(ReadText(run / "logs" / "run.log").find("policy version 2 of run ci"),
            std::string::npos);
}

// A typo in the pipeline config stops the job before it does anything, naming the key.
TEST(DartRun, UnknownKeyIsReportedWithTheNearestKey) {
  const fs::path dir = dart::test_support::MakeTempDir("run_e2e_bad");
  const DartResult r = dart::test_support::RunDart(
      DART_BIN, "run --set dds.profle=loopback --set run.dir=/nonexistent-dart", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE((r.out + r.err).find("unknown key 'dds.profle'; did you mean 'dds.profile'?"),
            std::string::npos)
      << r.out << r.err;
  EXPECT_FALSE(fs::exists("/nonexistent-dart"));
}

}  // namespace
