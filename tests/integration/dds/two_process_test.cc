// Two real `dart serve` processes (a probe sending EvalJobs and an echo answering with
// EvalResults) on their own domain over the loopback profile, observed by a third process,
// `dart monitor --once --json`. Every child is killed on the way out, even on failure.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dart/test_support/domain_id.h"

extern char** environ;

namespace {

using nlohmann::json;

// A child process with stdout and stderr in a log file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log) : log_(log) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  bool Running() {
    int status = 0;
    if (pid_ <= 0) return false;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }
  // Waits for the exit; -1 on timeout (the child is then killed by the destructor).
  int Wait(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (Running()) {
      if (std::chrono::steady_clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return exit_code_;
  }
  int Terminate(std::chrono::seconds timeout) {
    if (pid_ > 0) ::kill(pid_, SIGTERM);
    return Wait(timeout);
  }
  std::string Log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  std::string log_;
};

const json* FindBy(const json& array, const std::string& key, const std::string& value) {
  for (const auto& item : array) {
    if (item.value(key, "") == value) return &item;
  }
  return nullptr;
}

class TwoProcesses : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = std::to_string(dart::dds::testing::TestDomain());
    tmp_ = ::testing::TempDir();
  }
  std::vector<std::string> Serve(const std::string& kind, const std::string& id) {
    return {DART_BIN, "serve", kind, "--id", id, "--domain", domain_, "--profile", "loopback"};
  }
  json Monitor(const std::string& tag) {
    Child monitor({DART_BIN, "monitor", "--once", "--json", "--window", "2", "--domain", domain_,
                   "--profile", "loopback"},
                  tmp_ + "dart_monitor_" + tag + ".log");
    EXPECT_TRUE(monitor.started());
    EXPECT_EQ(monitor.Wait(std::chrono::seconds(30)), 0) << monitor.Log();
    const std::string out = monitor.Log();
    try {
      return json::parse(out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "monitor output is not JSON: " << e.what() << "\n" << out;
      return json::object();
    }
  }
  std::string domain_, tmp_;
};

TEST_F(TwoProcesses, ExchangeJobsAndAreSeenByTheMonitor) {
  const std::string echo_id = "echo-" + domain_, probe_id = "probe-" + domain_;
  Child echo(Serve("echo", echo_id), tmp_ + "dart_echo.log");
  auto probe_args = Serve("probe", probe_id);
  probe_args.insert(probe_args.end(), {"--target", echo_id, "--period-ms", "100"});
  Child probe(probe_args, tmp_ + "dart_probe.log");
  ASSERT_TRUE(echo.started() && probe.started());

  // Poll the monitor until it sees the exchange (normally the first try).
  json graph;
  auto exchanged = [&](const json& g) {
    const json* p = g.contains("services") ? FindBy(g["services"], "id", probe_id) : nullptr;
    return p != nullptr && (*p)["counters"].value("results_received", 0) > 0 &&
           FindBy(g["services"], "id", echo_id) != nullptr;
  };
  for (int attempt = 0; attempt < 4 && !exchanged(graph); ++attempt) {
    ASSERT_TRUE(echo.Running()) << echo.Log();
    ASSERT_TRUE(probe.Running()) << probe.Log();
    graph = Monitor(std::to_string(attempt));
  }
  ASSERT_TRUE(exchanged(graph)) << graph.dump(2);
  EXPECT_EQ(graph["domain"], std::stoi(domain_));

  for (const auto& id : {echo_id, probe_id}) {
    const json* s = FindBy(graph["services"], "id", id);
    ASSERT_NE(s, nullptr) << id;
    EXPECT_EQ((*s)["state"], "active") << id;
    EXPECT_TRUE((*s)["alive"].get<bool>()) << id;
    EXPECT_GT((*s)["pid"].get<int>(), 0);
    EXPECT_LT((*s)["age_s"].get<double>(), 2.0);
  }
  EXPECT_GT((*FindBy(graph["services"], "id", echo_id))["counters"].value("jobs_received", 0), 0);

  const json& topics = graph["topics"];
  const json* jobs = FindBy(topics, "name", "dart/eval/jobs");
  const json* results = FindBy(topics, "name", "dart/eval/results");
  const json* status = FindBy(topics, "name", "dart/status");
  ASSERT_TRUE(jobs && results && status) << topics.dump(2);
  EXPECT_EQ((*jobs)["type"], "dart::msg::EvalJob");
  EXPECT_EQ((*results)["type"], "dart::msg::EvalResult");
  EXPECT_EQ((*status)["type"], "dart::msg::ServiceStatus");
  EXPECT_EQ((*jobs)["writers"], 1);  // the probe
  EXPECT_EQ((*jobs)["readers"], 1);  // the echo
  EXPECT_EQ((*results)["writers"], 1);
  EXPECT_EQ((*results)["readers"], 1);
  EXPECT_EQ((*status)["writers"], 2);                // one status writer per service
  EXPECT_GT((*jobs)["rate_hz"].get<double>(), 2.0);  // probe sends 10 jobs/s

  int dart_participants = 0;
  for (const auto& p : graph["participants"]) {
    if (p["name"].get<std::string>().rfind("dart serve", 0) == 0) ++dart_participants;
    EXPECT_EQ(p["guid_prefix"].get<std::string>().size(), 35u);
  }
  EXPECT_EQ(dart_participants, 2);

  // SIGTERM: both deactivate, publish finalized and exit 0.
  EXPECT_EQ(probe.Terminate(std::chrono::seconds(15)), 0) << probe.Log();
  EXPECT_EQ(echo.Terminate(std::chrono::seconds(15)), 0) << echo.Log();
  const json after = Monitor("after");
  EXPECT_EQ(after["services"].size(), 0u) << after.dump(2);
}

}  // namespace
