#include "dart/deploy/deploy_runner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "dart/core/error.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/dds/topics.h"
#include "dart/dds/unitree_crc.h"
#include "dart/deploy/network.h"
#include "dart/deploy/realtime.h"
#include "deploy.h"
#include "deployPubSubTypes.h"
#include "unitree_hgPubSubTypes.h"

namespace dart::deploy {
namespace {

using LowCmdT = unitree_hg::msg::dds_::LowCmd_PubSubType;
using LowStateT = unitree_hg::msg::dds_::LowState_PubSubType;
using StatusT = dart::msg::DeployTransitionPubSubType;
using CommandT = dart::msg::DeployCommandPubSubType;

// Single producer (the loop) / single consumer (the reporter): a full ring drops the newest.
class TransitionRing {
 public:
  bool Push(const Transition& t) {
    const uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= kSize) return false;
    slots_[head % kSize] = t;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  bool Pop(Transition& t) {
    const uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    t = slots_[tail % kSize];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

 private:
  static constexpr uint64_t kSize = 64;
  std::array<Transition, kSize> slots_{};
  std::atomic<uint64_t> head_{0}, tail_{0};
};

// The latest LowState, written by the DDS listener, read by the loop.
struct StateMailbox {
  std::mutex mutex;
  RobotState state;
  double received = 0;
  uint64_t seq = 0;
};

}  // namespace

RunResult RunDeploy(const JointReference& reference, const robot::JointTable& joints,
                    const RunOptions& options) {
  const DeployConfig& config = options.config;
  const int domain = options.participant ? options.participant->domain_id() : config.network.domain;
  if (options.auto_confirm && domain == 0) {
    Fail("deploy: --yes is refused on domain 0 (the robot's): a person confirms on the robot");
  }
  auto participant =
      options.participant ? options.participant : MakeParticipant(config.network, "dart-deploy");
  const double t0 = MonotonicSeconds();
  StateMailbox mailbox;
  std::atomic<uint64_t> received{0}, bad_crc{0};
  // Shared with the stdin reader, which outlives this call (a blocking read cannot be stopped).
  auto confirm = std::make_shared<std::atomic<bool>>(false);
  std::atomic<bool> estop{false};

  dds::Publisher<LowCmdT> lowcmd(participant, dds::topics::kLowCmd, dds::TopicClass::kRealtime);
  dds::Publisher<StatusT> status(participant, kStatusTopic, dds::TopicClass::kGoals);
  dds::Subscriber<LowStateT>::Callbacks state_cb;
  state_cb.on_sample = [&](const unitree_hg::msg::dds_::LowState_& s, const auto&) {
    received.fetch_add(1, std::memory_order_relaxed);
    if (!dds::CrcMatches(s)) {
      bad_crc.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const double now = MonotonicSeconds() - t0;
    std::lock_guard<std::mutex> lock(mailbox.mutex);
    ReadLowState(s, mailbox.state);
    mailbox.received = now;
    ++mailbox.seq;
  };
  dds::Subscriber<LowStateT> lowstate(participant, dds::topics::kLowState,
                                      dds::TopicClass::kRealtime, state_cb);
  dds::Subscriber<CommandT>::Callbacks command_cb;
  command_cb.on_sample = [&](const dart::msg::DeployCommand& c, const auto&) {
    if (c.kind() == dart::msg::DEPLOY_ESTOP) {
      estop.store(true);
      spdlog::warn("deploy: e-stop from {}", c.sender().to_string());
    } else {
      confirm->store(true);
      spdlog::info("deploy: confirmation from {}", c.sender().to_string());
    }
  };
  dds::Subscriber<CommandT> commands(participant, kCommandTopic, dds::TopicClass::kWork,
                                     command_cb);
  if (options.stdin_confirm) {
    // Detached: a blocking read cannot be interrupted; it ends with the process.
    std::thread([confirm] {
      std::string line;
      while (std::getline(std::cin, line)) confirm->store(true);
    }).detach();
  }

  StateMachine machine(config, joints, reference);
  machine.SetPolicy(options.policy.get());
  TransitionRing ring;
  std::atomic<bool> loop_done{false};
  RunResult result;

  // The reporter: logs each transition and publishes it (allocation is fine here).
  std::thread reporter([&] {
    uint64_t seq = 0;
    auto drain = [&] {
      Transition t;
      while (ring.Pop(t)) {
        result.transitions.push_back(t);
        const std::string line =
            fmt::format("deploy: {} -> {} at {:.3f} s (tick {}): {}", ToString(t.from),
                        ToString(t.to), t.time, t.tick, t.reason.data());
        if (t.fault) {
          spdlog::warn("{}", line);
        } else {
          spdlog::info("{}", line);
        }
        dart::msg::DeployTransition sample;
        sample.seq(++seq);
        sample.from_state(ToString(t.from));
        sample.to_state(ToString(t.to));
        sample.reason(t.reason.data());
        sample.time_s(t.time);
        sample.tick(t.tick);
        sample.fault(t.fault);
        try {
          status.Write(sample);
        } catch (const Error& e) {
          spdlog::warn("deploy: {}", e.what());
        }
      }
    };
    while (!loop_done.load()) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    drain();
  });

  std::thread loop([&] {
    PrepareRealtime(config.loop);
    unitree_hg::msg::dds_::LowCmd_ cmd;
    PeriodicClock clock(config.loop.rate_hz);
    uint64_t seen = 0;
    RobotState state;
    clock.Start();
    while (!machine.done()) {
      clock.Wait();
      result.max_latency_ns = std::max(result.max_latency_ns, clock.last_latency_ns());
      const double now = MonotonicSeconds() - t0;
      double when = 0;
      bool fresh = false;
      {
        std::lock_guard<std::mutex> lock(mailbox.mutex);
        if (mailbox.seq != seen) {
          seen = mailbox.seq;
          state = mailbox.state;
          when = mailbox.received;
          fresh = true;
        }
      }
      if (fresh) machine.OnLowState(when, state);
      Inputs in;
      in.confirm = options.auto_confirm || confirm->exchange(false);
      in.estop = estop.load();
      in.interrupt = dds::ShutdownSignal::Requested();
      const Output& out = machine.Step(now, in);
      for (int i = 0; i < machine.new_transitions(); ++i) ring.Push(machine.transition(i));
      ++result.cycles;
      if (out.publish) {
        BuildLowCmd(out.targets, out.mode_machine, cmd);
        if (!LowCmdCrcOk(cmd)) {
          ++result.crc_guard_drops;
          continue;
        }
        try {
          lowcmd.Write(cmd);
          ++result.published;
        } catch (const Error&) {
          // best effort: the next cycle writes again; a robot that hears nothing goes stale
        }
      }
    }
    result.overruns = clock.overruns();
  });
  loop.join();
  loop_done.store(true);
  reporter.join();
  result.final_state = machine.state();
  result.faulted = machine.faulted();
  result.stream_start_tick = machine.stream_start() >= 0 ? machine.stream_start_tick() : 0;
  result.lowstate_received = received.load();
  result.lowstate_bad_crc = bad_crc.load();
  return result;
}

}  // namespace dart::deploy
