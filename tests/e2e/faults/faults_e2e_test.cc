// Fault tests of the loop with real processes on the test's own DDS domain (configs/pipeline/
// ci.yaml, smaller): SIGKILL one of two evaluators in the middle of an iteration and SIGKILL the
// archive and restart it, each service its own `dart serve` process; SIGKILL `dart run` (the
// orchestrator with it) in the middle of an iteration and continue with `dart run --resume`.
// Each is checked against the run's archive: every job issued has exactly one stored result.
// And `dart run --processes` (each service its own process) against the embedded run, in the
// deterministic mode: the same archive.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/core/child_process.h"
#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/orchestrator/pipeline_watch.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"
#include "evalPubSubTypes.h"

namespace {
namespace fs = std::filesystem;
using dart::ChildProcess;
using dart::msg::PipelinePhase;
using dart::orchestrator::PipelineView;
using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kConfig = std::string(DART_SOURCE_DIR) + "/configs/pipeline/ci.yaml";

// Waits until `ok` holds for the watcher's view (polled every 100 ms); false on timeout.
bool WaitForView(const dart::orchestrator::PipelineWatcher& watcher,
                 const std::function<bool(const PipelineView&)>& ok, seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (ok(watcher.View())) return true;
    std::this_thread::sleep_for(milliseconds(100));
  }
  return false;
}

bool Evaluating(const PipelineView& v, uint32_t iteration) {
  return v.state && v.state->phase() == PipelinePhase::PHASE_EVALUATING &&
         v.state->iteration() == iteration;
}

// Results per job id in the run's archive (opened once the run is over).
std::map<std::string, std::vector<dart::archive::ResultRecord>> ResultsPerJob(const fs::path& run) {
  const dart::archive::Archive archive = dart::archive::Archive::Open(run / "archive.sqlite");
  EXPECT_EQ(archive.IntegrityCheck(), "ok");
  std::map<std::string, std::vector<dart::archive::ResultRecord>> per_job;
  for (const auto& r : archive.Results()) per_job[r.job_id].push_back(r);
  return per_job;
}

// Every job issued has exactly one result: the four kick seeds and `candidates` per iteration
// under `prefixes` (e.g. "ci/g0/i0/e1"), nothing else.
void ExpectEveryJobOnce(
    const std::map<std::string, std::vector<dart::archive::ResultRecord>>& per_job,
    const std::vector<std::string>& prefixes, int candidates) {
  int seeds = 0;
  for (const auto& [id, results] : per_job) {
    EXPECT_EQ(results.size(), 1u) << id;
    seeds += id.rfind("seed:", 0) == 0;
  }
  EXPECT_EQ(seeds, 4);
  for (const std::string& prefix : prefixes) {
    for (int c = 0; c < candidates; ++c) {
      char id[96];
      std::snprintf(id, sizeof(id), "%s/c%04d", prefix.c_str(), c);
      EXPECT_EQ(per_job.count(id), 1u) << id;
    }
  }
  EXPECT_EQ(per_job.size(), 4 + prefixes.size() * static_cast<size_t>(candidates));
}

class LoopFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = dart::test_support::MakeTempDir("faults_e2e");
    domain_ = dart::dds::testing::TestDomain();
    overrides_ = {"run.dir=" + dir_.string(), "dds.domain=" + std::to_string(domain_),
                  "loop.samples=4",           "generator.pretrain_steps=20",
                  "eval.evaluators=2",        "eval.workers=1"};
    participant_ = dart::dds::Participant::Create(
        {.domain_id = domain_, .profile = "loopback", .name = "faults test"});
    watcher_ = std::make_unique<dart::orchestrator::PipelineWatcher>(participant_, "ci");
  }

  std::vector<std::string> Args(std::vector<std::string> argv) const {
    for (const std::string& o : overrides_) {
      argv.push_back("--set");
      argv.push_back(o);
    }
    return argv;
  }
  std::unique_ptr<ChildProcess> Serve(const std::string& service, const std::string& log,
                                      int index = 0) const {
    std::vector<std::string> argv = Args({DART_BIN, "serve", service, "--config", kConfig});
    if (service == "evaluator") {
      argv.push_back("--index");
      argv.push_back(std::to_string(index));
    }
    return std::make_unique<ChildProcess>(argv, dir_ / (log + ".log"));
  }

  fs::path dir_;
  int domain_ = 0;
  std::vector<std::string> overrides_;
  std::shared_ptr<dart::dds::Participant> participant_;
  std::unique_ptr<dart::orchestrator::PipelineWatcher> watcher_;
};

// One of two evaluators is SIGKILLed as it is given a job of iteration 0: the job goes to the
// other one with the next attempt. The archive is SIGKILLed while iteration 1 is evaluated and
// restarted: the run goes on with what it had stored, and nothing is lost or counted twice.
TEST_F(LoopFaults, EvaluatorKilledAndArchiveRestartedLoseNothing) {
  std::map<std::string, std::unique_ptr<ChildProcess>> p;
  p["archive"] = Serve("archive", "archive");
  p["trainer"] = Serve("trainer", "trainer");
  p["generator"] = Serve("generator", "generator");
  p["evaluator-0"] = Serve("evaluator", "evaluator-0", 0);
  p["evaluator-1"] = Serve("evaluator", "evaluator-1", 1);
  p["orchestrator"] = Serve("orchestrator", "orchestrator");

  // evaluator-1 is SIGKILLed the moment its first job of iteration 0 is on dart/eval/jobs (the
  // test reads the topic as the evaluator does), before it can have answered: a short job may be
  // over before the pipeline state shows it in flight.
  std::atomic<bool> killed{false};
  const pid_t victim = p["evaluator-1"]->pid();
  dart::dds::Subscriber<dart::msg::EvalJobPubSubType>::Callbacks cb;
  cb.on_sample = [&](const dart::msg::EvalJob& job, const dart::dds::fdds::SampleInfo&) {
    if (job.worker_id() == "ci/evaluator-1" &&
        job.job_id().to_string().rfind("ci/g0/i0/", 0) == 0 && !killed.exchange(true)) {
      ::kill(victim, SIGKILL);
    }
  };
  auto jobs = std::make_unique<dart::dds::Subscriber<dart::msg::EvalJobPubSubType>>(
      participant_, dart::dds::topics::kEvalJobs, dart::dds::TopicClass::kWork, cb);
  const bool busy = WaitForView(
      *watcher_, [&](const PipelineView&) { return killed.load(); }, seconds(400));
  ASSERT_TRUE(busy) << p["orchestrator"]->Log();
  jobs.reset();
  EXPECT_EQ(p["evaluator-1"]->Wait(seconds(10)), 128 + SIGKILL);

  // The archive dies while iteration 1 is evaluated and comes back.
  ASSERT_TRUE(WaitForView(
      *watcher_, [](const PipelineView& v) { return Evaluating(v, 1); }, seconds(400)))
      << p["orchestrator"]->Log();
  const uint64_t elites_before = watcher_->View().stats ? watcher_->View().stats->elites() : 0;
  p["archive"]->Signal(SIGKILL);
  EXPECT_EQ(p["archive"]->Wait(seconds(10)), 128 + SIGKILL);
  std::this_thread::sleep_for(seconds(2));
  p["archive"] = Serve("archive", "archive-restarted");

  EXPECT_EQ(p["orchestrator"]->Wait(seconds(600)), 0) << p["orchestrator"]->Log();
  const PipelineView end = watcher_->View();
  for (auto& [name, child] : p) {
    if (child->Running()) child->Terminate(seconds(15));
  }
  ASSERT_TRUE(end.state.has_value());
  EXPECT_EQ(end.state->phase(), PipelinePhase::PHASE_DONE) << end.state->message();
  ASSERT_TRUE(end.stats.has_value());
  EXPECT_GE(end.stats->elites(), elites_before);  // the restarted archive kept what it had

  const auto per_job = ResultsPerJob(dir_ / "ci");
  ExpectEveryJobOnce(per_job, {"ci/g0/i0/e1", "ci/g0/i1/e1"}, 4);
  // The killed worker's job was answered by a later attempt of the other evaluator.
  int reassigned = 0;
  for (const auto& [id, results] : per_job) {
    if (results.empty()) continue;
    EXPECT_TRUE(results[0].error.empty()) << id << ": " << results[0].error;
    if (results[0].attempt > 0) {
      ++reassigned;
      EXPECT_EQ(results[0].worker, "ci/evaluator-0") << id;
    }
  }
  std::printf("jobs %zu, reassigned %d, elites before the archive's kill %llu, at the end %llu\n",
              per_job.size(), reassigned, static_cast<unsigned long long>(elites_before),
              static_cast<unsigned long long>(end.stats->elites()));
  EXPECT_GE(reassigned, 1);
  // The orchestrator's account of each iteration: iteration 0 (evaluator-1 killed) had a
  // reassignment, and neither iteration lost or failed a job.
  const std::string log = p["orchestrator"]->Log();
  for (const char* line : {"generation 0 iteration 0: 4 jobs, 4 retired, 0 failed, ",
                           "generation 0 iteration 1: 4 jobs, 4 retired, 0 failed, "}) {
    EXPECT_NE(log.find(line), std::string::npos) << line << "\n" << log;
  }
  const size_t at = log.find("generation 0 iteration 0: 4 jobs");
  ASSERT_NE(at, std::string::npos);
  const size_t n = log.find("failed, ", at) + 8;
  EXPECT_GE(std::stoi(log.substr(n)), 1) << log.substr(at, 120);
}

// `dart run` (every service in it) is SIGKILLed while iteration 1 is evaluated; `dart run
// --resume` goes on from the last completed step: iteration 1 again, as epoch 2.
TEST_F(LoopFaults, KilledRunResumes) {
  overrides_ = {"run.dir=" + dir_.string(), "dds.domain=" + std::to_string(domain_),
                "loop.samples=4", "generator.pretrain_steps=20"};
  auto run = std::make_unique<ChildProcess>(Args({DART_BIN, "run", "-c", kConfig, "--no-progress"}),
                                            dir_ / "run.log");
  ASSERT_TRUE(WaitForView(
      *watcher_, [](const PipelineView& v) { return Evaluating(v, 1); }, seconds(400)))
      << run->Log();
  run->Signal(SIGKILL);
  EXPECT_EQ(run->Wait(seconds(10)), 128 + SIGKILL);

  auto resumed = std::make_unique<ChildProcess>(
      std::vector<std::string>{DART_BIN, "run", "--resume", (dir_ / "ci").string(),
                               "--no-progress"},
      dir_ / "resumed.log");
  EXPECT_EQ(resumed->Wait(seconds(600)), 0) << resumed->Log();
  EXPECT_NE(resumed->Log().find("resuming at generation 0 iteration 1"), std::string::npos)
      << resumed->Log();
  EXPECT_NE(resumed->Log().find("run 'ci' done"), std::string::npos) << resumed->Log();

  // Iteration 1 of epoch 1 was lost with the process before any of it was stored as complete;
  // its results that were stored stay (retired jobs of the first epoch), and the resumed run
  // redid the iteration as epoch 2.
  const auto per_job = ResultsPerJob(dir_ / "ci");
  std::map<std::string, std::vector<dart::archive::ResultRecord>> kept;
  int first_epoch_i1 = 0;
  for (const auto& [id, results] : per_job) {
    if (id.rfind("ci/g0/i1/e1/", 0) == 0) {
      ++first_epoch_i1;
      EXPECT_EQ(results.size(), 1u) << id;
    } else {
      kept[id] = results;
    }
  }
  ExpectEveryJobOnce(kept, {"ci/g0/i0/e1", "ci/g0/i1/e2"}, 4);
  EXPECT_LE(first_epoch_i1, 4);
  EXPECT_TRUE(fs::exists(dir_ / "ci" / "checkpoints" / "generator_v3.pt"));
  EXPECT_TRUE(fs::exists(dir_ / "ci" / "report" / "metrics.json"));
}

// In the deterministic mode, `dart run --processes` stores what the embedded run stores: the same
// job ids, attempts, goals, bins, fitness terms and elites (only workers and times differ).
TEST_F(LoopFaults, ProcessesStoreWhatTheEmbeddedRunStores) {
  std::map<std::string, std::vector<std::string>> rows;
  for (const bool processes : {false, true}) {
    const std::string name = processes ? "processes" : "embedded";
    std::vector<std::string> argv = {DART_BIN, "run", "-c", kConfig, "--no-progress"};
    if (processes) argv.push_back("--processes");
    for (const std::string& o :
         {"run.dir=" + (dir_ / name).string(), std::string("run.name=ci"),
          "dds.domain=" + std::to_string(domain_), std::string("deterministic=true"),
          std::string("loop.iterations=1"), std::string("loop.samples=4"),
          std::string("generator.pretrain_steps=20")}) {
      argv.push_back("--set");
      argv.push_back(o);
    }
    ChildProcess run(argv, dir_ / (name + ".log"));
    ASSERT_EQ(run.Wait(seconds(600)), 0) << run.Log();
    const dart::archive::Archive archive =
        dart::archive::Archive::Open(dir_ / name / "ci" / "archive.sqlite");
    for (const auto& r : archive.Results()) {
      // The job id (the same run name in both: a candidate's noise follows from its job id),
      // then everything the evaluation decided.
      std::string row = fmt::format("{} a{} bin {} F {:.9g} elite {} fell {} goal", r.job_id,
                                    r.attempt, r.bin, r.fitness, r.elite, r.fell);
      for (double g : r.achieved_goal) row += fmt::format(" {:.9g}", g);
      for (double t : r.terms) row += fmt::format(" {:.9g}", t);
      rows[name].push_back(row);
    }
  }
  for (auto& [name, r] : rows) std::sort(r.begin(), r.end());  // not in arrival order
  EXPECT_EQ(rows["embedded"].size(), 8u);                      // 4 seeds + 4 candidates
  EXPECT_EQ(rows["embedded"], rows["processes"]);
}

}  // namespace
