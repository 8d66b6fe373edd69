#include "dart/deploy/sim_bridge.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <mutex>

#include "dart/core/error.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/dds/unitree_crc.h"
#include "dart/deploy/low_cmd.h"
#include "dart/deploy/realtime.h"
#include "dart/motion/clip_io.h"
#include "unitree_hgPubSubTypes.h"

namespace dart::deploy {
namespace {

using LowCmdT = unitree_hg::msg::dds_::LowCmd_PubSubType;
using LowStateT = unitree_hg::msg::dds_::LowState_PubSubType;

struct PendingCommand {
  sim::PdCommand pd;
  uint64_t seq = 0;
  double arrival = 0;  // monotonic s
  std::array<uint32_t, 4> reserve{};
};

}  // namespace

struct SimBridge::Impl {
  Impl(std::shared_ptr<dds::Participant> p, SimBridgeOptions o)
      : options(std::move(o)),
        scene(options.scene),
        lowstate(p, dds::topics::kLowState, dds::TopicClass::kRealtime),
        lowcmd(p, dds::topics::kLowCmd, dds::TopicClass::kRealtime, Callbacks()) {
    if (!(options.rate_hz > 0)) Fail("sim-bridge: rate {} Hz: expected > 0", options.rate_hz);
    if (options.initial != nullptr) {
      scene.SetState(*options.initial, 0);
      scene.mutable_data()->time = 0;
    } else {
      scene.ResetToDefault();
    }
    pelvis = scene.ids().bodies.pelvis;
    band_body = scene.BodyId(options.band.body);
  }

  dds::Subscriber<LowCmdT>::Callbacks Callbacks() {
    dds::Subscriber<LowCmdT>::Callbacks cb;
    cb.on_sample = [this](const unitree_hg::msg::dds_::LowCmd_& c, const auto&) {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.lowcmd_received;
      if (!LowCmdCrcOk(c)) {
        ++stats.lowcmd_bad_crc;
        return;
      }
      sim::PdCommand& pd = pending.pd;
      for (int j = 0; j < sim::kNumJoints; ++j) {
        const auto& m = c.motor_cmd()[static_cast<size_t>(j)];
        const bool on = m.mode() == 1;
        pd.q[j] = m.q();
        pd.dq[j] = m.dq();
        pd.kp[j] = on ? m.kp() : 0.0;
        pd.kd[j] = on ? m.kd() : 0.0;
        pd.tau[j] = on ? m.tau() : 0.0;
      }
      ++pending.seq;
      pending.arrival = MonotonicSeconds();
      pending.reserve = c.reserve();
    };
    return cb;
  }

  void ApplyBand() {
    if (!options.band.enabled) return;
    const mjData* d = scene.data();
    const int b = band_body;
    const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    // The body's linear velocity in the world frame at its origin.
    double vel[6];
    mj_objectVelocity(scene.model(), d, mjOBJ_BODY, b, vel, 0);
    const Eigen::Vector3d v(vel[3], vel[4], vel[5]);
    const Eigen::Vector3d delta = options.band.anchor - x;
    const double dist = delta.norm();
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    if (dist > 1e-9) {
      const Eigen::Vector3d dir = delta / dist;
      f = (options.band.stiffness * (dist - options.band.length) -
           options.band.damping * v.dot(dir)) *
          dir;
    }
    mjData* md = scene.mutable_data();
    for (int i = 0; i < 3; ++i) md->xfrc_applied[6 * b + i] = f[i];
  }

  void Record() {
    const mjData* d = scene.data();
    const int r = scene.ids().root_qpos;
    std::array<double, 7 + sim::kNumJoints + 7> row{};
    for (int i = 0; i < 7; ++i) row[static_cast<size_t>(i)] = d->qpos[r + i];
    const sim::JointVector q = scene.pd().JointPositions(d);
    for (int j = 0; j < sim::kNumJoints; ++j) row[static_cast<size_t>(7 + j)] = q[j];
    if (scene.has_box()) {
      for (int i = 0; i < 7; ++i)
        row[static_cast<size_t>(36 + i)] = d->qpos[scene.ids().box_qpos + i];
    }
    rows.push_back(row);
  }

  void Publish() {
    const mjData* d = scene.data();
    const sim::JointVector q = scene.pd().JointPositions(d);
    const sim::JointVector dq = scene.pd().JointVelocities(d);
    const sim::JointVector& tau = scene.pd().last_torque();
    state.mode_pr(0);
    state.mode_machine(options.mode_machine);
    state.tick(static_cast<uint32_t>(std::llround((held_s + d->time) * 1000.0)));
    auto& motors = state.motor_state();
    for (int j = 0; j < sim::kNumJoints; ++j) {
      auto& m = motors[static_cast<size_t>(j)];
      m.mode(1);
      m.q(static_cast<float>(q[j]));
      m.dq(static_cast<float>(dq[j]));
      m.tau_est(static_cast<float>(tau[j]));
    }
    const int r = scene.ids().root_qpos, dof = scene.ids().root_dof;
    const Eigen::Quaterniond quat(d->qpos[r + 3], d->qpos[r + 4], d->qpos[r + 5], d->qpos[r + 6]);
    auto& imu = state.imu_state();
    imu.quaternion() = {static_cast<float>(quat.w()), static_cast<float>(quat.x()),
                        static_cast<float>(quat.y()), static_cast<float>(quat.z())};
    imu.gyroscope() = {static_cast<float>(d->qvel[dof + 3]), static_cast<float>(d->qvel[dof + 4]),
                       static_cast<float>(d->qvel[dof + 5])};
    const Eigen::Vector3d acc_world(d->qacc[dof], d->qacc[dof + 1], d->qacc[dof + 2] + 9.81);
    const Eigen::Vector3d acc = quat.normalized().toRotationMatrix().transpose() * acc_world;
    imu.accelerometer() = {static_cast<float>(acc.x()), static_cast<float>(acc.y()),
                           static_cast<float>(acc.z())};
    const Eigen::Vector3d rpy = quat.normalized().toRotationMatrix().eulerAngles(2, 1, 0);
    imu.rpy() = {static_cast<float>(rpy[2]), static_cast<float>(rpy[1]),
                 static_cast<float>(rpy[0])};
    state.crc(dds::ComputeCrc(state));
    lowstate.Write(state);
    ++stats.lowstate_published;
  }

  SimBridgeOptions options;
  sim::Scene scene;
  dds::Publisher<LowStateT> lowstate;
  mutable std::mutex mutex;  // pending and the command counters
  PendingCommand pending;
  SimBridgeStats stats;
  dds::Subscriber<LowCmdT> lowcmd;
  unitree_hg::msg::dds_::LowState_ state;
  int pelvis = -1, band_body = -1;
  double held_s = 0;
  std::vector<std::array<double, 43>> rows;
};

SimBridge::SimBridge(std::shared_ptr<dds::Participant> participant, SimBridgeOptions options)
    : impl_(std::make_unique<Impl>(std::move(participant), std::move(options))) {}

SimBridge::~SimBridge() = default;

const sim::Scene& SimBridge::scene() const { return impl_->scene; }

SimBridgeStats SimBridge::Run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  const double dt = s.options.scene.timestep;
  const double period = 1.0 / s.options.rate_hz;
  const double record_dt = 1.0 / s.options.record_fps;
  sim::PdCommand command;  // zero gains: no torque before the first LowCmd
  uint64_t applied_seq = 0;
  double next_record = s.scene.time();
  PeriodicClock clock(s.options.rate_hz);
  clock.Start();
  const double wall0 = MonotonicSeconds();
  double sim0 = s.scene.time();
  s.Record();
  next_record += record_dt;
  s.Publish();
  while (!stop.load()) {
    clock.Wait();
    const double wall = MonotonicSeconds() - wall0;
    if (s.options.hold_until_command && applied_seq == 0) {
      std::lock_guard<std::mutex> lock(s.mutex);
      if (s.pending.seq == 0) {
        s.held_s = wall;
        sim0 = s.scene.time() - wall;
        s.Publish();
        continue;
      }
    }
    double target = sim0 + wall;
    // More than 0.1 s behind the wall clock (a slow machine): carry on from here, counted.
    if (target - s.scene.time() > 0.1) {
      ++s.stats.late_cycles;
      sim0 = s.scene.time() - wall + period;
      target = sim0 + wall;
    }
    while (s.scene.time() + 0.5 * dt < target) {
      {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (s.pending.seq != applied_seq) {
          command = s.pending.pd;
          applied_seq = s.pending.seq;
          ++s.stats.lowcmd_applied;
          const double now = MonotonicSeconds();
          s.stats.max_apply_latency_s =
              std::max(s.stats.max_apply_latency_s, now - s.pending.arrival);
          if (s.options.on_apply) s.options.on_apply(s.pending.reserve, s.pending.arrival, now);
        }
      }
      s.ApplyBand();
      const sim::SimStatus status = s.scene.PhysicsStep(command);
      ++s.stats.physics_steps;
      if (!status.ok()) {
        s.stats.sim_error = status.message;
        break;
      }
      if (s.scene.time() + 1e-9 >= next_record) {
        s.Record();
        next_record += record_dt;
      }
    }
    if (!s.stats.sim_error.empty()) break;
    s.Publish();
    if (s.options.duration_s > 0 && s.scene.time() >= s.options.duration_s) break;
  }
  SimBridgeStats out;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.stats.sim_time = s.scene.time();
    s.stats.held_s = s.held_s;
    out = s.stats;
  }
  if (!s.options.record.empty()) {
    motion::WriteClipNpz(Recording(), s.options.record);
    spdlog::info("sim-bridge: wrote {} ({} frames)", s.options.record.string(), s.rows.size());
  }
  return out;
}

motion::Clip SimBridge::Recording() const {
  const Impl& s = *impl_;
  motion::Clip clip;
  clip.fps = s.options.record_fps;
  const int n = static_cast<int>(s.rows.size());
  clip.root_pos.resize(n, 3);
  clip.root_quat.resize(n, 4);
  clip.joint_pos.resize(n, sim::kNumJoints);
  if (s.scene.has_box()) {
    clip.object_pos.resize(n, 3);
    clip.object_quat.resize(n, 4);
  }
  for (int t = 0; t < n; ++t) {
    const auto& row = s.rows[static_cast<size_t>(t)];
    for (int i = 0; i < 3; ++i) clip.root_pos(t, i) = row[static_cast<size_t>(i)];
    for (int i = 0; i < 4; ++i) clip.root_quat(t, i) = row[static_cast<size_t>(3 + i)];
    for (int j = 0; j < sim::kNumJoints; ++j)
      clip.joint_pos(t, j) = row[static_cast<size_t>(7 + j)];
    if (s.scene.has_box()) {
      for (int i = 0; i < 3; ++i) clip.object_pos(t, i) = row[static_cast<size_t>(36 + i)];
      for (int i = 0; i < 4; ++i) clip.object_quat(t, i) = row[static_cast<size_t>(39 + i)];
    }
  }
  clip.metadata["source"] = "dart sim-bridge";
  return clip;
}

}  // namespace dart::deploy
