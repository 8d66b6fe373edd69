// What the multi-host tests share: four "hosts" (network namespaces, netns_cluster.h): head
// (Discovery Server, archive, trainer, generator, orchestrator) and eval-a, eval-b, eval-c (one
// evaluator each, one worker thread), each with its own working directory; the loop is
// configs/pipeline/ci.yaml with 4 candidates per iteration (the fault tests' size), started
// with `dart launch` over `ip netns exec`; the test process watches it from the root namespace
// through the Discovery Server and checks the head's archive at the end.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/core/child_process.h"
#include "dart/dds/participant.h"
#include "dart/orchestrator/pipeline_watch.h"
#include "dart/test_support/netns_cluster.h"
#include "dart/test_support/skip.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"

namespace dart::multihost_test {

namespace fs = std::filesystem;
using dart::msg::PipelinePhase;
using dart::orchestrator::PipelineView;
using std::chrono::milliseconds;
using std::chrono::seconds;
using Clock = std::chrono::steady_clock;

inline double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

inline bool Evaluating(const PipelineView& v, uint32_t iteration) {
  return v.state && v.state->phase() == PipelinePhase::PHASE_EVALUATING &&
         v.state->iteration() == iteration;
}

// The dispatcher's view of one worker (nullptr when it is not in the books).
inline const dart::msg::WorkerProgress* Worker(const PipelineView& v, const std::string& id) {
  if (!v.state) return nullptr;
  for (const auto& w : v.state->workers()) {
    if (w.worker_id() == id) return &w;
  }
  return nullptr;
}

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = test_support::NetnsCluster::Available();
    if (!why.empty()) DART_SKIP("network namespaces unavailable: " << why);
    cluster_ = std::make_unique<test_support::NetnsCluster>(
        std::vector<std::string>{"head", "eval-a", "eval-b", "eval-c"});
    ASSERT_TRUE(cluster_->ok()) << "could not set up the namespaces and the bridge";
    dir_ = test_support::MakeTempDir("multihost");
    domain_ = dds::testing::TestDomain();
    discovery_ = cluster_->host("head").address + ":11811";
    hosts_file_ = dir_ / "hosts.yaml";
    std::ofstream out(hosts_file_);
    out << "pipeline: " << DART_SOURCE_DIR << "/configs/pipeline/ci.yaml\n"
        << "set: [loop.samples=4, generator.pretrain_steps=20, eval.workers=1]\n"
        << "dds: {profile: udp, domain: " << domain_ << "}\n"
        << "hosts:\n";
    for (const auto& h : cluster_->hosts()) {
      out << "  - name: " << h.name << "\n"
          << "    remote: ip netns exec " << h.netns << "\n"
          << "    workdir: " << (dir_ / h.name).string() << "\n";
      if (h.name == "head") {
        out << "    discovery: {id: 0, address: " << h.address << ", port: 11811}\n"
            << "    services: [archive, trainer, generator, orchestrator]\n";
      } else {
        out << "    services: [evaluator]\n    workers: 1\n";
      }
    }
    out.close();
    participant_ = dds::Participant::Create(
        {.domain_id = domain_,
         .profile = "udp",
         .name = "multihost test",
         .discovery_servers = dds::DiscoveryServers::Parse(discovery_, "test")});
    watcher_ = std::make_unique<orchestrator::PipelineWatcher>(participant_, "ci");
  }

  void TearDown() override {
    // The launchers first (they stop their processes), then the namespaces go.
    for (auto& [name, launcher] : launchers_) {
      if (launcher->Running()) launcher->Terminate(seconds(30));
    }
    watcher_.reset();
    participant_.reset();
    cluster_.reset();
  }

  // `dart launch` for some hosts of the file (with more pipeline overrides); its output in
  // <dir>/launch-<label>.log.
  ChildProcess& Launch(const std::string& label, const std::vector<std::string>& hosts,
                       const std::vector<std::string>& overrides = {}) {
    std::vector<std::string> argv = {
        DART_BIN,  "launch", hosts_file_.string(), "--logs", (dir_ / "logs").string(),
        "--grace", "20"};
    for (const std::string& h : hosts) argv.insert(argv.end(), {"--host", h});
    for (const std::string& o : overrides) argv.insert(argv.end(), {"--set", o});
    launchers_[label] = std::make_unique<ChildProcess>(argv, dir_ / ("launch-" + label + ".log"));
    return *launchers_[label];
  }

  bool WaitForView(const std::function<bool(const PipelineView&)>& ok, seconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (ok(watcher_->View())) return true;
      std::this_thread::sleep_for(milliseconds(100));
    }
    return false;
  }

  std::string Logs() const {
    std::string all;
    for (const auto& [label, launcher] : launchers_) {
      all += "--- dart launch " + label + ":\n" + launcher->Log();
    }
    std::ifstream in(dir_ / "logs" / "head.orchestrator.log");
    std::stringstream s;
    s << in.rdbuf();
    return all + "--- head orchestrator:\n" + s.str();
  }

  // Results per job id in the head's archive (the run is over).
  std::map<std::string, std::vector<archive::ResultRecord>> ResultsPerJob() const {
    const archive::Archive a =
        archive::Archive::Open(dir_ / "head" / "runs" / "ci" / "archive.sqlite");
    EXPECT_EQ(a.IntegrityCheck(), "ok");
    std::map<std::string, std::vector<archive::ResultRecord>> per_job;
    for (const auto& r : a.Results()) per_job[r.job_id].push_back(r);
    return per_job;
  }

  // The single-host runs' counts (tests/e2e/faults, the same configuration): the four kick seeds
  // and 4 candidates in each iteration, every job with exactly one result.
  static void ExpectEveryJobOnce(
      const std::map<std::string, std::vector<archive::ResultRecord>>& per_job,
      int iterations = 2) {
    int seeds = 0;
    for (const auto& [id, results] : per_job) {
      EXPECT_EQ(results.size(), 1u) << id;
      if (!results.empty()) {
        EXPECT_TRUE(results[0].error.empty()) << id << ": " << results[0].error;
      }
      seeds += id.rfind("seed:", 0) == 0;
    }
    EXPECT_EQ(seeds, 4);
    for (int i = 0; i < iterations; ++i) {
      for (int c = 0; c < 4; ++c) {
        const std::string id = fmt::format("ci/g0/i{}/e1/c{:04d}", i, c);
        EXPECT_EQ(per_job.count(id), 1u) << id;
      }
    }
    EXPECT_EQ(per_job.size(), 4u + 4u * static_cast<size_t>(iterations));
  }

  std::unique_ptr<test_support::NetnsCluster> cluster_;
  fs::path dir_, hosts_file_;
  int domain_ = 0;
  std::string discovery_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<orchestrator::PipelineWatcher> watcher_;
  std::map<std::string, std::unique_ptr<ChildProcess>> launchers_;
};

}  // namespace dart::multihost_test
