// The loop across three "hosts" (network namespaces, multicast off) under DDS Security. Fast DDS
// 2.9 serves no secure participant from a Discovery Server (docs/security.md), so discovery here
// is unicast to initial peers (the hosts file's dds.initial_peers: every host's address):
// orchestrator, archive, generator and trainer on the head, an evaluator on each of eval-a and
// eval-b, each process with its service's identity, started with `dart launch` over `ip netns
// exec`. The run's jobs and results are those of the single-host run, each job with exactly one
// result. Meanwhile an outsider in the root namespace, on the same domain, reaching every host
// through the same initial peers but without credentials, hears none of the loop's samples and
// gets none of its forged results into the archive.

#include "dart/dds/initial_peers.h"
#include "dart/dds/security.h"
#include "dart/test_support/outsider.h"
#include "multihost_fixture.h"

namespace dart::multihost_test {
namespace {

class SecureMultiHost : public MultiHost {
 protected:
  void SetUp() override {
    const std::string why = test_support::NetnsCluster::Available();
    if (!why.empty()) DART_SKIP("network namespaces unavailable: " << why);
    cluster_ = std::make_unique<test_support::NetnsCluster>(
        std::vector<std::string>{"head", "eval-a", "eval-b"});
    ASSERT_TRUE(cluster_->ok()) << "could not set up the namespaces and the bridge";
    dir_ = test_support::MakeTempDir("multihost_secure");
    domain_ = dds::testing::TestDomain();
    // The credentials are provisioned to the hosts out of band (one folder here).
    dds::InitSecurity(dir_ / "pki",
                      {"archive", "trainer", "generator", "evaluator", "orchestrator", "launch"});
    for (const auto& h : cluster_->hosts()) peers_ += (peers_.empty() ? "" : ";") + h.address;
    hosts_file_ = dir_ / "hosts.yaml";
    std::ofstream out(hosts_file_);
    out << "pipeline: " << DART_SOURCE_DIR << "/configs/pipeline/ci.yaml\n"
        << "set: [loop.samples=4, generator.pretrain_steps=20, eval.workers=1]\n"
        << "dds: {profile: secure, domain: " << domain_ << ", initial_peers: '" << peers_
        << "', security: {dir: " << (dir_ / "pki").string() << "}}\n"
        << "hosts:\n";
    for (const auto& h : cluster_->hosts()) {
      out << "  - name: " << h.name << "\n"
          << "    remote: ip netns exec " << h.netns << "\n"
          << "    workdir: " << (dir_ / h.name).string() << "\n"
          << (h.name == "head" ? "    services: [archive, trainer, generator, orchestrator]\n"
                               : "    services: [evaluator]\n    workers: 1\n");
    }
  }
  void TearDown() override {
    MultiHost::TearDown();
    dds::ClearInitialPeersFlag();
  }
  std::string peers_;
};

TEST_F(SecureMultiHost, TheLoopCrossesHostsUnderSecurityAndAnOutsiderGetsNothingIn) {
  // The outsider: the clear `udp` profile, the same domain and peers, no credentials.
  dds::SetInitialPeersFlag(dds::InitialPeers::Parse(peers_, "test"));
  test_support::Outsider outsider(domain_, "udp");

  const auto start = Clock::now();
  ChildProcess& main = Launch("main", {"head", "eval-a", "eval-b"});
  while (main.Running() && Since(start) < 800) {
    outsider.WriteForgedBatch(0);
    std::this_thread::sleep_for(milliseconds(250));
  }
  EXPECT_EQ(main.Wait(seconds(30)), 0) << Logs();
  const double wall = Since(start);

  const auto per_job = ResultsPerJob();
  ExpectEveryJobOnce(per_job);
  std::map<std::string, int> per_worker;
  for (const auto& [id, results] : per_job) {
    for (const auto& r : results) ++per_worker[r.worker];
  }
  std::printf(
      "run %.1f s, %d forged batches written, %d samples heard by the outsider; "
      "results per worker:",
      wall, outsider.batches(), outsider.heard());
  for (const auto& [worker, n] : per_worker) std::printf(" %s %d", worker.c_str(), n);
  std::printf("\n");
  // Both evaluator hosts took jobs; nothing of the outsider's reached the archive or it.
  EXPECT_GE(per_worker["ci/evaluator-0"], 1) << Logs();
  EXPECT_GE(per_worker["ci/evaluator-1"], 1) << Logs();
  EXPECT_EQ(per_worker.count("outsider"), 0u);
  EXPECT_GT(outsider.batches(), 10);
  EXPECT_EQ(outsider.heard(), 0);
  // Every process joined secured, over the initial peers (the launcher said so).
  EXPECT_NE(main.Log().find("initial peers " + peers_), std::string::npos) << main.Log();
  const std::string log = Logs();
  for (const char* line : {"generation 0 iteration 0: 4 jobs, 4 retired, 0 failed, ",
                           "generation 0 iteration 1: 4 jobs, 4 retired, 0 failed, "}) {
    EXPECT_NE(log.find(line), std::string::npos) << line << "\n" << log;
  }
}

}  // namespace
}  // namespace dart::multihost_test
