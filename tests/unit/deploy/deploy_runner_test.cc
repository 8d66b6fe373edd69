// The deploy over real Fast DDS on this test's own domain, against a LowState writer of the
// test's (no simulator): every LowCmd that leaves it has a good CRC and the robot's layout, a
// LowState with a bad CRC is dropped, a LowState that stops sends it to damping within the
// timeout, the e-stop topic sends it to damping, and each transition is published.
#include "dart/deploy/deploy_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/dds/unitree_crc.h"
#include "dart/deploy/realtime.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/test_domain.h"
#include "deployPubSubTypes.h"
#include "unitree_hgPubSubTypes.h"

namespace dart::deploy {
namespace {

using LowCmdT = unitree_hg::msg::dds_::LowCmd_PubSubType;
using LowStateT = unitree_hg::msg::dds_::LowState_PubSubType;

const robot::JointTable& Joints() {
  static const robot::RobotModel model = robot::RobotModel::Load();
  return model.joints();
}

motion::Clip Standing(int frames) {
  motion::Clip clip;
  clip.root_pos = motion::RowMatrix::Zero(frames, 3);
  clip.root_quat = motion::RowMatrix::Zero(frames, 4);
  clip.root_quat.col(0).setOnes();
  clip.joint_pos.resize(frames, 29);
  for (int j = 0; j < 29; ++j) clip.joint_pos.col(j).setConstant(Joints()[j].default_q);
  return clip;
}

RunOptions FastOptions(std::shared_ptr<dds::Participant> participant) {
  RunOptions o;
  o.config.loop.lock_memory = false;
  o.config.phases.wait_state_s = 5.0;
  o.config.phases.soft_start_s = 0.1;
  o.config.phases.hold_min_s = 0.05;
  o.config.phases.hold_last_s = 0.1;
  o.config.phases.damping_s = 0.1;
  o.auto_confirm = true;
  o.participant = std::move(participant);
  return o;
}

// The robot's side: LowState at 500 Hz (tick in ms) until stopped.
class FakeRobotWriter {
 public:
  explicit FakeRobotWriter(std::shared_ptr<dds::Participant> p)
      : writer_(p, dds::topics::kLowState, dds::TopicClass::kRealtime) {
    thread_ = std::thread([this] {
      unitree_hg::msg::dds_::LowState_ s;
      s.mode_machine(5);
      s.imu_state().quaternion() = {1, 0, 0, 0};
      for (size_t j = 0; j < 29; ++j) {
        s.motor_state()[j].q(static_cast<float>(Joints()[static_cast<int>(j)].default_q));
      }
      PeriodicClock clock(500);
      clock.Start();
      for (uint32_t i = 1; !stop_.load(); ++i) {
        clock.Wait();
        s.tick(2 * i);
        // Samples 300..329 (0.6 s in, while streaming): every third has a wrong CRC and a knee
        // angle far beyond its range, which the deploy would damp on if it took the sample.
        const bool bad = i >= 300 && i < 330 && i % 3 == 0;
        s.motor_state()[3].q(bad ? 10.0f : static_cast<float>(Joints()[3].default_q));
        s.crc(dds::ComputeCrc(s) ^ (bad ? 1u : 0u));
        writer_.Write(s);
        last_sent_ = MonotonicSeconds();
      }
    });
  }
  ~FakeRobotWriter() { Stop(); }
  void Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  double last_sent() const { return last_sent_.load(); }

 private:
  dds::Publisher<LowStateT> writer_;
  std::atomic<bool> stop_{false};
  std::atomic<double> last_sent_{0};
  std::thread thread_;
};

// Every LowCmd the deploy sends, checked as it arrives.
struct LowCmdLog {
  std::mutex mutex;
  int received = 0, bad_crc = 0, bad_layout = 0;
  double first_damping = -1;  // monotonic s of the first kp 0, kd 8 command
};

dds::Subscriber<LowCmdT>::Callbacks Check(LowCmdLog& log) {
  dds::Subscriber<LowCmdT>::Callbacks cb;
  cb.on_sample = [&log](const unitree_hg::msg::dds_::LowCmd_& c, const auto&) {
    std::lock_guard<std::mutex> lock(log.mutex);
    ++log.received;
    if (dds::ComputeCrc(c) != c.crc()) ++log.bad_crc;
    bool layout = c.mode_pr() == 0 && c.mode_machine() == 5;
    for (size_t i = 0; i < 35; ++i) {
      const auto& m = c.motor_cmd()[i];
      layout = layout && (i < 29 ? m.mode() == 1 : (m.mode() == 0 && m.kp() == 0 && m.kd() == 0));
    }
    if (!layout) ++log.bad_layout;
    if (log.first_damping < 0 && c.motor_cmd()[0].kp() == 0 && c.motor_cmd()[0].kd() == 8) {
      log.first_damping = MonotonicSeconds();
    }
  };
  return cb;
}

TEST(DeployRunner, StreamsGoodLowCmdsAndDampsWhenLowStateStops) {
  auto participant = dds::testing::LoopbackParticipant("deploy-runner-test");
  LowCmdLog log;
  dds::Subscriber<LowCmdT> reader(participant, dds::topics::kLowCmd, dds::TopicClass::kRealtime,
                                  Check(log));
  std::mutex status_mutex;
  std::vector<std::string> published;
  dds::Subscriber<dart::msg::DeployTransitionPubSubType>::Callbacks scb;
  scb.on_sample = [&](const dart::msg::DeployTransition& t, const auto&) {
    std::lock_guard<std::mutex> lock(status_mutex);
    published.push_back(t.to_state().to_string());
  };
  dds::Subscriber<dart::msg::DeployTransitionPubSubType> status(participant, kStatusTopic,
                                                                dds::TopicClass::kGoals, scb);
  FakeRobotWriter robot(participant);
  const JointReference reference(Standing(500), Joints(), 0.05);  // 10 s: stopped before its end
  RunResult result;
  std::thread deploy([&] { result = RunDeploy(reference, Joints(), FastOptions(participant)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  robot.Stop();
  const double stopped = robot.last_sent();
  deploy.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  EXPECT_EQ(result.final_state, DeployState::kDone);
  EXPECT_TRUE(result.faulted);
  ASSERT_GE(result.transitions.size(), 5u);
  const Transition& fault = result.transitions[result.transitions.size() - 2];
  EXPECT_EQ(fault.from, DeployState::kStream);
  EXPECT_EQ(fault.to, DeployState::kDamping);
  EXPECT_NE(std::string(fault.reason.data()).find("stale"), std::string::npos);
  EXPECT_EQ(result.lowstate_bad_crc, 10u) << "every third of samples 300..329";
  EXPECT_EQ(result.crc_guard_drops, 0u);
  std::lock_guard<std::mutex> lock(log.mutex);
  EXPECT_GT(log.received, 500) << "about 1.5 s at 500 Hz";
  EXPECT_EQ(log.bad_crc, 0) << "no LowCmd with a bad CRC leaves the deploy";
  EXPECT_EQ(log.bad_layout, 0);
  ASSERT_GT(log.first_damping, 0);
  const double latency = log.first_damping - stopped;
  // The timeout is 50 ms; measured 51.3-51.9 ms on the busy 2-core machine (a cycle late).
  EXPECT_GT(latency, 0.045);
  EXPECT_LT(latency, 0.070) << "damping " << latency << " s after the last LowState";
  std::cout << "damping " << latency * 1e3 << " ms after the last LowState; " << log.received
            << " LowCmds, max wake-up latency " << result.max_latency_ns / 1000 << " us, "
            << result.overruns << " overruns\n";
  std::lock_guard<std::mutex> slock(status_mutex);
  EXPECT_EQ(published.size(), result.transitions.size());
  if (!published.empty()) {
    EXPECT_EQ(published.back(), "done");
  }
}

TEST(DeployRunner, EStopTopicSendsItToDamping) {
  auto participant = dds::testing::LoopbackParticipant("deploy-estop-test");
  FakeRobotWriter robot(participant);
  dds::Publisher<dart::msg::DeployCommandPubSubType> commands(participant, kCommandTopic,
                                                              dds::TopicClass::kWork);
  const JointReference reference(Standing(500), Joints(), 0.05);
  RunResult result;
  std::thread deploy([&] { result = RunDeploy(reference, Joints(), FastOptions(participant)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  dart::msg::DeployCommand stop;
  stop.kind(dart::msg::DEPLOY_ESTOP);
  stop.sender("test");
  commands.Write(stop);
  deploy.join();
  ASSERT_GE(result.transitions.size(), 2u);
  const Transition& fault = result.transitions[result.transitions.size() - 2];
  EXPECT_EQ(fault.to, DeployState::kDamping);
  EXPECT_STREQ(fault.reason.data(), "e-stop");
  EXPECT_TRUE(result.faulted);
}

// Without --yes nothing moves until the operator confirms on the command topic: it stays in zero
// torque, then a DEPLOY_CONFIRM starts the soft start, a second one the stream.
TEST(DeployRunner, OperatorConfirmsOnTheCommandTopic) {
  auto participant = dds::testing::LoopbackParticipant("deploy-confirm-test");
  FakeRobotWriter robot(participant);
  dds::Publisher<dart::msg::DeployCommandPubSubType> commands(participant, kCommandTopic,
                                                              dds::TopicClass::kWork);
  const JointReference reference(Standing(25), Joints(), 0.05);  // 0.48 s
  RunOptions options = FastOptions(participant);
  options.auto_confirm = false;
  RunResult result;
  std::thread deploy([&] { result = RunDeploy(reference, Joints(), options); });
  dart::msg::DeployCommand confirm;
  confirm.kind(dart::msg::DEPLOY_CONFIRM);
  confirm.sender("test");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  commands.Write(confirm);  // zero_torque -> soft_start
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  commands.Write(confirm);  // hold -> stream
  deploy.join();
  EXPECT_FALSE(result.faulted);
  const std::vector<DeployState> order = {
      DeployState::kZeroTorque, DeployState::kSoftStart, DeployState::kHold, DeployState::kStream,
      DeployState::kHoldLast,   DeployState::kDamping,   DeployState::kDone};
  ASSERT_EQ(result.transitions.size(), order.size());
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(result.transitions[i].to, order[i]) << i;
  // Zero torque lasted until the first confirmation (measured 0.58-0.59 s), hold until the
  // second (0.30 s).
  EXPECT_GT(result.transitions[1].time - result.transitions[0].time, 0.45);
  EXPECT_GT(result.transitions[3].time - result.transitions[2].time, 0.25) << "waited in hold";
}

TEST(DeployRunner, YesIsRefusedOnTheRobotsDomain) {
  RunOptions o;
  o.auto_confirm = true;
  o.config.network.domain = 0;
  const JointReference reference(Standing(2), Joints(), 0.05);
  EXPECT_THROW(RunDeploy(reference, Joints(), o), Error);
}

}  // namespace
}  // namespace dart::deploy
