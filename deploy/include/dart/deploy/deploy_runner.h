// The deploy over DDS: reads rt/lowstate (CRC checked; a sample with a wrong CRC is dropped and
// counted), runs the state machine at loop.rate_hz on its own thread (PrepareRealtime, the
// absolute-schedule PeriodicClock, no allocation in the cycle), writes rt/lowcmd after checking
// each sample's CRC once more, and hands every transition to a second thread that logs it and
// publishes it on dart/deploy/status. Operator confirmations come from --yes (auto_confirm), a
// line on stdin (stdin_confirm) or DEPLOY_CONFIRM on dart/deploy/command; DEPLOY_ESTOP there is
// the e-stop; SIGINT/SIGTERM through dds::ShutdownSignal (installed by the caller).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "dart/dds/participant.h"
#include "dart/deploy/deploy_config.h"
#include "dart/deploy/policy_streamer.h"
#include "dart/deploy/reference.h"
#include "dart/deploy/state_machine.h"
#include "dart/robot/joint_table.h"

namespace dart::deploy {

// The deploy's own topics (docs/topics.md): status reliable, volatile, keep-last 8 (the goals'
// class: a burst of transitions is kept), commands reliable keep-all (the work class).
inline constexpr const char* kStatusTopic = "dart/deploy/status";
inline constexpr const char* kCommandTopic = "dart/deploy/command";

struct RunOptions {
  DeployConfig config;
  bool auto_confirm = false;   // --yes: refused on domain 0 (the robot's)
  bool stdin_confirm = false;  // Enter on stdin confirms
  // The participant to use (tests hand in a loopback one); null: MakeParticipant(config.network).
  std::shared_ptr<dds::Participant> participant;
  // Streams with this policy's targets (policy_streamer.h); null: the clip's joint targets.
  std::shared_ptr<PolicyStreamer> policy;
};

struct RunResult {
  DeployState final_state = DeployState::kWaitState;
  bool faulted = false;
  std::vector<Transition> transitions;
  uint32_t stream_start_tick = 0;  // LowState tick when streaming began (0: never)
  uint64_t cycles = 0, published = 0;
  uint64_t lowstate_received = 0, lowstate_bad_crc = 0;
  uint64_t crc_guard_drops = 0;  // LowCmds not written because their CRC did not check
  int64_t overruns = 0;          // missed loop deadlines
  int64_t max_latency_ns = 0;    // latest wake-up after a deadline
};

// Runs the deploy to its end (done). Throws dart::Error before anything is commanded for a bad
// setup (--yes on domain 0, DDS entities that cannot be created).
RunResult RunDeploy(const JointReference& reference, const robot::JointTable& joints,
                    const RunOptions& options);

}  // namespace dart::deploy
