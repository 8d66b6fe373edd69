// The loop across three "hosts" (network namespaces, no multicast, a Discovery Server on the
// head): orchestrator, archive, generator and trainer on the head, an evaluator on each of
// eval-a and eval-b, started with `dart launch`; a third evaluator host, eval-c, is started with
// `dart launch --host eval-c` once iteration 0 is being evaluated and takes jobs. The run's jobs
// and results are those of the single-host run, each job with exactly one result. `dart
// monitor` in the root namespace, a super client of the head's server, names each service's host.
#include <nlohmann/json.hpp>

#include "dart/test_support/run_dart.h"
#include "multihost_fixture.h"

namespace dart::multihost_test {
namespace {

TEST_F(MultiHost, ThreeHostsRunTheLoopAndAJoiningHostTakesJobs) {
  const auto start = Clock::now();
  ChildProcess& main = Launch("main", {"head", "eval-a", "eval-b"});
  ASSERT_TRUE(WaitForView([](const PipelineView& v) { return Evaluating(v, 0); }, seconds(600)))
      << Logs();
  const double joined_at = Since(start);
  ChildProcess& joining = Launch("eval-c", {"eval-c"});

  // The graph from outside every host, through the Discovery Server.
  const test_support::DartResult monitor = test_support::RunDart(
      DART_BIN,
      fmt::format("monitor --once --window 3 --json --profile udp --domain {} "
                  "--discovery-server {}",
                  domain_, discovery_),
      dir_);
  ASSERT_EQ(monitor.code, 0) << monitor.err;
  std::map<std::string, std::string> host_of;
  const nlohmann::json graph = nlohmann::json::parse(monitor.out);
  for (const auto& s : graph["services"]) {
    host_of[s["id"].get<std::string>()] = s["host"].get<std::string>();
  }
  EXPECT_EQ(host_of["ci/archive"], "head") << monitor.out;
  EXPECT_EQ(host_of["ci/orchestrator"], "head") << monitor.out;
  EXPECT_EQ(host_of["ci/evaluator-0"], "eval-a") << monitor.out;
  EXPECT_EQ(host_of["ci/evaluator-1"], "eval-b") << monitor.out;

  EXPECT_EQ(main.Wait(seconds(800)), 0) << Logs();
  const double wall = Since(start);
  EXPECT_EQ(joining.Terminate(seconds(30)), 0) << joining.Log();

  const auto per_job = ResultsPerJob();
  ExpectEveryJobOnce(per_job);
  std::map<std::string, int> per_worker;
  for (const auto& [id, results] : per_job) {
    for (const auto& r : results) ++per_worker[r.worker];
  }
  std::printf("run %.1f s, eval-c started at %.1f s; results per worker:", wall, joined_at);
  for (const auto& [worker, n] : per_worker) std::printf(" %s %d", worker.c_str(), n);
  std::printf("\n");
  // Both first hosts evaluated, and the host that joined mid-run took jobs.
  EXPECT_GE(per_worker["ci/evaluator-0"], 1);
  EXPECT_GE(per_worker["ci/evaluator-1"], 1);
  EXPECT_GE(per_worker["ci/evaluator-2"], 1) << Logs();

  const std::string log = Logs();
  for (const char* line : {"generation 0 iteration 0: 4 jobs, 4 retired, 0 failed, ",
                           "generation 0 iteration 1: 4 jobs, 4 retired, 0 failed, "}) {
    EXPECT_NE(log.find(line), std::string::npos) << line << "\n" << log;
  }
  // The launcher showed each host's service by the host's name as it came up.
  EXPECT_NE(log.find("eval-a       evaluator-0    active"), std::string::npos) << log;
  EXPECT_NE(log.find("eval-c       evaluator-2    active"), std::string::npos) << log;
  // No file passed between hosts: the archive is on the head only.
  EXPECT_TRUE(fs::exists(dir_ / "head" / "runs" / "ci" / "archive.sqlite"));
  for (const char* host : {"eval-a", "eval-b", "eval-c"}) {
    EXPECT_FALSE(fs::exists(dir_ / host / "runs" / "ci" / "archive.sqlite")) << host;
  }
}

}  // namespace
}  // namespace dart::multihost_test
