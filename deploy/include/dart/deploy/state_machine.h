// The deploy's state machine (docs/deploy.md has it as a table), a pure class: time and the
// robot's LowState are handed in, a command comes out, so it is tested without DDS or a clock.
//
//   wait_state --LowState, tick advancing--> zero_torque --operator confirms--> soft_start
//   soft_start --soft_start_s passed--> hold --operator starts (after hold_min_s)--> stream
//   stream --clip ended--> hold_last --hold_last_s passed--> damping --damping_s--> done
//
// From every state after wait_state it goes to damping at once (a fault) on: LowState older than
// limits.state_timeout_s, a measured joint beyond its soft limit, a joint velocity or torque
// beyond its bound, the pelvis tilted or turning faster than the bounds, an e-stop, SIGINT.
// wait_state goes to done (a fault, nothing commanded) when no LowState comes in wait_state_s.
// Step() never allocates: reasons are written into a fixed buffer.
#pragma once

#include <array>
#include <cstdint>

#include "dart/deploy/deploy_config.h"
#include "dart/deploy/low_cmd.h"
#include "dart/deploy/policy_streamer.h"
#include "dart/deploy/reference.h"
#include "dart/robot/joint_table.h"

namespace dart::deploy {

enum class DeployState : uint8_t {
  kWaitState,
  kZeroTorque,
  kSoftStart,
  kHold,
  kStream,
  kHoldLast,
  kDamping,
  kDone
};
const char* ToString(DeployState state);  // "wait_state", "zero_torque", ...

// What the operator and the process asked for since the last Step (each a level, not an edge).
struct Inputs {
  bool confirm = false;    // a key press, the start topic or --yes
  bool estop = false;      // the e-stop topic
  bool interrupt = false;  // SIGINT / SIGTERM
};

struct Transition {
  DeployState from = DeployState::kWaitState, to = DeployState::kWaitState;
  double time = 0;  // the `now` of the Step that made it
  uint32_t tick = 0;
  bool fault = false;
  std::array<char, 192> reason{};  // NUL-terminated
};

// What to send this cycle.
struct Output {
  bool publish = false;  // false while no LowState was seen (no mode_machine to echo) and in done
  uint8_t mode_machine = 0;
  MotorTargets targets;
};

class StateMachine {
 public:
  // `joints` gives the gains (x gains scales), soft limits and torque bounds; `reference` must
  // outlive the machine.
  StateMachine(const DeployConfig& config, const robot::JointTable& joints,
               const JointReference& reference);
  // While streaming, the policy's targets instead of the clip's (the clip still sets the
  // stream's duration, the soft start's pose and hold_last's); null: the clip's. Must outlive
  // the machine.
  void SetPolicy(PolicyStreamer* policy) { policy_ = policy; }

  // A LowState sample received at `now` (seconds on any monotonic clock).
  void OnLowState(double now, const RobotState& state);
  // Advances to `now` and returns the command for this cycle.
  const Output& Step(double now, const Inputs& inputs);

  DeployState state() const { return state_; }
  bool done() const { return state_ == DeployState::kDone; }
  bool faulted() const { return faulted_; }
  // Transitions made by the last Step (0, 1 or 2: e.g. hold_last -> damping -> done is two).
  int new_transitions() const { return new_transitions_; }
  const Transition& transition(int i) const { return transitions_[static_cast<size_t>(i)]; }
  // Seconds into the clip while streaming (0 before, the clip's duration after).
  double stream_time() const { return stream_time_; }
  // `now` at the entry into stream, or -1.
  double stream_start() const { return stream_start_; }
  uint32_t stream_start_tick() const { return stream_start_tick_; }
  const RobotState& last_state() const { return robot_; }

 private:
  void Enter(DeployState to, double now, bool fault, const char* format, ...)
      __attribute__((format(printf, 5, 6)));
  // Empty reason when every bound holds; else writes into reason_ and returns false.
  bool CheckBounds(double now);
  void Hold(const MotorArray& q);

  DeployConfig config_;
  const JointReference& reference_;
  PolicyStreamer* policy_ = nullptr;
  MotorArray kp_{}, kd_{}, lower_{}, upper_{}, torque_bound_{};
  DeployState state_ = DeployState::kWaitState;
  double entered_ = -1;  // `now` when the current state began (-1: before the first Step)
  bool faulted_ = false;
  // LowState bookkeeping.
  bool have_state_ = false, tick_advanced_ = false;
  double state_time_ = 0;
  uint32_t first_tick_ = 0;
  RobotState robot_;
  // Soft start from the measured pose.
  MotorArray start_q_{}, first_q_{};
  bool confirmed_ = false;  // a start confirmation latched in hold
  double stream_time_ = 0, stream_start_ = -1;
  uint32_t stream_start_tick_ = 0;
  Output output_;
  std::array<Transition, 2> transitions_{};
  int new_transitions_ = 0;
  std::array<char, 160> reason_{};
};

}  // namespace dart::deploy
