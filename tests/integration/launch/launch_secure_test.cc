// The loop under DDS Security, as `dart launch` starts it: a security folder of the loop's
// identities (dart::dds::InitSecurity, what `dart security init` makes), a hosts file with
// `dds.security` (each process its service's identity) on the loopback profile (one host; the
// `secure` profile is `udp`'s multicast discovery, which this machine's CI may not have),
// configs/pipeline/ci.yaml made small. Meanwhile an outsider without credentials joins the same
// domain, listens to the pipeline topics and writes forged EvalResults for the run's job ids.
// The loop runs to the end with one result per job, all from the loop's evaluators; the
// outsider hears nothing and the archive holds nothing of it. And the `secure` profile refuses
// to start a process without an identity.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <string>
#include <thread>

#include "dart/archive/archive.h"
#include "dart/core/child_process.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/security.h"
#include "dart/dds/topics.h"
#include "dart/test_support/outsider.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"
#include "evalPubSubTypes.h"
#include "statusPubSubTypes.h"

namespace {

using std::chrono::seconds;

TEST(LaunchSecure, TheLoopRunsUnderSecurityAndAnOutsiderGetsNothingIn) {
  const auto dir = dart::test_support::MakeTempDir("launch_secure");
  dart::dds::InitSecurity(
      dir / "pki", {"archive", "trainer", "generator", "evaluator", "orchestrator", "launch"});
  const int domain = dart::dds::testing::TestDomain();
  std::ofstream(dir / "hosts.yaml") << fmt::format(
      "pipeline: {}/configs/pipeline/ci.yaml\n"
      "set: [loop.samples=4, generator.pretrain_steps=20, eval.workers=1, run.dir={}]\n"
      "dds: {{profile: loopback, domain: {}, security: {{dir: {}}}}}\n"
      "hosts:\n"
      "  - name: local\n"
      "    services: [archive, trainer, generator, evaluator, orchestrator]\n"
      "    evaluators: 2\n",
      DART_SOURCE_DIR, (dir / "runs").string(), domain, (dir / "pki").string());

  // The outsider: the same profile and domain, no credentials.
  dart::test_support::Outsider outsider(domain, "loopback");

  dart::ChildProcess launch(
      {DART_BIN, "launch", (dir / "hosts.yaml").string(), "--logs", (dir / "logs").string()},
      dir / "launch.log");
  const auto end = std::chrono::steady_clock::now() + seconds(240);
  while (launch.Running() && std::chrono::steady_clock::now() < end) {
    outsider.WriteForgedBatch(outsider.batches() % 2);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_FALSE(launch.Running()) << "the loop did not finish within 240 s\n" << launch.Log();
  ASSERT_EQ(launch.Wait(seconds(30)), 0) << launch.Log();

  const auto archive = dart::archive::Archive::Open(dir / "runs" / "ci" / "archive.sqlite");
  std::map<std::string, int> per_job;
  int outsiders = 0, from_evaluators = 0;
  for (const auto& result : archive.Results()) {
    ++per_job[result.job_id];
    outsiders += result.worker == "outsider";
    from_evaluators += result.worker.rfind("ci/evaluator-", 0) == 0;
  }
  std::printf("%zu results (%d from the evaluators), %d forged batches written, %d heard\n",
              per_job.size(), from_evaluators, outsider.batches(), outsider.heard());
  for (const auto& [id, n] : per_job) EXPECT_EQ(n, 1) << id;
  // The kick seeds (4) and 2 iterations x 4 candidates, every one tracked by an evaluator.
  EXPECT_EQ(per_job.size(), 12u);
  EXPECT_EQ(from_evaluators, 12);
  EXPECT_EQ(outsiders, 0);
  EXPECT_GT(outsider.batches(), 10);
  EXPECT_EQ(outsider.heard(), 0);
  EXPECT_EQ(outsider.jobs_matched(), 0);
  EXPECT_EQ(outsider.forged_matched(), 0);
}

TEST(LaunchSecure, TheSecureProfileRefusesAProcessWithoutAnIdentity) {
  const auto dir = dart::test_support::MakeTempDir("secure_profile");
  dart::dds::InitSecurity(dir / "pki", {"echo"});
  const std::string domain = std::to_string(dart::dds::testing::TestDomain());
  dart::ChildProcess bare(
      {DART_BIN, "serve", "echo", "--profile", "secure", "--domain", domain, "--duration", "0.5"},
      dir / "bare.log");
  EXPECT_EQ(bare.Wait(seconds(30)), 1) << bare.Log();
  EXPECT_NE(bare.Log().find("requires DDS Security: give an identity with --security DIR"),
            std::string::npos)
      << bare.Log();
  dart::ChildProcess with(
      {DART_BIN, "serve", "echo", "--profile", "secure", "--domain", domain, "--duration", "0.5",
       "--security", (dir / "pki").string(), "--identity", "echo"},
      dir / "with.log");
  EXPECT_EQ(with.Wait(seconds(30)), 0) << with.Log();
}

}  // namespace
