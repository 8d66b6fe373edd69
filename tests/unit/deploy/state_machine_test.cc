// The deploy's state machine without DDS or a clock: time and LowState handed in at 500 Hz.
#include "dart/deploy/state_machine.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dart/core/config.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/expect_error.h"

namespace dart::deploy {
namespace {

constexpr double kDt = 0.002;

const robot::JointTable& Joints() {
  static const robot::RobotModel model = robot::RobotModel::Load();
  return model.joints();
}

// A standing clip at the default pose with joint 3 (left knee) moving by `swing` over 1 s.
motion::Clip StandingClip(double swing = 0.0) {
  motion::Clip clip;
  clip.fps = 50;
  const int frames = 51;
  clip.root_pos = motion::RowMatrix::Zero(frames, 3);
  clip.root_quat = motion::RowMatrix::Zero(frames, 4);
  clip.joint_pos.resize(frames, 29);
  for (int t = 0; t < frames; ++t) {
    clip.root_pos(t, 2) = 0.79;
    clip.root_quat(t, 0) = 1;
    for (int j = 0; j < 29; ++j) clip.joint_pos(t, j) = Joints()[j].default_q;
    clip.joint_pos(t, 3) += swing * t / (frames - 1);
  }
  return clip;
}

DeployConfig TestConfig() {
  DeployConfig c;
  c.phases.soft_start_s = 0.5;
  c.phases.hold_min_s = 0.2;
  c.phases.hold_last_s = 0.3;
  c.phases.damping_s = 0.1;
  c.phases.wait_state_s = 1.0;
  return c;
}

RobotState Standing() {
  RobotState s;
  s.mode_machine = 5;
  for (int j = 0; j < 29; ++j) s.q[static_cast<size_t>(j)] = Joints()[j].default_q;
  return s;
}

// Drives a machine: one LowState per 2 ms cycle (tick in ms, as unitree_mujoco).
struct Driver {
  explicit Driver(const motion::Clip& clip, DeployConfig config = TestConfig())
      : reference(clip, Joints(), config.limits.target_margin),
        machine(config, Joints(), reference) {}
  // Runs `seconds` of cycles; feeds a state unless `feed` is false. Returns the last output.
  const Output& Run(double seconds, Inputs in = {}, bool feed = true) {
    const Output* out = nullptr;
    const int n = std::max(1, static_cast<int>(std::lround(seconds / kDt)));
    for (int i = 0; i < n; ++i) {
      now += kDt;
      if (feed) {
        state.tick += 2;
        machine.OnLowState(now, state);
      }
      out = &machine.Step(now, in);
      for (int k = 0; k < machine.new_transitions(); ++k) log.push_back(machine.transition(k));
      if (machine.done()) break;
    }
    return *out;
  }
  // Runs until `target` is entered or `limit` seconds passed; returns the time it took.
  double RunUntil(DeployState target, double limit, Inputs in = {}, bool feed = true) {
    const double start = now;
    while (machine.state() != target && now - start < limit) Run(kDt, in, feed);
    return now - start;
  }
  JointReference reference;
  StateMachine machine;
  RobotState state = Standing();
  double now = 0;
  std::vector<Transition> log;
};

Inputs Confirm() {
  Inputs in;
  in.confirm = true;
  return in;
}

TEST(StateMachine, WalksThroughEveryPhaseInOrder) {
  Driver d(StandingClip(0.3));
  Output out = d.Run(0.01);
  EXPECT_EQ(d.machine.state(), DeployState::kZeroTorque) << "two LowStates with ticks 2, 4";
  EXPECT_TRUE(out.publish);
  EXPECT_EQ(out.mode_machine, 5) << "echoed from LowState";
  for (size_t j = 0; j < 29; ++j) {
    EXPECT_EQ(out.targets.kp[j], 0.0);
    EXPECT_EQ(out.targets.kd[j], 0.0);
    EXPECT_EQ(out.targets.tau[j], 0.0);
  }
  d.Run(1.0);  // no confirmation: it stays in zero torque
  EXPECT_EQ(d.machine.state(), DeployState::kZeroTorque);

  // The measured pose is off the first frame: the soft start begins there.
  d.state.q[0] += 0.2;
  out = d.Run(kDt, Confirm());
  EXPECT_EQ(d.machine.state(), DeployState::kSoftStart);
  EXPECT_NEAR(out.targets.q[0], d.state.q[0], 1e-9);
  EXPECT_NEAR(out.targets.kp[0], Joints()[0].kp, 1e-9);
  out = d.Run(0.25);
  EXPECT_NEAR(out.targets.q[0], Joints()[0].default_q + 0.1, 0.002) << "half way at 0.25 s";
  const double soft = d.RunUntil(DeployState::kHold, 1.0);
  EXPECT_NEAR(soft, 0.25, 0.005);
  d.state = Standing();
  // Hold waits for the start confirmation, and at least hold_min_s.
  d.Run(0.5);
  EXPECT_EQ(d.machine.state(), DeployState::kHold);
  out = d.Run(kDt, Confirm());
  EXPECT_EQ(d.machine.state(), DeployState::kStream) << "held 0.5 s > hold_min_s";
  out = d.Run(0.5);
  EXPECT_NEAR(d.machine.stream_time(), 0.5, 1e-6);
  EXPECT_NEAR(out.targets.q[3], Joints()[3].default_q + 0.15, 1e-3) << "clip interpolated";
  EXPECT_NEAR(out.targets.dq[3], 0.3, 1e-3);
  const double stream = 0.5 + d.RunUntil(DeployState::kHoldLast, 2.0);
  EXPECT_NEAR(stream, 1.0, 0.005) << "the clip lasts 1 s";
  EXPECT_NEAR(d.RunUntil(DeployState::kDamping, 1.0), 0.3, 0.005);
  out = d.Run(kDt);
  for (size_t j = 0; j < 29; ++j) {
    EXPECT_EQ(out.targets.kp[j], 0.0);
    EXPECT_EQ(out.targets.kd[j], 8.0);
  }
  d.Run(0.2);
  EXPECT_TRUE(d.machine.done());
  EXPECT_FALSE(d.machine.faulted());
  const std::vector<DeployState> order = {
      DeployState::kZeroTorque, DeployState::kSoftStart, DeployState::kHold, DeployState::kStream,
      DeployState::kHoldLast,   DeployState::kDamping,   DeployState::kDone};
  ASSERT_EQ(d.log.size(), order.size());
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(d.log[i].to, order[i]) << i;
}

TEST(StateMachine, WaitsForAnAdvancingTick) {
  Driver d(StandingClip());
  d.machine.OnLowState(0.0, d.state);
  for (int i = 1; i < 100; ++i) {  // the same tick again and again
    d.machine.OnLowState(i * kDt, d.state);
    d.machine.Step(i * kDt, {});
    EXPECT_EQ(d.machine.state(), DeployState::kWaitState);
  }
  Driver none(StandingClip());
  const Output& out = none.Run(1.1, {}, false);
  EXPECT_FALSE(out.publish) << "nothing commanded without a LowState";
  EXPECT_TRUE(none.machine.done());
  EXPECT_TRUE(none.machine.faulted());
}

// Streaming, then the LowState stops: damping within the timeout (50 ms) plus one cycle.
TEST(StateMachine, StaleStateGoesToDampingWithinTheTimeout) {
  Driver d(StandingClip());
  d.Run(0.01);
  d.Run(kDt, Confirm());
  d.RunUntil(DeployState::kStream, 2.0, Confirm());
  ASSERT_EQ(d.machine.state(), DeployState::kStream);
  const double t = d.RunUntil(DeployState::kDamping, 1.0, {}, false);
  EXPECT_GT(t, 0.05);
  EXPECT_LE(t, 0.05 + kDt + 1e-9);
  EXPECT_TRUE(d.machine.faulted());
  EXPECT_NE(std::string(d.log.back().reason.data()).find("stale"), std::string::npos);

  // A LowState that keeps coming with a frozen tick is stale too.
  Driver frozen(StandingClip());
  frozen.Run(0.01);
  frozen.Run(kDt, Confirm());
  double now = frozen.now;
  for (int i = 0; i < 40 && frozen.machine.state() != DeployState::kDamping; ++i) {
    now += kDt;
    frozen.machine.OnLowState(now, frozen.state);
    frozen.machine.Step(now, {});
  }
  EXPECT_EQ(frozen.machine.state(), DeployState::kDamping);
}

// Each bound alone sends it to damping in the cycle that sees it.
TEST(StateMachine, ALimitCrossedGoesToDampingAtOnce) {
  struct Case {
    const char* what;
    std::function<void(RobotState&)> spoil;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"knee beyond its soft limit", [](RobotState& s) { s.q[3] = Joints()[3].upper - 0.01; },
       "soft limits"},
      {"joint velocity", [](RobotState& s) { s.dq[7] = -10.5; }, "velocity"},
      {"torque", [](RobotState& s) { s.tau_est[0] = 0.96 * Joints()[0].effort; }, "torque"},
      {"tilt",
       [](RobotState& s) {
         s.quat = {std::cos(0.55), std::sin(0.55), 0, 0};
       },
       "tilt"},
      {"gyro",
       [](RobotState& s) {
         s.gyro = {0, 0, 6.5};
       },
       "angular velocity"},
      {"nan", [](RobotState& s) { s.q[5] = std::nan(""); }, "non-finite"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Driver d(StandingClip());
    d.Run(0.01);
    d.Run(kDt, Confirm());
    d.Run(0.1);
    ASSERT_EQ(d.machine.state(), DeployState::kSoftStart);
    c.spoil(d.state);
    d.Run(kDt);
    EXPECT_EQ(d.machine.state(), DeployState::kDamping);
    EXPECT_NE(std::string(d.log.back().reason.data()).find(c.reason), std::string::npos)
        << d.log.back().reason.data();
  }
  // Just inside every bound: it carries on.
  Driver ok(StandingClip());
  ok.Run(0.01);
  ok.Run(kDt, Confirm());
  ok.state.dq[7] = -9.9;
  ok.state.tau_est[0] = 0.94 * Joints()[0].effort;
  ok.state.quat = {std::cos(0.45), std::sin(0.45), 0, 0};  // 0.9 rad
  ok.state.gyro = {0, 0, 5.9};
  ok.Run(0.1);
  EXPECT_EQ(ok.machine.state(), DeployState::kSoftStart);
}

TEST(StateMachine, EStopAndInterruptGoToDamping) {
  for (const bool estop : {true, false}) {
    SCOPED_TRACE(estop);
    Driver d(StandingClip());
    d.Run(0.01);
    d.Run(kDt, Confirm());
    d.RunUntil(DeployState::kStream, 2.0, Confirm());
    Inputs in;
    (estop ? in.estop : in.interrupt) = true;
    const Output& out = d.Run(kDt, in);
    EXPECT_EQ(d.machine.state(), DeployState::kDamping);
    EXPECT_EQ(out.targets.kp[0], 0.0);
    EXPECT_EQ(out.targets.kd[0], 8.0);
    EXPECT_NE(std::string(d.log.back().reason.data()).find(estop ? "e-stop" : "interrupted"),
              std::string::npos);
    d.Run(0.5, in);
    EXPECT_TRUE(d.machine.done()) << "damping_s later";
  }
  // An e-stop in zero torque goes to damping too.
  Driver z(StandingClip());
  z.Run(0.01);
  Inputs in;
  in.estop = true;
  z.Run(kDt, in);
  EXPECT_EQ(z.machine.state(), DeployState::kDamping);
}

TEST(JointReference, InterpolatesAndClampsIntoTheSoftLimits) {
  motion::Clip clip = StandingClip(0.3);
  clip.joint_pos(10, 3) = Joints()[3].upper + 0.5;  // beyond the knee's range
  const JointReference ref(clip, Joints(), 0.05);
  EXPECT_EQ(ref.clamped_frames(), 1);
  MotorArray q, dq;
  ref.Sample(0.01, q, dq);  // half way between frames 0 and 1
  EXPECT_NEAR(q[3], Joints()[3].default_q + 0.003, 1e-9);
  ref.Sample(0.2, q, dq);
  EXPECT_NEAR(q[3], Joints()[3].upper - 0.05, 1e-9);
  ref.Sample(5.0, q, dq);
  EXPECT_NEAR(q[3], Joints()[3].default_q + 0.3, 1e-9) << "the last frame past the end";
}

TEST(DeployConfig, DefaultFileLoadsAndBadKeysAreNamed) {
  const DeployConfig c = DeployConfig::Load();
  EXPECT_EQ(c.network.domain, 0);
  EXPECT_DOUBLE_EQ(c.limits.state_timeout_s, 0.05);
  EXPECT_DOUBLE_EQ(c.phases.damping_kd, 8.0);
  test_support::ExpectError(
      [] { DeployConfig::FromConfig(Config::Parse("limits: {max_tilt_rad: 1}", "<t>")); },
      {"max_tilt_rad", "max_tilt"});
  test_support::ExpectError(
      [] { DeployConfig::FromConfig(Config::Parse("limits: {state_timeout_s: 5}", "<t>")); },
      {"limits.state_timeout_s"});
  test_support::ExpectError(
      [] { DeployConfig::FromConfig(Config::Parse("loop: {lock_memory: maybe}", "<t>")); },
      {"loop.lock_memory"});
}

}  // namespace
}  // namespace dart::deploy
