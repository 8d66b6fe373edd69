// `dart launch` on this host: a hosts file with one host running a Discovery Server (its own
// port), the loop's services and two evaluators (configs/pipeline/ci.yaml). Every service comes
// up `active` on dart/status as the launcher shows, and SIGINT (Ctrl-C) stops every process:
// the launcher exits 0, each process exited 0 and none is left running.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "dart/core/child_process.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"

namespace {

using std::chrono::seconds;

TEST(Launch, ServicesComeUpAndCtrlCStopsEveryProcess) {
  const auto dir = dart::test_support::MakeTempDir("launch_integration");
  const int port = 42000 + static_cast<int>(getpid() % 3000);
  std::ofstream(dir / "hosts.yaml") << fmt::format(
      "pipeline: {}/configs/pipeline/ci.yaml\n"
      "set: [loop.samples=4, generator.pretrain_steps=20, eval.workers=1, run.dir={}]\n"
      "dds: {{profile: udp, domain: {}}}\n"
      "hosts:\n"
      "  - name: local\n"
      "    discovery: {{id: 0, address: 127.0.0.1, port: {}}}\n"
      "    services: [archive, trainer, generator, evaluator, orchestrator]\n"
      "    evaluators: 2\n",
      DART_SOURCE_DIR, (dir / "runs").string(), dart::dds::testing::TestDomain(), port);
  dart::ChildProcess launch(
      {DART_BIN, "launch", (dir / "hosts.yaml").string(), "--logs", (dir / "logs").string()},
      dir / "launch.log");
  // Up: the launcher reports each loop service active (seen on dart/status).
  const std::vector<std::string> services = {"archive",     "trainer",     "generator",
                                             "evaluator-0", "evaluator-1", "orchestrator"};
  auto all_active = [&] {
    const std::string log = launch.Log();
    for (const auto& s : services) {
      if (!std::regex_search(log, std::regex("local +" + s + " +active"))) return false;
    }
    return true;
  };
  const auto end = std::chrono::steady_clock::now() + seconds(90);
  while (!all_active() && std::chrono::steady_clock::now() < end && launch.Running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(all_active()) << launch.Log();

  launch.Signal(SIGINT);
  EXPECT_EQ(launch.Wait(seconds(60)), 0) << launch.Log();
  const std::string log = launch.Log();
  EXPECT_NE(log.find("signal: stopping every process"), std::string::npos) << log;
  // Every started process exited 0, and none of their pids is still alive.
  const std::regex started("(\\S+) +started, pid (\\d+)");
  int count = 0;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), started);
       it != std::sregex_iterator(); ++it) {
    ++count;
    const std::string name = (*it)[1];
    EXPECT_TRUE(std::regex_search(log, std::regex("local +" + name + " +exited 0"))) << name;
    EXPECT_NE(::kill(std::stoi((*it)[2]), 0), 0) << name << " is still running";
  }
  EXPECT_EQ(count, 7);  // the server, 4 single services, 2 evaluators
}

}  // namespace
