// Wire compatibility with unitree_sdk2's middleware: the real `dart deploy` (Fast DDS 2.9, the
// loopback profile) streams a standing clip to cyclone_g1, a G1 played on Cyclone DDS 0.10 (C,
// type support from its own IDL, tests/integration/wire/unitree_hg_cyclone.idl), on this test's
// domain. Both directions are checked field by field: the deploy accepts Cyclone's LowState_
// (its CRC, an advancing tick: it leaves wait_state and streams the clip to its end), and every
// LowCmd_ Cyclone reads has unitree_sdk2's CRC and layout, echoes mode_machine, and in zero
// torque / damping holds exactly the pose Cyclone published.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/domain_id.h"
#include "dart/test_support/run_dart.h"
#include "dart/test_support/temp_dir.h"

extern char** environ;

namespace dart {
namespace {

namespace fs = std::filesystem;

constexpr int kRateHz = 500;           // both sides: the deploy's loop.rate_hz and cyclone_g1's
constexpr int kModeMachine = 7;        // not the sim bridge's 5: the deploy must echo what it reads
constexpr int kJoint = 3;              // left knee: cyclone_g1 reports its q*
constexpr float kPublishedQ = 0.004f;  // cyclone_g1 reports motor m at 0.001 (m + 1) rad
constexpr double kClipSeconds = 2.0;
// The deploy's phases, shortened (docs/deploy.md has the defaults). The staleness bound is
// relaxed from 50 ms to 0.2 s as in deploy_sim_test: a stall of this shared machine must not
// fail a wire test (the bound itself is deploy_runner_test's).
constexpr double kSoftStart = 0.5, kHoldMin = 0.2, kHoldLast = 0.2, kDamping = 0.4;

// The default pose for kClipSeconds at 50 fps.
motion::Clip StandingClip(const robot::RobotModel& robot) {
  const int frames = static_cast<int>(kClipSeconds * 50) + 1;
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos = motion::RowMatrix::Zero(frames, 3);
  clip.root_pos.col(2).setConstant(0.76);
  clip.root_quat = motion::RowMatrix::Zero(frames, 4);
  clip.root_quat.col(0).setOnes();
  clip.joint_pos.resize(frames, 29);
  for (int j = 0; j < 29; ++j) clip.joint_pos.col(j).setConstant(robot.joints()[j].default_q);
  return clip;
}

// A child process with stdout / stderr in files, without CYCLONEDDS_URI in its environment
// (cyclone_g1 then configures Cyclone for loopback itself).
pid_t Spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "CYCLONEDDS_URI=", 15) != 0) envp.push_back(*e);
  }
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// The exit status (128 + signal), or -1 when it did not end within `timeout` (then it is killed).
int WaitFor(pid_t pid, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (done < 0) return -1;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

TEST(WireCyclone, DeployStreamsToACycloneG1) {
  const int domain = dart::dds::testing::TestDomain();
  const fs::path dir = dart::test_support::MakeTempDir("wire_cyclone");
  const robot::RobotModel robot = robot::RobotModel::Load();
  const fs::path clip = dir / "standing.npz";
  motion::WriteClipNpz(StandingClip(robot), clip);

  const auto start = std::chrono::steady_clock::now();
  const fs::path g1_out = dir / "cyclone_g1.json", g1_err = dir / "cyclone_g1.log";
  // It stops 1 s after the last LowCmd (the deploy has ended), at the latest after 60 s.
  const pid_t g1 = Spawn({CYCLONE_G1_BIN, "--domain", std::to_string(domain), "--mode-machine",
                          std::to_string(kModeMachine), "--joint", std::to_string(kJoint),
                          "--seconds", "60", "--idle-exit", "1"},
                         g1_out, g1_err);
  ASSERT_GT(g1, 0) << "could not start " << CYCLONE_G1_BIN;

  char sets[512];
  std::snprintf(sets, sizeof(sets),
                "--set loop.lock_memory=false --set phases.wait_state_s=10 "
                "--set phases.soft_start_s=%g --set phases.hold_min_s=%g "
                "--set phases.hold_last_s=%g --set phases.damping_s=%g "
                "--set limits.state_timeout_s=0.2",
                kSoftStart, kHoldMin, kHoldLast, kDamping);
  const dart::test_support::DartResult deploy =
      dart::test_support::RunDart(DART_BIN,
                                  "deploy '" + clip.string() + "' --domain " +
                                      std::to_string(domain) + " --interface lo --yes " + sets,
                                  dir);
  const int g1_code = WaitFor(g1, std::chrono::seconds(30));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string g1_text = dart::test_support::ReadText(g1_out);
  const std::string log = deploy.out + deploy.err;
  std::cout << "deploy:\n"
            << log << "cyclone_g1 (exit " << g1_code << "): " << g1_text
            << dart::test_support::ReadText(g1_err) << "wall " << wall << " s\n";

  // The deploy heard Cyclone's LowState_ (valid CRC, advancing tick) and streamed to the end.
  ASSERT_EQ(deploy.code, 0) << log;
  EXPECT_NE(log.find("wait_state -> zero_torque"), std::string::npos) << log;
  EXPECT_NE(log.find("hold -> stream"), std::string::npos) << log;
  EXPECT_NE(log.find("stream -> hold_last"), std::string::npos) << log;
  EXPECT_NE(log.find("damping -> done"), std::string::npos) << log;
  std::smatch m;
  const std::regex summary(R"((\d+) LowCmds, (\d+) LowStates \((\d+) with a bad CRC dropped\))");
  ASSERT_TRUE(std::regex_search(log, m, summary)) << log;
  const long published = std::stol(m[1]), states = std::stol(m[2]), states_bad = std::stol(m[3]);
  EXPECT_EQ(states_bad, 0) << "Cyclone's LowState_ CRC rejected by the deploy";

  // Commands from zero torque to the end of damping, at 500 Hz.
  const double active = kSoftStart + kHoldMin + kClipSeconds + kHoldLast + kDamping;
  const long expected = static_cast<long>(active * kRateHz);
  // Margins: 10 % of the expected count (0.33 s of cycles) for stalls of the shared machine
  // (measured: up to 110 ms, the deploy then skips the missed deadlines);
  // Cyclone must read at least 95 % of what the deploy wrote (best effort on loopback: measured
  // 100 %, docs/deploy.md); the deploy hears LowStates at 500 Hz the whole time it publishes.
  EXPECT_GE(published, expected * 9 / 10);
  EXPECT_GE(states, published * 9 / 10);

  ASSERT_EQ(g1_code, 0) << g1_text << dart::test_support::ReadText(g1_err);
  const nlohmann::json g = nlohmann::json::parse(g1_text);
  const long received = g.at("received");
  EXPECT_GE(received, expected * 9 / 10);
  EXPECT_GE(received, published * 95 / 100);
  EXPECT_LE(received, published);
  EXPECT_EQ(g.at("crc_ok").get<long>(), received);
  EXPECT_EQ(g.at("crc_bad").get<long>(), 0);
  EXPECT_EQ(g.at("layout_bad").get<long>(), 0);
  EXPECT_EQ(g.at("echo_bad").get<long>(), 0);
  // Zero torque and damping (kDamping s) hold the measured pose: q* = what Cyclone published.
  // A quarter of damping's cycles: the deploy's loop skips the deadlines it misses, and on this
  // loaded machine it stalled up to 110 ms (55 cycles) once in a run (docs/deploy.md).
  EXPECT_GE(g.at("echo_checked").get<long>(), static_cast<long>(kDamping * kRateHz / 4));
  EXPECT_EQ(g.at("first_q").get<float>(), kPublishedQ);
  EXPECT_EQ(g.at("last_q").get<float>(), kPublishedQ);
  // The soft start reaches the clip's knee (the default pose) exactly: a float, as BuildLowCmd
  // casts it.
  EXPECT_FLOAT_EQ(g.at("max_q").get<float>(), static_cast<float>(robot.joints()[kJoint].default_q));
  EXPECT_NEAR(g.at("rate_hz").get<double>(), kRateHz, kRateHz * 0.1);
  EXPECT_GE(g.at("states_published").get<long>(), states);
  EXPECT_EQ(g.at("mode_machine").get<int>(), kModeMachine);
}

}  // namespace
}  // namespace dart
